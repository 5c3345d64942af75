// Known-answer tests of models/dualhex.xml and models/scene.xml (MuJoCo 2.2.2, no plugin).
// Every tolerance states its reason. See models/README.md for the figures printed here.
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "dualhex/plugin/engine_plugin.h"
#include "dualhex/plugin/imperfections.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "propulsion_config_check.h"
#include "test_util.h"

namespace {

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

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kD = 0.12;               // rotor arm length, m (DESIGN.md)
const double kPropDiameter = dualhex::physics::propulsion_data().prop.diameter_m;  // APC 4.2x4, 0.10668 m
constexpr double kFmax = 2.6;             // N per rotor at w_max
constexpr double kLimitDeg = 20.0;        // hinge range +/- 20 deg
// Centre-of-mass height of the vehicle standing on the floor (feet centres 0.30 m below
// the CoM, foot radius 0.01 m), before contact penetration. models/README.md.
constexpr double kStandingHeight = 0.31;

std::string ScenePath() { return SourcePath("models/scene.xml"); }

// The models declare the engine plugin dualhex.vehicle; libdualhex_plugin registers it when
// loaded, and calling it here makes sure this test links (and so loads) the library.
const bool kPluginsRegistered = (dualhex::plugin::register_engine_plugins(), true);

// Removes the text from `begin` up to and including `end` (both must be there).
void Cut(std::string& xml, const std::string& begin, const std::string& end) {
  const size_t a = xml.find(begin);
  const size_t b = a == std::string::npos ? a : xml.find(end, a);
  ASSERT_NE(b, std::string::npos) << begin << " ... " << end;
  xml.erase(a, b + end.size() - a);
}

Mat3 Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

// MuJoCo stores 3x3 matrices row-major.
Mat3 ToMat3(const mjtNum* m9) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m9[3 * i + j];
  return r;
}
Vec3 ToVec3(const mjtNum* v) { return Vec3(v[0], v[1], v[2]); }

int Id(const mjModel* m, mjtObj type, const char* name) {
  int id = mj_name2id(m, type, name);
  EXPECT_GE(id, 0) << "missing " << mju_type2Str(type) << " '" << name << "'";
  return id;
}

// ---------------------------------------------------------------------------------------
// 1. Composite mass and inertia at zero tilt: the paper's m = 0.8 kg and
//    J = diag(0.0120, 0.0115, 0.0024) kg m^2.
TEST(DualhexModel, CompositeMassAndInertiaMatchPaper) {
  ModelPtr m = LoadModel(ScenePath());
  ASSERT_NE(m, nullptr);
  DataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());

  double mass = 0;
  Vec3 com = Vec3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    com += m->body_mass[b] * ToVec3(d->xipos + 3 * b);
  }
  com /= mass;
  Mat3 J = Mat3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    const Mat3 R = ToMat3(d->ximat + 9 * b);  // principal axes in world
    const Vec3 I = ToVec3(m->body_inertia + 3 * b);
    const Vec3 r = ToVec3(d->xipos + 3 * b) - com;
    J += R * I.asDiagonal() * R.transpose() +
         m->body_mass[b] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  std::cout << "composite mass " << mass << " kg, CoM offset from fuselage origin "
            << (com - ToVec3(d->xpos + 3 * Id(m.get(), mjOBJ_BODY, "fuselage"))).transpose()
            << " m\ncomposite inertia about CoM (kg m^2):\n" << J << "\n";
  ::testing::Test::RecordProperty("composite_Ixx", std::to_string(J(0, 0)));
  ::testing::Test::RecordProperty("composite_Iyy", std::to_string(J(1, 1)));
  ::testing::Test::RecordProperty("composite_Izz", std::to_string(J(2, 2)));

  // Mass: only the explicit <inertial> elements count (inertiafromgeom="false"); the
  // mocap ghost has none. 1e-12: exact sums of decimal inputs.
  EXPECT_NEAR(mass, 0.8, 1e-12);
  EXPECT_NEAR(m->body_subtreemass[Id(m.get(), mjOBJ_BODY, "fuselage")], 0.8, 1e-12);
  // The fuselage origin is the composite CoM (frames symmetric, CoMs on the pivots).
  const Vec3 fus = ToVec3(d->xpos + 3 * Id(m.get(), mjOBJ_BODY, "fuselage"));
  EXPECT_LT((com - fus).norm(), 1e-12);
  // J within 1% (the brief's tolerance; the chosen set matches to rounding).
  EXPECT_NEAR(J(0, 0), 0.0120, 0.01 * 0.0120);
  EXPECT_NEAR(J(1, 1), 0.0115, 0.01 * 0.0115);
  EXPECT_NEAR(J(2, 2), 0.0024, 0.01 * 0.0024);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(J(i, j)), 0.01 * 0.0024) << i << "," << j;
      }
  ExpectNoWarnings(d.get());
}

// ---------------------------------------------------------------------------------------
// 2. Joint order: a frame's rotation relative to the fuselage is Rx(phi) Ry(theta),
//    the paper's eq. (1). 1e-12: pure kinematics, only rounding in quaternion products.
TEST(DualhexModel, UniversalJointComposesRollThenPitch) {
  ModelPtr m = LoadModel(ScenePath());
  ASSERT_NE(m, nullptr);
  DataPtr d = MakeData(m.get());
  const int fus = Id(m.get(), mjOBJ_BODY, "fuselage");
  const int root = Id(m.get(), mjOBJ_JOINT, "root");
  ASSERT_EQ(m->jnt_type[root], mjJNT_FREE);

  const std::vector<std::pair<double, double>> angles = {
      {0, 0}, {20, 0}, {-20, 0}, {0, 20}, {0, -20}, {20, 20}, {-20, 20},
      {20, -20}, {-20, -20}, {7.5, -13.0}, {-3.0, 11.0}, {15.0, 4.0}};
  // Fuselage attitudes: identity and an arbitrary rotation (relative rotation must hold).
  const std::vector<Eigen::Quaterniond> fuselage_q = {
      Eigen::Quaterniond::Identity(),
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()))};

  for (const char* frame : {"top", "bottom"}) {
    const std::string s(frame);
    const int body = Id(m.get(), mjOBJ_BODY, (s + "_frame").c_str());
    const int jr = Id(m.get(), mjOBJ_JOINT, (s + "_roll").c_str());
    const int jp = Id(m.get(), mjOBJ_JOINT, (s + "_pitch").c_str());
    ASSERT_EQ(m->jnt_bodyid[jr], body);
    ASSERT_EQ(m->jnt_bodyid[jp], body);
    // Written order roll then pitch: roll's dof comes first.
    EXPECT_EQ(m->jnt_dofadr[jp], m->jnt_dofadr[jr] + 1);
    for (const auto& q : fuselage_q) {
      for (const auto& [phi_deg, theta_deg] : angles) {
        mj_resetData(m.get(), d.get());
        mjtNum* qf = d->qpos + m->jnt_qposadr[root];
        qf[3] = q.w(); qf[4] = q.x(); qf[5] = q.y(); qf[6] = q.z();
        d->qpos[m->jnt_qposadr[jr]] = phi_deg * kDeg;
        d->qpos[m->jnt_qposadr[jp]] = theta_deg * kDeg;
        mj_kinematics(m.get(), d.get());
        const Mat3 rel = ToMat3(d->xmat + 9 * fus).transpose() * ToMat3(d->xmat + 9 * body);
        const Mat3 expect = Rx(phi_deg * kDeg) * Ry(theta_deg * kDeg);
        EXPECT_LT((rel - expect).cwiseAbs().maxCoeff(), 1e-12)
            << frame << " phi " << phi_deg << " theta " << theta_deg;
        // Tilting a frame does not move the vehicle's CoM (frame CoM on its pivot).
        mj_comPos(m.get(), d.get());
        EXPECT_LT((ToVec3(d->subtree_com + 3 * fus) - ToVec3(d->xpos + 3 * fus)).norm(), 1e-12);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// 3. Rotor geometry (DESIGN.md r_i; the paper's r6 typo corrected).
TEST(DualhexModel, RotorSitesMatchDesign) {
  ModelPtr m = LoadModel(ScenePath());
  ASSERT_NE(m, nullptr);
  DataPtr d = MakeData(m.get());
  const double s3 = std::sqrt(3.0) / 2;
  const Vec3 r[6] = {kD * Vec3(0.5, s3, 0),  kD * Vec3(-1, 0, 0),   kD * Vec3(0.5, -s3, 0),
                     kD * Vec3(1, 0, 0),     kD * Vec3(-0.5, s3, 0), kD * Vec3(-0.5, -s3, 0)};
  const int top = Id(m.get(), mjOBJ_BODY, "top_frame");
  const int bottom = Id(m.get(), mjOBJ_BODY, "bottom_frame");
  // Kinematics at a tilted pose, to check the sites ride with their frames.
  const char* joints[4] = {"top_roll", "top_pitch", "bottom_roll", "bottom_pitch"};
  const double tilt[4] = {12 * kDeg, -7 * kDeg, -15 * kDeg, 18 * kDeg};
  for (int j = 0; j < 4; ++j)
    d->qpos[m->jnt_qposadr[Id(m.get(), mjOBJ_JOINT, joints[j])]] = tilt[j];
  mj_kinematics(m.get(), d.get());

  std::vector<Vec3> world_axis_xy;
  for (int i = 0; i < 6; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    const int s = Id(m.get(), mjOBJ_SITE, name.c_str());
    ASSERT_GE(s, 0);
    const int body = i < 3 ? top : bottom;
    EXPECT_EQ(m->site_bodyid[s], body) << name;
    // Model value, 1e-12 m: the MJCF carries 16 significant digits.
    EXPECT_LT((ToVec3(m->site_pos + 3 * s) - r[i]).norm(), 1e-12) << name;
    // Site axes = frame axes (no site rotation): quat exactly identity.
    EXPECT_EQ(m->site_quat[4 * s], 1.0) << name;
    // Position in the frame from world kinematics, 1e-12 m (rounding only).
    const Mat3 Rb = ToMat3(d->xmat + 9 * body);
    const Vec3 local = Rb.transpose() * (ToVec3(d->site_xpos + 3 * s) - ToVec3(d->xpos + 3 * body));
    EXPECT_LT((local - r[i]).norm(), 1e-12) << name;
    EXPECT_LT((ToMat3(d->site_xmat + 9 * s) - Rb).cwiseAbs().maxCoeff(), 1e-12) << name;
    world_axis_xy.push_back(ToVec3(m->site_pos + 3 * s));
  }
  // Interleaving: each top azimuth is 60 deg from its nearest bottom neighbours.
  // 1e-9 rad: atan2 of 16-digit inputs.
  auto azimuth = [](const Vec3& v) { return std::atan2(v.y(), v.x()); };
  auto angdist = [](double a, double b) {
    double x = std::fmod(std::abs(a - b), 2 * kPi);
    return std::min(x, 2 * kPi - x);
  };
  for (int i = 0; i < 3; ++i) {
    std::vector<double> dist;
    for (int j = 3; j < 6; ++j) dist.push_back(angdist(azimuth(r[i]), azimuth(world_axis_xy[j])));
    std::sort(dist.begin(), dist.end());
    EXPECT_NEAR(dist[0], kPi / 3, 1e-9) << "rotor" << i + 1;
    EXPECT_NEAR(dist[1], kPi / 3, 1e-9) << "rotor" << i + 1;
  }
  // Top view, zero tilt: no two prop discs overlap (axes farther apart than a diameter).
  double min_dist = 1e9;
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      min_dist = std::min(min_dist, (world_axis_xy[i] - world_axis_xy[j]).head<2>().norm());
  std::cout << "min horizontal distance between rotor axes " << min_dist << " m\n";
  EXPECT_GT(min_dist, kPropDiameter);
  // Prop geoms prop1..6 exist, on their rotor's body, radius D/2 = 0.05334 m (the data set's prop).
  for (int i = 0; i < 6; ++i) {
    const std::string name = "prop" + std::to_string(i + 1);
    const int g = Id(m.get(), mjOBJ_GEOM, name.c_str());
    ASSERT_GE(g, 0);
    EXPECT_EQ(m->geom_bodyid[g], i < 3 ? top : bottom) << name;
    EXPECT_NEAR(2 * m->geom_size[3 * g], kPropDiameter, 1e-12) << name;
  }
}

// ---------------------------------------------------------------------------------------
// 4. Actuators: the layout the rotor plugin relies on.
TEST(DualhexModel, RotorActuators) {
  ModelPtr m = LoadModel(ScenePath());
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->nu, 6);
  ASSERT_EQ(m->na, 6);  // one activation (rotor speed) per rotor
  for (int i = 0; i < 6; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    EXPECT_EQ(mj_name2id(m.get(), mjOBJ_ACTUATOR, name.c_str()), i) << name;
    EXPECT_EQ(m->actuator_trntype[i], mjTRN_SITE) << name;
    EXPECT_EQ(m->actuator_trnid[2 * i], mj_name2id(m.get(), mjOBJ_SITE, name.c_str())) << name;
    EXPECT_EQ(m->actuator_plugin[i], 0) << name << ": an actuator of the plugin instance";
    EXPECT_EQ(m->actuator_dyntype[i], mjDYN_NONE) << name;
    EXPECT_EQ(m->actuator_actnum[i], 1) << name << ": the rotor speed";
    const mjtNum* gear = m->actuator_gear + 6 * i;
    EXPECT_EQ(gear[0], 0.0);
    EXPECT_EQ(gear[1], 0.0);
    EXPECT_EQ(gear[2], 1.0) << name;  // thrust along the site (frame) z
    EXPECT_EQ(gear[3], 0.0);
    EXPECT_EQ(gear[4], 0.0);
    if (i < 3) {
      EXPECT_LT(gear[5], 0.0) << name << ": top rotors CCW, torque -kappa f";
    } else {
      EXPECT_GT(gear[5], 0.0) << name << ": bottom rotors CW, torque +kappa f";
    }
    // kappa of the data set (16 digits in the MJCF: 1e-15 relative).
    EXPECT_NEAR(std::abs(gear[5]), dualhex::physics::propulsion_data().kappa_m(), 1e-15) << name;
    EXPECT_TRUE(m->actuator_ctrllimited[i]);
    EXPECT_EQ(m->actuator_ctrlrange[2 * i], 0.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * i + 1], 1.0);
  }
  // The propulsion constants are the plugin instance's config (plugin/README.md), each the
  // data set's (physics/propulsion_data.h): the MJCF cannot drift from its source.
  ASSERT_EQ(m->nplugin, 1);
  dualhex::test::ExpectPropulsionConfigIsTheDataSet(m.get(), 0);
  EXPECT_STREQ(mj_getPluginConfig(m.get(), 0, "mode"), "internal");
  auto config = [&](const char* key) { return std::strtod(mj_getPluginConfig(m.get(), 0, key), nullptr); };
  // f_max = C_L w_max^2 = 2.6 N; 1e-12 relative: 16-digit C_L and w_max in the MJCF.
  EXPECT_NEAR(config("thrust_coefficient") * config("omega_max") * config("omega_max"), kFmax, 1e-12);
  for (const char* s : {"fuselage_gyro", "fuselage_accel", "top_gyro", "top_accel",
                        "bottom_gyro", "bottom_accel", "fuselage_pos", "fuselage_quat"}) {
    const int id = mj_name2id(m.get(), mjOBJ_SENSOR, s);
    EXPECT_GE(id, 0) << s;
    if (id >= 0) {
      EXPECT_EQ(m->sensor_noise[id], 0.0) << s;
    }
  }
}

// ---------------------------------------------------------------------------------------
// 5. Hinge limits. The vehicle with its fuselage welded to the world (dualhex.xml with
//    the freejoint removed, loaded from a string), the scene's time step and integrator,
//    and a torque on one hinge dof through qfrc_applied: a fixed base is the worst case
//    (a free fuselage would recoil and take part of the swing energy) and the frame's CoM
//    is on the pivot, so gravity adds no torque.
struct HingeResult {
  double pressed_deg;  // steady angle, torque held against the stop
  double swing_deg;    // peak angle after a full swing from the opposite stop
};

HingeResult MeasureHinge(const mjModel* m, mjData* d, int joint, double torque) {
  const int qa = m->jnt_qposadr[joint], va = m->jnt_dofadr[joint];
  const double sign = torque > 0 ? 1 : -1;
  HingeResult r{};
  // (a) pressed: from rest at zero, torque held 1.5 s (settled long before).
  mj_resetData(m, d);
  d->qfrc_applied[va] = torque;
  for (int k = 0; k < 1500; ++k) mj_step(m, d);
  r.pressed_deg = sign * d->qpos[qa] / kDeg;
  EXPECT_LT(std::abs(d->qvel[va]), 1e-6) << "not steady after 1.5 s";
  ExpectNoWarnings(d);
  // (b) full swing: at rest on the opposite stop, then the torque; peak over 0.5 s.
  mj_resetData(m, d);
  d->qpos[qa] = -sign * kLimitDeg * kDeg;
  d->qfrc_applied[va] = torque;
  double peak = 0;
  for (int k = 0; k < 500; ++k) {
    mj_step(m, d);
    peak = std::max(peak, sign * d->qpos[qa] / kDeg);
  }
  r.swing_deg = peak;
  ExpectNoWarnings(d);
  return r;
}

TEST(DualhexModel, HingeLimitsHoldAtMaximumRotorTorque) {
  ModelPtr scene = LoadModel(ScenePath());
  ASSERT_NE(scene, nullptr);
  std::string xml = ReadSourceFile("models/dualhex.xml");
  const std::string freejoint = "<freejoint name=\"root\"/>";
  const size_t at = xml.find(freejoint);
  ASSERT_NE(at, std::string::npos);
  xml.erase(at, freejoint.size());
  // A mechanism test: no rotors, so neither the plugin (which needs the freejoint) nor its
  // actuators and sensors.
  Cut(xml, "<extension>", "</extension>");
  Cut(xml, "<actuator>", "</actuator>");
  while (xml.find("instance=\"dualhex\"") != std::string::npos) Cut(xml, "<plugin name=", "instance=\"dualhex\"/>");
  ModelPtr m = LoadModelFromString(xml, "dualhex_fixed.xml");
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->nv, 4);  // four hinges, fuselage welded
  ASSERT_EQ(m->nplugin, 0);
  m->opt.timestep = scene->opt.timestep;
  m->opt.integrator = scene->opt.integrator;
  m->opt.gravity[2] = scene->opt.gravity[2];
  ASSERT_EQ(m->opt.timestep, 0.001);
  DataPtr d = MakeData(m.get());

  // Largest torque the rotors make about a hinge: pitch d f_max (rotor 2 or 4 alone at
  // 2.6 N), roll (sqrt3/2) d f_max.
  const double pitch_torque = kD * kFmax;                    // 0.312 N m
  const double roll_torque = std::sqrt(3.0) / 2 * kD * kFmax;  // 0.270 N m
  double worst_pressed = 0, worst_swing = 0;
  for (const char* name : {"top_roll", "top_pitch", "bottom_roll", "bottom_pitch"}) {
    const int j = Id(m.get(), mjOBJ_JOINT, name);
    ASSERT_GE(j, 0);
    EXPECT_TRUE(m->jnt_limited[j]) << name;
    EXPECT_NEAR(m->jnt_range[2 * j + 1], kLimitDeg * kDeg, 1e-15) << name;
    const bool pitch = std::string(name).find("pitch") != std::string::npos;
    for (double sign : {1.0, -1.0}) {
      const double tau = sign * (pitch ? pitch_torque : roll_torque);
      const HingeResult r = MeasureHinge(m.get(), d.get(), j, tau);
      std::cout << name << " torque " << tau << " N m: pressed " << r.pressed_deg
                << " deg, full-swing peak " << r.swing_deg << " deg\n";
      // Brief: pressed <= 20.05 deg; full swing overshoot <= 1.2 deg (soft limits at a
      // 1 ms step cannot do much better, DESIGN.md).
      EXPECT_LE(r.pressed_deg, 20.05) << name << " " << tau;
      EXPECT_GE(r.pressed_deg, 19.9) << name << " " << tau << ": should rest on the stop";
      EXPECT_LE(r.swing_deg, kLimitDeg + 1.2) << name << " " << tau;
      worst_pressed = std::max(worst_pressed, r.pressed_deg);
      worst_swing = std::max(worst_swing, r.swing_deg);
    }
  }
  ::testing::Test::RecordProperty("hinge_pressed_deg", std::to_string(worst_pressed));
  ::testing::Test::RecordProperty("hinge_swing_peak_deg", std::to_string(worst_swing));
}

// ---------------------------------------------------------------------------------------
// 6. Standing on the floor with the rotors off (external mode, ctrl = 0).
TEST(DualhexModel, StandsOnItsFeet) {
  std::string vehicle = ReadSourceFile("models/dualhex.xml");
  const std::string internal = "<config key=\"mode\" value=\"internal\"/>";
  ASSERT_NE(vehicle.find(internal), std::string::npos);
  vehicle.replace(vehicle.find(internal), internal.size(), "<config key=\"mode\" value=\"external\"/>");
  ModelPtr m = LoadModelFromString(ReadSourceFile("models/scene.xml"), "scene.xml", {{"dualhex.xml", vehicle}});
  ASSERT_NE(m, nullptr);
  DataPtr d = MakeData(m.get());
  const int fus = Id(m.get(), mjOBJ_BODY, "fuselage");
  const int floor = Id(m.get(), mjOBJ_GEOM, "floor");
  const int feet[3] = {Id(m.get(), mjOBJ_GEOM, "foot1"), Id(m.get(), mjOBJ_GEOM, "foot2"),
                       Id(m.get(), mjOBJ_GEOM, "foot3")};
  // Placed at the standing height: qpos0 has the fuselage origin (= CoM) at 0.31 m.
  ASSERT_NEAR(d->qpos[2], kStandingHeight, 1e-12);
  mj_forward(m.get(), d.get());
  double zmin = 1e9, zmax = -1e9, max_tilt = 0, max_speed = 0;
  double z_at_2s = 0;
  for (int k = 0; k < 4000; ++k) {
    mj_step(m.get(), d.get());
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
      const int other = g1 == floor ? g2 : (g2 == floor ? g1 : -1);
      EXPECT_TRUE(other == feet[0] || other == feet[1] || other == feet[2])
          << "unexpected contact " << mj_id2name(m.get(), mjOBJ_GEOM, g1) << " / "
          << mj_id2name(m.get(), mjOBJ_GEOM, g2);
    }
    if (d->time >= 2.0 - 1e-9) {  // settled
      if (k == 1999) z_at_2s = d->subtree_com[3 * fus + 2];
      const double z = d->subtree_com[3 * fus + 2];
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
      const double cz = d->xmat[9 * fus + 8];  // world z of body z axis
      max_tilt = std::max(max_tilt, std::acos(std::min(1.0, cz)) / kDeg);
      max_speed = std::max(max_speed, Vec3(d->qvel[0], d->qvel[1], d->qvel[2]).norm());
    }
  }
  EXPECT_EQ(d->ncon, 3);
  std::cout << "standing: CoM height at 2 s " << z_at_2s << " m, range after 2 s [" << zmin
            << ", " << zmax << "] m, tilt " << max_tilt << " deg, max speed " << max_speed
            << " m/s\n";
  ::testing::Test::RecordProperty("standing_height_m", std::to_string(z_at_2s));
  // 2 mm: contact penetration of the soft (solref 0.02 1) feet, documented in README.
  EXPECT_NEAR(zmin, kStandingHeight, 2e-3);
  EXPECT_NEAR(zmax, kStandingHeight, 2e-3);
  EXPECT_LT(zmax - zmin, 1e-4) << "still moving / bouncing after 2 s";
  EXPECT_LT(max_speed, 1e-3) << "not settled after 2 s";
  EXPECT_LT(max_tilt, 0.5);
  ExpectNoWarnings(d.get());
}

}  // namespace

// --- Imperfections that exist (issue 25 item 4) ----------------------------------------------
// MuJoCo's compiler decides whether principal moments are a body's: a one-body model with them.
bool CompilerAcceptsInertia(const Eigen::Vector3d& I) {
  char xml[512];
  std::snprintf(xml, sizeof xml,
                "<mujoco><worldbody><body><freejoint/><inertial pos=\"0 0 0\" mass=\"0.1\" diaginertia=\"%.17g %.17g "
                "%.17g\"/></body></worldbody></mujoco>",
                I.x(), I.y(), I.z());
  char err[1000] = "";
  mjSpec* spec = mj_parseXMLString(xml, nullptr, err, sizeof err);
  if (!spec) return false;
  mjModel* m = mj_compile(spec, nullptr);
  const bool ok = m != nullptr;
  if (m) mj_deleteModel(m);
  mj_deleteSpec(spec);
  return ok;
}

TEST(Imperfections, EveryPerturbedBodyIsOneThatExists) {
  namespace plugin = dualhex::plugin;
  ModelPtr m = LoadModel(dualhex::test::SourcePath("models/scene.xml"));
  ASSERT_NE(m, nullptr);
  DataPtr d = MakeData(m.get());
  const plugin::VehicleModel v = plugin::VehiclePlugin::of(m.get(), d.get())->vehicle();
  const Eigen::Vector3d frame0(m->body_inertia[3 * v.top.body], m->body_inertia[3 * v.top.body + 1],
                               m->body_inertia[3 * v.top.body + 2]);
  // Known answers: unit scales change nothing, a uniform scale k scales every moment by k.
  EXPECT_LT((plugin::spread_scaled_inertia(frame0, Eigen::Vector3d::Ones()) - frame0).norm(), 1e-18);
  EXPECT_LT((plugin::spread_scaled_inertia(frame0, Eigen::Vector3d::Constant(1.3)) - 1.3 * frame0).norm(), 1e-18);
  // The documented imperfect vehicle: every body of it passes MuJoCo's own compiler rules.
  std::string error;
  ASSERT_TRUE(plugin::apply_model_imperfections(m.get(), v, plugin::imperfect_vehicle(), &error)) << error;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != v.fuselage_body) continue;
    const Eigen::Vector3d I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    EXPECT_TRUE(plugin::physical_inertia(I)) << mj_id2name(m.get(), mjOBJ_BODY, b) << ": " << I.transpose();
    EXPECT_TRUE(CompilerAcceptsInertia(I)) << mj_id2name(m.get(), mjOBJ_BODY, b) << ": " << I.transpose();
  }
  // Teeth: the old rule (each principal moment scaled on its own) gave the top frame
  // (5.4, 3.825, 9.68)e-4, which MuJoCo's compiler refuses (A + B < C), and so does the check.
  const Eigen::Vector3d old = frame0.cwiseProduct(plugin::imperfect_vehicle().frame_inertia_scale[0]);
  EXPECT_FALSE(CompilerAcceptsInertia(old)) << old.transpose();
  EXPECT_FALSE(plugin::physical_inertia(old)) << old.transpose();
  // Any positive spread scales give a body that exists: 2000 draws over [0.2, 5] per axis.
  std::srand(25);
  for (int n = 0; n < 2000; ++n) {
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) s[k] = 0.2 + 4.8 * std::rand() / static_cast<double>(RAND_MAX);
    const Eigen::Vector3d I = plugin::spread_scaled_inertia(frame0, s);
    ASSERT_TRUE(plugin::physical_inertia(I)) << "scales " << s.transpose() << ": " << I.transpose();
  }
}
