// Issues 8 and 13: the efficiency comparison's known answers.
//
// Pins: the rotor power model (propulsion_data.h's prop, motor and battery) against the
// equations by hand, its derived figure of merit and its endurance against the exact
// discharge integral; the general allocation's effectiveness
// matrix against hand-computed columns (pure function and as read from the shipped models);
// the pseudo-inverse reproducing a feasible wrench; the desaturation staying within the rotor
// limits and reporting what it cut; the level-hover lateral capacity against its closed form;
// and, simulated, the hover thrust sums (dual-frame m g, fixed-tilt m g / cos alpha, 0.5 %), the
// hover power ratio (the model's at equal thrusts m g / (6 cos alpha), 0.5 %) and the
// simulation's battery power against the power model's (1 %). Comparisons print both sides.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "dualhex/controller/general_allocation.h"
#include "dualhex/physics/power_model.h"
#include "dualhex/physics/propulsion_data.h"
#include "efficiency_run.h"
#include "rigid_simulation.h"
#include "propulsion_config_check.h"
#include "runner/scenario.h"

namespace dualhex {
namespace {

using control::Mat6;
using control::RotorGeometry;
using control::Vec3;
using control::Vec6;

constexpr double kPi = 3.14159265358979323846;
constexpr double kL = 0.14;       // m, arm radius of models/fixed_tilt_hex_*.xml
const double kKappa = physics::propulsion_data().kappa_m();  // m, D C_P / (2 pi C_T) = 0.01428
constexpr double kMg = 0.8 * 9.8; // N

std::string Src(const std::string& rel) { return std::string(DUALHEX_SOURCE_DIR) + "/" + rel; }

// The fixed-tilt hexarotor of scripts/make_rigid_hex_models.py: rotor i at azimuth 60 i deg,
// spin +1 for even i, cant beta_i = spin_i alpha about the arm: axis = cos(beta) z - sin(beta) e_t
// with e_t = (-sin psi, cos psi, 0).
std::array<RotorGeometry, 6> FixedTilt(double alpha) {
  std::array<RotorGeometry, 6> r;
  for (int i = 0; i < 6; ++i) {
    const double psi = i * kPi / 3.0, spin = i % 2 == 0 ? 1.0 : -1.0, beta = spin * alpha;
    r[i].p_B = Vec3(kL * std::cos(psi), kL * std::sin(psi), 0.0);
    r[i].axis_B = Vec3(std::sin(beta) * std::sin(psi), -std::sin(beta) * std::cos(psi), std::cos(beta));
    r[i].spin = spin;
    r[i].kappa_m = kKappa;
  }
  return r;
}

void ExpectNear(const Vec6& a, const Vec6& b, double tol, const std::string& what) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what << "\n got      " << a.transpose() << "\n expected " << b.transpose();
}

// Power of one rotor at the dual-frame hover thrust m g / 6, by hand from the data set
// (APC 4.2x4: C_T 0.1299, C_P 0.1092, D 0.10668 m; F40-III: Kv 2400 rpm/V, R 0.042 ohm, I_0 1 A
// at 10 V): w = sqrt(T / C_L), Q = kappa T, K_t i = Q + tau_loss, v = w / K_v + R i, and the
// electrical power v i equals Q w + i^2 R + tau_loss w exactly (1e-9: rounding only).
TEST(PowerModel, HoverPowerFromTheDataSetByHand) {
  const physics::PowerModel pm;
  const double T = kMg / 6.0;  // 1.306667 N
  const double D = 4.20 * 0.0254, rho = 1.225, CT = pm.prop.C_T, CP = pm.prop.C_P;
  EXPECT_NEAR(CT, 0.1299, 5e-5);
  EXPECT_NEAR(CP, 0.1092, 5e-5);
  const double C_L = CT * rho * std::pow(D, 4) / (4 * kPi * kPi), kappa = D * CP / (2 * kPi * CT);
  const double Kv = 2400.0 * 2 * kPi / 60, Kt = 1 / Kv, R = 0.042;
  const double w = std::sqrt(T / C_L), Q = kappa * T;
  const double w0 = Kv * (10.0 - R * 1.0), tau_loss = Kt * 1.0 * w / w0;
  const double i = (Q + tau_loss) / Kt, v = w / Kv + R * i;
  const physics::RotorOperatingPoint op = physics::rotor_operating_point(pm, T);
  EXPECT_NEAR(op.omega_rad_s, w, 1e-9);
  EXPECT_NEAR(op.current_A, i, 1e-12);
  EXPECT_NEAR(physics::rotor_shaft_power_W(pm, T), Q * w, 1e-9);
  EXPECT_NEAR(physics::rotor_electrical_power_W(pm, T), v * i, 1e-9);
  EXPECT_NEAR(physics::rotor_electrical_power_W(pm, T), Q * w + i * i * R + tau_loss * w, 1e-9);
  // The figures docs/efficiency.md quotes: 29.51 W shaft, 34.68 W electrical, 208.05 W total.
  EXPECT_NEAR(Q * w, 29.51, 0.005);
  EXPECT_NEAR(v * i, 34.68, 0.005);
  const double f[6] = {T, T, T, T, T, T};
  EXPECT_NEAR(physics::electrical_power_W(pm, f, 6), 6 * v * i, 1e-9);
  EXPECT_NEAR(physics::electrical_power_W(pm, f, 6), 208.05, 0.005);
  // Derived: FM = T^1.5 / sqrt(2 rho A) / (Q w) = sqrt(2 / pi) C_T^1.5 / C_P for any thrust
  // (0.342); eta_motor = Q w / (v i) (0.851 at hover).
  const double A = kPi * D * D / 4;
  EXPECT_NEAR(physics::figure_of_merit(pm, T), std::pow(T, 1.5) / std::sqrt(2 * rho * A) / (Q * w), 1e-12);
  EXPECT_NEAR(physics::figure_of_merit(pm, 0.3), std::sqrt(2 / kPi) * std::pow(CT, 1.5) / CP, 1e-12);
  EXPECT_NEAR(physics::figure_of_merit(pm, T), 0.342, 0.0005);
  EXPECT_NEAR(physics::motor_efficiency(pm, T), Q * w / (v * i), 1e-12);
  EXPECT_NEAR(physics::motor_efficiency(pm, T), 0.851, 0.0005);
  EXPECT_EQ(physics::rotor_shaft_power_W(pm, -1.0), 0.0);
  EXPECT_EQ(physics::rotor_electrical_power_W(pm, 0.0), 0.0);
  // Shaft power alone still scales as T^1.5 (kappa T sqrt(T / C_L)).
  EXPECT_NEAR(physics::rotor_shaft_power_W(pm, 1.2 * T) / physics::rotor_shaft_power_W(pm, T), std::pow(1.2, 1.5), 1e-12);
}

// Endurance: soc 1 to 0.2 of the 3S 1300 mAh pack, less the pack's R_b I^2 at the mean
// terminal voltage, over the power; the same as the usable charge over the current. Against
// the exact discharge at constant terminal power, t = C / P integral v_t(soc) dsoc with
// v_t = (v_oc + sqrt(v_oc^2 - 4 R_b P)) / 2: the constant-current approximation is within
// 0.01 % (v_t is nearly linear in v_oc; measured 0.0013 % at hover).
TEST(PowerModel, EnduranceFromTheBatteryModel) {
  const physics::PowerModel pm;
  const physics::BatteryConstants& b = pm.battery;
  EXPECT_EQ(b.cells, 3);
  EXPECT_NEAR(b.resistance_ohm, 3 * 0.00334, 1e-15);
  EXPECT_NEAR(pm.usable_fraction(), 0.8, 1e-15);
  EXPECT_NEAR(pm.open_circuit_energy_J(), physics::battery_energy_J(b, 1.0, 0.2), 1e-9);
  const double P = 208.05;
  const double v = pm.mean_terminal_V(P), I = P / v;
  EXPECT_NEAR(v, pm.mean_open_circuit_V() - b.resistance_ohm * I, 1e-9);  // v = v_oc - R_b I
  EXPECT_NEAR(pm.internal_loss_W(P), b.resistance_ohm * I * I, 1e-12);
  EXPECT_NEAR(pm.usable_energy_J(P), pm.open_circuit_energy_J() - b.resistance_ohm * I * I * physics::endurance_s(pm, P), 1e-6);
  EXPECT_NEAR(physics::endurance_s(pm, P), 1.3 * 3600 * 0.8 / I, 1e-9);
  double exact = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double soc = 1.0 - 0.8 * (k + 0.5) / n;
    exact += 1.3 * 3600 * 0.8 / n * physics::battery_terminal_V(b, soc, P) / P;
  }
  EXPECT_NEAR(physics::endurance_s(pm, P) / exact, 1.0, 1e-4) << "model " << physics::endurance_s(pm, P) << " s, exact " << exact << " s";
  EXPECT_NEAR(physics::endurance_s(pm, P), 205.4, 0.05);  // s: the hover figure docs/efficiency.md quotes
  EXPECT_EQ(physics::endurance_s(pm, 0.0), 0.0);
}

// Effectiveness columns by hand, alpha = 30 deg (s = sin, c = cos):
//  rotor 1: p = (L, 0, 0), spin +1, beta = +alpha: a = (0, -s, c);
//           p x a = (0, -L c, -L s); minus spin kappa a: torque (0, -L c + kappa s, -L s - kappa c).
//  rotor 2: p = L (1/2, sqrt3/2, 0), spin -1, beta = -alpha: a = (-s sqrt3/2, s/2, c);
//           p x a = L (sqrt3/2 c, -c/2, s/4 + 3 s/4) = L (sqrt3/2 c, -c/2, s); plus kappa a.
//  coplanar (alpha 0): a = e3, torque (L y_i, -L x_i, -spin kappa).
TEST(GeneralAllocation, EffectivenessColumnsByHand) {
  const double a = 30.0 * kPi / 180.0, s = std::sin(a), c = std::cos(a), r3 = std::sqrt(3.0);
  const Mat6 B = control::effectiveness_matrix(FixedTilt(a), 6);
  Vec6 col1, col2;
  col1 << 0, -s, c, 0, -kL * c + kKappa * s, -kL * s - kKappa * c;
  col2 << -s * r3 / 2, s / 2, c, kL * r3 / 2 * c + kKappa * (-s * r3 / 2), -kL * c / 2 + kKappa * s / 2, kL * s + kKappa * c;
  ExpectNear(B.col(0), col1, 1e-15, "rotor 1");
  ExpectNear(B.col(1), col2, 1e-15, "rotor 2");
  const Mat6 B0 = control::effectiveness_matrix(FixedTilt(0.0), 6);
  for (int i = 0; i < 6; ++i) {
    const double psi = i * kPi / 3.0, spin = i % 2 == 0 ? 1.0 : -1.0;
    Vec6 e;
    e << 0, 0, 1, kL * std::sin(psi), -kL * std::cos(psi), -spin * kKappa;
    ExpectNear(B0.col(i), e, 1e-15, "coplanar rotor " + std::to_string(i + 1));
  }
  EXPECT_EQ(control::effectiveness_rank(B), 6);
  EXPECT_EQ(control::effectiveness_rank(B0), 4);  // no lateral force: underactuated
  // Unused columns are zero.
  EXPECT_EQ(control::effectiveness_matrix(FixedTilt(a), 4).col(5).norm(), 0.0);
}

// The shipped MJCF encodes the same geometry (site positions and orientations, actuator gear):
// the rigid plugin reads columns equal to the hand formula (1e-12: 15-digit numbers in the files).
TEST(GeneralAllocation, ShippedModelsEncodeTheCant) {
  const struct { const char* scene; double alpha_deg; } cases[] = {
      {"models/fixed_tilt_scene_20.xml", 20.0}, {"models/fixed_tilt_scene_30.xml", 30.0}, {"models/coplanar_scene.xml", 0.0}};
  for (const auto& k : cases) {
    runner::Scenario sc;
    std::string error;
    ASSERT_TRUE(runner::load_scenario(Src("scenarios/efficiency/hover.xml"), &sc, &error)) << error;
    auto sim = efficiency::RigidSimulation::create(sc, Src(k.scene), &error);
    ASSERT_TRUE(sim) << error;
    const control::RigidVehicleParams& p = sim->plugin().params();
    EXPECT_NEAR(p.mass_kg, 0.8, 1e-12);
    EXPECT_NEAR(p.J_B(0, 0), 0.0120, 1e-12);
    EXPECT_NEAR(p.J_B(1, 1), 0.0115, 1e-12);
    EXPECT_NEAR(p.J_B(2, 2), 0.0024, 1e-12);
    const Mat6 got = control::effectiveness_matrix(p.rotors, p.rotor_count);
    const Mat6 want = control::effectiveness_matrix(FixedTilt(k.alpha_deg * kPi / 180.0), 6);
    for (int i = 0; i < 6; ++i) ExpectNear(got.col(i), want.col(i), 1e-12, std::string(k.scene) + " rotor " + std::to_string(i + 1));
    // The same rotors as the dual-frame vehicle: the data set's constants, key by key.
    SCOPED_TRACE(k.scene);
    dualhex::test::ExpectPropulsionConfigIsTheDataSet(sim->model(), 0);
  }
}

// A wrench made from thrusts inside the limits is reproduced by the allocation to 1e-9 (no
// desaturation touched): fixed-tilt (full rank, unique thrusts) and coplanar (rank 4; the
// wrench is in the range of B by construction).
TEST(GeneralAllocation, PseudoInverseReproducesFeasibleWrench) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> f(0.3, 2.3);
  for (double alpha_deg : {0.0, 20.0, 30.0}) {
    const control::GeneralAllocator a(FixedTilt(alpha_deg * kPi / 180.0), 6, control::GeneralAllocationSettings());
    for (int trial = 0; trial < 50; ++trial) {
      Vec6 t;
      for (int i = 0; i < 6; ++i) t(i) = f(rng);
      const Vec6 w = a.effectiveness() * t;
      const control::GeneralAllocationResult r = a.allocate(w);
      Vec6 achieved = Vec6::Zero();
      for (int i = 0; i < 6; ++i) achieved += a.effectiveness().col(i) * r.thrust_N[i];
      ExpectNear(achieved, w, 1e-9, "alpha " + std::to_string(alpha_deg));
      EXPECT_LE(r.unallocated.cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_FALSE(r.saturated);
      if (alpha_deg > 0) {  // unique: the thrusts themselves come back
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.thrust_N[i], t(i), 1e-9);
      }
    }
  }
}

// An infeasible request: every thrust stays in [f_min, f_max], the result says it saturated,
// and unallocated = requested - B f exactly. With the default weights (roll/pitch torque first)
// a feasible torque is kept while an impossible lateral force (5 N at 30 deg) is cut.
TEST(GeneralAllocation, DesaturationKeepsLimitsAndReportsTheCut) {
  const control::GeneralAllocator a(FixedTilt(30.0 * kPi / 180.0), 6, control::GeneralAllocationSettings());
  Vec6 w;
  w << 0, -5.0, kMg, 0.02, -0.01, 0.0;
  const control::GeneralAllocationResult r = a.allocate(w);
  EXPECT_TRUE(r.saturated);
  Vec6 achieved = Vec6::Zero();
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(r.thrust_N[i], 0.05 - 1e-12);
    EXPECT_LE(r.thrust_N[i], 2.6 + 1e-12);
    achieved += a.effectiveness().col(i) * r.thrust_N[i];
  }
  ExpectNear(r.unallocated, w - achieved, 1e-12, "unallocated");
  EXPECT_GT(std::fabs(r.unallocated(1)), 1.0);          // the lateral force was cut
  EXPECT_LT(std::fabs(r.unallocated(3)), 0.2 * 0.02);   // roll torque kept to 20 %
  EXPECT_LT(std::fabs(r.unallocated(4)), 0.2 * 0.01);
}

// Lateral force the fixed-tilt hexarotor holds at level hover along -y, by hand: the y-force
// pattern of the thrust increments is sin(alpha) (-1, 1/2, 1/2, -1, 1/2, 1/2) per unit delta
// (it makes no torque and no vertical force), so pushing -y raises rotors 1 and 4 by delta and
// lowers the others by delta/2: delta <= f_max - f_hover, F = 3 sin(alpha) delta, with
// f_hover = m g / (6 cos alpha). 20 deg: 1.24 N; 30 deg: 1.64 N (< the 2 N of task 5).
TEST(GeneralAllocation, LevelHoverLateralCapacityByHand) {
  for (double alpha_deg : {20.0, 30.0}) {
    const double al = alpha_deg * kPi / 180.0;
    const control::GeneralAllocator a(FixedTilt(al), 6, control::GeneralAllocationSettings());
    Vec6 base = Vec6::Zero(), dir = Vec6::Zero();
    base(2) = kMg;
    dir(1) = -1.0;
    const double f_h = kMg / (6.0 * std::cos(al));
    const double want = 3.0 * std::sin(al) * std::min(2.6 - f_h, 2.0 * (f_h - 0.05));
    EXPECT_NEAR(control::max_feasible_scale(a, base, dir), want, 1e-9) << "alpha " << alpha_deg;
  }
}

// Simulated hover (scenarios/efficiency/hover.xml, 4-12 s): thrust sums m g (dual-frame) and
// m g / cos(alpha) (fixed-tilt), 0.5 %; the power ratio fixed-tilt / dual-frame equals the power
// model's at equal thrusts, P(m g / (6 cos alpha)) / P(m g / 6), 0.5 % (the dual-frame's six
// axes are vertical, the fixed-tilt's each lean by alpha with equal thrusts by symmetry).
// And the simulation's mean battery power (v_bat i_bat, what the ESCs draw) equals the power
// model's from the applied thrusts within 1 %, the criterion: the model is the
// simulated propulsion's steady state, so in a steady hover only the ESC loops' small speed
// corrections (rotor kinetic energy, their transient copper loss) separate them (measured
// below 0.01 %).
TEST(EfficiencyHover, ThrustSumsPowerRatioAndSimulatedPower) {
  runner::Scenario sc;
  std::string error;
  ASSERT_TRUE(runner::load_scenario(Src("scenarios/efficiency/hover.xml"), &sc, &error)) << error;
  const physics::PowerModel pm;
  efficiency::FlightEnergy dual;
  ASSERT_TRUE(efficiency::fly(sc, efficiency::vehicles()[0], pm, DUALHEX_SOURCE_DIR, &dual, &error)) << error;
  ASSERT_FALSE(dual.diverged) << dual.divergence;
  EXPECT_NEAR(dual.thrust_ratio, 1.0, 0.005);
  const double P_h = physics::rotor_electrical_power_W(pm, kMg / 6.0);
  EXPECT_NEAR(dual.mean_power_W / dual.model_power_W, 1.0, 0.01)
      << "simulated " << dual.mean_power_W << " W, model " << dual.model_power_W << " W";
  EXPECT_NEAR(dual.model_power_W / (6 * P_h), 1.0, 0.005) << dual.model_power_W << " W, 6 P(m g / 6) " << 6 * P_h;
  EXPECT_NEAR(dual.energy_J, dual.mean_power_W * dual.window_s, 1e-9 * dual.energy_J);
  for (const efficiency::VehicleSpec& v : efficiency::vehicles()) {
    if (v.dual_frame) continue;
    efficiency::FlightEnergy r;
    ASSERT_TRUE(efficiency::fly(sc, v, pm, DUALHEX_SOURCE_DIR, &r, &error)) << error;
    ASSERT_FALSE(r.diverged) << r.divergence;
    EXPECT_NEAR(r.mean_power_W / r.model_power_W, 1.0, 0.01)
        << v.id << ": simulated " << r.mean_power_W << " W, model " << r.model_power_W << " W";
    EXPECT_LT(r.position_max_m, 1e-3) << v.id;
    if (!v.fully_actuated) {
      EXPECT_NEAR(r.mean_power_W / dual.mean_power_W, 1.0, 0.005) << v.id;  // the same six vertical rotors
      continue;
    }
    const double c = std::cos(v.cant_deg * kPi / 180.0);
    EXPECT_NEAR(r.thrust_ratio * c, 1.0, 0.005) << v.id << ": thrust/mg " << r.thrust_ratio << ", 1/cos " << 1.0 / c;
    const double ratio = r.mean_power_W / dual.mean_power_W;
    const double want = physics::rotor_electrical_power_W(pm, kMg / (6.0 * c)) / P_h;
    EXPECT_NEAR(ratio / want, 1.0, 0.005) << v.id << ": power ratio " << ratio << ", model at equal thrusts " << want;
  }
}

// The rigid plugin keeps all evolving state in mjData: a copy continues bit for bit.
TEST(RigidMultirotor, CopiedDataContinuesBitForBit) {
  runner::Scenario sc;
  std::string error;
  ASSERT_TRUE(runner::load_scenario(Src("scenarios/efficiency/circle.xml"), &sc, &error)) << error;
  auto sim = efficiency::RigidSimulation::create(sc, Src("models/fixed_tilt_scene_30.xml"), &error);
  ASSERT_TRUE(sim) << error;
  for (int k = 0; k < 1500; ++k) ASSERT_TRUE(sim->step());
  mjData* copy = mj_makeData(sim->model());
  mj_copyData(copy, sim->model(), sim->data());
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(sim->step());
    mj_step(sim->model(), copy);
  }
  EXPECT_EQ(std::memcmp(copy->qpos, sim->data()->qpos, sizeof(mjtNum) * sim->model()->nq), 0);
  EXPECT_EQ(std::memcmp(copy->act, sim->data()->act, sizeof(mjtNum) * sim->model()->na), 0);
  mj_deleteData(copy);
}

}  // namespace
}  // namespace dualhex
