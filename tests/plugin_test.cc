// Known-answer tests of the engine plugin dualhex.vehicle (plugin/): the rotor wrench against
// DESIGN.md's exact composite wrench, momentum balance, hover, the signs, the motor/ESC
// model, the gyroscopic and spin-up reactions, thread safety, determinism of copied
// mjData, and the validation of bad models. Every tolerance states its reason.
//
// MuJoCo errors throw and warnings fail the test through test_util.h's handlers, which are
// installed before main(). The tests deliberately do NOT call
// runner::install_error_handlers(): it would replace the failing warning handler with one
// that only counts. Each test also checks d->warning (ExpectNoWarnings).
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <array>
#include <optional>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dualhex/controller/controller.h"
#include "dualhex/controller/geometry.h"
#include "dualhex/physics/aerodynamics.h"
#include "dualhex/physics/propulsion_data.h"
#include "dualhex/physics/wind.h"
#include "dualhex/controller/reference.h"
#include "dualhex/plugin/rotor_model.h"
#include "dualhex/plugin/vehicle_model.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "test_util.h"

namespace {

namespace control = dualhex::control;
namespace physics = dualhex::physics;
namespace plugin = dualhex::plugin;
using dualhex::test::DataPtr;
using dualhex::test::ExpectNoWarnings;
using dualhex::test::LoadModel;
using dualhex::test::LoadModelFromString;
using dualhex::test::MakeData;
using dualhex::test::ModelPtr;
using dualhex::test::ReadSourceFile;
using dualhex::test::SourcePath;

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Rotors = std::array<double, 6>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Mat3 ToMat3(const mjtNum* m9) { return Eigen::Map<const RowMat3>(m9); }
Vec3 ToVec3(const mjtNum* v) { return Vec3(v[0], v[1], v[2]); }

// A model and one mjData; the plugin object lives in the mjData (plugin_data).
struct Sim {
  ModelPtr m;
  DataPtr d;
  plugin::VehiclePlugin* p = nullptr;
  // The reference a user writes into the mocap body and the feedforward (StartHovering does).
  std::optional<control::ReferenceSample> ref;
  const plugin::VehicleModel& v() const { return p->vehicle(); }
};

using ConfigOverrides = std::vector<std::pair<std::string, std::string>>;  // (key, value)

// models/dualhex.xml with some <config> values replaced (each key must exist there).
std::string VehicleXmlWith(const ConfigOverrides& config) {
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

// Loads models/scene.xml with the vehicle's config overridden (default: external mode, so
// the tests drive d->ctrl), lets `edit` change the compiled model, makes the data.
// The air's effects, all off: the known answers below are for rotors in free, still air
// (PluginAero tests switch them on).
const ConfigOverrides kNoAir = {{"aero.interference", "false"}, {"aero.rotor_drag", "false"},
                                {"aero.inflow", "false"},       {"aero.ground_effect", "false"},
                                {"aero.airframe_drag", "false"}};

std::unique_ptr<Sim> MakeSim(const std::function<void(mjModel*)>& edit = {},
                             ConfigOverrides config = {{"mode", "external"}}, bool air = false) {
  if (!air) config.insert(config.begin(), kNoAir.begin(), kNoAir.end());
  auto s = std::make_unique<Sim>();
  std::string scene = ReadSourceFile("models/scene.xml");
  s->m = LoadModelFromString(scene, "scene.xml", {{"dualhex.xml", VehicleXmlWith(config)}});
  if (!s->m) return nullptr;
  if (edit) edit(s->m.get());
  if (s->m->opt.timestep != 0.001) {
    // The plugin sizes its delay lines when MuJoCo compiles (rotor_set.h DelayLines): compile
    // at the edited timestep, then apply the edit again to that model.
    const std::string from = "timestep=\"0.001\"";
    EXPECT_NE(scene.find(from), std::string::npos);
    char to[64];
    std::snprintf(to, sizeof to, "timestep=\"%.17g\"", s->m->opt.timestep);
    scene.replace(scene.find(from), from.size(), to);
    s->m = LoadModelFromString(scene, "scene.xml", {{"dualhex.xml", VehicleXmlWith(config)}});
    if (!s->m) return nullptr;
    edit(s->m.get());
  }
  s->d = MakeData(s->m.get());
  s->p = plugin::VehiclePlugin::of(s->m.get(), s->d.get());
  EXPECT_NE(s->p, nullptr);
  if (!s->p) return nullptr;
  return s;
}

// The scene with extra <config> elements after the shipped ones (keys the MJCF does not write
// out, such as gains and sensor parameters), and `config` overrides of the written ones.
std::unique_ptr<Sim> MakeSimWithExtraConfig(const std::string& extra, ConfigOverrides config) {
  config.insert(config.begin(), kNoAir.begin(), kNoAir.end());
  std::string xml = VehicleXmlWith(config);
  const std::string anchor = "<config key=\"frame_rate\" value=\"1000\"/>";
  EXPECT_NE(xml.find(anchor), std::string::npos);
  xml.insert(xml.find(anchor) + anchor.size(), extra);
  auto s = std::make_unique<Sim>();
  s->m = LoadModelFromString(ReadSourceFile("models/scene.xml"), "scene.xml", {{"dualhex.xml", xml}});
  if (!s->m) return nullptr;
  s->d = MakeData(s->m.get());
  s->p = plugin::VehiclePlugin::of(s->m.get(), s->d.get());
  EXPECT_NE(s->p, nullptr);
  return s->p ? std::move(s) : nullptr;
}


// Rotor speeds, each rotor's ESC in the steady state that holds it (integrator, delay lines).
void SetRotorSpeeds(Sim& s, const Rotors& w) {
  const plugin::RotorRunState run = s.p->rotor_run(s.m.get(), s.d.get());
  plugin::PropulsionState ps = s.p->propulsion_state(s.m.get(), s.d.get());
  for (int i = 0; i < 6; ++i) s.p->rotors().hold_speed(s.d.get(), i, w[i], run, &ps);
  s.p->set_propulsion_state(s.m.get(), s.d.get(), ps);
}
// Commands that hold each rotor at its speed (u = w / w_max).
void SetHoldingCommands(Sim& s, const Rotors& w) {
  for (int i = 0; i < 6; ++i) s.d->ctrl[s.v().rotor_ids[i].actuator] = w[i] / s.v().rotors[i].omega_max_rad_s;
}
// The speed nearest w that a DShot command asks for exactly (k / 1999 of w_max).
double OnCommandGrid(const Sim& s, double w) {
  const double w_max = s.v().rotors[0].omega_max_rad_s;
  return plugin::dshot_command(w / w_max) * w_max;
}
// Hinge angles in radians: top roll, top pitch, bottom roll, bottom pitch.
void SetTilts(Sim& s, const std::array<double, 4>& a) {
  s.d->qpos[s.v().top.roll_qpos] = a[0];
  s.d->qpos[s.v().top.pitch_qpos] = a[1];
  s.d->qpos[s.v().bottom.roll_qpos] = a[2];
  s.d->qpos[s.v().bottom.pitch_qpos] = a[3];
}
void SetFuselagePose(Sim& s, const Vec3& pos, const Eigen::Quaterniond& q) {
  double* qp = s.d->qpos + s.v().root_qpos;
  for (int k = 0; k < 3; ++k) qp[k] = pos[k];
  qp[3] = q.w(), qp[4] = q.x(), qp[5] = q.y(), qp[6] = q.z();
}

// Linear acceleration of the vehicle's composite centre of mass, world axes. At zero
// velocity the bias term d/dt(J) qvel vanishes, so a = J_com qacc exactly.
Vec3 ComAcceleration(const Sim& s) {
  std::vector<mjtNum> jac(3 * s.m->nv);
  mj_jacSubtreeCom(s.m.get(), s.d.get(), jac.data(), s.v().fuselage_body);
  Vec3 a = Vec3::Zero();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < s.m->nv; ++c) a[r] += jac[r * s.m->nv + c] * s.d->qacc[c];
  return a;
}

double TotalMass(const Sim& s) { return s.m->body_subtreemass[s.v().fuselage_body]; }

// Thrust of rotor i at speed w as the model defines it: C_L (config thrust_coefficient) w^2.
Rotors Thrusts(const Sim& s, const Rotors& w) {
  Rotors f;
  for (int i = 0; i < 6; ++i) f[i] = s.v().rotors[i].C_L * w[i] * w[i];
  return f;
}

// The wrench the actuators apply, about point `c` in world axes, computed site by site
// from actuator_force and the 6-component gear in the rotor site's frame. Optionally only
// the thrust moments about the rotor's frame pivot (thrust_about_pivot_W).
struct WorldWrench {
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  Vec3 frame_rotor_moment[2] = {Vec3::Zero(), Vec3::Zero()};  // sum (site - pivot) x f, per frame
};
WorldWrench ActuatorWrenchFromSites(const Sim& s, const Vec3& c) {
  WorldWrench w;
  for (int i = 0; i < 6; ++i) {
    const int a = s.v().rotor_ids[i].actuator, site = s.v().rotor_ids[i].site;
    const Mat3 R = ToMat3(s.d->site_xmat + 9 * site);
    const double* g = s.m->actuator_gear + 6 * a;
    const double F = s.d->actuator_force[a];
    const Vec3 f = F * (R * Vec3(g[0], g[1], g[2]));
    const Vec3 t = F * (R * Vec3(g[3], g[4], g[5]));
    const Vec3 x = ToVec3(s.d->site_xpos + 3 * site);
    w.force += f;
    w.moment += (x - c).cross(f) + t;
    const int fb = s.v().frame(plugin::VehicleModel::frame_of_rotor(i)).body;
    w.frame_rotor_moment[plugin::VehicleModel::frame_of_rotor(i)] += (x - ToVec3(s.d->xpos + 3 * fb)).cross(f);
  }
  return w;
}

// |a - b| <= rel * |b| (+ a floor for expected values that are exactly zero).
void ExpectNear(const Vec3& a, const Vec3& b, double rel, double abs_floor, const std::string& what) {
  EXPECT_LE((a - b).norm(), rel * b.norm() + abs_floor)
      << what << "\n  got      " << a.transpose() << "\n  expected " << b.transpose();
}

// ---------------------------------------------------------------------------------------
// 1. The wrench the rotors apply equals DESIGN.md's exact composite wrench.

struct WrenchCase {
  Rotors w;
  std::array<double, 4> tilt_deg;
  Eigen::Quaterniond q_WB;
};

TEST(PluginWrench, ActuatorWrenchEqualsCompositeRotorWrench) {
  // gyroscopic off: isolate thrust + drag.
  auto s = MakeSim([](mjModel* m) { m->opt.gravity[0] = m->opt.gravity[1] = m->opt.gravity[2] = 0; },
                   {{"mode", "external"}, {"gyroscopic", "false"}});
  ASSERT_NE(s, nullptr);
  const control::VehicleParams params = plugin::controller_params_from_model(s->m.get(), s->v());
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  const std::vector<WrenchCase> cases = {
      {{1500, 1680, 1860, 2040, 2220, 2400}, {0, 0, 0, 0}, Eigen::Quaterniond::Identity()},
      {{2400, 2220, 2040, 1860, 1680, 1500}, {10, -5, -15, 20}, Eigen::Quaterniond::Identity()},
      {{1500, 2400, 1700, 2300, 1900, 2100}, {-20, 20, 20, -20}, Eigen::Quaterniond::Identity()},
      {{1750, 1600, 2350, 1550, 2250, 1950}, {-7, -13, 3, 11}, tilted},
      {{1800, 1800, 1800, 2200, 2200, 2200}, {20, 0, -20, 0}, tilted},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const WrenchCase& c = cases[k];
    SCOPED_TRACE("case " + std::to_string(k));
    mj_resetData(s->m.get(), s->d.get());
      SetFuselagePose(*s, Vec3(0.4, -0.3, 2.0), c.q_WB);
    const std::array<double, 4> tilt = {c.tilt_deg[0] * kDeg, c.tilt_deg[1] * kDeg, c.tilt_deg[2] * kDeg,
                                        c.tilt_deg[3] * kDeg};
    SetTilts(*s, tilt);
    SetRotorSpeeds(*s, c.w);
    mj_forward(s->m.get(), s->d.get());

    const Mat3 R_WB = ToMat3(s->d->xmat + 9 * s->v().fuselage_body);
    const Mat3 R_BT = control::frame_rotation(tilt[0], tilt[1]);
    const Mat3 R_BBf = control::frame_rotation(tilt[2], tilt[3]);
    // Preconditions (1e-12: rotation matrices built two ways, round-off only): MuJoCo
    // composes the two hinges as R = Rx(phi) Ry(theta), and the fuselage origin is the
    // composite centre of mass at any tilt (frame centres of mass on their pivots).
    EXPECT_LE((R_WB.transpose() * ToMat3(s->d->xmat + 9 * s->v().top.body) - R_BT).norm(), 1e-12);
    EXPECT_LE((R_WB.transpose() * ToMat3(s->d->xmat + 9 * s->v().bottom.body) - R_BBf).norm(), 1e-12);
    const Vec3 com = ToVec3(s->d->subtree_com + 3 * s->v().fuselage_body);
    const Vec3 origin = ToVec3(s->d->xpos + 3 * s->v().fuselage_body);
    EXPECT_LE((com - origin).norm(), 1e-12);

    // Thrust = C_L w^2 exactly: 1e-14 relative, round-off.
    const Rotors f = Thrusts(*s, c.w);
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(s->d->actuator_force[s->v().rotor_ids[i].actuator], f[i], 1e-14 * f[i]) << "rotor " << i + 1;

    const control::Wrench expected = control::composite_rotor_wrench_B(params, R_BT, R_BBf, f);

    // View 1: actuator by actuator from the sites. 1e-9 relative: both sides are exact
    // formulas evaluated in double precision (terms of size h F ~ 2 N m, round-off 1e-15).
    const WorldWrench sites = ActuatorWrenchFromSites(*s, com);
    ExpectNear(R_WB.transpose() * sites.force, expected.force_B, 1e-9, 1e-12, "force from sites");
    ExpectNear(R_WB.transpose() * sites.moment, expected.torque_B, 1e-9, 1e-12, "moment from sites");

    // View 2: MuJoCo's generalized actuator force on the free joint. The three
    // translational dofs are world axes, so qfrc_actuator[0..2] is the world force; the
    // three rotational dofs are the fuselage's local axes, so qfrc_actuator[3..5] is the
    // moment about the joint anchor (the fuselage origin = composite CoM) in B.
    const double* qf = s->d->qfrc_actuator + s->v().root_dof;
    ExpectNear(ToVec3(qf), R_WB * expected.force_B, 1e-9, 1e-12, "qfrc_actuator force (world)");
    ExpectNear(ToVec3(qf + 3), expected.torque_B, 1e-9, 1e-12, "qfrc_actuator moment (B)");

    // At zero tilt the paper's body-level model (eq. 7) is the part that reaches the
    // fuselage: the total minus each frame's own rotor-thrust moments about its pivot.
    // 1e-12 absolute: moments of order 1 N m, exact formulas, round-off only.
    if (c.tilt_deg == std::array<double, 4>{0, 0, 0, 0}) {
      const Vec3 F_t = control::frame_thrust_B(R_BT, {f[0], f[1], f[2]});
      const Vec3 F_b = control::frame_thrust_B(R_BBf, {f[3], f[4], f[5]});
      const Vec3 fuselage_part =
          R_WB.transpose() * (sites.moment - sites.frame_rotor_moment[0] - sites.frame_rotor_moment[1]);
      const Vec3 body = control::body_moment_paper_B(params, F_t, F_b);
      EXPECT_LE((fuselage_part - body).norm(), 1e-12) << fuselage_part.transpose() << " vs " << body.transpose();
    }
    ExpectNoWarnings(s->d.get());
  }

  // Equal thrusts within each frame at zero tilt: the frames' own moments vanish and the
  // whole moment is eq. (7): (0, 0, kappa (T_b - T_t)). 1e-12 absolute, round-off.
  mj_resetData(s->m.get(), s->d.get());
  const Rotors w = {1700, 1700, 1700, 2300, 2300, 2300};
  SetRotorSpeeds(*s, w);
  mj_forward(s->m.get(), s->d.get());
  const Rotors f = Thrusts(*s, w);
  const Vec3 F_t(0, 0, f[0] + f[1] + f[2]), F_b(0, 0, f[3] + f[4] + f[5]);
  const Vec3 body = control::body_moment_paper_B(params, F_t, F_b);
  EXPECT_LE((ToVec3(s->d->qfrc_actuator + s->v().root_dof + 3) - body).norm(), 1e-12);
  EXPECT_NEAR(body.z(), physics::propulsion_data().kappa_m() * (F_b.z() - F_t.z()), 1e-15);
  ExpectNoWarnings(s->d.get());
}

// ---------------------------------------------------------------------------------------
// 2. Momentum balance in free flight: m a_com = F_t + F_b + m g.

TEST(PluginDynamics, MomentumBalanceInFreeFlight) {
  auto s = MakeSim();
  ASSERT_NE(s, nullptr);
  ASSERT_DOUBLE_EQ(s->m->opt.gravity[2], -9.8);
  const Vec3 g = ToVec3(s->m->opt.gravity);
  const std::vector<WrenchCase> cases = {
      {{1500, 1680, 1860, 2040, 2220, 2400}, {0, 0, 0, 0}, Eigen::Quaterniond::Identity()},
      {{2400, 2220, 2040, 1860, 1680, 1500}, {10, -5, -15, 19}, Eigen::Quaterniond::Identity()},
      {{1500, 2400, 1700, 2300, 1900, 2100}, {-19, 18, 17, -19},
       Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vec3(1, 2, -0.5).normalized()))},
  };
  const double M = TotalMass(*s);
  EXPECT_NEAR(M, 0.8, 1e-12);  // DESIGN.md's m (sum of the three inertial masses)
  for (size_t k = 0; k < cases.size(); ++k) {
    const WrenchCase& c = cases[k];
    SCOPED_TRACE("case " + std::to_string(k));
    mj_resetData(s->m.get(), s->d.get());
      SetFuselagePose(*s, Vec3(0, 0, 2.0), c.q_WB);  // 2 m up: no contact
    const std::array<double, 4> tilt = {c.tilt_deg[0] * kDeg, c.tilt_deg[1] * kDeg, c.tilt_deg[2] * kDeg,
                                        c.tilt_deg[3] * kDeg};
    SetTilts(*s, tilt);
    SetRotorSpeeds(*s, c.w);
    SetHoldingCommands(*s, c.w);
    mj_forward(s->m.get(), s->d.get());
    ASSERT_EQ(s->d->ncon, 0);
    const Mat3 R_WB = ToMat3(s->d->xmat + 9 * s->v().fuselage_body);
    const Rotors f = Thrusts(*s, c.w);
    const Vec3 F_t = control::frame_thrust_B(control::frame_rotation(tilt[0], tilt[1]), {f[0], f[1], f[2]});
    const Vec3 F_b = control::frame_thrust_B(control::frame_rotation(tilt[2], tilt[3]), {f[3], f[4], f[5]});
    const Vec3 expected = R_WB * (F_t + F_b) / M + g;
    // 1e-6 relative: qacc comes from a factorised mass matrix and the constraint solver
    // (joint limits are not active below 20 deg; their forces would be internal anyway).
    ExpectNear(ComAcceleration(*s), expected, 1e-6, 0.0, "composite CoM acceleration");
    ExpectNoWarnings(s->d.get());
  }
}

// ---------------------------------------------------------------------------------------
// 3. Hover: six equal rotors at sqrt(m g / 6 / C_L), zero tilt.

TEST(PluginDynamics, HoverAtEqualRotorSpeeds) {
  auto s = MakeSim();
  ASSERT_NE(s, nullptr);
  const double M = TotalMass(*s), g = 9.8;
  const double C_L = s->v().rotors[0].C_L;
  const double w = std::sqrt(M * g / 6.0 / C_L);
  SetFuselagePose(*s, Vec3(0, 0, 1.0), Eigen::Quaterniond::Identity());
  const Rotors ws = {w, w, w, w, w, w};
  SetRotorSpeeds(*s, ws);
  SetHoldingCommands(*s, ws);
  mj_forward(s->m.get(), s->d.get());
  ASSERT_EQ(s->d->ncon, 0);
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) sum += s->d->actuator_force[s->v().rotor_ids[i].actuator];
  // 1e-12 relative: six products C_L w^2 with w from a square root, round-off only. All
  // six thrust straight up and sum to m g: no internal cancellation.
  EXPECT_NEAR(sum, M * g, 1e-12 * M * g);
  // 1e-6 m/s^2: the residual of m g - sum f is ~1e-15 N; the solver adds no more.
  EXPECT_LT(ComAcceleration(*s).norm(), 1e-6);
  // Everything balanced: no dof accelerates (1e-6, same reason).
  for (int i = 0; i < s->m->nv; ++i) EXPECT_NEAR(s->d->qacc[i], 0.0, 1e-6) << "dof " << i;
  ExpectNoWarnings(s->d.get());
}

// ---------------------------------------------------------------------------------------
// 4. Signs.

TEST(PluginDynamics, Signs) {
  auto s = MakeSim();
  ASSERT_NE(s, nullptr);
  const double M = TotalMass(*s), g = 9.8, C_L = s->v().rotors[0].C_L;
  // Speeds on the DShot command grid: the ESCs hold them exactly (no spin-up reaction).
  const double w = OnCommandGrid(*s, std::sqrt(M * g / 6.0 / C_L));
  const double wp = OnCommandGrid(*s, w + 200), wm = OnCommandGrid(*s, w - 200);
  auto setup = [&](const Rotors& ws, const std::array<double, 4>& tilt) {
    mj_resetData(s->m.get(), s->d.get());
      SetFuselagePose(*s, Vec3(0, 0, 1.0), Eigen::Quaterniond::Identity());
    SetTilts(*s, tilt);
    SetRotorSpeeds(*s, ws);
    SetHoldingCommands(*s, ws);
    mj_forward(s->m.get(), s->d.get());
    ASSERT_EQ(s->d->ncon, 0);
  };
  // (a) Top rotors spin counter-clockwise seen from above, so their reaction on the vehicle
  // is clockwise (-z): faster top rotors (wp) and slower bottom ones (wm) yaw the
  // fuselage clockwise seen from above: angular acceleration about world z < 0. Fuselage at
  // identity orientation, so the free joint's local z is world z.
  setup({wp, wp, wp, wm, wm, wm}, {0, 0, 0, 0});
  const double yaw_acc = s->d->qacc[s->v().root_dof + 5];
  EXPECT_LT(yaw_acc, 0.0);
  // Magnitude: the whole vehicle turns as one body about z (no yaw freedom in the hinges):
  // kappa (T_b - T_t) / Izz. 1e-6 relative (solver).
  const double dT = 3 * C_L * ((wm) * (wm) - (wp) * (wp));
  const double kappa = physics::propulsion_data().kappa_m();
  EXPECT_NEAR(yaw_acc, kappa * dT / 0.0024, 1e-6 * std::fabs(kappa * dT / 0.0024));
  // (b) Positive top pitch (+5 deg) tilts the top thrust axis toward +x (n = (sin th, ...)):
  // the CoM accelerates toward +x, by T_t sin(5 deg) / m (1e-6 relative, solver).
  setup({w, w, w, w, w, w}, {0, 5 * kDeg, 0, 0});
  const Vec3 ab = ComAcceleration(*s);
  EXPECT_GT(ab.x(), 0.0);
  EXPECT_NEAR(ab.x(), 3 * C_L * w * w * std::sin(5 * kDeg) / M, 1e-6 * ab.x());
  // (c) Positive top roll (+5 deg): n_y = -sin(phi) cos(theta) < 0: toward -y.
  setup({w, w, w, w, w, w}, {5 * kDeg, 0, 0, 0});
  const Vec3 ac = ComAcceleration(*s);
  EXPECT_LT(ac.y(), 0.0);
  EXPECT_NEAR(ac.y(), -3 * C_L * w * w * std::sin(5 * kDeg) / M, 1e-6 * std::fabs(ac.y()));
  ExpectNoWarnings(s->d.get());
}

// ---------------------------------------------------------------------------------------
// 5. Motor and ESC step responses, integrated by MuJoCo (Euler on the activation).

// Steps all six rotors from w0 with command u (held), at dt = 1e-4, gravity 0, 2 m up;
// returns rotor 1's speed after each step (index 0 = w0 at t = 0).
std::vector<double> StepResponse(Sim& s, double w0, double u, int steps) {
  mj_resetData(s.m.get(), s.d.get());
  SetFuselagePose(s, Vec3(0, 0, 2.0), Eigen::Quaterniond::Identity());
  const Rotors ws = {w0, w0, w0, w0, w0, w0};
  SetRotorSpeeds(s, ws);
  for (int i = 0; i < 6; ++i) s.d->ctrl[s.v().rotor_ids[i].actuator] = u;
  std::vector<double> out{w0};
  const int adr = s.v().rotor_ids[0].act_adr;
  for (int n = 0; n < steps; ++n) {
    mj_step(s.m.get(), s.d.get());
    for (int i = 1; i < 6; ++i) EXPECT_EQ(s.d->act[s.v().rotor_ids[i].act_adr], s.d->act[adr]);
    out.push_back(s.d->act[adr]);
  }
  return out;
}

// Time (linear interpolation between steps) at which w first crosses `level`.
double CrossingTime(const std::vector<double>& w, double level, double dt) {
  for (size_t n = 1; n < w.size(); ++n)
    if ((w[n - 1] - level) * (w[n] - level) <= 0.0 && w[n] != w[n - 1])
      return dt * ((n - 1) + (level - w[n - 1]) / (w[n] - w[n - 1]));
  return -1.0;
}

// The rotor tests' scene: a 0.1 ms step (the motor's 8 ms and the ESC's 6 ms resolved to about
// 1 %) and no gravity (the vehicle floats while its rotors are stepped). Their dt is this one.
constexpr double kFineDt = 1e-4;
void FineStepWeightless(mjModel* m) {
  m->opt.timestep = kFineDt;
  m->opt.gravity[2] = 0;
}

// Rotor 1's state for the analytic answers below: the data set's constants as the plugin has
// them (models/dualhex.xml), and the terms of I_r dw/dt = K_t i - b w - a w^2.
struct RotorTerms {
  double I_r, K_t, R, K_v, a, b;  // a = kappa C_L (drag), b = K_t I_0 / w_0 (losses)
};
RotorTerms Terms(const Sim& s) {
  const plugin::RotorParams& p = s.v().rotors[0];
  return {p.inertia_kgm2, p.motor.torque_constant_Nm_A(), p.motor.resistance_ohm, p.motor.kv_rad_s_per_V(),
          p.kappa_m * p.C_L, p.motor.torque_constant_Nm_A() * p.motor.no_load_current_A / p.motor.no_load_speed_rad_s()};
}

// Open loop (tau_esc 0: duty = command) at a constant terminal voltage v (battery without
// internal resistance): I_r dw/dt = c0 - c1 w - a w^2 with c0 = K_t v / R, c1 = K_t / (K_v R) + b.
// A Riccati equation with constant coefficients: with w_f > 0 > w_n the roots of
// a w^2 + c1 w - c0, (w - w_f) / (w - w_n) = (w0 - w_f) / (w0 - w_n) exp(-a (w_f - w_n) t / I_r).
TEST(PluginRotor, OpenLoopMotorFollowsTheClosedFormTorqueModel) {
  constexpr double dt = kFineDt;
  auto s = MakeSim(FineStepWeightless,
                   {{"mode", "external"}, {"tau_esc", "0"}, {"battery_resistance", "0"}, {"command_latency", "0"}});
  ASSERT_NE(s, nullptr);
  const RotorTerms k = Terms(*s);
  const double v_oc = physics::battery_open_circuit_V(s->p->rotors().config().battery, 1.0);
  const double u = 0.535, w0 = 1500.0;  // a 1500 -> ~1600 rad/s step; 15 A at its start (below the 45 A limit)
  const double v = plugin::dshot_command(u) * v_oc;
  const double c0 = k.K_t * v / k.R, c1 = k.K_t / (k.K_v * k.R) + k.b;
  const double disc = std::sqrt(c1 * c1 + 4 * k.a * c0);
  const double w_f = (-c1 + disc) / (2 * k.a), w_n = (-c1 - disc) / (2 * k.a);
  const double tau = k.I_r / (k.a * (w_f - w_n));
  const auto w = StepResponse(*s, w0, u, static_cast<int>(4 * tau / dt));
  for (double t : {0.5 * tau, tau, 2 * tau, 3 * tau}) {
    const int n = static_cast<int>(std::lround(t / dt));
    const double r = (w0 - w_f) / (w0 - w_n) * std::exp(-n * dt / tau);
    const double expected = (w_f - r * w_n) / (1 - r);
    std::cout << "[ measured ] open loop at " << n * dt * 1e3 << " ms: " << w[n] << " rad/s, closed form " << expected
              << " (tau " << tau * 1e3 << " ms, w_f " << w_f << ")\n";
    // 0.5 % of the step: Euler's error, dt / (2 tau) = 0.6 % of the change made in one tau
    // and shrinking with it; the state of charge moves the voltage by < 1e-5 relative here.
    EXPECT_NEAR(w[n], expected, 0.005 * (w_f - w0));
  }
  ExpectNoWarnings(s->d.get());
}

// The ESC speed loop on the motor, linearised about w (small step): I_r s dw = K_t di - c dw,
// c = b + 2 a w, with di = K_p e + x, dx/dt = K_i e. Closed loop K_t (K_p s + K_i) / (I_r s^2 +
// (K_t K_p + c) s + K_t K_i): two real poles p1, p2; step response 1 + sum_k res_k e^(p_k t).
// (These rotor tests set command_latency 0: they measure the motor and ESC from the command's
// arrival; the latency is the DShot/telemetry tests' subject.)
TEST(PluginRotor, EscSpeedLoopStepMatchesItsLinearModel) {
  constexpr double dt = kFineDt;
  auto s = MakeSim(FineStepWeightless,
                   {{"mode", "external"}, {"command_latency", "0"}});
  ASSERT_NE(s, nullptr);
  const RotorTerms k = Terms(*s);
  const plugin::RotorParams& p = s->v().rotors[0];
  ASSERT_EQ(p.tau_esc_s, 0.006);
  const plugin::EscGains g = plugin::esc_gains(p, 1.0);
  const double w0 = 1600.0, u = plugin::dshot_command(1650.0 / p.omega_max_rad_s), w1 = u * p.omega_max_rad_s;
  const double c = k.b + 2 * k.a * 0.5 * (w0 + w1);
  const double A = k.I_r, B = k.K_t * g.kp_A_s_per_rad + c, C = k.K_t * g.ki_A_per_rad;
  const double p1 = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A), p2 = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);
  auto step = [&](double t) {
    auto res = [&](double pk, double pj) { return (k.K_t * g.kp_A_s_per_rad * pk + C) / (pk * A * (pk - pj)); };
    return 1.0 + res(p1, p2) * std::exp(p1 * t) + res(p2, p1) * std::exp(p2 * t);
  };
  const double level = 1.0 - std::exp(-1.0);
  double lo = 0.0, hi = 0.05;
  for (int it = 0; it < 60; ++it) (step(0.5 * (lo + hi)) < level ? lo : hi) = 0.5 * (lo + hi);
  const auto w = StepResponse(*s, w0, u, 1000);
  const double t63 = CrossingTime(w, w0 + level * (w1 - w0), dt);
  // The overshoot: the integrator taking up the prop's added torque carries the speed past the
  // command before the slow pole settles it (issue 25: the loop is not first order). The
  // linear model's peak against the flight's, both over the 0.1 s recorded.
  double model_peak = 0.0, model_peak_t = 0.0, peak = 0.0, peak_t = 0.0;
  for (size_t n = 0; n < w.size(); ++n) {
    const double t = n * dt, y = step(t), y_sim = (w[n] - w0) / (w1 - w0);
    if (y > model_peak) model_peak = y, model_peak_t = t;
    if (y_sim > peak) peak = y_sim, peak_t = t;
  }
  std::cout << "[ measured ] ESC loop overshoot " << (peak - 1) * 100 << " % at " << peak_t * 1e3
            << " ms (linear model " << (model_peak - 1) * 100 << " % at " << model_peak_t * 1e3
            << " ms); prop damping c = " << c / (k.K_t * g.kp_A_s_per_rad) * 100 << " % of K_t K_p\n";
  // 0.5 percentage points and 3 ms: the same causes as t63's 2 % on a 3.5 % peak on a flat top.
  EXPECT_NEAR(peak, model_peak, 0.005);
  EXPECT_NEAR(peak_t, model_peak_t, 0.003);
  EXPECT_GT(peak, 1.02);  // it does overshoot: not first order
  std::cout << "[ measured ] ESC loop " << w0 << " -> " << w1 << ": t63 = " << t63 * 1e3 << " ms, linear model "
            << 0.5 * (lo + hi) * 1e3 << " ms (poles " << p1 << ", " << p2 << " 1/s)\n";
  // 2 %: Euler at dt = tau / 60 (0.8 %), the drag's curvature over the step (c varies 3 %
  // of its 6 % share of K_t K_p + c), the interpolation.
  EXPECT_NEAR(t63, 0.5 * (lo + hi), 0.02 * t63);
  // The first-order figure the frame controller was designed around: tau_esc to 15 %.
  EXPECT_NEAR(t63, p.tau_esc_s, 0.15 * p.tau_esc_s);
  ExpectNoWarnings(s->d.get());
}

// Full command from rest: the ESC asks for far more than the 45 A limit; the current stays at
// the limit (both signs never beyond it), and the first step's acceleration is the limit's
// torque over the rotor inertia (at w = 0 there is no drag and no loss).
TEST(PluginRotor, CurrentLimitHoldsOnAFullStepFromRest) {
  constexpr double dt = kFineDt;
  auto s = MakeSim(FineStepWeightless,
                   {{"mode", "external"}, {"command_latency", "0"}});
  ASSERT_NE(s, nullptr);
  const RotorTerms k = Terms(*s);
  const double limit = s->v().rotors[0].motor.current_limit_A;
  ASSERT_EQ(limit, 45.0);
  const auto w = StepResponse(*s, 0.0, 1.0, 1);
  EXPECT_NEAR((w[1] - w[0]) / dt, k.K_t * limit / k.I_r, 1e-9 * k.K_t * limit / k.I_r);
  double peak = 0.0, limited_s = 0.0;
  for (int n = 0; n < 2000; ++n) {
    mj_step(s->m.get(), s->d.get());
    const plugin::PropulsionNow& ps = s->p->propulsion_now();
    for (int i = 0; i < 6; ++i) peak = std::fmax(peak, std::fabs(ps.current_A[i]));
    limited_s += ps.current_limited[0] * dt;
  }
  std::cout << "[ measured ] full step from rest: peak current " << peak << " A, at the limit for " << limited_s * 1e3
            << " ms, speed after 0.2 s " << s->d->act[s->v().rotor_ids[0].act_adr] << " rad/s\n";
  EXPECT_LE(peak, limit * (1 + 1e-12));
  EXPECT_GT(limited_s, 0.01);  // not vacuous: the limit was reached and held
  EXPECT_NEAR(s->d->act[s->v().rotor_ids[0].act_adr], s->v().rotors[0].omega_max_rad_s, 0.005 * s->v().rotors[0].omega_max_rad_s);
  ExpectNoWarnings(s->d.get());
}

// Command 0 from 2000 rad/s without active braking: the diodes block reverse current, so the
// rotor slows by drag and losses alone, I_r dw/dt = -a w^2 - b w:
// w(t) = b w0 e^(-b t / I_r) / (b + a w0 (1 - e^(-b t / I_r))). With braking it stops faster.
TEST(PluginRotor, SpinDownWithoutBrakingIsDragAlone) {
  constexpr double dt = kFineDt;
  auto coast = MakeSim(FineStepWeightless,
                       {{"mode", "external"}, {"active_braking", "false"}, {"command_latency", "0"}});
  auto brake = MakeSim(FineStepWeightless,
                       {{"mode", "external"}, {"command_latency", "0"}});
  ASSERT_NE(coast, nullptr);
  ASSERT_NE(brake, nullptr);
  const RotorTerms k = Terms(*coast);
  const double w0 = 2000.0;
  const auto w = StepResponse(*coast, w0, 0.0, 1000);
  const auto wb = StepResponse(*brake, w0, 0.0, 1000);
  for (int n : {200, 500, 1000}) {
    const double e = std::exp(-k.b * n * dt / k.I_r);
    const double expected = k.b * w0 * e / (k.b + k.a * w0 * (1 - e));
    std::cout << "[ measured ] coasting at " << n * dt * 1e3 << " ms: " << w[n] << " rad/s, closed form " << expected
              << "; braking: " << wb[n] << " rad/s\n";
    // 0.2 %: Euler at dt is 1/2000 of the slowing's time scale I_r / (a w0) = 0.22 s.
    EXPECT_NEAR(w[n], expected, 0.002 * expected);
    EXPECT_LT(wb[n], 0.8 * w[n]);  // braking matters
  }
  const plugin::PropulsionNow& ps = coast->p->propulsion_now();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(ps.current_A[i], 0.0);
  ExpectNoWarnings(coast->d.get());
}

// A weightless vehicle 2 m up with every rotor held at speed w by its ESC (external mode).
std::unique_ptr<Sim> WeightlessAtSpeed(double w) {
  auto s = MakeSim([](mjModel* m) { m->opt.gravity[2] = 0; });
  if (!s) return nullptr;
  mj_resetData(s->m.get(), s->d.get());
  SetFuselagePose(*s, Vec3(0, 0, 2.0), Eigen::Quaterniond::Identity());
  SetRotorSpeeds(*s, {w, w, w, w, w, w});
  return s;
}

// Hover: the battery's terminal voltage is v_oc(soc) - R_b i (the sag at a known load), and
// the load is what the data set's steady rotors draw (physics::rotor_operating_point).
TEST(PluginBattery, VoltageSagsByTheInternalResistanceAtHoverLoad) {
  const physics::PropulsionDataSet& data = physics::propulsion_data();
  const double thrust = 0.8 * 9.8 / 6.0, w = std::sqrt(thrust / data.C_L());  // the model's 0.8 kg (model_test)
  auto s = WeightlessAtSpeed(w);
  ASSERT_NE(s, nullptr);
  SetHoldingCommands(*s, {w, w, w, w, w, w});
  for (int n = 0; n < 200; ++n) mj_step(s->m.get(), s->d.get());  // let the ESCs settle on the quantised command
  mj_forward(s->m.get(), s->d.get());
  const plugin::PropulsionNow& ps = s->p->propulsion_now();
  const physics::BatteryConstants& b = s->p->rotors().config().battery;
  const double v_oc = physics::battery_open_circuit_V(b, s->p->propulsion_state(s->m.get(), s->d.get()).battery_soc);
  std::cout << "[ measured ] hover: battery " << ps.battery_V << " V (open circuit " << v_oc << " V), "
            << ps.battery_current_A << " A, " << ps.battery_power_W << " W, sag " << v_oc - ps.battery_V << " V\n";
  // 1e-6 V: the plugin solves v = v_oc - R_b P / v by three fixed-point passes (each shrinks the
  // error by R_b P / v^2 ~ 1 %).
  EXPECT_NEAR(ps.battery_V, v_oc - b.resistance_ohm * ps.battery_current_A, 1e-6);
  EXPECT_GT(v_oc - ps.battery_V, 0.05);  // not vacuous: 0.17 V at 17 A
  const double model_W = 6 * physics::rotor_operating_point(data.prop, data.motor, thrust).electrical_power_W;
  // 0.5 %: the rotors run at the quantised command's speed (1 part in 2000 of w_max, 0.1 % of
  // thrust) and their motion from the exact hover state over 0.2 s.
  EXPECT_NEAR(ps.battery_power_W, model_W, 0.005 * model_W);
  ExpectNoWarnings(s->d.get());
}

// The energy the battery delivers is what the rotors dissipate and store: per step
// v i = R i^2 + loss(w) w + Q w + I_r w dw/dt for each rotor (e i = K_t w i exactly), so over a
// manoeuvre the battery's integral equals copper + no-load + aerodynamic losses plus the work
// that spun the rotors up. Commands step up and down, braking included.
TEST(PluginBattery, EnergyDrawnIsEnergyDissipatedAndStored) {
  auto s = WeightlessAtSpeed(1580.0);
  ASSERT_NE(s, nullptr);
  const Rotors ws = {1580.0, 1580.0, 1580.0, 1580.0, 1580.0, 1580.0};
  const plugin::RotorParams& p = s->v().rotors[0];
  const double dt = s->m->opt.timestep;
  const plugin::PropulsionNow& ps = s->p->propulsion_now();
  const double e0 = s->p->propulsion_state(s->m.get(), s->d.get()).battery_energy_J;
  double kinetic0 = 0.0, dissipated = 0.0, spin_work = 0.0, euler = 0.0;
  for (int i = 0; i < 6; ++i) kinetic0 += 0.5 * p.inertia_kgm2 * ws[i] * ws[i];
  for (int n = 0; n < 600; ++n) {
    const double u = (n / 100) % 2 == 0 ? 0.9 : 0.4;  // 100 ms up, 100 ms down
    for (int i = 0; i < 6; ++i) s->d->ctrl[s->v().rotor_ids[i].actuator] = i < 3 ? u : 1.3 - u;
    Rotors w;
    for (int i = 0; i < 6; ++i) w[i] = s->d->act[s->v().rotor_ids[i].act_adr];
    mj_step(s->m.get(), s->d.get());
    for (int i = 0; i < 6; ++i) {  // the values solved at this step's start (ps), at its speed w
      dissipated += dt * (ps.current_A[i] * ps.current_A[i] * p.motor.resistance_ohm +
                          physics::motor_loss_torque_Nm(p.motor, w[i]) * w[i] + ps.drag_torque_Nm[i] * w[i]);
      spin_work += dt * p.inertia_kgm2 * w[i] * ps.omega_dot_rad_s2[i];
      euler += 0.5 * p.inertia_kgm2 * std::pow(ps.omega_dot_rad_s2[i] * dt, 2);
    }
  }
  double kinetic1 = 0.0;
  for (int i = 0; i < 6; ++i) kinetic1 += 0.5 * p.inertia_kgm2 * std::pow(s->d->act[s->v().rotor_ids[i].act_adr], 2);
  const double drawn = s->p->propulsion_state(s->m.get(), s->d.get()).battery_energy_J - e0;
  std::cout << "[ measured ] 0.6 s of steps: battery " << drawn << " J, dissipated " << dissipated
            << " J, spin-up work " << spin_work << " J; kinetic energy change " << kinetic1 - kinetic0
            << " J (Euler's excess " << euler << " J)\n";
  // 1e-9: the balance holds at every instant (e i = K_t w i), so its sum closes to rounding.
  EXPECT_NEAR(drawn, dissipated + spin_work, 1e-9 * drawn);
  // Euler's w_(n+1) = w_n + dw dt makes the kinetic energy grow by I_r w dw dt + I_r (dw dt)^2 / 2:
  // the excess is exactly that sum (1e-9), 1.6 % of the energy in these current-limited steps
  // (55 rad/s per 1 ms step), nothing in steady flight.
  EXPECT_NEAR(kinetic1 - kinetic0, spin_work + euler, 1e-9 * drawn);
  EXPECT_GT(drawn, 100.0);  // not vacuous: ~200 W for 0.6 s
  ExpectNoWarnings(s->d.get());
}

// ---------------------------------------------------------------------------------------
// 6. Gyroscopic and spin-up reaction torques (qfrc_passive).

// Expected generalized force of the rotors' reaction torques, tau_F = -w_F x h - spin I_r
// sum(dw/dt) z_F with h = spin I_r sum(w) z_F, for the state in s (fuselage rate in B in
// qvel[3..5], hinge rates), computed from the hinge kinematics (not from cvel), and mapped
// with the frames' rotational Jacobians.
std::vector<double> ExpectedReactionForce(const Sim& s, const Rotors& w) {
  const double* qpos = s.d->qpos;
  const double* qvel = s.d->qvel;
  const Mat3 R_WB = ToMat3(s.d->xmat + 9 * s.v().fuselage_body);
  const Vec3 w_B = ToVec3(qvel + s.v().root_dof + 3);
  std::vector<double> out(s.m->nv, 0.0);
  std::vector<mjtNum> jacr(3 * s.m->nv);
  const double I_r = s.v().rotor_inertia_kgm2;
  for (int f = 0; f < 2; ++f) {
    const plugin::FrameIds& fr = s.v().frame(f);
    const double phi = qpos[fr.roll_qpos], th = qpos[fr.pitch_qpos];
    const double spin = f == 0 ? 1.0 : -1.0;  // top counter-clockwise
    // Frame rate: fuselage rate + roll rate about B's x + pitch rate about Rx(phi) y.
    const Vec3 w_F_B = w_B + qvel[fr.roll_dof] * Vec3::UnitX() +
                       qvel[fr.pitch_dof] * (Eigen::AngleAxisd(phi, Vec3::UnitX()) * Vec3::UnitY());
    const Vec3 w_F_W = R_WB * w_F_B;
    const Vec3 z_F_W = R_WB * control::frame_rotation(phi, th) * Vec3::UnitZ();
    double wsum = 0.0, dwsum = 0.0;
    for (int k = 0; k < 3; ++k) {
      wsum += w[3 * f + k];
      dwsum += s.d->act_dot[s.v().rotor_ids[3 * f + k].act_adr];  // as the plugin solved it (checked below)
    }
    const Vec3 h = spin * I_r * wsum * z_F_W;
    const Vec3 tau = -w_F_W.cross(h) - spin * I_r * dwsum * z_F_W;
    mj_jacBody(s.m.get(), s.d.get(), nullptr, jacr.data(), fr.body);
    for (int c = 0; c < s.m->nv; ++c)
      for (int r = 0; r < 3; ++r) out[c] += jacr[r * s.m->nv + c] * tau[r];
  }
  return out;
}

TEST(PluginGyroscopic, ReactionTorquesInQfrcPassive) {
  auto s = MakeSim([](mjModel* m) { m->opt.gravity[2] = 0; });
  auto off_sim = MakeSim([](mjModel* m) { m->opt.gravity[2] = 0; }, {{"mode", "external"}, {"gyroscopic", "false"}});
  ASSERT_NE(s, nullptr);
  ASSERT_NE(off_sim, nullptr);
  ASSERT_TRUE(s->p->rotors().config().gyroscopic);
  ASSERT_FALSE(off_sim->p->rotors().config().gyroscopic);
  ASSERT_NEAR(s->v().rotor_inertia_kgm2, physics::propulsion_data().rotor_inertia_kgm2(), 1e-18);
  const Rotors w = {1700, 1900, 2100, 1600, 2000, 2300};
  Rotors hold, full;
  for (int i = 0; i < 6; ++i) hold[i] = w[i] / s->v().rotors[i].omega_max_rad_s, full[i] = 1.0;
  struct Case {
    const char* name;
    std::array<double, 4> tilt_deg;
    std::array<double, 6> rates;  // fuselage w_B (3), top roll, bottom pitch, top pitch
    Rotors u;
    bool spin_up_dominant;
  };
  const std::vector<Case> cases = {
      {"top roll rate 1 rad/s, holding", {0, 0, 0, 0}, {0, 0, 0, 1, 0, 0}, hold, false},
      {"tilted, hinge and fuselage rates, holding", {5, -8, -12, 15}, {0.3, -0.2, 0.5, 1, -0.7, 0.4}, hold, false},
      {"spin-up only (u = 1, at rest)", {7, 3, -4, -9}, {0, 0, 0, 0, 0, 0}, full, true},
      {"spin-up and rates", {7, 3, -4, -9}, {0.1, 0.2, -0.3, -0.5, 0.6, 0.2}, full, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    mj_resetData(s->m.get(), s->d.get());
      SetFuselagePose(*s, Vec3(0, 0, 2), Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3(0.2, 1, 0.3).normalized())));
    SetTilts(*s, {c.tilt_deg[0] * kDeg, c.tilt_deg[1] * kDeg, c.tilt_deg[2] * kDeg, c.tilt_deg[3] * kDeg});
    for (int k = 0; k < 3; ++k) s->d->qvel[s->v().root_dof + 3 + k] = c.rates[k];
    s->d->qvel[s->v().top.roll_dof] = c.rates[3];
    s->d->qvel[s->v().bottom.pitch_dof] = c.rates[4];
    s->d->qvel[s->v().top.pitch_dof] = c.rates[5];
    SetRotorSpeeds(*s, w);
    for (int i = 0; i < 6; ++i) s->d->ctrl[s->v().rotor_ids[i].actuator] = c.u[i];

    // The same state in the twin model without the reactions.
    mj_resetData(off_sim->m.get(), off_sim->d.get());
    mj_setState(off_sim->m.get(), off_sim->d.get(), [&] {
      static std::vector<mjtNum> st;
      st.resize(mj_stateSize(s->m.get(), mjSTATE_FULLPHYSICS | mjSTATE_CTRL));
      mj_getState(s->m.get(), s->d.get(), st.data(), mjSTATE_FULLPHYSICS | mjSTATE_CTRL);
      return st.data();
    }(), mjSTATE_FULLPHYSICS | mjSTATE_CTRL);
    mj_forward(off_sim->m.get(), off_sim->d.get());
    const std::vector<double> off(off_sim->d->qfrc_passive, off_sim->d->qfrc_passive + s->m->nv);
    mj_forward(s->m.get(), s->d.get());
    // The spin-up rate the plugin uses is the one MuJoCo integrates (act_dot), exactly.
    const plugin::PropulsionNow& ps = s->p->propulsion_now();
    for (int i = 0; i < 6; ++i) EXPECT_EQ(s->d->act_dot[s->v().rotor_ids[i].act_adr], ps.omega_dot_rad_s2[i]);
    const std::vector<double> expected = ExpectedReactionForce(*s, w);
    Eigen::VectorXd got(s->m->nv), exp(s->m->nv);
    for (int i = 0; i < s->m->nv; ++i) got[i] = s->d->qfrc_passive[i] - off[i], exp[i] = expected[i];
    // 1e-9 relative: exact formulas; the rates enter through MuJoCo's cvel on one side and
    // the hinge kinematics on the other, which agree to round-off.
    EXPECT_GT(exp.norm(), 1e-4);  // not vacuous: |h| ~ 0.02 N m s per frame
    EXPECT_LE((got - exp).norm(), 1e-9 * exp.norm()) << "got " << got.transpose() << "\nexpected " << exp.transpose();
    ExpectNoWarnings(s->d.get());
  }
}

// ---------------------------------------------------------------------------------------
// 7. Two models in two threads give bitwise the results of running them one after the other,
//    and so do two mjData of one const model flying different references.

struct Trace {
  std::vector<double> qpos, qvel, act;
};

std::shared_ptr<const control::Controller> MakeController(const Sim& s) {
  // Nominal parameters from a fresh mjData of the model (the plugin's own default controller
  // is built the same way).
  return std::make_shared<const control::Controller>(plugin::controller_params_from_model(s.m.get(), s.v()),
                                                     control::ControllerSettings{});
}

// Starts hovering at (0, 0, z) with rotors at the hover speed of the model's C_L.
void StartHovering(Sim& s, double z, const std::array<double, 4>& tilt = {0, 0, 0, 0}) {
  mj_resetData(s.m.get(), s.d.get());
  if (s.ref) s.p->write_reference(s.m.get(), s.d.get(), *s.ref);
  SetFuselagePose(s, Vec3(0, 0, z), Eigen::Quaterniond::Identity());
  SetTilts(s, tilt);
  Rotors w;
  for (int i = 0; i < 6; ++i) w[i] = std::sqrt(TotalMass(s) * 9.8 / 6.0 / s.v().rotors[i].C_L);
  SetRotorSpeeds(s, w);
  SetHoldingCommands(s, w);
}

Trace RunSteps(Sim& s, mjData* d, int steps) {
  for (int n = 0; n < steps; ++n) mj_step(s.m.get(), d);
  Trace t;
  t.qpos.assign(d->qpos, d->qpos + s.m->nq);
  t.qvel.assign(d->qvel, d->qvel + s.m->nv);
  t.act.assign(d->act, d->act + s.m->na);
  return t;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(PluginThreads, TwoModelsInTwoThreadsMatchSequentialRuns) {
  auto a = MakeSim();
  auto b = MakeSim({}, {{"mode", "external"}, {"thrust_coefficient", "4.230769230769231e-7"}});  // C_L + 10 %
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_NE(a->v().rotors[0].C_L, b->v().rotors[0].C_L);
  control::ReferenceSpec ra, rb;
  ra.setpoint_W = Vec3(0, 0, 1.0);
  rb.setpoint_W = Vec3(0.3, -0.2, 1.2);
  a->p->set_controller(MakeController(*a));
  a->ref = control::evaluate_reference(ra, 0.0);
  b->p->set_controller(MakeController(*b));
  b->ref = control::evaluate_reference(rb, 0.0);
  const std::array<double, 4> tilt_b = {3 * kDeg, -2 * kDeg, 0, 4 * kDeg};

  StartHovering(*a, 1.0);
  const Trace seq_a = RunSteps(*a, a->d.get(), 2000);
  StartHovering(*b, 1.0, tilt_b);
  const Trace seq_b = RunSteps(*b, b->d.get(), 2000);
  ExpectNoWarnings(a->d.get());
  ExpectNoWarnings(b->d.get());
  ASSERT_FALSE(SameBits(seq_a.qpos, seq_b.qpos));  // the two runs really differ

  StartHovering(*a, 1.0);
  StartHovering(*b, 1.0, tilt_b);
  Trace par_a, par_b;
  std::thread ta([&] { par_a = RunSteps(*a, a->d.get(), 2000); });
  std::thread tb([&] { par_b = RunSteps(*b, b->d.get(), 2000); });
  ta.join();
  tb.join();
  // Bitwise: the plugin keeps no state outside mjData and dispatches per model.
  EXPECT_TRUE(SameBits(par_a.qpos, seq_a.qpos));
  EXPECT_TRUE(SameBits(par_a.qvel, seq_a.qvel));
  EXPECT_TRUE(SameBits(par_a.act, seq_a.act));
  EXPECT_TRUE(SameBits(par_b.qpos, seq_b.qpos));
  EXPECT_TRUE(SameBits(par_b.qvel, seq_b.qvel));
  EXPECT_TRUE(SameBits(par_b.act, seq_b.act));
  // Sanity: both flew (no divergence): within 0.5 m of their setpoints' heights.
  EXPECT_NEAR(seq_a.qpos[a->v().root_qpos + 2], 1.0, 0.5);
  EXPECT_NEAR(seq_b.qpos[b->v().root_qpos + 2], 1.2, 0.5);
  ExpectNoWarnings(a->d.get());
  ExpectNoWarnings(b->d.get());
}

// ---------------------------------------------------------------------------------------
// 8. Copied mjData continue bit for bit; extra mj_forward calls change nothing.

bool SameState(const mjModel* m, const mjData* x, const mjData* y, std::string* what) {
  auto same = [](const double* a, const double* b, int n) { return std::memcmp(a, b, n * sizeof(double)) == 0; };
  *what = "";
  if (!same(x->qpos, y->qpos, m->nq)) *what += " qpos";
  if (!same(x->qvel, y->qvel, m->nv)) *what += " qvel";
  if (!same(x->act, y->act, m->na)) *what += " act";
  if (!same(x->plugin_state, y->plugin_state, m->npluginstate)) *what += " plugin_state";
  if (!same(x->ctrl, y->ctrl, m->nu)) *what += " ctrl";
  if (x->time != y->time) *what += " time";
  return what->empty();
}

// Flies 0.5 s, copies the mjData, flies both 1 s more: they must end bit-identical.
void ExpectCopyContinuesBitIdentically(Sim& s) {
  for (int n = 0; n < 500; ++n) mj_step(s.m.get(), s.d.get());
  DataPtr copy(mj_copyData(nullptr, s.m.get(), s.d.get()));
  for (int n = 0; n < 1000; ++n) {
    mj_step(s.m.get(), s.d.get());
    mj_step(s.m.get(), copy.get());
  }
  std::string what;
  EXPECT_TRUE(SameState(s.m.get(), s.d.get(), copy.get(), &what)) << "differs in" << what;
  ExpectNoWarnings(copy.get());
}

TEST(PluginDeterminism, CopiedDataContinuesBitIdentically) {
  auto s = MakeSim();
  ASSERT_NE(s, nullptr);
  control::ReferenceSpec ref;
  ref.setpoint_W = Vec3(0, 0, 1.0);
  s->p->set_controller(MakeController(*s));
  s->ref = control::evaluate_reference(ref, 0.0);
  StartHovering(*s, 1.0);
  ExpectCopyContinuesBitIdentically(*s);
  EXPECT_NEAR(s->d->qpos[s->v().root_qpos + 2], 1.0, 0.1);  // it hovers near 1 m
  ExpectNoWarnings(s->d.get());
}

// ---------------------------------------------------------------------------------------
// 9. The air (issue 14): the plugin applies the models of physics/aerodynamics.h exactly, each
//    effect alone (the others off), and a turbulent flight is still copied bit for bit.

// The scene with only `effect` of the air on (external mode), the vehicle level at z, rotors
// held at speed w.
std::unique_ptr<Sim> OneAirEffect(const std::string& effect, double z, double w) {
  ConfigOverrides config = kNoAir;
  config.push_back({"mode", "external"});
  if (!effect.empty()) config.push_back({"aero." + effect, "true"});
  auto s = MakeSim([](mjModel* m) { m->opt.gravity[2] = 0; }, config, true);
  if (!s) return nullptr;
  mj_resetData(s->m.get(), s->d.get());
  SetFuselagePose(*s, Vec3(0, 0, z), Eigen::Quaterniond::Identity());
  SetRotorSpeeds(*s, {w, w, w, w, w, w});
  return s;
}

double RotorHeight(const Sim& s, int i) { return s.d->site_xpos[3 * s.v().rotor_ids[i].site + 2]; }

TEST(PluginAero, GroundEffectPerRotorAtItsOwnHeight) {
  const double w = 1580.0, R = 0.5 * physics::propulsion_data().prop.diameter_m;
  for (double z : {0.31, 0.5, 1.5}) {  // standing height, low, the scenarios' hover
    SCOPED_TRACE(z);
    auto s = OneAirEffect("ground_effect", z, w);
    ASSERT_NE(s, nullptr);
    SetTilts(*s, {0.0, 10 * kDeg, 0.0, 0.0});  // the top frame pitched: its rotors at three heights
    mj_forward(s->m.get(), s->d.get());
    for (int i = 0; i < 6; ++i) {
      const double want = s->v().rotors[i].C_L * w * w * physics::ground_effect_factor(RotorHeight(*s, i), R);
      // 1e-12: the same formula at the same site height.
      EXPECT_NEAR(s->d->actuator_force[s->v().rotor_ids[i].actuator], want, 1e-12 * want) << "rotor " << i + 1;
    }
    if (z < 0.4) EXPECT_GT(s->d->actuator_force[s->v().rotor_ids[3].actuator], 1.01 * s->v().rotors[3].C_L * w * w);
  }
}

// Top frame pitched 0, 5 and 17 deg, vehicle at rest in still air: no, partial and nearly
// full overlap of top rotors 1 and 3's slipstreams on bottom rotors 5 and 6 (the geometry of
// aerodynamics_test); the bottom thrusts carry exactly the model's factor.
TEST(PluginAero, SlipstreamFactorOnTheBottomRotorsIsTheModels) {
  const double w = 1580.0, R = 0.5 * physics::propulsion_data().prop.diameter_m;
  double factor_at[3] = {0, 0, 0};
  int k = 0;
  for (double pitch_deg : {0.0, 5.0, 17.0}) {
    SCOPED_TRACE(pitch_deg);
    auto s = OneAirEffect("interference", 1.5, w);
    ASSERT_NE(s, nullptr);
    SetTilts(*s, {0.0, pitch_deg * kDeg, 0.0, 0.0});
    mj_forward(s->m.get(), s->d.get());
    double worst = 1.0;
    for (int i = 3; i < 6; ++i) {
      const Vec3 p_i = ToVec3(s->d->site_xpos + 3 * s->v().rotor_ids[i].site);
      const Vec3 n_i = ToMat3(s->d->site_xmat + 9 * s->v().rotor_ids[i].site).col(2);
      double overlap = 0.0;
      for (int j = 0; j < 3; ++j) {
        const Vec3 p_j = ToVec3(s->d->site_xpos + 3 * s->v().rotor_ids[j].site);
        const Vec3 n_j = ToMat3(s->d->site_xmat + 9 * s->v().rotor_ids[j].site).col(2);
        const double v_h = physics::induced_velocity_hover_m_s(s->v().rotors[j].C_L * w * w, R, 1.225);
        const physics::WakeCrossing c = physics::wake_at_plane(p_j, n_j, R, v_h, Vec3::Zero(), p_i, n_i);
        if (c.reaches) overlap += physics::disc_overlap_fraction((c.centre - p_i).norm(), c.radius_m, R);
      }
      const double f = physics::interference_factor(std::min(overlap, 1.0)).thrust;
      const double want = s->v().rotors[i].C_L * w * w * f;
      EXPECT_NEAR(s->d->actuator_force[s->v().rotor_ids[i].actuator], want, 1e-12 * want) << "rotor " << i + 1;
      EXPECT_EQ(s->p->aero_now().interference[i], f);
      worst = std::min(worst, f);
    }
    for (int i = 0; i < 3; ++i) EXPECT_EQ(s->p->aero_now().interference[i], 1.0);
    factor_at[k++] = worst;
  }
  std::cout << "[ measured ] worst bottom-rotor factor at 0 / 5 / 17 deg of top pitch: " << factor_at[0] << " / "
            << factor_at[1] << " / " << factor_at[2] << "\n";
  EXPECT_EQ(factor_at[0], 1.0);  // no overlap: the wakes fall between the bottom rotors
  EXPECT_LT(factor_at[1], 1.0);  // partial
  EXPECT_LT(factor_at[2], 0.8);  // nearly a whole contracted wake on the disc
}

// Moving at 2 m/s along x, level, in still air: the six H-forces are -c_h w v each, in the
// rotor plane (the free joint's linear dofs hold their sum: 1e-12 relative).
TEST(PluginAero, RotorDragOpposesTheMotionWithTheModelsSize) {
  const double w = 1580.0;
  auto s = OneAirEffect("rotor_drag", 1.5, w);
  auto off = OneAirEffect("", 1.5, w);
  ASSERT_NE(s, nullptr);
  ASSERT_NE(off, nullptr);
  for (Sim* x : {s.get(), off.get()}) {
    x->d->qvel[x->v().root_dof] = 2.0;
    mj_forward(x->m.get(), x->d.get());
  }
  const Vec3 got = ToVec3(s->d->qfrc_passive + s->v().root_dof) - ToVec3(off->d->qfrc_passive + off->v().root_dof);
  const Vec3 want(-6 * physics::h_force_coefficient() * w * 2.0, 0.0, 0.0);
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-12 * want.norm()) << got.transpose();
  const plugin::AeroNow& a = s->p->aero_now();
  EXPECT_NEAR(a.force_W[0], want.x(), 1e-12 * want.norm());
}

// Turbulence and a gust: the wind filters' state is in plugin_state, so a copy continues the
// same flight bit for bit, and the same seed gives the same wind.
TEST(PluginAero, TurbulentFlightCopiesBitForBit) {
  auto s = MakeSim({}, {{"wind.turbulence", "moderate"}, {"wind.seed", "7"}}, true);
  ASSERT_NE(s, nullptr);
  physics::WindSettings wind = s->p->aero_config().wind;
  ASSERT_EQ(wind.turbulence, physics::Turbulence::kModerate);
  wind.gust_count = 1;
  wind.gusts[0] = physics::Gust{0.8, 0.5, Vec3(0, 3, 0)};
  plugin::AeroConfig air = s->p->aero_config();
  air.wind = wind;
  s->p->set_aero_config(air);
  control::ReferenceSpec ref;
  ref.setpoint_W = Vec3(0, 0, 1.0);
  s->p->set_controller(MakeController(*s));
  s->ref = control::evaluate_reference(ref, 0.0);
  StartHovering(*s, 1.0);
  s->p->restart_wind(s->m.get(), s->d.get());
  ExpectCopyContinuesBitIdentically(*s);
  const plugin::AeroNow& a = s->p->aero_now();
  EXPECT_GT(Vec3(a.wind_W[0], a.wind_W[1], a.wind_W[2]).norm(), 0.1);  // not vacuous: it blows
  ExpectNoWarnings(s->d.get());
}

// The physics, not the formula (issue 15): with no external force or torque (zero gravity,
// every prop lost so no thrust and no drag, still air) the total angular momentum of the
// vehicle, its bodies' (MuJoCo's subtree_angmom) plus the spinning rotors' spin I_r w z, is
// conserved while the fuselage tumbles and the frames swing. The gyroscopic and spin-up
// reactions are what conserves it: Euler's drift is first order in dt with them, and the
// rotors' momentum, turned with the frames but never reacted, breaks it without them.
double AngularMomentumDrift(double dt, bool gyroscopic) {
  ConfigOverrides config = {{"mode", "external"}, {"gyroscopic", gyroscopic ? "true" : "false"}};
  auto s = MakeSim([dt](mjModel* m) { m->opt.timestep = dt, m->opt.gravity[2] = 0; }, config);
  EXPECT_NE(s, nullptr);
  if (!s) return -1;
  mj_resetData(s->m.get(), s->d.get());
  plugin::RotorRunState run = s->p->rotor_run(s->m.get(), s->d.get());
  for (int i = 0; i < 6; ++i) {
    run.fault_time_s[i] = 0.0;
    run.fault_kind[i] = static_cast<double>(plugin::RotorFaultKind::kPropLoss);
  }
  s->p->set_rotor_run(s->m.get(), s->d.get(), run);
  SetFuselagePose(*s, Vec3(0, 0, 5.0), Eigen::Quaterniond::Identity());
  const Rotors w = {1500, 1500, 1500, 1500, 1500, 1500};
  SetRotorSpeeds(*s, w);
  SetHoldingCommands(*s, w);
  double* qv = s->d->qvel + s->v().root_dof;
  qv[3] = 0.8, qv[4] = -0.5, qv[5] = 0.3;  // tumbling
  s->d->qvel[s->v().top.roll_dof] = 2.0;   // the frames swinging on their hinges
  s->d->qvel[s->v().bottom.pitch_dof] = -1.5;
  const double I_r = s->v().rotors[0].inertia_kgm2 - s->v().rotors[0].prop_inertia_kgm2;
  auto total = [&]() {
    mj_forward(s->m.get(), s->d.get());
    mj_subtreeVel(s->m.get(), s->d.get());
    Vec3 L = ToVec3(s->d->subtree_angmom + 3 * s->v().fuselage_body);
    for (int i = 0; i < 6; ++i) {
      const int site = s->v().rotor_ids[i].site;
      L += s->v().rotors[i].spin * I_r * s->d->act[s->v().rotor_ids[i].act_adr] * ToMat3(s->d->site_xmat + 9 * site).col(2);
    }
    return L;
  };
  const Vec3 L0 = total();
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int n = 0; n < steps; ++n) mj_step(s->m.get(), s->d.get());
  const Vec3 L1 = total();
  ExpectNoWarnings(s->d.get());
  return (L1 - L0).norm() / L0.norm();
}

TEST(PluginPhysics, AngularMomentumIsConservedByTheRotorReactions) {
  const double with_1ms = AngularMomentumDrift(1e-3, true), with_half = AngularMomentumDrift(5e-4, true);
  const double without = AngularMomentumDrift(1e-3, false);
  std::cout << "[ measured ] angular momentum drift over 1 s: " << with_1ms << " (dt 1 ms), " << with_half
            << " (0.5 ms); without the reactions " << without << "\n";
  // First order in dt: halving the step halves the drift (within 30 %: the next order).
  EXPECT_NEAR(with_1ms / with_half, 2.0, 0.6);
  EXPECT_LT(with_1ms, 0.003);          // measured 0.11 % of |L| over a second of tumbling at 1 ms
  EXPECT_GT(without, 10.0 * with_1ms);  // the reactions are what conserves it
}

// The internal-mode model as shipped (the plugin's own controller following the mocap
// reference), flown 0.5 s up toward a raised reference.
std::unique_ptr<Sim> InternalSimInFlight() {
  auto s = MakeSim({}, {});
  if (!s) return nullptr;
  const int k = s->v().mocap_reference;
  EXPECT_GE(k, 0);
  s->d->mocap_pos[3 * k + 2] = 1.0;
  for (int n = 0; n < 500; ++n) mj_step(s->m.get(), s->d.get());
  return s;
}

// FULLPHYSICS carries plugin_state: a fresh mjData given the state continues bit for bit.
// (The mocap reference is not physics state: it is copied as MOCAP_POS/QUAT too.)
TEST(PluginDeterminism, GetStateSetStateIntoFreshDataContinuesBitIdentically) {
  auto s = InternalSimInFlight();
  ASSERT_NE(s, nullptr);
  const int spec = mjSTATE_FULLPHYSICS | mjSTATE_MOCAP_POS | mjSTATE_MOCAP_QUAT;
  std::vector<mjtNum> state(mj_stateSize(s->m.get(), spec));
  mj_getState(s->m.get(), s->d.get(), state.data(), spec);
  DataPtr fresh = MakeData(s->m.get());
  mj_setState(s->m.get(), fresh.get(), state.data(), spec);
  for (int n = 0; n < 1000; ++n) {
    mj_step(s->m.get(), s->d.get());
    mj_step(s->m.get(), fresh.get());
  }
  std::string what;
  EXPECT_TRUE(SameState(s->m.get(), s->d.get(), fresh.get(), &what)) << "differs in" << what;
  EXPECT_GT(s->d->qpos[s->v().root_qpos + 2], 0.5);  // it took off
}

// mj_resetData runs the plugin's reset: the flight after it is the flight of a fresh mjData.
TEST(PluginDeterminism, ResetDataGivesTheFlightOfAFreshData) {
  auto s = InternalSimInFlight();
  ASSERT_NE(s, nullptr);
  mj_resetData(s->m.get(), s->d.get());
  DataPtr fresh = MakeData(s->m.get());
  const int k = s->v().mocap_reference;
  s->d->mocap_pos[3 * k + 2] = fresh->mocap_pos[3 * k + 2] = 1.0;
  for (int n = 0; n < 1000; ++n) {
    mj_step(s->m.get(), s->d.get());
    mj_step(s->m.get(), fresh.get());
  }
  std::string what;
  EXPECT_TRUE(SameState(s->m.get(), s->d.get(), fresh.get(), &what)) << "differs in" << what;
}

// One const mjModel, two mjData in two threads following different mocap references: the
// same bits as the two flights one after the other (plugin objects are per mjData).
TEST(PluginThreads, OneModelTwoDataDifferentReferencesInTwoThreads) {
  auto s = MakeSim({}, {});
  ASSERT_NE(s, nullptr);
  const mjModel* m = s->m.get();
  const int k = s->v().mocap_reference;
  auto fly = [&](mjData* d, double x, double z) {
    d->mocap_pos[3 * k] = x;
    d->mocap_pos[3 * k + 2] = z;
    for (int n = 0; n < 2000; ++n) mj_step(m, d);
  };
  DataPtr a = MakeData(m), b = MakeData(m), pa = MakeData(m), pb = MakeData(m);
  fly(a.get(), 0.0, 1.0);
  fly(b.get(), 0.4, 0.8);
  std::thread ta([&] { fly(pa.get(), 0.0, 1.0); });
  std::thread tb([&] { fly(pb.get(), 0.4, 0.8); });
  ta.join();
  tb.join();
  std::string what;
  EXPECT_FALSE(SameState(m, a.get(), b.get(), &what));  // the two flights really differ
  EXPECT_TRUE(SameState(m, a.get(), pa.get(), &what)) << "differs in" << what;
  EXPECT_TRUE(SameState(m, b.get(), pb.get(), &what)) << "differs in" << what;
}

// The plugin installs no process-global MuJoCo callback (loading and stepping done above
// and here): every mjcb_ pointer stays null.
TEST(PluginGlobals, NoMujocoCallbackIsInstalled) {
  auto s = InternalSimInFlight();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(mjcb_passive, nullptr);
  EXPECT_EQ(mjcb_control, nullptr);
  EXPECT_EQ(mjcb_act_dyn, nullptr);
  EXPECT_EQ(mjcb_act_gain, nullptr);
  EXPECT_EQ(mjcb_act_bias, nullptr);
  EXPECT_EQ(mjcb_sensor, nullptr);
  EXPECT_EQ(mjcb_time, nullptr);
  EXPECT_EQ(mjcb_contactfilter, nullptr);
}

// The controller schedules its loops by d->time, so mj_forward at an instant that was
// already computed must not change what the next mj_step does (DESIGN.md, "MuJoCo here").
void CheckExtraForwardCallsChangeNothing(bool gyroscopic) {
  auto s = MakeSim({}, {{"mode", "external"}, {"gyroscopic", gyroscopic ? "true" : "false"}});
  ASSERT_NE(s, nullptr);
  control::ReferenceSpec ref;
  ref.setpoint_W = Vec3(0.2, 0.1, 1.1);
  s->p->set_controller(MakeController(*s));
  s->ref = control::evaluate_reference(ref, 0.0);
  StartHovering(*s, 1.0);
  for (int n = 0; n < 300; ++n) mj_step(s->m.get(), s->d.get());

  // (a) Once: mj_forward twice before one step, then plain steps.
  {
    DataPtr plain(mj_copyData(nullptr, s->m.get(), s->d.get()));
    DataPtr extra(mj_copyData(nullptr, s->m.get(), s->d.get()));
    mj_forward(s->m.get(), extra.get());
    mj_forward(s->m.get(), extra.get());
    mj_step(s->m.get(), plain.get());
    mj_step(s->m.get(), extra.get());
    std::string what;
    double dq = 0.0;
    for (int i = 0; i < s->m->nv; ++i) dq = std::fmax(dq, std::fabs(plain->qvel[i] - extra->qvel[i]));
    EXPECT_TRUE(SameState(s->m.get(), plain.get(), extra.get(), &what))
        << "after one step, differs in" << what << " (max |qvel difference| " << dq << ")";
    for (int n = 0; n < 500; ++n) {
      mj_step(s->m.get(), plain.get());
      mj_step(s->m.get(), extra.get());
    }
    EXPECT_TRUE(SameState(s->m.get(), plain.get(), extra.get(), &what)) << "500 steps later, differs in" << what;
  }
  // (b) Before every step.
  {
    DataPtr plain(mj_copyData(nullptr, s->m.get(), s->d.get()));
    DataPtr extra(mj_copyData(nullptr, s->m.get(), s->d.get()));
    for (int n = 0; n < 500; ++n) {
      mj_forward(s->m.get(), extra.get());
      mj_forward(s->m.get(), extra.get());
      mj_step(s->m.get(), plain.get());
      mj_step(s->m.get(), extra.get());
    }
    std::string what;
    EXPECT_TRUE(SameState(s->m.get(), plain.get(), extra.get(), &what)) << "differs in" << what;
    ExpectNoWarnings(plain.get());
    ExpectNoWarnings(extra.get());
  }
  ExpectNoWarnings(s->d.get());
}

// The model as shipped (gyroscopic and spin-up reactions on): the controller runs at the
// start of the PASSIVE compute, so the spin-up reaction uses this instant's command.
TEST(PluginDeterminism, ExtraForwardCallsChangeNothing) { CheckExtraForwardCallsChangeNothing(true); }

// And with the reaction torques off.
TEST(PluginDeterminism, ExtraForwardCallsChangeNothingWithoutReactionTorques) {
  CheckExtraForwardCallsChangeNothing(false);
}

// ---------------------------------------------------------------------------------------
// 9. Bad configurations: mj_loadXML fails, and the plugin's warning names the field.

struct BadCase {
  const char* name;
  std::vector<std::pair<std::string, std::string>> edits;  // (find, replace), each must match
  const char* expected;                                    // substring of the message
  std::vector<std::pair<std::string, std::string>> scene_edits = {};  // edits of scene.xml
};

std::string Replace(std::string text, const std::string& from, const std::string& to, bool* ok) {
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    *ok = false;
    return text;
  }
  return text.replace(at, from.size(), to);
}

// Warnings are expected here: collect them instead of failing (test_util's handler fails).
// MuJoCo 4 sends mju_warning to the log handler (mju_setLogHandler), not mju_user_warning.
std::vector<std::string>* g_warnings = nullptr;
void CollectWarning(const mjLogMessage* msg) {
  if (msg->level == mjLOG_WARNING) g_warnings->emplace_back(msg->subject);
}

// Loads the scene with the edited vehicle; returns "" if it loaded, else the compiler's
// error followed by the warnings MuJoCo reported.
std::string LoadError(const std::string& vehicle_xml, const std::string& scene) {
  std::vector<std::string> warnings;
  g_warnings = &warnings;
  const mjfLogHandler previous = mju_setLogHandler(CollectWarning);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_addBufferVFS(vfs.get(), "scene.xml", scene.data(), static_cast<int>(scene.size()));
  mj_addBufferVFS(vfs.get(), "dualhex.xml", vehicle_xml.data(), static_cast<int>(vehicle_xml.size()));
  char error[2000] = "";
  mjModel* m = mj_loadXML("scene.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  mju_setLogHandler(previous);
  g_warnings = nullptr;
  if (m) {
    mj_deleteModel(m);
    return "";
  }
  std::string out = error;
  for (const std::string& w : warnings) out += " | " + w;
  return out.empty() ? "(no message)" : out;
}

TEST(PluginValidation, BadConfigurationsAreRejectedWithTheField) {
  const std::string xml = ReadSourceFile("models/dualhex.xml");
  ASSERT_FALSE(xml.empty());
  const std::string rotor6 =
      "    <plugin name=\"rotor6\" instance=\"dualhex\" site=\"rotor6\" gear=\"0 0 1 0 0 0.014275714276855098\" actdim=\"1\" "
      "ctrllimited=\"true\" ctrlrange=\"0 1\"/>\n";
  const std::string roll = "        <joint name=\"top_roll\" type=\"hinge\" axis=\"1 0 0\"/>\n";
  const std::string pitch = "        <joint name=\"top_pitch\" type=\"hinge\" axis=\"0 1 0\"/>\n";
  auto config = [](const char* key, const char* from, const char* to) {
    return std::pair<std::string, std::string>{std::string("key=\"") + key + "\" value=\"" + from + "\"",
                                               std::string("key=\"") + key + "\" value=\"" + to + "\""};
  };
  const std::vector<BadCase> cases = {
      {"negative ESC time constant", {config("tau_esc", "0.006", "-0.006")}, "'tau_esc' = -0.006 is out of range; allowed: [0, 1] s"},
      {"thrust coefficient zero", {config("thrust_coefficient", "5.221570012628015e-7", "0")}, "'thrust_coefficient'"},
      {"thrust coefficient not a number", {config("thrust_coefficient", "5.221570012628015e-7", "fast")}, "is not a number"},
      {"omega_max beyond 1e5", {config("omega_max", "2231.4446622439714", "2e5")}, "'omega_max'"},
      {"rotor inertia negative", {config("rotor_inertia", "3.24e-6", "-4e-6")}, "'rotor_inertia'"},
      {"prop heavier than the rotor", {config("prop_inertia", "1.9e-6", "4e-6")},
       "'prop_inertia' = 4e-6 is out of range; allowed: [0, rotor_inertia) kg m^2"},
      {"motor Kv zero", {config("motor_kv", "2400", "0")}, "'motor_kv' = 0 is out of range; allowed: (0, 100000] rpm/V"},
      {"motor resistance negative", {config("motor_resistance", "0.042", "-0.042")}, "'motor_resistance'"},
      {"current limit zero", {config("current_limit", "45", "0")}, "'current_limit'"},
      {"pole pairs not whole", {config("motor_pole_pairs", "7", "7.5")}, "'motor_pole_pairs' = 7.5 is not a whole number"},
      {"battery soc above 1", {config("battery_soc", "1", "1.2")}, "'battery_soc' = 1.2 is out of range; allowed: [0, 1]"},
      {"battery cells zero", {config("battery_cells", "3", "0")}, "'battery_cells'"},
      {"battery curve falling", {{"key=\"battery_cell_ocv\" value=\"2.654000", "key=\"battery_cell_ocv\" value=\"4.5"}},
       "'battery_cell_ocv'"},
      {"telemetry latency beyond the delay line", {config("telemetry_latency", "0.001", "0.02")},
       "allowed: up to 16 physics steps"},
      {"gyroscopic = 2", {config("gyroscopic", "true", "2")}, "'gyroscopic'"},
      {"mode unknown", {config("mode", "internal", "autopilot")}, "allowed: internal, external"},
      {"frame rate zero", {config("frame_rate", "1000", "0")}, "'frame_rate'"},
      {"gain out of range", {config("frame_rate", "1000", "1000\"/><config key=\"body.kp_position.x\" value=\"-1")},
       "'body.kp_position.x' = -1 is out of range; allowed: [0, 100000] 1/s"},
      {"switch not whole", {config("frame_rate", "1000", "1000\"/><config key=\"frame.drag_feedforward\" value=\"0.5")},
       "'frame.drag_feedforward' = 0.5 is not a whole number"},
      {"sensing unknown", {config("sensing", "ideal", "perfect")}, "allowed: ideal, datasheet"},
      {"seed not whole", {config("sensor_seed", "1", "1.5")}, "'sensor_seed' = 1.5 is not a whole number"},
      {"sensor parameter out of range", {config("sensing", "ideal", "datasheet\"/><config key=\"uwb.std\" value=\"2")},
       "'uwb.std' = 2 is out of range; allowed: [0, 1] m"},
      {"IMU faster than the physics",
       {config("sensing", "ideal", "datasheet\"/><config key=\"imu.top.rate\" value=\"2000")},
       "imu top rate 2000.000000 Hz is faster than the physics"},
      {"five thrust scales", {config("frame_rate", "1000", "1000\"/><config key=\"thrust_scale\" value=\"1 1 1 1 1")},
       "'thrust_scale' has 5 numbers; allowed: 6 numbers, each in (0, 10]"},
      {"zero time-constant scale",
       {config("frame_rate", "1000", "1000\"/><config key=\"motor_tau_scale\" value=\"1 1 0 1 1 1")},
       "'motor_tau_scale': 0 is out of range"},
      {"unknown config key", {config("tau_esc", "0.006", "0.006\"/><config key=\"tau_escc\" value=\"1")}, "tau_escc"},
      {"rotor site renamed",
       {{"<site name=\"rotor3\"", "<site name=\"rotorX\""}, {"site=\"rotor3\"", "site=\"rotorX\""}},
       "site 'rotor3'"},
      {"missing actuator", {{rotor6, ""}}, "actuator"},
      {"wrong gear sign on a top rotor", {{"site=\"rotor2\" gear=\"0 0 1 0 0 -0.014275714276855098\"", "site=\"rotor2\" gear=\"0 0 1 0 0 0.014275714276855098\""}}, "gear[5]"},
      {"wrong gear sign on a bottom rotor", {{"site=\"rotor5\" gear=\"0 0 1 0 0 0.014275714276855098\"", "site=\"rotor5\" gear=\"0 0 1 0 0 -0.014275714276855098\""}}, "gear[5]"},
      {"thrust not along the site z", {{"site=\"rotor1\" gear=\"0 0 1 0 0 -0.014275714276855098\"", "site=\"rotor1\" gear=\"1 0 0 0 0 -0.014275714276855098\""}}, "gear must be"},
      {"ctrlrange not 0..1", {{"ctrlrange=\"0 1\"", "ctrlrange=\"0 2\""}}, "ctrlrange"},
      {"no rotor speed state", {{"site=\"rotor4\" gear=\"0 0 1 0 0 0.014275714276855098\" actdim=\"1\"", "site=\"rotor4\" gear=\"0 0 1 0 0 0.014275714276855098\" actdim=\"0\""}}, "actdim"},
      {"joint order swapped", {{roll + pitch, pitch + roll}}, "hinge number"},
      {"roll axis wrong", {{"name=\"bottom_roll\" type=\"hinge\" axis=\"1 0 0\"", "name=\"bottom_roll\" type=\"hinge\" axis=\"0 0 1\""}}, "axis"},
      {"joint unlimited", {{"<joint limited=\"true\"", "<joint limited=\"false\""}}, "limited"},
      {"joint range beyond 90 deg", {{"range=\"-20 20\"", "range=\"-95 95\""}}, "range"},
      {"body top_frame renamed", {{"name=\"top_frame\"", "name=\"upper_frame\""}}, "top_frame"},
      {"body fuselage renamed", {{"name=\"fuselage\" childclass", "name=\"hull\" childclass"}}, "fuselage",
       {{"target=\"fuselage\"", "target=\"hull\""}, {"target=\"fuselage\"", "target=\"hull\""}}},
  };
  ASSERT_GE(cases.size(), 12u);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    bool ok = true;
    std::string edited = xml;
    for (const auto& [from, to] : c.edits) edited = Replace(edited, from, to, &ok);
    ASSERT_TRUE(ok) << "an edit did not match models/dualhex.xml";
    std::string scene = ReadSourceFile("models/scene.xml");
    // Without the scene's keyframes: the "hover" key holds one act per rotor, and MuJoCo's
    // compiler would reject an edit that removes one with the key's size error before the
    // plugin's init says what is wrong (the unedited check below keeps them).
    if (const auto k = scene.find("<keyframe>"); k != std::string::npos)
      scene.erase(k, scene.find("</keyframe>", k) + std::string("</keyframe>").size() - k);
    for (const auto& [from, to] : c.scene_edits) scene = Replace(scene, from, to, &ok);
    ASSERT_TRUE(ok) << "a scene edit did not match models/scene.xml";
    std::string error;
    EXPECT_NO_THROW(error = LoadError(edited, scene));
    EXPECT_NE(error, "") << "the bad model loaded";
    EXPECT_NE(error.find(c.expected), std::string::npos) << "message: " << error;
    std::cout << "[ rejected ] " << c.name << ": " << error << "\n";
  }
  // The unedited model is accepted (the table tests the edits, not a broken base).
  EXPECT_EQ(LoadError(xml, ReadSourceFile("models/scene.xml")), "");
}

// ---------------------------------------------------------------------------------------
// 10. The plugin sensors (plugin_sensors.h) in d->sensordata.

const mjtNum* Sensor(const Sim& s, const char* name) {
  const int id = mj_name2id(s.m.get(), mjOBJ_SENSOR, name);
  EXPECT_GE(id, 0) << name;
  return id < 0 ? nullptr : s.d->sensordata + s.m->sensor_adr[id];
}
double MaxDiff(const mjtNum* a, const mjtNum* b, int n) {
  double e = 0.0;
  for (int i = 0; i < n; ++i) e = std::fmax(e, std::fabs(a[i] - b[i]));
  return e;
}

// Ideal sensing: the plugin's IMU and UWB outputs are MuJoCo's own gyro, accelerometer and
// framepos of the same sites, and the estimate is the truth the controller reads.
TEST(PluginSensors, IdealReadingsEqualMujocosSensorsAndTheTruth) {
  auto s = InternalSimInFlight();
  ASSERT_NE(s, nullptr);
  mj_forward(s->m.get(), s->d.get());  // sensordata of the current state (mj_step leaves the previous one)
  const struct { const char* plugin; const char* native; } pairs[] = {
      {"bmi088_gyro", "fuselage_gyro"},     {"bmi088_accel", "fuselage_accel"},
      {"top_mpu6050_gyro", "top_gyro"},     {"top_mpu6050_accel", "top_accel"},
      {"bottom_mpu6050_gyro", "bottom_gyro"}, {"bottom_mpu6050_accel", "bottom_accel"},
      {"uwb_position", "fuselage_pos"}};
  for (const auto& p : pairs) {
    // 1e-12: the same MuJoCo functions of the same state, in another order at most.
    EXPECT_LE(MaxDiff(Sensor(*s, p.plugin), Sensor(*s, p.native), 3), 1e-12) << p.plugin << " vs " << p.native;
  }
  const Vec3 w = ToVec3(Sensor(*s, "bmi088_gyro"));
  EXPECT_GT(w.norm() + ToVec3(Sensor(*s, "bmi088_accel")).norm(), 1.0);  // not vacuous: g at least
  const control::Measurement truth = s->p->estimate(s->m.get(), s->d.get());
  EXPECT_EQ(MaxDiff(Sensor(*s, "estimate_position"), truth.p_W.data(), 3), 0.0);
  EXPECT_EQ(MaxDiff(Sensor(*s, "estimate_velocity"), truth.v_W.data(), 3), 0.0);
  const mjtNum* tilts = Sensor(*s, "estimate_tilts");
  EXPECT_EQ(tilts[0], s->d->qpos[s->v().top.roll_qpos]);
  EXPECT_EQ(tilts[3], s->d->qpos[s->v().bottom.pitch_qpos]);
  const Eigen::Quaterniond q(Sensor(*s, "estimate_attitude")[0], Sensor(*s, "estimate_attitude")[1],
                             Sensor(*s, "estimate_attitude")[2], Sensor(*s, "estimate_attitude")[3]);
  EXPECT_LE((q.toRotationMatrix() - truth.R_WB).norm(), 1e-12);
}

// Datasheet sensing (config key sensing): the outputs are the sensor models' last samples,
// which differ from the truth by their noise and bias.
TEST(PluginSensors, DatasheetReadingsAreTheSensorModelsSamples) {
  auto s = MakeSim({}, {{"sensing", "datasheet"}, {"sensor_seed", "7"}});
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->p->sensors_enabled());
  const int k = s->v().mocap_reference;
  s->d->mocap_pos[3 * k + 2] = 1.0;
  for (int n = 0; n < 3000; ++n) mj_step(s->m.get(), s->d.get());
  mj_forward(s->m.get(), s->d.get());
  const plugin::SensorState st = s->p->sensor_state(s->m.get(), s->d.get());
  EXPECT_EQ(MaxDiff(Sensor(*s, "bmi088_gyro"), st.imu[0].gyro, 3), 0.0);
  EXPECT_EQ(MaxDiff(Sensor(*s, "top_mpu6050_accel"), st.imu[1].accel, 3), 0.0);
  EXPECT_EQ(MaxDiff(Sensor(*s, "uwb_position"), st.uwb.last_p, 3), 0.0);
  // Noise and bias: the BMI088 reading is off MuJoCo's ideal gyro (its white noise alone is
  // 0.014 deg/s/sqrt(Hz) x sqrt(500 Hz) = 0.31 deg/s per sample), and the flight still holds
  // 1 m within 0.2 m on its estimate.
  EXPECT_GT(MaxDiff(Sensor(*s, "bmi088_gyro"), Sensor(*s, "fuselage_gyro"), 3), 1e-4);
  EXPECT_NEAR(Sensor(*s, "estimate_position")[2], 1.0, 0.2);
}

// The controller's gains are config keys of the instance, by their names in the gain table.
TEST(PluginConfig, GainsAreConfigKeys) {
  auto s = MakeSimWithExtraConfig(
      "<config key=\"body.kp_position.x\" value=\"4.5\"/><config key=\"frame.drag_feedforward\" value=\"0\"/>", {});
  ASSERT_NE(s, nullptr);
  const plugin::VehiclePlugin* p = s->p;
  ASSERT_NE(p->controller(), nullptr);
  EXPECT_EQ(p->controller()->settings().body.kp_position.x(), 4.5);
  EXPECT_EQ(p->controller()->settings().body.kp_position.y(), control::ControllerSettings{}.body.kp_position.y());
  EXPECT_FALSE(p->controller()->settings().frame.drag_feedforward);
  EXPECT_TRUE(control::ControllerSettings{}.frame.drag_feedforward);  // not vacuous
}

// An imperfect vehicle declared in the MJCF: per-rotor C_L and time-constant scales are the
// per-run state of every fresh and every reset mjData.
TEST(PluginConfig, RotorScalesFromConfigAreThePerRunDefaults) {
  auto s = MakeSimWithExtraConfig("<config key=\"thrust_scale\" value=\"1.1 1 1 1 1 0.9\"/>"
                                  "<config key=\"motor_tau_scale\" value=\"2 1 1 1 1 1\"/>",
                                  {{"mode", "external"}});
  ASSERT_NE(s, nullptr);
  const mjModel* m = s->m.get();
  mjData* d = s->d.get();
  const plugin::VehiclePlugin* p = s->p;
  for (int pass = 0; pass < 2; ++pass) {  // fresh, then after mj_resetData
    SCOPED_TRACE(pass == 0 ? "fresh" : "reset");
    EXPECT_EQ(p->rotor_run(m, d).thrust_scale[0], 1.1);
    EXPECT_EQ(p->rotor_run(m, d).thrust_scale[5], 0.9);
    EXPECT_EQ(p->rotor_run(m, d).motor_tau_scale[0], 2.0);
    const double w = 2000.0;
    for (int i = 0; i < 6; ++i) d->act[p->vehicle().rotor_ids[i].act_adr] = w;
    mj_forward(m, d);
    const double C_L = p->vehicle().rotors[0].C_L;
    // Thrust = scale C_L w^2: 1e-14 relative, round-off.
    EXPECT_NEAR(d->actuator_force[p->vehicle().rotor_ids[0].actuator], 1.1 * C_L * w * w, 1e-14 * C_L * w * w);
    EXPECT_NEAR(d->actuator_force[p->vehicle().rotor_ids[5].actuator], 0.9 * C_L * w * w, 1e-14 * C_L * w * w);
    EXPECT_NEAR(d->actuator_force[p->vehicle().rotor_ids[2].actuator], C_L * w * w, 1e-14 * C_L * w * w);
    mj_resetData(m, d);
  }
}

// The sensor models' parameters are config keys too (sensor_fields.h): a noise-free,
// bias-free, unquantised BMI088 reads exactly MuJoCo's gyro of its site.
TEST(PluginSensors, SensorParametersAreConfigKeys) {
  auto s = MakeSim({}, {{"sensing", "datasheet"}, {"sensor_seed", "3"}});
  ASSERT_NE(s, nullptr);
  auto clean_sim = MakeSimWithExtraConfig(
      "<config key=\"imu.fuselage.gyro_noise\" value=\"0\"/><config key=\"imu.fuselage.gyro_bias\" value=\"0\"/>"
      "<config key=\"imu.fuselage.gyro_bias_instability\" value=\"0\"/><config key=\"imu.fuselage.bits\" value=\"0\"/>"
      "<config key=\"imu.fuselage.dlpf_gyro\" value=\"0\"/>",
      {{"sensing", "datasheet"}});
  ASSERT_NE(clean_sim, nullptr);
  Sim& clean = *clean_sim;
  EXPECT_EQ(clean.p->sensors().config().imu[0].gyro_noise_density, 0.0);
  EXPECT_NE(s->p->sensors().config().imu[0].gyro_noise_density, 0.0);  // the default is the datasheet's
  for (Sim* sim : {s.get(), &clean}) {
    const int k = sim->v().mocap_reference;
    sim->d->mocap_pos[3 * k + 2] = 1.0;
    for (int n = 0; n < 1500; ++n) mj_step(sim->m.get(), sim->d.get());
  }
  // 1e-12 rad/s: the same state through mj_objectVelocity on both sides.
  EXPECT_LE(MaxDiff(Sensor(clean, "bmi088_gyro"), Sensor(clean, "fuselage_gyro"), 3), 1e-12);
  EXPECT_GT(MaxDiff(Sensor(*s, "bmi088_gyro"), Sensor(*s, "fuselage_gyro"), 3), 1e-4);
}

// A sensor of the instance with a name the plugin does not know: the load fails naming it
// and the allowed names.
TEST(PluginSensors, UnknownSensorNameIsRejected) {
  std::string xml = ReadSourceFile("models/dualhex.xml");
  const std::string from = "<plugin name=\"uwb_velocity\" instance=\"dualhex\"/>";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(), "<plugin name=\"lidar\" instance=\"dualhex\"/>");
  const std::string error = LoadError(xml, ReadSourceFile("models/scene.xml"));
  EXPECT_NE(error.find("sensor 'lidar': unknown plugin sensor; allowed names: bmi088_gyro"), std::string::npos)
      << error;
}


// --- MuJoCo's stage contracts (issue 24) ----------------------------------------------------
// The whole FULLPHYSICS state (plugin_state included), for bitwise comparisons.
std::vector<double> FullState(const mjModel* m, const mjData* d) {
  std::vector<double> x(mj_stateSize(m, mjSTATE_FULLPHYSICS));
  mj_getState(m, d, x.data(), mjSTATE_FULLPHYSICS);
  return x;
}

// Alternating commands in external mode: mj_step1, then ctrl, then mj_step2 leaves exactly what
// mj_step with that ctrl leaves, at latency 0 and at the default one step.
void CheckStep1CtrlStep2(const std::string& latency) {
  auto a = MakeSim({}, {{"mode", "external"}, {"command_latency", latency}});
  auto b = MakeSim({}, {{"mode", "external"}, {"command_latency", latency}});
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  StartHovering(*a, 1.0);
  StartHovering(*b, 1.0);
  for (int n = 0; n < 50; ++n) {
    const double u = n % 2 == 0 ? 0.62 : 0.48;
    for (int i = 0; i < 6; ++i) a->d->ctrl[a->v().rotor_ids[i].actuator] = u;
    mj_step(a->m.get(), a->d.get());
    mj_step1(b->m.get(), b->d.get());
    for (int i = 0; i < 6; ++i) b->d->ctrl[b->v().rotor_ids[i].actuator] = u;
    mj_step2(b->m.get(), b->d.get());
  }
  EXPECT_TRUE(SameBits(FullState(a->m.get(), a->d.get()), FullState(b->m.get(), b->d.get()))) << "latency " << latency;
  // Not vacuous: the alternating commands moved the rotors apart from the hover speed.
  EXPECT_GT(std::fabs(a->d->act[a->v().rotor_ids[0].act_adr] - b->d->act[b->v().rotor_ids[0].act_adr]) +
                std::fabs(a->d->act[a->v().rotor_ids[0].act_adr] - 1300.0), 1.0);
  ExpectNoWarnings(a->d.get());
}
TEST(PluginStages, Step1CtrlStep2EqualsStepAtLatencyZero) { CheckStep1CtrlStep2("0"); }
TEST(PluginStages, Step1CtrlStep2EqualsStepAtDefaultLatency) { CheckStep1CtrlStep2("0.001"); }

// mjd_transitionFD perturbs ctrl and re-runs the actuator stage: with latency 0 its rows of act
// by ctrl are the rotors' d(w_next)/d(u), equal to a finite difference of whole mj_steps (the
// same eps: both difference the same function). eps 0.01 is 20 DShot steps (1/1999 each): a
// smaller one would difference the quantisation's stairs.
TEST(PluginStages, TransitionDerivativesSeeTheCommand) {
  auto s = MakeSim({}, {{"mode", "external"}, {"command_latency", "0"}});
  ASSERT_NE(s, nullptr);
  StartHovering(*s, 1.0);
  for (int n = 0; n < 20; ++n) mj_step(s->m.get(), s->d.get());
  const mjModel* m = s->m.get();
  const int nx = 2 * m->nv + m->na, nu = m->nu;
  const double eps = 0.01;
  std::vector<double> A(nx * nx), B(nx * nu);
  mjd_transitionFD(m, s->d.get(), eps, 1, A.data(), B.data(), nullptr, nullptr);
  DataPtr work = MakeData(m);
  const std::vector<double> x0 = FullState(m, s->d.get());
  for (int i = 0; i < 6; ++i) {
    const int a = s->v().rotor_ids[i].actuator, row = 2 * m->nv + s->v().rotor_ids[i].act_adr;
    double w[2];
    for (int k = 0; k < 2; ++k) {
      mj_setState(m, work.get(), x0.data(), mjSTATE_FULLPHYSICS);
      mju_copy(work->ctrl, s->d->ctrl, nu);
      work->ctrl[a] += k == 0 ? eps : -eps;
      mj_step(m, work.get());
      w[k] = work->act[s->v().rotor_ids[i].act_adr];
    }
    const double fd = (w[0] - w[1]) / (2 * eps), b = B[row * nu + a];  // B is row-major nx x nu
    std::cout << "[ measured ] rotor " << i + 1 << ": d w_next / d u = " << b << " rad/s (FD of mj_step " << fd << ")\n";
    EXPECT_GT(std::fabs(b), 1.0);
    EXPECT_NEAR(b, fd, 0.05 * std::fabs(fd));
  }
}

// NaN in ctrl: MuJoCo zeroes every control for its own actuators and steps on (mjWARN_BADCTRL);
// the rotors do the same, with no reset and a finite plugin_state.
TEST(PluginStages, BadCtrlIsTakenAsZeroWithoutReset) {
  auto a = MakeSim();
  auto b = MakeSim();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  StartHovering(*a, 1.0);
  StartHovering(*b, 1.0);
  // MuJoCo's warning is the expected outcome here: collect it instead of failing the test.
  void (*const saved)(const char*) = mju_user_warning;
  mju_user_warning = [](const char* msg) { dualhex::test::MujocoWarnings().emplace_back(msg); };
  for (int n = 0; n < 10; ++n) {
    for (int i = 0; i < 6; ++i) a->d->ctrl[a->v().rotor_ids[i].actuator] = 0.5;
    a->d->ctrl[a->v().rotor_ids[2].actuator] = n % 2 ? std::nan("") : std::numeric_limits<double>::infinity();
    for (int i = 0; i < 6; ++i) b->d->ctrl[b->v().rotor_ids[i].actuator] = 0.0;
    mj_step(a->m.get(), a->d.get());
    mj_step(b->m.get(), b->d.get());
  }
  mju_user_warning = saved;
  dualhex::test::MujocoWarnings().clear();
  EXPECT_NEAR(a->d->time, 10 * a->m->opt.timestep, 1e-12);  // not reset to 0
  for (int k = 0; k < a->m->npluginstate; ++k) ASSERT_TRUE(std::isfinite(a->d->plugin_state[k])) << k;
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(a->d->act[a->v().rotor_ids[i].act_adr], b->d->act[b->v().rotor_ids[i].act_adr]) << "rotor " << i + 1;
  EXPECT_GT(a->d->warning[mjWARN_BADCTRL].number, 0);
}

// A pure forward: before each of 200 steps, move the fuselage, mj_forward, put the state back;
// the flight is bit for bit the plain one (internal mode, ideal and datasheet sensing).
void CheckForwardIsPure(const ConfigOverrides& config) {
  auto plain = MakeSim({}, config);
  auto probed = MakeSim({}, config);
  ASSERT_NE(plain, nullptr);
  ASSERT_NE(probed, nullptr);
  for (Sim* s : {plain.get(), probed.get()}) {
    s->ref = control::ReferenceSample{};
    s->ref->p_W = Vec3(0.1, -0.05, 1.05);
    StartHovering(*s, 1.0);
  }
  const mjModel* m = probed->m.get();
  for (int n = 0; n < 200; ++n) {
    mj_step(plain->m.get(), plain->d.get());
    const std::vector<double> x = FullState(m, probed->d.get());
    probed->d->qpos[probed->v().root_qpos] += 0.3;
    probed->d->qvel[probed->v().root_dof + 3] += 1.0;
    mj_forward(m, probed->d.get());
    mj_setState(m, probed->d.get(), x.data(), mjSTATE_FULLPHYSICS);
    mj_step(m, probed->d.get());
  }
  EXPECT_TRUE(SameBits(FullState(plain->m.get(), plain->d.get()), FullState(m, probed->d.get())));
  // Not vacuous: the controller flew (it moved toward the reference).
  EXPECT_GT(plain->d->qpos[plain->v().root_qpos], 1e-4);
}
TEST(PluginStages, ForwardIsAPureFunctionOfTheStateIdeal) { CheckForwardIsPure({{"mode", "internal"}}); }
TEST(PluginStages, ForwardIsAPureFunctionOfTheStateSensors) {
  CheckForwardIsPure({{"mode", "internal"}, {"sensing", "datasheet"}});
}

// The controller ticks once per step, on the step's start state, under every integrator: after
// step n (from t = 0) its frame loop's last tick is step n - 1's, never the next step's
// (RK4's last stage evaluates at t + h).
TEST(PluginStages, ControllerTicksOncePerStepUnderEveryIntegrator) {
  for (const int integrator : {mjINT_EULER, mjINT_RK4, mjINT_IMPLICIT, mjINT_IMPLICITFAST}) {
    auto s = MakeSim([integrator](mjModel* m) { m->opt.integrator = integrator; }, {{"mode", "internal"}});
    ASSERT_NE(s, nullptr);
    StartHovering(*s, 1.0);
    for (int n = 1; n <= 5; ++n) {
      mj_step(s->m.get(), s->d.get());
      const control::ControllerState c = s->p->committed_controller_state(s->m.get(), s->d.get());
      EXPECT_EQ(c.last_tick[2], n - 1) << "integrator " << integrator << ", step " << n;  // a step index
    }
  }
}

// Under RK4 the circle's hover holds as under Euler: the same controller, ticking on the same
// states, so a short hover differs by far less than a millimetre.
TEST(PluginStages, Rk4HoverStaysWithEulers) {
  auto e = MakeSim({}, {{"mode", "internal"}});
  auto r = MakeSim([](mjModel* m) { m->opt.integrator = mjINT_RK4; }, {{"mode", "internal"}});
  ASSERT_NE(e, nullptr);
  ASSERT_NE(r, nullptr);
  for (Sim* s : {e.get(), r.get()}) {
    s->ref = control::ReferenceSample{};
    s->ref->p_W = Vec3(0.2, 0.0, 1.0);
    StartHovering(*s, 1.0);
    for (int n = 0; n < 1500; ++n) mj_step(s->m.get(), s->d.get());
  }
  const double dx = e->d->qpos[e->v().root_qpos] - r->d->qpos[r->v().root_qpos];
  std::cout << "[ measured ] 1.5 s toward a 0.2 m step: Euler x " << e->d->qpos[e->v().root_qpos] << " m, RK4 x "
            << r->d->qpos[r->v().root_qpos] << " m\n";
  EXPECT_NEAR(e->d->qpos[e->v().root_qpos], 0.2, 0.02);
  EXPECT_LT(std::fabs(dx), 2e-3);
}

// A keyframe-like start: act at hover speed and a reset plugin_state (nothing else set): the
// first step primes each ESC from its speed, so the rotors hold their speed.
TEST(PluginStages, ResetStatePrimesTheEscsFromAct) {
  auto s = MakeSim();
  ASSERT_NE(s, nullptr);
  mj_resetData(s->m.get(), s->d.get());
  SetFuselagePose(*s, Vec3(0, 0, 1.0), Eigen::Quaterniond::Identity());
  const double w = OnCommandGrid(*s, std::sqrt(TotalMass(*s) * 9.8 / 6.0 / s->v().rotors[0].C_L));
  for (int i = 0; i < 6; ++i) s->d->act[s->v().rotor_ids[i].act_adr] = w;
  SetHoldingCommands(*s, {w, w, w, w, w, w});
  for (int n = 0; n < 20; ++n) mj_step(s->m.get(), s->d.get());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s->d->act[s->v().rotor_ids[i].act_adr], w, 0.5) << "rotor " << i + 1;
  EXPECT_EQ(s->p->propulsion_state(s->m.get(), s->d.get()).primed, 1.0);
}

// Two vehicles attached under prefixes (MJCF <attach>, as MjSpec.attach): each instance binds
// its own elements, and VehiclePlugin::of finds it by id or by its prefixed name.
TEST(PluginMultiVehicle, EachInstanceFindsItsOwnVehicle) {
  const std::string world =
      "<mujoco><option timestep=\"0.001\"/><asset><model name=\"hex\" file=\"dualhex.xml\"/></asset><worldbody>"
      "<frame pos=\"0 0 0\"><attach model=\"hex\" prefix=\"a/\"/></frame>"
      "<frame pos=\"2 0 0\"><attach model=\"hex\" prefix=\"b/\"/></frame></worldbody></mujoco>";
  ModelPtr m = LoadModelFromString(world, "world.xml", {{"dualhex.xml", ReadSourceFile("models/dualhex.xml")}});
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->nplugin, 2);
  DataPtr d = MakeData(m.get());
  plugin::VehiclePlugin* b = plugin::VehiclePlugin::of(m.get(), d.get(), "b/dualhex");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->instance(), 1);
  EXPECT_EQ(plugin::VehiclePlugin::of(m.get(), d.get(), 1), b);
  EXPECT_EQ(plugin::VehiclePlugin::of(m.get(), d.get()), plugin::VehiclePlugin::of(m.get(), d.get(), 0));
  EXPECT_NE(plugin::VehiclePlugin::of(m.get(), d.get(), 0), b);
  EXPECT_EQ(plugin::VehiclePlugin::of(m.get(), d.get(), "dualhex"), nullptr);
  EXPECT_EQ(plugin::VehiclePlugin::of(m.get(), d.get(), 2), nullptr);
  EXPECT_EQ(plugin::VehiclePlugin::of(m.get(), d.get(), -1), nullptr);
  EXPECT_EQ(b->vehicle().fuselage_body, mj_name2id(m.get(), mjOBJ_BODY, "b/fuselage"));
  EXPECT_EQ(b->vehicle().mocap_reference, m->body_mocapid[mj_name2id(m.get(), mjOBJ_BODY, "b/reference")]);
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(b->vehicle().rotor_ids[i].actuator,
              mj_name2id(m.get(), mjOBJ_ACTUATOR, ("b/rotor" + std::to_string(i + 1)).c_str()));
}

}  // namespace
