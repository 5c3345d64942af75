// The controller's frame torques and joint correction checked against MuJoCo's universal
// joints (issue 15, "tests with teeth").
//
// The controller (controller/, no MuJoCo) computes, for a frame it wants to hold, the torque
// about the frame's own x and y axes from the frame's Euler equation projected on the two
// hinge axes (frame_torque_for_acceleration, controller/README.md):
//   N = J_F alpha + w x J_F w + w x h,  tau_y = N_y,  tau_x = N_x + tan(theta) (N_z - tau_z,drag),
// and the allocation assumes that the fuselage then receives eq. (7)'s body moment plus
// joint_drag_correction_B (the drag torque reaches it along c = Rx(phi) e3 with magnitude
// kappa T / cos(theta); DESIGN.md "What the universal joint really passes on"). Here MuJoCo
// is the judge: the torques go through the controller's mixer to the three rotor thrusts,
// the plant (the plugin's rotors, MuJoCo's gear for the drag torque, the plugin's gyroscopic
// reaction) applies them, and MuJoCo's multibody dynamics of the two hinges say whether the
// frame really is held and what the fuselage really receives.
//
// Equation numbers are DESIGN.md's / the compiled paper's (geometry.h): (1) R_BF = Rx(phi)
// Ry(theta), (6) the rotational dynamics, (7) the body moment.
//
// How the bench is built, and why:
// - Gravity off and the air off (aero.* false): the only loads on a frame are its rotors and
//   its joint, the terms the formula models. External mode: d->ctrl, not the controller, owns
//   the rotors.
// - The fuselage is held by making it heavy (mjModel body_mass 1e16 kg, an isotropic
//   body_inertia of 1e12 kg m^2, set after compilation) rather than by a weld or by removing
//   its freejoint: MuJoCo's weld is a soft constraint (solimp <= 0.9999 leaves 1e-4 of the free
//   acceleration, ~1e-5 rad/s^2 here, far above the tolerances below), and the plugin refuses a
//   fuselage without its freejoint. An isotropic body turning at constant w_B has exactly zero
//   w x J w; the frames' reactions (< 1 N m) turn it by < 1e-12 rad/s^2 and the thrust (8 N)
//   moves it by < 1e-15 m/s^2 (the frames' share of that motion, m_F a h, is < 1e-16 N m). So
//   the hinges are the only joints that move, and the fuselage's angular acceleration times its
//   inertia IS the torque the joints pass to it (part 2).
// - The thrusts are applied by the plugin, as in flight: each rotor's speed is set so that
//   C_L w^2 equals its thrust (d->act, with the ESC in its steady state), so the thrust
//   (actuator_force), the drag torque (the actuator's gear 0 0 1 0 0 -/+kappa) and the
//   gyroscopic reaction -w_F x h (qfrc_passive) are the plant's own, none re-implemented here.
//   xfrc_applied would have made the test apply its own idea of the drag and gyroscopic torques,
//   the very terms under test. The ESC integrator is set so that the motor torque equals the
//   rotor's drag and losses exactly (dw/dt = 0, measured < 2e-11 rad/s^2): the ESC follows the
//   DShot command grid (w_max / 1999 = 1.1 rad/s), and its speed error alone gave dw/dt up to
//   88 rad/s^2 here, a spin-up reaction I_r dw/dt of 3e-4 N m per rotor.
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dualhex/controller/frame_controller.h"
#include "dualhex/controller/geometry.h"
#include "dualhex/controller/mixer.h"
#include "dualhex/plugin/rotor_model.h"
#include "dualhex/plugin/vehicle_model.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "test_util.h"

namespace {

namespace control = dualhex::control;
namespace plugin = dualhex::plugin;
using dualhex::test::DataPtr;
using dualhex::test::ExpectNoWarnings;
using dualhex::test::LoadModelFromString;
using dualhex::test::MakeData;
using dualhex::test::ModelPtr;
using dualhex::test::ReadSourceFile;

using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kHeavyMass_kg = 1e16;       // the held fuselage (see the header)
constexpr double kHeavyInertia_kgm2 = 1e12;  // isotropic, about its centre of mass

// The vehicle the controller knows (its nominal parameters; models/dualhex.xml holds the same
// values, tests/model_test.cc checks them).
const control::VehicleParams& Params() {
  static const control::VehicleParams p = control::default_vehicle_params();
  return p;
}

// Tolerance on a held frame's hinge accelerations. The computation is exact (no small-angle
// step anywhere), so only rounding (torques ~1e-2 N m over J_F ~ 5e-4 kg m^2: ~1e-13 rad/s^2)
// and the heavy fuselage's own motion (reaction / 1e12 < 1e-12 rad/s^2) are left. The scale a
// controller cares about is what one rotor's 1 % thrust error does to the frame: 0.01 f d / J_xx
// at the hover share f = m g / 6 and arm d = 0.12 m, 3.5 rad/s^2. 1e-9 of it, 3.5e-9 rad/s^2,
// is far below anything the frame loop could notice and far above rounding.
double OnePercentRotorErrorAcceleration() {
  const control::VehicleParams& p = Params();
  const double f_hover_N = p.mass_kg * p.gravity_m_s2 / 6.0;
  return 0.01 * f_hover_N * p.top.r_rotor_F[0].norm() / p.top.J_F(0, 0);
}
double HingeTolerance() { return 1e-9 * OnePercentRotorErrorAcceleration(); }

// Tolerance on the torque the fuselage receives (part 2): 1e-9 of the yaw torque one rotor's
// 1 % thrust error makes through its drag (kappa 0.01 f = 1.9e-4 N m), 1.9e-13 N m. The
// reaction is read as 1e12 kg m^2 x MuJoCo's fuselage acceleration, exact up to the rounding
// of the generalised forces (~1 N m x 1e-16) and the held frames' residual accelerations
// (measured < 2e-12 rad/s^2, times J_F < 1e-15 N m).
double ReactionTolerance() {
  const control::VehicleParams& p = Params();
  return 1e-9 * p.kappa_m * 0.01 * p.mass_kg * p.gravity_m_s2 / 6.0;
}

// models/dualhex.xml with some <config> values replaced (each key must exist there).
std::string VehicleXmlWith(const std::vector<std::pair<std::string, std::string>>& config) {
  std::string xml = ReadSourceFile("models/dualhex.xml");
  for (const auto& [key, value] : config) {
    const std::string tag = "<config key=\"" + key + "\" value=\"";
    const size_t at = xml.find(tag);
    EXPECT_NE(at, std::string::npos) << "no config key " << key << " in models/dualhex.xml";
    if (at == std::string::npos) continue;
    const size_t from = at + tag.size();
    xml.replace(from, xml.find('"', from) - from, value);
  }
  return xml;
}

// The scene with gravity off, the air off, external mode, the fuselage made heavy.
struct Bench {
  ModelPtr m;
  DataPtr d;
  plugin::VehiclePlugin* p = nullptr;
  const plugin::VehicleModel& v() const { return p->vehicle(); }
};

std::unique_ptr<Bench> MakeBench() {
  auto b = std::make_unique<Bench>();
  b->m = LoadModelFromString(ReadSourceFile("models/scene.xml"), "scene.xml",
                             {{"dualhex.xml", VehicleXmlWith({{"mode", "external"},
                                                              {"gyroscopic", "true"},
                                                              {"aero.interference", "false"},
                                                              {"aero.rotor_drag", "false"},
                                                              {"aero.inflow", "false"},
                                                              {"aero.ground_effect", "false"},
                                                              {"aero.airframe_drag", "false"}})}});
  if (!b->m) return nullptr;
  mjModel* m = b->m.get();
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = 0.0;
  b->d = MakeData(m);  // the plugin's init runs here, on the model as shipped
  b->p = plugin::VehiclePlugin::of(m, b->d.get());
  EXPECT_NE(b->p, nullptr);
  if (!b->p) return nullptr;
  // The held fuselage. Its centre of mass is its origin (inertial pos 0 0 0), so its angular
  // acceleration times kHeavyInertia_kgm2 is the torque about that origin. body_subtreemass is kept
  // consistent (MuJoCo uses it for subtree_com, the reference point of its spatial algebra).
  const int fus = b->v().fuselage_body;
  EXPECT_EQ(Vec3(m->body_ipos[3 * fus], m->body_ipos[3 * fus + 1], m->body_ipos[3 * fus + 2]).norm(), 0.0);
  const double extra_kg = kHeavyMass_kg - m->body_mass[fus];
  m->body_mass[fus] = kHeavyMass_kg;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * fus + k] = kHeavyInertia_kgm2;
  for (int body = fus; body >= 0; body = body == 0 ? -1 : m->body_parentid[body]) m->body_subtreemass[body] += extra_kg;
  return b;
}

// One held configuration: hinge angles of both frames, their collective thrusts, the
// fuselage's attitude and (constant) angular velocity. Hinge rates are zero throughout.
struct Case {
  const char* name;
  Vec2 tilt_top_deg, tilt_bottom_deg;  // (phi, theta) of eq. (1)
  double thrust_top_N, thrust_bottom_N;
  Vec3 w_B_rad_s;                      // fuselage angular velocity, B axes
};

const Eigen::Quaterniond kQ_WB(Eigen::AngleAxisd(0.4, Vec3(0.2, 1.0, 0.3).normalized()));

// Tilts of 0, +/-10 and +/-17 deg (the allocation's limit), alone and mixed, both frames at
// once, and two turning cases where the rotors' gyroscopic torque w_F x h is the largest term
// (|h| ~ 0.015 N m s per frame). The still cases put the fuselage at a general attitude kQ_WB
// (gravity is off: it only exercises the axes). The turning ones keep it at the identity
// attitude, with rates of few mantissa bits: an isotropic 1e12 kg m^2 inertia turned into other
// axes is isotropic only to 1e12 eps = 1e-4 kg m^2, and its rounded w x J w (measured 1.4e-4 N m)
// would swamp the reaction of part 2; at the identity and with these rates it is exactly zero.
const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {"level", {0, 0}, {0, 0}, 3.92, 3.92, Vec3::Zero()},
      {"roll only +/-10", {10, 0}, {-10, 0}, 3.92, 3.92, Vec3::Zero()},
      {"pitch only 10 / -17", {0, 10}, {0, -17}, 3.92, 3.92, Vec3::Zero()},
      {"both 17", {17, 17}, {-17, 17}, 3.92, 3.92, Vec3::Zero()},
      {"mixed -17/-10, 10/-17", {-17, -10}, {10, -17}, 3.92, 3.92, Vec3::Zero()},
      {"mixed, unequal thrust", {-10, 17}, {17, -10}, 4.5, 3.0, Vec3::Zero()},
      {"turning, level frames", {0, 0}, {0, 0}, 3.92, 3.92, Vec3(1.0, 0.5, -0.25)},
      {"turning, tilted frames", {10, -17}, {-17, 10}, 4.2, 3.6, Vec3(0.75, -0.5, 1.25)},
  };
  return cases;
}
bool Turning(const Case& c) { return c.w_B_rad_s.norm() > 0.0; }

// Which frame torque to apply: the controller's, or a hand-made one with a term removed.
enum class Torque { kController, kWithoutDragTerm, kWithoutGyroscopicTerm };

struct FrameResult {
  double phi_rad = 0.0, theta_rad = 0.0;
  std::array<double, 3> thrust_N{};  // as the mixer gave them (and MuJoCo applied them)
  Vec3 w_F = Vec3::Zero();                // rad/s, the frame's angular velocity, frame axes
  Vec3 h_F = Vec3::Zero();                // N m s, its rotors' spin momentum, frame axes
  Vec2 hinge_qacc_rad_s2 = Vec2::Zero();  // MuJoCo's (roll, pitch)
  double thrust_sum_N() const { return thrust_N[0] + thrust_N[1] + thrust_N[2]; }
};
struct HeldResult {
  FrameResult frame[2];       // top, bottom
  Vec3 reaction_B = Vec3::Zero();  // N m, torque the joints pass to the fuselage (about its origin, B axes)
};

// The frame torque by hand, for the teeth: the frame's Euler equation (6) at alpha = 0,
// N = w x (J w + h), projected on the hinges with one term left out.
Vec2 HandTorque(const control::FrameGeometry& f, double theta_rad, double thrust_N, const Vec3& w_F,
                const Vec3& h_F, Torque which) {
  const Vec3 gyro = which == Torque::kWithoutGyroscopicTerm ? Vec3::Zero() : Vec3(w_F.cross(h_F));
  const Vec3 N = w_F.cross(f.J_F * w_F) + gyro;
  const double tau_z_drag = which == Torque::kWithoutDragTerm ? 0.0 : -f.spin * Params().kappa_m * thrust_N;
  return Vec2(N.x() + std::tan(theta_rad) * (N.z() - tau_z_drag), N.y());
}

// Puts the bench in case c, computes each frame's holding torque (alpha_F = 0) with the
// controller's functions, mixes it into three rotor thrusts, makes the plugin's rotors apply
// exactly those, and runs mj_forward. `ablate` picks which frame (0 top, 1 bottom, -1 none)
// gets the torque variant `which` instead of the controller's. With zero hinge rates and the
// fuselage at a constant rate, a frame's angular acceleration is alpha_F = alpha_B + qdd_roll a1
// + qdd_pitch a2 with alpha_B = 0, so "held" (alpha_F = 0) is exactly zero hinge acceleration.
HeldResult Hold(Bench& b, const Case& c, int ablate = -1, Torque which = Torque::kController) {
  const mjModel* m = b.m.get();
  mjData* d = b.d.get();
  const plugin::VehicleModel& v = b.v();
  const control::VehicleParams& p = Params();
  mj_resetData(m, d);
  double* root_q = d->qpos + v.root_qpos;
  root_q[2] = 5.0;  // clear of the floor: no contact
  const Eigen::Quaterniond q = Turning(c) ? Eigen::Quaterniond::Identity() : kQ_WB;
  root_q[3] = q.w(), root_q[4] = q.x(), root_q[5] = q.y(), root_q[6] = q.z();
  for (int k = 0; k < 3; ++k) d->qvel[v.root_dof + 3 + k] = c.w_B_rad_s[k];  // free joint: local axes
  const Vec2 tilt_deg[2] = {c.tilt_top_deg, c.tilt_bottom_deg};
  for (int f = 0; f < 2; ++f) {
    d->qpos[v.frame(f).roll_qpos] = tilt_deg[f].x() * kDeg;
    d->qpos[v.frame(f).pitch_qpos] = tilt_deg[f].y() * kDeg;
  }
  mj_forward(m, d);  // kinematics: the frames' angular velocities

  HeldResult r;
  std::array<double, 6> w_rad_s{};
  for (int f = 0; f < 2; ++f) {
    const bool top = f == 0;
    const control::FrameGeometry& geo = top ? p.top : p.bottom;
    FrameResult& out = r.frame[f];
    out.phi_rad = tilt_deg[f].x() * kDeg;
    out.theta_rad = tilt_deg[f].y() * kDeg;
    const double T_N = top ? c.thrust_top_N : c.thrust_bottom_N;
    // w_F: what the frame's gyro reads, MuJoCo's angular velocity of the frame body in its own axes.
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, v.frame(f).body, vel, 1);
    const Vec3 w_F(vel[0], vel[1], vel[2]);
    // h depends on the rotor speeds, which depend on the thrusts, which depend on the torque:
    // a fixed point, from the collective's speeds. The speed sum moves only to second order in
    // the torque share, so it settles in a few passes; 20 are plenty.
    std::array<double, 3> thrust_N = {T_N / 3, T_N / 3, T_N / 3};
    for (int pass = 0; pass < 20; ++pass) {
      double speed_sum = 0.0;
      for (int k = 0; k < 3; ++k) speed_sum += std::sqrt(thrust_N[k] / v.rotors[3 * f + k].C_L);
      const Vec3 h_F(0.0, 0.0, geo.spin * p.rotor_inertia_kgm2 * speed_sum);  // as frame_loop builds it
      Vec2 tau;
      if (f == ablate) {
        tau = HandTorque(geo, out.theta_rad, T_N, w_F, h_F, which);
      } else {
        tau = control::frame_torque_for_acceleration(geo, p.kappa_m, out.theta_rad, T_N, Vec3::Zero(), w_F, h_F,
                                                     true, true);
        // The controller's formula is the hand one with every term in (guards HandTorque; 1e-15
        // N m: the same algebra, rounded in another order).
        EXPECT_LE((tau - HandTorque(geo, out.theta_rad, T_N, w_F, h_F, Torque::kController)).norm(), 1e-15);
      }
      const control::MixerResult mix =
          control::mix_frame(geo, top, control::MixerSettings{}, p.thrust_max_N(), T_N, tau.x(), tau.y());
      EXPECT_FALSE(mix.saturated()) << "frame " << f;  // the torque must reach the rotors whole
      thrust_N = mix.thrust_N;
    }
    out.thrust_N = thrust_N;
    out.w_F = w_F;
    double speed_sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      w_rad_s[3 * f + k] = std::sqrt(thrust_N[k] / v.rotors[3 * f + k].C_L);
      speed_sum += w_rad_s[3 * f + k];
    }
    out.h_F = Vec3(0.0, 0.0, geo.spin * p.rotor_inertia_kgm2 * speed_sum);
  }

  // The rotors at those speeds, each ESC in the steady state that holds it with dw/dt = 0.
  const plugin::RotorRunState run = b.p->rotor_run(m, d);
  plugin::PropulsionState state = b.p->propulsion_state(m, d);
  plugin::PropulsionState* ps = &state;
  for (int i = 0; i < 6; ++i) {
    const plugin::RotorParams& rp = v.rotors[i];
    b.p->rotors().hold_speed(d, i, w_rad_s[i], run, ps);
    d->ctrl[v.rotor_ids[i].actuator] = w_rad_s[i] / rp.omega_max_rad_s;
    // The ESC follows the DShot command (grid of w_max / 1999), not w itself: shift its
    // integrator by the proportional term of that grid error, so that the current is exactly
    // the steady current of w (esc_integral_steady: drag plus motor losses).
    const double w_ref = plugin::dshot_command(w_rad_s[i] / rp.omega_max_rad_s) * rp.omega_max_rad_s;
    ps->esc_integral_A[i] += plugin::esc_gains(rp, run.motor_tau_scale[i]).kp_A_s_per_rad * (w_rad_s[i] - w_ref);
  }
  b.p->set_propulsion_state(m, d, state);
  mj_forward(m, d);

  for (int i = 0; i < 6; ++i) {
    const int f = i / 3, k = i % 3;
    // MuJoCo applies the thrust asked for (1e-14: C_L (sqrt(T / C_L))^2 rounds).
    EXPECT_NEAR(d->actuator_force[v.rotor_ids[i].actuator], r.frame[f].thrust_N[k], 1e-14) << "rotor " << i + 1;
    // dw/dt = 0 (measured < 2e-11): a spin-up reaction I_r dw/dt below 3.3e-16 N m, < 1e-12
    // rad/s^2 on a hinge.
    EXPECT_LE(std::fabs(d->act_dot[v.rotor_ids[i].act_adr]), 1e-10) << "rotor " << i + 1;
  }
  for (int f = 0; f < 2; ++f)
    r.frame[f].hinge_qacc_rad_s2 = Vec2(d->qacc[v.frame(f).roll_dof], d->qacc[v.frame(f).pitch_dof]);
  // The free joint's angular acceleration is in the fuselage's own axes (B).
  const Vec3 alpha_B(d->qacc[v.root_dof + 3], d->qacc[v.root_dof + 4], d->qacc[v.root_dof + 5]);
  r.reaction_B = kHeavyInertia_kgm2 * alpha_B;
  ExpectNoWarnings(d);
  return r;
}

Vec3 TiltVector(const FrameResult& f) { return Vec3(f.phi_rad, f.theta_rad, f.thrust_sum_N()); }
Vec3 ThrustVector_B(const FrameResult& f) {
  return control::frame_thrust_B(control::frame_rotation(f.phi_rad, f.theta_rad), f.thrust_N);
}

// ---------------------------------------------------------------------------------------
// 1. A frame held by the controller's torques has zero hinge acceleration in MuJoCo.

TEST(JointCorrection, FrameHeldByComputedRotorTorquesHasZeroHingeAcceleration) {
  auto b = MakeBench();
  ASSERT_NE(b, nullptr);
  // The controller's rotor constants are the plant's (else the residual would be a parameter
  // mismatch, not the formula): kappa in the gears, C_L and I_r in the config.
  for (int i = 0; i < 6; ++i) {
    ASSERT_NEAR(b->v().rotors[i].kappa_m, Params().kappa_m, 1e-15);
    ASSERT_NEAR(b->v().rotors[i].C_L, Params().C_L, 1e-20);
  }
  ASSERT_NEAR(b->v().rotor_inertia_kgm2, Params().rotor_inertia_kgm2, 1e-20);
  const double tol = HingeTolerance();
  std::cout << "[ measured ] tolerance " << tol << " rad/s^2 (1e-9 of " << OnePercentRotorErrorAcceleration()
            << " rad/s^2, one rotor's 1 % thrust error)\n";
  double worst = 0.0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const HeldResult r = Hold(*b, c);
    for (int f = 0; f < 2; ++f) {
      SCOPED_TRACE(f == 0 ? "top frame" : "bottom frame");
      EXPECT_LE(r.frame[f].hinge_qacc_rad_s2.cwiseAbs().maxCoeff(), tol)
          << "hinge qacc (roll, pitch) " << r.frame[f].hinge_qacc_rad_s2.transpose() << " rad/s^2";
      worst = std::fmax(worst, r.frame[f].hinge_qacc_rad_s2.cwiseAbs().maxCoeff());
    }
    std::cout << "[ measured ] " << c.name << ": hinge qacc top " << r.frame[0].hinge_qacc_rad_s2.transpose()
              << ", bottom " << r.frame[1].hinge_qacc_rad_s2.transpose() << " rad/s^2\n";
  }
  std::cout << "[ measured ] worst |hinge qacc| " << worst << " rad/s^2\n";
}

// The same bench has teeth: leave the drag term (kappa T tan theta) or the gyroscopic term
// (w_F x h) out of one frame's torque and that frame's hinges accelerate, by far more than
// 100 x the tolerance (kappa T tan 17 deg / J_xx ~ 35 rad/s^2; |w| |h| / J ~ 30 rad/s^2).
TEST(JointCorrection, WithoutTheDragOrGyroscopicTermTheFrameIsNotHeld) {
  auto b = MakeBench();
  ASSERT_NE(b, nullptr);
  const double tol = HingeTolerance();
  struct Teeth {
    const char* what;
    std::string case_name;
    int frame;  // 0 top, 1 bottom
    Torque which;
  };
  const std::vector<Teeth> teeth = {
      {"no drag term, top frame at (17, 17) deg", "both 17", 0, Torque::kWithoutDragTerm},
      {"no drag term, bottom frame at (0, -17) deg", "pitch only 10 / -17", 1, Torque::kWithoutDragTerm},
      {"no gyroscopic term, top frame level, turning", "turning, level frames", 0, Torque::kWithoutGyroscopicTerm},
      {"no gyroscopic term, bottom frame at (-17, 10) deg, turning", "turning, tilted frames", 1,
       Torque::kWithoutGyroscopicTerm},
  };
  for (const Teeth& t : teeth) {
    SCOPED_TRACE(t.what);
    const Case* found = nullptr;
    for (const Case& c : Cases()) found = t.case_name == c.name ? &c : found;
    ASSERT_NE(found, nullptr) << t.case_name;
    const Case& c = *found;
    const HeldResult held = Hold(*b, c);
    const HeldResult r = Hold(*b, c, t.frame, t.which);
    const double ablated = r.frame[t.frame].hinge_qacc_rad_s2.cwiseAbs().maxCoeff();
    std::cout << "[ measured ] " << t.what << ": |hinge qacc| " << ablated << " rad/s^2 (with the term "
              << held.frame[t.frame].hinge_qacc_rad_s2.cwiseAbs().maxCoeff() << ")\n";
    EXPECT_GT(ablated, 100.0 * tol);
    EXPECT_GT(ablated, 1.0);  // and it is a real error, not a rounding one: rad/s^2, not 1e-7
    // The other frame is untouched: the heavy fuselage decouples the two.
    EXPECT_LE(r.frame[1 - t.frame].hinge_qacc_rad_s2.cwiseAbs().maxCoeff(), tol);
  }
}

// ---------------------------------------------------------------------------------------
// 2. The fuselage's reaction in the held configuration is eq. (7) plus joint_drag_correction_B.
//
// What a held frame must pass to the fuselage is its Newton-Euler balance: its centre of mass
// is its pivot and its angular acceleration is zero, so it passes on its rotors' force at the
// pivot and their moment about it (frame_moment_B: thrust moments and drag torques), minus what
// turning it takes, the pivot's centripetal force m_F w_B x (w_B x p) and w_F x (J_F w_F + h_F)
// (eq. (6) at zero acceleration). The joint carries torque only along c, which the frame torques
// of part 1 guarantee. With both frames still (no rates) the turning terms vanish and this is
// what eq. (7) plus the correction claim: eq. (7) keeps the pivot moments and -spin kappa F_z
// about z, the correction the rest of the drag torque along c.
Vec3 NewtonEulerReaction_B(const Bench& b, const Case& c, const HeldResult& r) {
  const control::VehicleParams& p = Params();
  Vec3 sum_B = Vec3::Zero();
  for (int f = 0; f < 2; ++f) {
    const control::FrameGeometry& geo = f == 0 ? p.top : p.bottom;
    const FrameResult& fr = r.frame[f];
    const Mat3 R_BF = control::frame_rotation(fr.phi_rad, fr.theta_rad);
    const Vec3& p_B = geo.p_pivot_B;
    const Vec3& w_B = c.w_B_rad_s;
    const double m_F_kg = b.m->body_mass[b.v().frame(f).body];
    sum_B += p_B.cross(ThrustVector_B(fr)) + control::frame_moment_B(geo, p.kappa_m, R_BF, fr.thrust_N) -
             m_F_kg * p_B.cross(w_B.cross(w_B.cross(p_B))) - R_BF * fr.w_F.cross(geo.J_F * fr.w_F + fr.h_F);
  }
  return sum_B;
}

TEST(JointCorrection, FuselageReactionIsEq7PlusJointDragCorrection) {
  auto b = MakeBench();
  ASSERT_NE(b, nullptr);
  const control::VehicleParams& p = Params();
  const double tol = ReactionTolerance();
  std::cout << "[ measured ] reaction tolerance " << tol << " N m\n";
  double worst = 0.0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const HeldResult r = Hold(*b, c);
    const Vec3 eq7_B = control::body_moment_paper_B(p, ThrustVector_B(r.frame[0]), ThrustVector_B(r.frame[1]));
    const Vec3 correction_B = control::joint_drag_correction_B(p, TiltVector(r.frame[0]), TiltVector(r.frame[1]));
    const Vec3 predicted_B = eq7_B + correction_B;
    const Vec3 balance_B = NewtonEulerReaction_B(*b, c, r);
    std::cout << "[ measured ] " << c.name << ": MuJoCo " << r.reaction_B.transpose() << " N m; |MuJoCo - (eq.(7) + "
              << "correction)| " << (r.reaction_B - predicted_B).norm() << ", |MuJoCo - eq.(7)| "
              << (r.reaction_B - eq7_B).norm() << ", |correction| " << correction_B.norm()
              << ", |MuJoCo - Newton-Euler| " << (r.reaction_B - balance_B).norm() << " N m\n";
    // The bench measures what the joints pass (and the balance above is the right one).
    EXPECT_LE((r.reaction_B - balance_B).cwiseAbs().maxCoeff(), tol)
        << "MuJoCo " << r.reaction_B.transpose() << "\nNewton-Euler " << balance_B.transpose();
    // Turning, the fuselage also takes the frames' turning reactions, which the correction does
    // not claim to model (it is for frames held still): printed above, not asserted against
    // eq. (7).
    if (Turning(c)) continue;
    EXPECT_LE((r.reaction_B - predicted_B).cwiseAbs().maxCoeff(), tol)
        << "MuJoCo " << r.reaction_B.transpose() << "\neq. (7) + correction " << predicted_B.transpose();
    worst = std::fmax(worst, (r.reaction_B - predicted_B).cwiseAbs().maxCoeff());
    // Eq. (7) alone misses exactly the correction, which is zero only with both frames level.
    EXPECT_LE(((r.reaction_B - eq7_B) - correction_B).cwiseAbs().maxCoeff(), tol);
    if (c.tilt_top_deg.isZero() && c.tilt_bottom_deg.isZero()) {
      EXPECT_LE(correction_B.norm(), tol);
    } else {
      EXPECT_GT((r.reaction_B - eq7_B).norm(), 100.0 * tol);  // teeth: eq. (7) alone fails
      EXPECT_GT(correction_B.norm(), 1e-3);                   // by milli-N m, not by rounding
    }
  }
  std::cout << "[ measured ] worst |MuJoCo - (eq.(7) + correction)|, frames still: " << worst << " N m\n";
}

}  // namespace
