#include "dualhex/plugin/vehicle_aero.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "dualhex/physics/aerodynamics.h"
#include "dualhex/physics/propulsion_data.h"

namespace dualhex::plugin {
namespace {
using control::Vec3;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Vec3 v3(const mjtNum* a) { return Vec3(a[0], a[1], a[2]); }

// Linear velocity (world axes) of an object's frame origin: site, or a body's centre of mass.
Vec3 linear_velocity_W(const mjModel* m, const mjData* d, int type, int id) {
  mjtNum res[6];
  mj_objectVelocity(m, d, type, id, res, 0);
  return Vec3(res[3], res[4], res[5]);
}

// Bluff-body drag of a body with separate drag areas along its own z and in its xy plane:
// F_B = -1/2 rho |v| diag(A_xy, A_xy, A_z) v_B, v the body's velocity relative to the air.
Vec3 body_drag_W(const mjtNum* xmat, const Vec3& v_rel_W, double cda_xy, double cda_z, double rho) {
  const Eigen::Map<const RowMat3> R_WB(xmat);
  const Vec3 v_B = R_WB.transpose() * v_rel_W;
  const Vec3 f_B = -0.5 * rho * v_B.norm() * Vec3(cda_xy * v_B.x(), cda_xy * v_B.y(), cda_z * v_B.z());
  return R_WB * f_B;
}
}  // namespace

bool read_aero_config(ConfigReader& c, AeroConfig* out) {
  c.boolean("aero.interference", &out->interference);
  c.boolean("aero.rotor_drag", &out->rotor_drag);
  c.boolean("aero.inflow", &out->inflow);
  c.boolean("aero.ground_effect", &out->ground_effect);
  c.boolean("aero.airframe_drag", &out->airframe_drag);
  c.number("aero.ground_height", -1e4, 1e4, "m", &out->ground_height_m);
  double mean[3] = {out->wind.mean_W.x(), out->wind.mean_W.y(), out->wind.mean_W.z()};
  c.numbers("wind.mean", 3, -50.0, 50.0, "m/s", mean);
  out->wind.mean_W = Vec3(mean[0], mean[1], mean[2]);
  int turbulence = static_cast<int>(out->wind.turbulence);
  c.choice("wind.turbulence", {"none", "light", "moderate", "severe"}, &turbulence);
  out->wind.turbulence = static_cast<physics::Turbulence>(turbulence);
  double seed = static_cast<double>(out->wind.seed);
  c.whole_number("wind.seed", 0.0, 9007199254740992.0, "", &seed);
  out->wind.seed = static_cast<std::uint64_t>(seed);
  return c.ok();
}

void VehicleAero::configure(const mjModel*, const VehicleModel& v, const AeroConfig& config) {
  config_ = config;
  fuselage_ = v.fuselage_body;
  frames_[0] = v.top.body;
  frames_[1] = v.bottom.body;
  for (int i = 0; i < 6; ++i) rotor_site_[i] = v.rotor_ids[i].site;
  const physics::PropulsionDataSet& data = physics::propulsion_data();
  rotor_radius_m_ = 0.5 * data.prop.diameter_m;
  air_density_kg_m3_ = data.prop.air_density_kg_m3;
}

AeroNow still_air_now() {
  AeroNow air{};
  for (int i = 0; i < kMaxRotors; ++i) air.interference[i] = 1.0;
  return air;
}

void VehicleAero::reset(AeroState* as) const {
  *as = AeroState{};
  physics::wind_reset(config_.wind, &as->wind);
}

void VehicleAero::apply(const mjModel* m, mjData* d, const RotorSet& rotors, const RotorRunState& run,
                        const AeroState& state, AeroNow* as, PropulsionNow* ps, BodyWrenches* wrenches) const {
  const double rho = air_density_kg_m3_, R = rotor_radius_m_;
  const Vec3 wind_W = physics::wind_velocity_W(config_.wind, state.wind, d->time);
  Vec3 total_W = Vec3::Zero();
  Vec3 pos[kMaxRotors], axis[kMaxRotors], v_rel[kMaxRotors], air_rel[kMaxRotors];
  double v_h[kMaxRotors], omega[kMaxRotors], static_thrust[kMaxRotors];
  for (int i = 0; i < 6; ++i) {
    const int s = rotor_site_[i];
    pos[i] = v3(d->site_xpos + 3 * s);
    axis[i] = Vec3(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5], d->site_xmat[9 * s + 8]);
    v_rel[i] = linear_velocity_W(m, d, mjOBJ_SITE, s) - wind_W;  // the rotor through the air
    air_rel[i] = -v_rel[i];                                       // the air past the rotor
    omega[i] = rotors.speed(d, i);
    // The static thrust (no aerodynamic factor) sets the slipstream: C_L w^2 x its condition.
    static_thrust[i] = rotors.static_thrust_N(d, i, run);
    v_h[i] = physics::induced_velocity_hover_m_s(static_thrust[i], R, rho);
  }
  for (int i = 0; i < 6; ++i) {
    double inflow = 1.0, ground = 1.0, interference = 1.0, interference_torque = 1.0;
    if (config_.inflow && v_h[i] > 0.0) {
      const double climb = v_rel[i].dot(axis[i]);
      inflow = physics::inflow_thrust_factor(climb, (v_rel[i] - climb * axis[i]).norm(), v_h[i]);
    }
    if (config_.ground_effect) ground = physics::ground_effect_factor(pos[i].z() - config_.ground_height_m, R);
    if (config_.interference && i >= 3) {
      const physics::InterferenceFactor f =
          physics::slipstream_interference(pos, axis, v_h, air_rel, 3, R, pos[i], axis[i]);
      interference = f.thrust;
      interference_torque = f.torque;
    }
    as->interference[i] = interference;
    const double thrust_factor = inflow * ground * interference;
    ps->aero_thrust_factor[i] = thrust_factor;
    // The drag torque: the gear makes kappa times the (factored) thrust; an immersed rotor's
    // torque changes by its own factor, so the difference is applied about the rotor's axis
    // (inflow and ground effect change thrust and torque alike here).
    const double torque_factor = inflow * ground * interference_torque;
    ps->aero_torque_factor[i] = torque_factor;
    if (torque_factor != thrust_factor) {
      const RotorParams& p = rotors.nominal(i);
      const Vec3 tau = -p.spin * p.kappa_m * static_thrust[i] * (torque_factor - thrust_factor) * axis[i];
      wrenches->add_torque(m, d, m->site_bodyid[rotor_site_[i]], tau.data());
    }
    if (config_.rotor_drag) {
      const Vec3 h = physics::rotor_h_force(axis[i], v_rel[i], omega[i], physics::h_force_coefficient());
      wrenches->add_force_at(m, d, m->site_bodyid[rotor_site_[i]], h.data(), d->site_xpos + 3 * rotor_site_[i]);
      total_W += h;
    }
  }
  if (config_.airframe_drag) {
    const physics::AirframeDrag a = physics::airframe_drag_areas();
    const int bodies[3] = {fuselage_, frames_[0], frames_[1]};
    for (int k = 0; k < 3; ++k) {
      const int b = bodies[k];
      const Vec3 v = linear_velocity_W(m, d, mjOBJ_BODY, b) - wind_W;
      const Vec3 f = k == 0 ? body_drag_W(d->xmat + 9 * b, v, a.fuselage_horizontal_cda_m2, a.fuselage_vertical_cda_m2, rho)
                            : body_drag_W(d->xmat + 9 * b, v, a.frame_horizontal_cda_m2, a.frame_vertical_cda_m2, rho);
      wrenches->add_force_at(m, d, b, f.data(), d->xipos + 3 * b);
      total_W += f;
    }
  }
  for (int k = 0; k < 3; ++k) {
    as->wind_W[k] = wind_W[k];
    as->force_W[k] = total_W[k];
  }
  // Taylor's frozen turbulence: the gusts' spatial pattern passes the vehicle at its speed
  // relative to the mean wind; the height is the vehicle's centre of mass above the floor.
  as->airspeed_m_s = (linear_velocity_W(m, d, mjOBJ_BODY, fuselage_) - config_.wind.mean_W).norm();
  as->height_m = d->subtree_com[3 * fuselage_ + 2] - config_.ground_height_m;
}

void VehicleAero::advance(const mjModel* m, const AeroNow& start, AeroState* as) const {
  if (config_.wind.turbulence == physics::Turbulence::kNone) return;
  physics::wind_step(config_.wind, m->opt.timestep, start.height_m, start.airspeed_m_s, &as->wind);
}

}  // namespace dualhex::plugin
