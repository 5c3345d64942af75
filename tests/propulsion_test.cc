// Known answers of the propulsion data set and its equations (physics/propulsion*.h,
// plugin/rotor_model.h): the prop reproduces its UIUC test rows, the drag ratio and the power
// model agree (Q w is the shaft power), the motor's steady state, the battery, DShot
// quantisation and eRPM telemetry. Every tolerance states its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dualhex/physics/propulsion_data.h"
#include "dualhex/plugin/rotor_model.h"
#include "dualhex/plugin/rotor_set.h"

namespace {

namespace physics = dualhex::physics;
namespace plugin = dualhex::plugin;

constexpr double kPi = 3.14159265358979323846;

// Thrust and power of a test row as the data set reports them, T = C_T rho n^2 D^4 and
// P = C_P rho n^3 D^5, against what the vehicle's rotor makes at that speed: C_L w^2 and
// Q w = kappa C_L w^3.
struct RowCheck {
  double thrust_data_N, thrust_model_N, power_data_W, power_model_W;
};
RowCheck Check(const physics::PropTestRow& row) {
  const physics::PropulsionDataSet& d = physics::propulsion_data();
  const double rho = d.prop.air_density_kg_m3, D = d.prop.diameter_m, n = row.rpm / 60.0, w = 2 * kPi * n;
  const double T = d.C_L() * w * w;
  return {row.C_T * rho * n * n * std::pow(D, 4), T, row.C_P * rho * n * n * n * std::pow(D, 5), d.kappa_m() * T * w};
}

TEST(PropData, ThrustAndPowerReproduceTheTestAtThreeSpeeds) {
  // The plateau's first row, a middle one and a high one (6000, 7460, 8470 rpm): 2 %.
  for (int k : {0, 3, 5}) {
    const physics::PropTestRow& row = physics::kApc42x4StaticPlateau[k];
    const RowCheck c = Check(row);
    std::cout << "[ measured ] " << row.rpm << " rpm: thrust " << c.thrust_model_N << " N (data " << c.thrust_data_N
              << "), power " << c.power_model_W << " W (data " << c.power_data_W << ")\n";
    EXPECT_NEAR(c.thrust_model_N, c.thrust_data_N, 0.02 * c.thrust_data_N) << row.rpm;
    EXPECT_NEAR(c.power_model_W, c.power_data_W, 0.02 * c.power_data_W) << row.rpm;
  }
}

TEST(PropData, EveryPlateauRowWithinTheTestsOwnScatter) {
  // 2.5 %: the rows scatter +-2.3 % (C_T 0.1275-0.1330, C_P 0.1070-0.1118) about their mean,
  // which is what the constant coefficients are; no row may lie outside that band.
  for (const physics::PropTestRow& row : physics::kApc42x4StaticPlateau) {
    const RowCheck c = Check(row);
    EXPECT_NEAR(c.thrust_model_N, c.thrust_data_N, 0.025 * c.thrust_data_N) << row.rpm;
    EXPECT_NEAR(c.power_model_W, c.power_data_W, 0.025 * c.power_data_W) << row.rpm;
  }
}

TEST(PropData, DerivedConstants) {
  const physics::PropulsionDataSet& d = physics::propulsion_data();
  // By hand from the means C_T 0.129925, C_P 0.109241 and D = 4.20 in (1e-9 relative, rounding).
  EXPECT_NEAR(d.prop.C_T, 0.129925, 1e-9);
  EXPECT_NEAR(d.prop.C_P, 0.10924144444444, 1e-12);
  EXPECT_NEAR(d.C_L(), 0.129925 * 1.225 * std::pow(0.10668, 4) / (4 * kPi * kPi), 1e-9 * d.C_L());
  EXPECT_NEAR(d.kappa_m(), 0.10668 * d.prop.C_P / (2 * kPi * 0.129925), 1e-9 * d.kappa_m());
  // Full-scale command: 2.6 N (the controller's f_max) at 2231 rad/s.
  EXPECT_NEAR(d.C_L() * d.omega_max_rad_s() * d.omega_max_rad_s(), 2.6, 1e-12);
  std::cout << "[ measured ] C_L " << d.C_L() << " N s^2, kappa " << d.kappa_m() << " m, w_max "
            << d.omega_max_rad_s() << " rad/s, rotor inertia " << d.rotor_inertia_kgm2() << " kg m^2\n";
}

// The consistency check: the power model's shaft power is Q w with Q = kappa T, to 1 %
// (it is the same product here: 1e-12), and its electrical power is shaft + copper + losses.
TEST(PowerModel, ShaftPowerIsDragTorqueTimesSpeed) {
  const physics::PropulsionDataSet& d = physics::propulsion_data();
  for (double thrust : {0.6, 1.30666, 2.0, 2.6}) {
    const physics::RotorOperatingPoint op = physics::rotor_operating_point(d.prop, d.motor, thrust);
    const double w = std::sqrt(thrust / d.C_L());
    EXPECT_NEAR(op.omega_rad_s, w, 1e-12 * w);
    EXPECT_NEAR(op.shaft_power_W, d.kappa_m() * thrust * w, 1e-12 * op.shaft_power_W);
    // From the coefficients directly: P = C_P rho n^3 D^5 at this speed.
    const double n = w / (2 * kPi);
    EXPECT_NEAR(op.shaft_power_W, d.prop.C_P * 1.225 * n * n * n * std::pow(d.prop.diameter_m, 5), 1e-9 * op.shaft_power_W);
    const double loss_W = physics::motor_loss_torque_Nm(d.motor, w) * w;
    EXPECT_NEAR(op.electrical_power_W, op.shaft_power_W + op.current_A * op.current_A * d.motor.resistance_ohm + loss_W,
                1e-9 * op.electrical_power_W);
  }
  const physics::RotorOperatingPoint hover = physics::rotor_operating_point(d.prop, d.motor, 0.8 * 9.8 / 6);
  const double A = kPi * 0.25 * d.prop.diameter_m * d.prop.diameter_m;
  const double fm = std::pow(0.8 * 9.8 / 6, 1.5) / std::sqrt(2 * 1.225 * A) / hover.shaft_power_W;
  std::cout << "[ measured ] hover per rotor: " << hover.omega_rad_s << " rad/s, " << hover.shaft_power_W
            << " W shaft, " << hover.electrical_power_W << " W electrical, " << hover.current_A << " A at "
            << hover.voltage_V << " V; figure of merit " << fm << ", motor efficiency "
            << hover.shaft_power_W / hover.electrical_power_W << "\n";
}

TEST(Battery, OpenCircuitCurveAndSag) {
  const physics::BatteryConstants b = physics::lipo_3s_1300mah();
  // Chen & Rincon-Mora at soc 1 and 0.5, three cells (1e-12: the formula itself).
  EXPECT_NEAR(physics::battery_open_circuit_V(b, 1.0), 3 * (-1.031 * std::exp(-35.0) + 3.685 + 0.2156 - 0.1178 + 0.3201), 1e-12);
  EXPECT_NEAR(physics::battery_open_circuit_V(b, 0.5),
              3 * (-1.031 * std::exp(-17.5) + 3.685 + 0.1078 - 0.1178 * 0.25 + 0.3201 * 0.125), 1e-12);
  // Linear between the table's points.
  EXPECT_NEAR(physics::battery_open_circuit_V(b, 0.55),
              0.5 * (physics::battery_open_circuit_V(b, 0.5) + physics::battery_open_circuit_V(b, 0.6)), 1e-12);
  // The terminal voltage solves v = v_oc - R_b P / v (1e-12 relative).
  const double P = 200.0, v = physics::battery_terminal_V(b, 0.8, P), v_oc = physics::battery_open_circuit_V(b, 0.8);
  EXPECT_NEAR(v, v_oc - b.resistance_ohm * P / v, 1e-12 * v);
  // Energy from full to 20 %: the trapezoid of a piecewise-linear curve, 1e-6 relative.
  double e = 0.0;
  for (int k = 2; k < 10; ++k) e += 0.5 * (b.cell_ocv_V[k] + b.cell_ocv_V[k + 1]) * 0.1;
  EXPECT_NEAR(physics::battery_energy_J(b, 1.0, 0.2), 3 * e * 1.3 * 3600, 1e-6 * 3 * e * 1.3 * 3600);
}

TEST(Dshot, CommandHas2000Steps) {
  EXPECT_EQ(plugin::dshot_command(0.0), 0.0);
  EXPECT_EQ(plugin::dshot_command(1.0), 1.0);
  EXPECT_EQ(plugin::dshot_command(1.5), 1.0);
  EXPECT_EQ(plugin::dshot_command(0.5), 1000.0 / 1999.0);
  EXPECT_EQ(plugin::dshot_command(0.5 + 0.4 / 1999.0), 1000.0 / 1999.0);
}

TEST(Dshot, ErpmTelemetryResolution) {
  // 7 pole pairs at 1582 rad/s (hover): electrical period 2 pi 1e6 / (1582 * 7) = 567.4 us,
  // over 511: exponent 1, 2 us steps -> 568 us -> 1580.3 rad/s (exact arithmetic below).
  const double w = 1582.0, period = 2 * kPi * 1e6 / (w * 7);
  const double decoded = 2 * kPi * 1e6 / (7 * 2 * std::round(period / 2));
  EXPECT_DOUBLE_EQ(plugin::erpm_telemetry_rad_s(w, 7, 0.0), decoded);
  EXPECT_NEAR(plugin::erpm_telemetry_rad_s(w, 7, 0.0), w, 0.004 * w);  // resolution ~2 us in 567: 0.35 %
  EXPECT_EQ(plugin::erpm_telemetry_rad_s(0.0, 7, 0.0), 0.0);
  EXPECT_EQ(plugin::erpm_telemetry_rad_s(10.0, 7, 0.0), 0.0);  // period 89760 us: beyond 511 x 2^7
}

// The ESC's gains give the speed loop its stated time constant with the rotor's inertia.
TEST(Esc, GainsFromTheTimeConstant) {
  const plugin::RotorParams p = plugin::default_rotor_config().nominal;
  const plugin::EscGains g = plugin::esc_gains(p, 1.0);
  EXPECT_NEAR(g.kp_A_s_per_rad * p.motor.torque_constant_Nm_A(), p.inertia_kgm2 / p.tau_esc_s, 1e-15);
  EXPECT_NEAR(g.ki_A_per_rad, g.kp_A_s_per_rad / (10 * p.tau_esc_s), 1e-12);
  const plugin::EscGains slow = plugin::esc_gains(p, 2.0);
  EXPECT_NEAR(slow.kp_A_s_per_rad, 0.5 * g.kp_A_s_per_rad, 1e-15);
}

}  // namespace
