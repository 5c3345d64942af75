// Rotor and airframe aerodynamics of the dual-frame hexacopter (issue 14): pure models, Eigen
// only, no allocation, no state. The plugin evaluates them per rotor and per step.
// Units SI; angles in radians; Vec3 in whatever frame the caller uses (stated per function).
//
// Sources (equation numbers are given only where they were checked; the textbook was not at
// hand in this session, so its chapters are cited, not its equation numbers):
//  [L]   J. G. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., Cambridge University
//        Press, 2006. Ch. 2 (momentum theory: hover induced velocity v_h = sqrt(T / (2 rho A)),
//        far-wake velocity 2 v_i and contraction to R / sqrt(2), the climb solution
//        v_i / v_h = -V_c / (2 v_h) + sqrt((V_c / (2 v_h))^2 + 1), its invalidity in the
//        vortex-ring state -2 < V_c / v_h < 0, Glauert's forward-flight inflow
//        v_i = v_h^2 / sqrt(V_xy^2 + (V_c + v_i)^2)); ch. 3 (blade-element thrust with uniform
//        inflow, C_T = (sigma a / 2) (theta_75 / 3 - lambda / 2), and its forward-flight form
//        with theta_75 (1 + 3/2 mu^2) for untwisted blades).
//  [LA]  J. G. Leishman and S. Ananthan, "Aerodynamic optimization of a coaxial proprotor",
//        AHS 62nd Annual Forum, 2006: the lower rotor of a coaxial pair works with a
//        double-valued inflow, one value inside the upper rotor's wake boundary and one
//        outside; this is the idea of interference_factor() below.
//  [F]   J. Foerster, "System Identification of the Crazyflie 2.0 Nano Quadrocopter",
//        bachelor thesis, IDSC, ETH Zurich, 2015: the drag of the vehicle moving through
//        still air, F = K_aero (sum_i omega_i) v, K_aero = -10.2506e-7 kg/rad in x and y (the
//        in-plane diagonal; as reproduced in RotorPy's crazyflie_params.py, k_d, and in a
//        public MATLAB model that quotes the full matrix). The per-rotor form -c_h omega
//        v_inplane is that of M. Faessler, A. Franchi, D. Scaramuzza, "Differential flatness
//        of quadrotor dynamics subject to rotor drag for accurate tracking of high-speed
//        trajectories", IEEE RA-L 3(2), 620-626, 2018 (there lumped into one linear drag on
//        the vehicle) and of P. Martin, E. Salaun, "The true role of accelerometer feedback in
//        quadrotor control", ICRA 2010 (drag proportional to rotor speed times airspeed).
//  [CB]  I. C. Cheeseman, W. E. Bennett, "The effect of the ground on a helicopter rotor in
//        forward flight", ARC R&M 3021, 1955: T_IGE / T_OGE = 1 / (1 - (R / 4z)^2) in hover.
//  [SC]  P. Sanchez-Cuevas, G. Heredia, A. Ollero, "Characterization of the aerodynamic
//        ground effect and its influence in multirotor control", Int. J. Aerospace Eng. 2017,
//        1823056: a multirotor near the ground gains more than [CB] predicts for one rotor
//        (neighbouring rotors and the body add terms); not modelled here (see below).
//  [M]   C. Matthews, Aeronautical Engineer's Data Book, Butterworth-Heinemann, fig. 5.13(b)
//        "Drag coefficients for standard shapes" (subcritical values of the kind compiled by
//        S. F. Hoerner, Fluid-Dynamic Drag, 2nd ed., 1965, whose own figures were not seen
//        here): cylinder across the flow, C_d = 0.63 / 0.68 / 0.74 / 0.82 / 0.98 / 1.20 at
//        l/d = 1 / 2 / 5 / 10 / 40 / infinity (area d l); flat-faced cylinder along the flow,
//        0.91 / 0.85 / 0.87 / 0.99 at l/d = 1 / 2 / 4 / 7 (area pi d^2 / 4); square flat
//        plate normal to the flow 1.17.
//  Data: the APC 4.2x4 static coefficients of propulsion_data.h (C_T = 0.129925,
//        C_P = 0.109241, D = 0.10668 m); the geometry of models/dualhex.xml.
//
// Not found in a source in this session (derived or assumed here, and said so where used):
// the slipstream contraction law (derived from the vortex-cylinder actuator disc, below), the
// zero-thrust inflow of the prop (its geometric pitch), the 45 mm Crazyflie prop diameter used
// to scale [F], the crossflow (sin^3) rule for inclined cylinders, and the box's C_d (proxied
// by the flat-faced cylinder of [M]). The coaxial/tandem measurements the issue mentions
// (B. Theys, G. Dimitriadis, P. Hendrick, J. De Schutter, "Influence of propeller
// configuration on propulsion system efficiency of multi-rotor Unmanned Aerial Vehicles",
// conference paper, KU Leuven: only its abstract was seen, venue and year not checked; Ramasamy
// 2015 and Shukla & Komerath were not found) were not read for figures, so the interference
// loss below is the momentum / blade-element model, not a fit to measurements.
#pragma once

#include "dualhex/physics/types.h"

namespace dualhex::physics {

// ---------------------------------------------------------------------------------------------
// Momentum theory [L ch. 2]: hover induced velocity at thrust T for a disc of radius R,
// v_h = sqrt(T / (2 rho pi R^2)). T <= 0 (or R, rho <= 0) gives 0. At the vehicle's hover
// (1.307 N, R = 0.05334 m, rho = 1.225) v_h = 7.73 m/s.
double induced_velocity_hover_m_s(double thrust_N, double radius_m, double rho);

// ---------------------------------------------------------------------------------------------
// The slipstream of an upper rotor where it crosses a lower rotor's plane.
//
// Axial velocity: the uniformly loaded actuator disc as a semi-infinite vortex cylinder gives,
// on the axis at a distance s downstream, w(s) = v_i (1 + s / sqrt(s^2 + R^2)): v_i at the disc,
// 2 v_i far downstream [L ch. 2]. (The on-axis form is derived here from the Biot-Savart law
// of a semi-infinite cylindrical vortex sheet; no source for it was read in this session.)
// Contraction: continuity of the slipstream's mass flow with that velocity taken as uniform
// over the section, R_w(s)^2 (V_d + w(s)) = R^2 (V_d + v_i), with V_d the air's own velocity
// along -axis relative to the rotor (climb inflow); in hover R_w = R / sqrt(1 + s/sqrt(s^2+R^2)),
// from R at the disc to R / sqrt(2) far away (0.7087 R at 0.4 m below a 4.2-inch prop; the far
// wake's 0.7071 R). An approximation: the real section's velocity is not uniform.
// Path: the centre line starts at rotor_pos and travels along -axis at V_d + w(s), and sideways
// with the in-plane part of air_velocity (the air's velocity relative to the rotor, same frame
// as the positions), so the skew grows as 1 / (V_d + w(s)) near the disc; integrated in steps
// of R / 8 (midpoint rule; exact for no sideways air) until it crosses the plane
// (plane_point, plane_normal; either side of the normal). The crossing is reported as a
// circle of radius R_w in the plane (the ellipse of an oblique cut is not modelled).
// reaches = false when: induced_velocity <= 0, the slipstream stops or reverses (V_d + v_i
// <= 0, the vortex-ring / windmill states, or V_d + w(s) <= 0 anywhere), or no crossing
// within 50 R downstream.
struct WakeCrossing {
  Vec3 centre = Vec3::Zero();
  double radius_m = 0.0;
  bool reaches = false;
};
// Cost (issue 17): the steps before the crossing cost a division and a few multiplications each
// (the R-only terms are tabulated, the side of the plane is decided on a scalar form with a
// rounding margin, aerodynamics.cc); the result is bitwise that of the step-by-step
// integration, detail::wake_at_plane_stepwise.
WakeCrossing wake_at_plane(const Vec3& rotor_pos, const Vec3& rotor_axis, double rotor_radius_m,
                           double induced_velocity_m_s, const Vec3& air_velocity,
                           const Vec3& plane_point, const Vec3& plane_normal);
inline constexpr int kWakeSteps = 400;  // steps of R / 8: the 50 R limit above
namespace detail {
// The integration above step by step, exactly as described: the definition that wake_at_plane
// reproduces bit for bit (tested), and what it falls back to for non-finite input.
WakeCrossing wake_at_plane_stepwise(const Vec3& rotor_pos, const Vec3& rotor_axis, double rotor_radius_m,
                                    double induced_velocity_m_s, const Vec3& air_velocity,
                                    const Vec3& plane_point, const Vec3& plane_normal);
}  // namespace detail

// Contracted-wake radius at a distance s downstream (the law above), for the plugin and tests.
double wake_radius_m(double rotor_radius_m, double induced_velocity_m_s, double axial_inflow_m_s,
                     double distance_m);

// ---------------------------------------------------------------------------------------------
// Fraction of a disc (radius r) covered by a circle (radius rw) in the same plane, centres
// `centre_distance_m` apart: the exact lens area / (pi r^2). 0 when apart or touching, (rw/r)^2
// (or 1) when one lies inside the other; 0 for r <= 0 or rw <= 0.
double disc_overlap_fraction(double centre_distance_m, double wake_radius_m, double disc_radius_m);

// ---------------------------------------------------------------------------------------------
// Thrust and torque factors of a lower rotor with a fraction `overlap` (0..1, summed over the
// upper wakes by the caller and clamped here) of its disc inside upper slipstreams, at the same
// rotor speed as without them.
// Model ([LA]'s double-valued inflow, with the blade-element-momentum thrust of
// inflow_thrust_factor() applied per unit of disc area): the immersed part works as if
// climbing at the slipstream's speed V_w, the rest as in free air, so
//   thrust = 1 - overlap (1 - t_w),   t_w = inflow_thrust_factor(V_w, 0, v_h).
// Torque: power = induced + profile; at fixed speed the profile part is unchanged and the
// ideal induced part, a share FM of the hover power (FM = C_T^1.5 / (sqrt(pi/2) C_P) = 0.342 for
// this prop, the propulsion data set), scales with T (V_c + v_i), so
//   torque = 1 - overlap (1 - q_w),   q_w = 1 - FM + FM t_w Lambda_w,
// with Lambda_w = (V_w + v_i) / v_h from the same solution (the non-ideal induced excess is
// lumped with the profile part: an assumption). The one-argument form takes the upper rotor at
// the same thrust as the lower (the vehicle's hover), so V_w = 2 v_h (its far wake; the planes
// are 7.5 R apart, where w = 1.991 v_i): t_w = 0.475, q_w = 1.017. A coaxial pair (a
// fully contracted wake covers half the disc) then gives the lower rotor thrust 0.737 and torque
// 1.009 of free air; full immersion (overlap 1, an uncontracted wake) gives 0.475 / 1.017.
// The immersed rotor needs about twice the torque per thrust: the effect [LA] and the coaxial
// literature describe (the lower rotor absorbs similar power for less thrust).
struct InterferenceFactor {
  double thrust = 1.0, torque = 1.0;
};
InterferenceFactor interference_factor(double overlap_fraction);
// The factors of one lower rotor (disc at disc_pos, axis disc_axis, radius R) under the
// slipstreams of n upper rotors (positions, axes, hover induced velocities, and the air's
// velocity relative to each; one frame for all): each wake's crossing of the disc's plane
// (wake_at_plane), the overlaps summed and clamped to 1, then interference_factor. An upper
// rotor without induced velocity (stopped, or its prop lost) leaves no slipstream. The plant
// (plugin/vehicle_aero) and the controller's prediction (interference_compensation) both use it.
InterferenceFactor slipstream_interference(const Vec3* upper_pos, const Vec3* upper_axis, const double* upper_v_h,
                                           const Vec3* air_velocity, int n, double radius_m, const Vec3& disc_pos,
                                           const Vec3& disc_axis);
// The same for a slipstream of speed wake_speed_over_vh (in units of the LOWER rotor's v_h) at
// the lower plane, e.g. w(s) of the upper rotor (wake_at_plane's law) / v_h of the lower.
InterferenceFactor interference_factor(double overlap_fraction, double wake_speed_over_vh);

// ---------------------------------------------------------------------------------------------
// Thrust change with inflow, as a factor on the static thrust at the same rotor speed.
// axial_climb_m_s: the air's velocity into the rotor from above, along -axis relative to the
// rotor (climbing > 0, descending < 0); inplane_speed_m_s: the in-plane airspeed; v_h the hover
// induced velocity at the same rotor speed (v_h is proportional to rotor speed, so the factor
// depends on the ratios only).
// Model: blade element with uniform inflow [L ch. 3], C_T = K (lambda_p (1 + 3/2 mu^2) - lambda),
// lambda = lambda_c + lambda_i, closed with Glauert's momentum inflow [L ch. 2],
// lambda_i = C_T / (2 sqrt(mu^2 + lambda^2)); K and lambda_p from two points of this prop: the
// static C_T of the data set (lambda_h = sqrt(C_T,heli / 2) = 0.09155, C_T,heli = 4 C_T / pi^3)
// and zero thrust at the geometric pitch inflow lambda_p = P / (pi D) = 4 / (4.2 pi) = 0.3032
// (an assumption: no advance-ratio data for this prop were at hand; cambered props reach zero
// thrust somewhat later). In units of v_h, with u = V_c / v_h, w = V_xy / v_h, p = lambda_p /
// lambda_h = 3.311 and Lambda = lambda / lambda_h the total inflow:
//   t (p - 1) = p (1 + 1.5 lambda_h^2 w^2) - Lambda,   t = (Lambda - u) sqrt(w^2 + Lambda^2),
// solved for Lambda (the root of a function rising with slope >= 1 on its bracket), then the
// factor t. Results: t = 1 exactly at u = w = 0; dt/du = -1 / (2p - 1) = -0.178 at hover
// (1 m/s of climb at hover speed: -2.4 %, 1 m/s of descent: +2.2 %); in-plane speed raises it
// (translational lift: +8.9 % at w = 1, 7.7 m/s); 3 v_h of climb leaves 0.118, 0.5 v_h of
// descent gives 1.079.
// Validity and clamps: momentum theory holds for climb and for descent faster than 2 v_h, not in
// the vortex-ring state between [L ch. 2]; u is clamped to [-0.5, 3] (the continuation of the
// climb branch is used down to -0.5 v_h, 3.9 m/s of descent at hover speed: a linearisation
// about hover, not the vortex ring), w to [0, 4] (31 m/s at hover speed), the factor to [0, 2].
// v_h <= 0 (rotor stopped) gives 1.
double inflow_thrust_factor(double axial_climb_m_s, double inplane_speed_m_s,
                            double induced_velocity_hover_m_s);
// Cost (issue 17): solved by Newton's method in the bracket (a few evaluations), which agrees
// with the 60 halvings of the definition to the rounding of f (4.4e-16 measured;
// detail::inflow_solution, tested).
namespace detail {
// The solution in units of v_h (u = V_c / v_h, w = V_xy / v_h, before the clamps): the thrust
// factor t and the total inflow Lambda. fast = false: 60 halvings of the bracket, the
// definition; true: Newton's method, what inflow_thrust_factor and inflow_ratio use.
void inflow_solution(double u, double w, bool fast, double* thrust_factor, double* total_inflow);
}  // namespace detail
// p = lambda_p / lambda_h of the prop (above), for tests and documentation.
double prop_pitch_inflow_ratio();
// The normalised total inflow Lambda = (V_c + v_i) / v_h of the same solution.
double inflow_ratio(double axial_climb_m_s, double inplane_speed_m_s,
                    double induced_velocity_hover_m_s);

// ---------------------------------------------------------------------------------------------
// In-plane rotor drag (H-force, blade flapping): F = -c_h |omega| v_inplane, v_inplane the part
// of the rotor's velocity relative to the air normal to rotor_axis; no axial component; the
// sign of omega (spin direction) does not matter. Frame of the inputs.
Vec3 rotor_h_force(const Vec3& rotor_axis, const Vec3& rotor_velocity_rel_air, double omega_rad_s,
                   double c_h);
// c_h of the APC 4.2x4, N s / (rad m) = kg/rad: [F]'s 10.2506e-7 kg/rad for the Crazyflie 2.0
// scaled by (R / R_cf)^3 with R_cf = 0.0225 m (its 45 mm prop: an assumption, not from [F]).
// The cube: blade-element theory gives H = C_H rho pi R^2 (Omega R)^2 with C_H proportional to
// the advance ratio mu = V / (Omega R) at small mu [L ch. 3], so H / (Omega V) scales as
// rho pi R^3 for similar blades. c_h = 1.366e-5 kg/rad: 0.0216 N per m/s per rotor at the
// hover speed, 0.130 N per m/s for the six. [F]'s figure lumps the whole vehicle's drag per
// summed rotor speed (frame included), so it errs on the high side for a rotor alone.
double h_force_coefficient();

// ---------------------------------------------------------------------------------------------
// Ground effect [CB], per rotor: factor on the thrust of a rotor whose centre is height_m above
// the ground (along gravity), 1 / (1 - (R / 4z)^2); 1 far away. Clamped at z >= R / 2 (factor
// 4/3), below which [CB]'s image-source model is outside its range (and z <= 0, under the
// floor, is clamped the same way). [CB] is a hover / constant-power result for a single rotor;
// it is applied to thrust at constant speed, per rotor, so that a tilted vehicle feels it
// unevenly. [SC]'s extra terms for neighbouring rotors and the body are not modelled.
// At standing height the bottom rotors (0.11 m, z/R = 2.06) gain 1.5 %.
double ground_effect_factor(double height_m, double radius_m);

// ---------------------------------------------------------------------------------------------
// Bluff-body drag of a body moving at velocity v relative to the air: -0.5 rho CdA |v| v.
Vec3 bluff_body_drag(const Vec3& velocity_rel_air, double cd_area_m2, double rho);
// The same with different drag areas along an axis and across it (an axisymmetric body, e.g. a
// frame with its axis, or the fuselage with z): -0.5 rho |v| (CdA_axial v_par + CdA_inplane v_perp).
Vec3 axisymmetric_body_drag(const Vec3& velocity_rel_air, const Vec3& axis, double cda_inplane_m2,
                            double cda_axial_m2, double rho);

// The airframe's drag areas (C_d A, m^2), from the geometry of models/dualhex.xml and [M].
// Horizontal = air moving in the plane normal to the body's axis (fuselage z, frame z);
// vertical = along that axis. Reynolds numbers at 1-10 m/s are 5e2-2e4 (subcritical), where
// [M]'s values apply. The props are not drag bodies here (their in-plane drag is the H-force).
//  fuselage (legs included: they are fixed to it):
//   tube, capsule d 0.024 m, 0.32 m exposed (0.4 m less the 0.08 m box): across, l/d 16.7,
//     C_d 0.86 (between [M]'s 0.82 at 10 and 0.98 at 40) x 0.00768 m^2 = 0.00660; along it,
//     its ends sit in the frame hubs: 0.
//   box 0.06 x 0.05 x 0.08 m: horizontal, mean frontal area 0.0044 m^2 (0.004 along x, 0.0048
//     along y), C_d 0.91 ([M]'s flat-faced cylinder, l/d 1: a proxy for a box) = 0.00400;
//     vertical, 0.003 m^2, C_d 0.88 (l/d 1.5, between 0.91 and 0.85) = 0.00264.
//   legs, 3 capsules d 0.008 m, 0.2624 m, 40.3 deg from vertical: C_d 0.94 (l/d 33), crossflow
//     rule (drag along the flow ~ sin^3 of the angle between flow and leg; not from a source
//     read here): vertical 3 x 0.94 x 0.0021 x 0.272 = 0.00161; horizontal, averaged over the
//     flow's azimuth, mean sin^3 = 0.711: 0.00421.
//   fuselage: horizontal 0.01482, vertical 0.00425 m^2.
//  each frame (in its own axes):
//   arms, 3 capsules d 0.01 m, 0.084 m exposed (hub edge to motor edge), C_d 0.83 (l/d 8.4
//     exposed, but closed at both ends by hub and motor, so taken near [M]'s l/d 10-12: an
//     assumption): vertical 3 x 0.83 x 0.00084 = 0.00209; horizontal,
//     crossflow rule averaged over azimuth (mean |sin|^3 = 4 / (3 pi) = 0.424): 0.00089.
//   motors, 3 cylinders d 0.028 x 0.016 m: horizontal C_d 0.63 ([M] l/d 1, the shortest
//     tabulated) x 3 x 0.000448 = 0.00085; vertical C_d 0.91 x 3 x 0.000616 = 0.00168.
//   hub, d 0.044 x 0.012 m: horizontal 0.63 x 0.000528 = 0.00033; vertical, a thin disc,
//     C_d 1.17 (the square plate of [M]) x 0.00152 = 0.00178.
//   frame: horizontal 0.00207, vertical 0.00555 m^2.
// Interference between the parts and the props' wash over them are not modelled.
struct AirframeDrag {
  double fuselage_horizontal_cda_m2, fuselage_vertical_cda_m2, frame_horizontal_cda_m2,
      frame_vertical_cda_m2;
};
AirframeDrag airframe_drag_areas();

}  // namespace dualhex::physics
