// Wind at the vehicle (issue 14): a mean wind, Dryden turbulence and 1-cosine discrete gusts.
// A pure model on Eigen: no MuJoCo, no heap allocation, no globals. All evolving state is in
// WindState, a trivially copyable struct of doubles (the engine plugin keeps it in
// mjData::plugin_state, so a copied simulation continues bit for bit).
//
// Sources
//   [8785C] MIL-F-8785C, Flying Qualities of Piloted Airplanes, 5 Nov 1980, section 3.7
//           (atmospheric disturbances): the Dryden form of the continuous random turbulence
//           (its spectra Phi_u, Phi_v, Phi_w), the low-altitude scale lengths and intensities
//           (W20 = 15 / 30 / 45 kt for light / moderate / severe), and the discrete gust.
//   [1797]  MIL-HDBK-1797, Flying Qualities of Piloted Aircraft, 19 Dec 1997, 4.9.2
//           (definition of the atmospheric disturbance model form) and its appendix
//           discussion: the same Dryden model. The handbook writes the lateral and
//           vertical scales as half lengths (2 L_v = L_u, 2 L_w = h) with 2L in the spectra;
//           that is the same spectrum as [8785C]'s L_v = L_u, L_w = h used here.
//
// Conventions
//   * Turbulence axes: u along the mean wind's horizontal direction (world x when the mean is
//     calm, |horizontal mean| < 1e-6 m/s), v horizontal and 90 deg to the left of u (so that
//     u x v = z), w vertical, positive up (world z). MIL's w is positive down in body axes;
//     the model is symmetric in sign, so only the naming differs.
//   * The turbulence is a frozen field carried past the vehicle at the airspeed V (Taylor's
//     hypothesis, [8785C] 3.7): temporal frequency omega = Omega V, spatial Omega (rad/m).
//   * V near 0: the filters use the convection speed V_c = max(|V|, sigma_u, 0.1 m/s)
//     (dryden_convection_speed). Reason: with no mean airspeed the frozen field would stop
//     (a constant random offset, not turbulence); in still mean air the small eddies are
//     still swept past a fixed point by the energetic large eddies, at about their rms
//     velocity sigma_u (the random-sweeping hypothesis, Tennekes 1975, J. Fluid Mech. 67,
//     561-567). For V >= sigma_u the model is exactly MIL's. The 0.1 m/s only keeps the
//     formulas finite when sigma_u = 0 (turbulence none), where the output is 0 anyway.
//   * Height: h is clamped to [10 ft, 1000 ft] = [3.048 m, 304.8 m], the range of the
//     low-altitude forms ([8785C] 3.7: valid for h >= 10 ft; above 1000 ft MIL blends into the
//     medium/high-altitude model, which is not modelled). A hexacopter hovering at 1.5 m
//     therefore sees the 10 ft statistics (L_w = 3.048 m).
//   * Spectra (dryden_psd) are ONE-sided in temporal frequency omega (rad/s), omega >= 0,
//     normalised so that the variance is their integral: sigma^2 = int_0^inf Phi(omega) d omega.
//     (In Hz, one-sided: Phi_Hz(f) = 2 pi Phi(2 pi f).)
//
// Discretisation: exact. Each shaping filter is written with states normalised to a
// stationary covariance that does not depend on L, V or sigma, and advanced by the exact
// transition matrix and the exact discrete noise covariance of the continuous filter driven
// by white noise (Van Loan's integral, evaluated in closed form / series). The sampled output
// therefore has exactly the MIL autocorrelation at any dt (no dt error at all; dt = 1 ms or
// 20 ms give the same statistics), its variance is sigma^2 regardless of dt, and a change of
// h or V between steps changes the correlation time without a transient in the variance.
// The output scaled by sigma(h) follows the height at once.
#pragma once

#include <array>
#include <cstdint>

#include "dualhex/physics/types.h"
#include "dualhex/physics/random.h"

namespace dualhex::physics {

enum class Turbulence { kNone = 0, kLight = 1, kModerate = 2, kSevere = 3 };

inline constexpr int kMaxGusts = 8;

// A full 1-cosine gust, world axes: 0.5 A (1 - cos(2 pi (t - start) / duration)) for
// start <= t <= start + duration, 0 outside (rises to A at mid-duration and back to 0).
struct Gust {
  double start_s = 0.0, duration_s = 0.0;
  Vec3 amplitude_m_s = Vec3::Zero();
};

struct WindSettings {
  Vec3 mean_W = Vec3::Zero();  // m/s, world axes (z up)
  Turbulence turbulence = Turbulence::kNone;
  std::uint64_t seed = 1;
  std::array<Gust, kMaxGusts> gusts{};
  int gust_count = 0;  // gusts[0 .. gust_count) are active (clamped to [0, kMaxGusts])
};

// Plain doubles only. Filter states are normalised (see wind.cc): x_u has unit stationary
// variance; (p, q) of v and w have the stationary covariance [[1, 1/2], [1/2, 1/2]].
struct WindState {
  RngState rng;                          // xoshiro256** state, 8 doubles
  double x_u = 0.0;                      // u filter state
  double x_v[2] = {0.0, 0.0};            // v filter states (p, q)
  double x_w[2] = {0.0, 0.0};            // w filter states (p, q)
  double uvw_m_s[3] = {0.0, 0.0, 0.0};   // turbulence velocity now, turbulence axes (u, v, w)
  double cos_psi = 1.0, sin_psi = 0.0;   // direction of u in the world x-y plane
  double steps = 0.0;                    // wind_step calls with dt > 0 since wind_reset
};
inline constexpr int kWindStateDoubles = sizeof(WindState) / sizeof(double);
static_assert(sizeof(WindState) % sizeof(double) == 0, "WindState must be whole doubles");

// Seeds the generator from s.seed, draws the filter states from their stationary
// distribution (so the turbulence is stationary from the first step, with no spin-up), and
// sets the u direction from s.mean_W. The turbulence velocity is 0 until the first
// wind_step (which knows the height). Deterministic.
void wind_reset(const WindSettings& s, WindState* st);

// Advances the turbulence filters by one step dt at height h above the ground (m) and the
// airspeed V (m/s) that carries the frozen turbulence past the vehicle (Taylor's hypothesis).
// V is replaced by the convection speed max(|V|, sigma_u, 0.1 m/s) (see above), h is clamped
// to [3.048, 304.8] m; non-finite V counts as 0, non-finite h as the lower clamp. Draws
// exactly 5 normal deviates per call with dt > 0 and turbulence != none; dt <= 0 (or NaN) does
// nothing; turbulence none sets the turbulence to 0 and draws nothing.
void wind_step(const WindSettings& s, double dt_s, double height_m, double airspeed_m_s,
               WindState* st);

Vec3 turbulence_W(const WindState& st);  // the turbulence velocity now, world axes

// 0.5 A (1 - cos(2 pi (t - start)/duration)) inside [start, start + duration], 0 outside and
// for duration <= 0.
Vec3 gust_velocity_W(const Gust& g, double t_s);

// mean + turbulence + every active gust, world axes.
Vec3 wind_velocity_W(const WindSettings& s, const WindState& st, double t_s);

// Dryden scale lengths (m) and intensities (m/s).
struct DrydenScales {
  double L_u_m, L_v_m, L_w_m, sigma_u_m_s, sigma_v_m_s, sigma_w_m_s;
};

inline constexpr double kFoot_m = 0.3048;
inline constexpr double kKnot_m_s = 1852.0 / 3600.0;
inline constexpr double kDrydenMinHeight_m = 10.0 * kFoot_m;    // 3.048 m
inline constexpr double kDrydenMaxHeight_m = 1000.0 * kFoot_m;  // 304.8 m
inline constexpr double kMinConvectionSpeed_m_s = 0.1;

// MIL-HDBK-1797 / MIL-F-8785C low altitude (h < 1000 ft), h clamped as above: L_w = h,
// L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h, L in ft; W20 = 15 / 30 / 45 kt
// for light / moderate / severe), converted to SI. kNone: the same lengths, sigmas 0.
DrydenScales dryden_scales(Turbulence t, double height_m);

// The speed that carries the frozen field past the vehicle: max(|V|, sigma_u, 0.1 m/s).
double dryden_convection_speed(const DrydenScales& sc, double airspeed_m_s);

// The MIL Dryden PSD of axis 0 (u), 1 (v), 2 (w) as a function of the temporal frequency
// omega (rad/s), at the convection speed dryden_convection_speed(sc, V) (what the filters
// use). One-sided: sigma^2 = int_0^inf Phi(omega) d omega (Phi(-omega) = Phi(omega) is
// returned for omega < 0). Units (m/s)^2 / (rad/s). Other axes: 0.
double dryden_psd(int axis, const DrydenScales& sc, double airspeed_m_s, double omega_rad_s);

}  // namespace dualhex::physics
