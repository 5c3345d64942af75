#include "dualhex/plugin/imperfections.h"

#include <cmath>
#include <utility>

namespace dualhex::plugin {

Imperfections imperfect_vehicle() {
  Imperfections imp;
  imp.fuselage_com_offset_m = control::Vec3(0.005, 0.005, 0.0);
  imp.C_L_scale = {1.03, 0.97, 1.015, 0.985, 1.03, 0.97};
  imp.C_T_scale = {0.98, 1.03, 1.01, 0.97, 0.99, 1.02};
  imp.motor_tau_scale = {1.10, 0.90, 1.05, 0.95, 0.90, 1.10};
  imp.rotor_inertia_scale = {1.20, 0.85, 1.10, 0.80, 0.90, 1.15};
  imp.frame_inertia_scale = {control::Vec3(1.20, 0.85, 1.10), control::Vec3(0.80, 1.15, 0.90)};
  imp.frame_com_offset_m = {control::Vec3(0.003, -0.002, 0.0), control::Vec3(-0.002, 0.003, -0.002)};
  imp.hinge_friction_Nm = 0.002;
  return imp;
}

control::Vec3 spread_scaled_inertia(const control::Vec3& I, const control::Vec3& scale) {
  const control::Vec3 S(0.5 * (I.y() + I.z() - I.x()), 0.5 * (I.x() + I.z() - I.y()), 0.5 * (I.x() + I.y() - I.z()));
  const control::Vec3 s = S.cwiseProduct(scale);
  return control::Vec3(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
}

bool physical_inertia(const control::Vec3& I) {
  // MuJoCo's compiler (user_objects.cc) refuses A + B < C (1 + mjEPS); the same margin here.
  const double eps = 1e-10;
  return I.minCoeff() > 0.0 && I.x() + I.y() >= I.z() * (1.0 - eps) && I.x() + I.z() >= I.y() * (1.0 - eps) &&
         I.y() + I.z() >= I.x() * (1.0 - eps);
}

bool check_imperfections(const Imperfections& imp, std::string* error) {
  for (int i = 0; i < 6; ++i) {
    const double scales[4] = {imp.C_L_scale[i], imp.C_T_scale[i], imp.motor_tau_scale[i], imp.rotor_inertia_scale[i]};
    const char* names[4] = {"C_L_scale", "C_T_scale", "motor_tau_scale", "rotor_inertia_scale"};
    for (int k = 0; k < 4; ++k) {
      if (!(std::isfinite(scales[k]) && scales[k] > 0.0 && scales[k] <= 10.0)) {
        *error = std::string("imperfection ") + names[k] + "[" + std::to_string(i + 1) +
                 "] = " + std::to_string(scales[k]) + " is out of range; allowed: (0, 10]";
        return false;
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(imp.fuselage_com_offset_m[k]) && std::fabs(imp.fuselage_com_offset_m[k]) <= 0.1)) {
      *error = "imperfection fuselage_com_offset_m[" + std::to_string(k) + "] is out of range; allowed: [-0.1, 0.1] m";
      return false;
    }
  }
  const char* frame_names[2] = {"top", "bottom"};
  for (int f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const double s = imp.frame_inertia_scale[f][k], o = imp.frame_com_offset_m[f][k];
      if (!(std::isfinite(s) && s > 0.0 && s <= 10.0)) {
        *error = std::string("imperfection ") + frame_names[f] + "_inertia_scale[" + std::to_string(k) +
                 "] = " + std::to_string(s) + " is out of range; allowed: (0, 10]";
        return false;
      }
      if (!(std::isfinite(o) && std::fabs(o) <= 0.05)) {
        *error = std::string("imperfection ") + frame_names[f] + "_com_offset_m[" + std::to_string(k) +
                 "] is out of range; allowed: [-0.05, 0.05] m";
        return false;
      }
    }
  if (!(std::isfinite(imp.hinge_friction_Nm) && imp.hinge_friction_Nm >= 0.0 && imp.hinge_friction_Nm <= 1.0)) {
    *error = "imperfection hinge_friction_Nm = " + std::to_string(imp.hinge_friction_Nm) +
             " is out of range; allowed: [0, 1] N m";
    return false;
  }
  for (const auto& [name, value] : {std::pair<const char*, double>{"mass_scale", imp.mass_scale},
                                    std::pair<const char*, double>{"inertia_scale", imp.inertia_scale}}) {
    if (!(std::isfinite(value) && value > 0.0 && value <= 10.0)) {
      *error = std::string("imperfection ") + name + " = " + std::to_string(value) + " is out of range; allowed: (0, 10]";
      return false;
    }
  }
  return true;
}

bool apply_model_imperfections(mjModel* m, const VehicleModel& v, const Imperfections& imp, std::string* error) {
  if (!check_imperfections(imp, error)) return false;
  const int b = v.fuselage_body;
  for (int k = 0; k < 3; ++k) m->body_ipos[3 * b + k] += imp.fuselage_com_offset_m[k];
  for (int body = 1; body < m->nbody; ++body) {
    if (m->body_rootid[body] != b) continue;
    m->body_mass[body] *= imp.mass_scale;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * body + k] *= imp.mass_scale * imp.inertia_scale;
  }
  for (int i = 0; i < 6; ++i) {
    const int a = v.rotor_ids[i].actuator;
    m->actuator_gear[6 * a + 5] *= imp.C_T_scale[i] / imp.C_L_scale[i];
  }
  // The frames: body_ipos is in the body's frame, whose origin is the pivot (the hinges sit
  // there), and body_inertia is along the principal axes (body_iquat), here the frame's own.
  for (int f = 0; f < 2; ++f) {
    const FrameIds& frame = v.frame(f);
    double* I = m->body_inertia + 3 * frame.body;
    const control::Vec3 scaled = spread_scaled_inertia(control::Vec3(I[0], I[1], I[2]), imp.frame_inertia_scale[f]);
    for (int k = 0; k < 3; ++k) {
      m->body_ipos[3 * frame.body + k] += imp.frame_com_offset_m[f][k];
      I[k] = scaled[k];
    }
    m->dof_frictionloss[frame.roll_dof] += imp.hinge_friction_Nm;
    m->dof_frictionloss[frame.pitch_dof] += imp.hinge_friction_Nm;
  }
  // Every perturbed body must still be one that exists (the compiler checked the nominal ones).
  for (int body = 1; body < m->nbody; ++body) {
    if (m->body_rootid[body] != b) continue;
    const control::Vec3 I(m->body_inertia[3 * body], m->body_inertia[3 * body + 1], m->body_inertia[3 * body + 2]);
    if (!physical_inertia(I)) {
      const char* name = mj_id2name(m, mjOBJ_BODY, body);
      *error = "imperfections give body '" + std::string(name ? name : "?") + "' principal inertia (" +
               std::to_string(I.x()) + ", " + std::to_string(I.y()) + ", " + std::to_string(I.z()) +
               ") kg m^2, which no body has; allowed: positive, each at most the sum of the other two";
      return false;
    }
  }
  // Masses and centres of mass feed derived constants (body_subtreemass, which mj_comPos
  // divides by, the constraint solver's inverse weights, and body_sameframe: without its
  // recomputation kinematics would take the fuselage's centre of mass to be at its origin and
  // ignore the offset): recompute them.
  mjData* d = mj_makeData(m);
  mj_setConst(m, d);
  mj_deleteData(d);
  return true;
}

void apply_rotor_imperfections(const Imperfections& imp, RotorRunState* run) {
  for (int i = 0; i < 6; ++i) {
    run->thrust_scale[i] = imp.C_L_scale[i];
    run->motor_tau_scale[i] = imp.motor_tau_scale[i];
    run->inertia_scale[i] = imp.rotor_inertia_scale[i];
  }
}

}  // namespace dualhex::plugin
