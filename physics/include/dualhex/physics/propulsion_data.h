// The one data set the vehicle's propulsion comes from (issue 13). Every rotor, motor, ESC and
// battery constant of the models, the controller's nominal vehicle and the power model is
// derived here; models/README.md gives the sources and tests/propulsion_test.cc checks the
// MJCF's config keys against these values.
//
// Prop: APC Free Flight 4.2x4 (2 blades, true diameter 4.20 in), static test of the UIUC
//   Propeller Data Site, volume 2, file apcff_4.2x4_static_0615rd.txt (Brandt, Deters, Ananda,
//   Dantsker, Selig; diameter from Deters, Ananda & Selig, AIAA 2014-2151, table 1). The rows
//   at 6000 rpm and above, where C_T and C_P no longer change with Reynolds number, are kept
//   below; C_T and C_P are their means. The vehicle flies at 15000-21000 rpm, above the
//   tested 9880 rpm: the plateau is extrapolated (small props gain a little C_T and lose a
//   little C_P with Reynolds number, so the extrapolation is on the conservative side).
// Motor: T-Motor F40-III 2400KV (2306, 12N14P), manufacturer's figures: Kv 2400 rpm/V,
//   internal resistance 42 mOhm, 30.8 g. The no-load current is not on that sheet (see
//   models/README.md: an assumption, 1.0 A at 10 V, inside the 0.6-1.5 A the class lists).
//   Rotor inertia: a 22xx bell (DYS/Quanum 2206 rotor, 12.1 g, Izz 1.34e-6 kg m^2) plus the
//   prop as a 2.0 g rod of length D (m D^2 / 12 = 1.9e-6).
// ESC: DShot (11-bit command, 2000 throttle steps), bidirectional eRPM telemetry, active
//   braking (complementary PWM, BLHeli_32 / AM32 "damped light", their default), 45 A current
//   limit: the class's peak rating (EMAX RS2205 datasheet: 30 A continuous, 45 A for 100 ms).
//   Only spin-ups from rest reach it, for ~40 ms; hovering takes ~4 A. (At 30 A the take-off
//   from the ground in sensors mode drove a frame onto its 20 deg stop: 20.06 deg.)
// Battery: 3S LiPo 1300 mAh; 3.34 mOhm per cell (a measured 1300 mAh 75C pack); open-circuit
//   voltage against state of charge from Chen & Rincon-Mora, IEEE Trans. Energy Conversion
//   21(2), 2006, eq. for the polymer Li-ion cell, tabulated every 10 %.
#pragma once

#include <array>

#include "dualhex/physics/propulsion.h"

namespace dualhex::physics {

struct PropTestRow {
  double rpm, C_T, C_P;
};
// apcff_4.2x4_static_0615rd.txt, rows at 6000 rpm and above (exact copies).
inline constexpr std::array<PropTestRow, 9> kApc42x4StaticPlateau = {{
    {6003.333, 0.129000, 0.110073},
    {6423.333, 0.127502, 0.107641},
    {6946.667, 0.128834, 0.108129},
    {7456.667, 0.129242, 0.108655},
    {7793.333, 0.131300, 0.110325},
    {8466.667, 0.129458, 0.108728},
    {8846.667, 0.131741, 0.111847},
    {9413.333, 0.133007, 0.110814},
    {9880.000, 0.129241, 0.106961},
}};

// The prop: C_T, C_P the means of the plateau rows; D the measured 4.20 in.
PropConstants apc_4_2x4_prop();
// The motor; the ESC is taken as lossless (its MOSFETs' few mOhm are left out of R).
MotorConstants f40_iii_2400kv_motor();
// 3S 1300 mAh LiPo.
BatteryConstants lipo_3s_1300mah();

struct PropulsionDataSet {
  PropConstants prop;
  MotorConstants motor;
  BatteryConstants battery;
  double bell_inertia_kgm2 = 1.34e-6;  // DYS/Quanum 2206 rotor
  double prop_inertia_kgm2 = 1.9e-6;   // 2.0 g, m D^2 / 12
  int motor_pole_pairs = 7;            // 12N14P
  double esc_current_limit_A = 45.0;
  bool esc_active_braking = true;
  // The ESC's full-scale speed command (u = 1): the speed of 2.6 N thrust, thrust/weight 1.99
  // for the 0.8 kg vehicle (the controller's f_max; reachable down to 3.3 V per cell under load).
  double omega_max_rad_s() const;
  double C_L() const { return prop_thrust_coefficient_Ns2(prop); }
  double kappa_m() const { return prop_drag_ratio_m(prop); }
  double rotor_inertia_kgm2() const { return bell_inertia_kgm2 + prop_inertia_kgm2; }
};
const PropulsionDataSet& propulsion_data();

inline constexpr double kFullScaleThrustN = 2.6;  // N, the thrust of the full-scale command

}  // namespace dualhex::physics
