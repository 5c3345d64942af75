// The air around the dual-frame vehicle inside MuJoCo's step (issue 14): the wind, the
// rotors' aerodynamics and the airframe's drag, from the models of physics/aerodynamics.h and
// physics/wind.h. Every effect is a switch (config keys aero.*, the scenarios' <aerodynamics>).
//
// Per step, in the PASSIVE compute (velocity stage done), before the rotors are solved:
//   wind       the wind at the vehicle (mean + Dryden turbulence + gusts), one velocity for the
//              whole vehicle, taken at its centre of mass;
//   factors    each rotor's thrust factor: inflow (momentum theory, from the rotor's velocity
//              relative to the air), ground effect (its own height above the floor, so a tilted
//              vehicle near the ground feels it unevenly) and, for the bottom rotors, the top
//              rotors' slipstreams (their overlap with its disc in its plane). The factor
//              multiplies C_L w^2; the gear turns the same force into the drag torque, so the
//              drag torque scales with it (the models' torque factor is the thrust factor);
//   forces     each rotor's in-plane drag (H-force) at its site, the fuselage's and frames'
//              bluff-body drag at their centres of mass, into qfrc_passive.
// In advance, the turbulence filters step once (Euler-free: physics/wind.h's discretisation).
// The evolving part (the turbulence filters and their RNG) and this instant's values are
// AeroState, in plugin_state.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/physics/wind.h"
#include "dualhex/plugin/plugin_config.h"
#include "dualhex/plugin/rotor_set.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

struct AeroConfig {
  bool interference = true;   // the top rotors' slipstreams on the bottom rotors
  bool rotor_drag = true;     // in-plane H-force
  bool inflow = true;         // thrust change with axial and in-plane inflow
  bool ground_effect = true;  // per rotor, above the floor plane z = ground_height_m
  bool airframe_drag = true;  // fuselage and frames
  double ground_height_m = 0.0;
  physics::WindSettings wind;  // mean and turbulence from config keys; gusts from C++ (the runner)
};
bool read_aero_config(ConfigReader& config, AeroConfig* out);

// What evolves: the turbulence (plugin_state).
struct AeroState {
  physics::WindState wind;
};
// This instant (derived, in the plugin object): the slipstreams' factors, the wind, the force,
// and what the turbulence's next step reads (taken at the step's first evaluation).
struct AeroNow {
  double interference[kMaxRotors];    // the slipstreams' thrust factor (1 for the top rotors)
  double wind_W[3];                   // m/s, at the vehicle
  double force_W[3];                  // N, sum of the aerodynamic forces (H-forces and drag)
  double airspeed_m_s = 0.0;          // the vehicle's speed relative to the mean wind
  double height_m = 0.0;              // its centre of mass above the floor
};
AeroNow still_air_now();
constexpr int kAeroStateDoubles = sizeof(AeroState) / sizeof(double);

class VehicleAero {
 public:
  void configure(const mjModel* m, const VehicleModel& v, const AeroConfig& config);
  const AeroConfig& config() const { return config_; }
  // Replaces the wind (the runner's <wind> and <gust>s); the turbulence restarts from its seed
  // at the next reset.
  void set_wind(const physics::WindSettings& wind) { config_.wind = wind; }
  void set_config(const AeroConfig& config) { config_ = config; }

  void reset(AeroState* as) const;
  // Factors into now->aero_thrust_factor / aero_torque_factor (the slipstreams' also into air),
  // forces and torques into *wrenches (PASSIVE compute; the caller applies them).
  void apply(const mjModel* m, mjData* d, const RotorSet& rotors, const RotorRunState& run, const AeroState& as,
             AeroNow* air, PropulsionNow* now, BodyWrenches* wrenches) const;
  // One turbulence step (advance), from the step's first evaluation `start`.
  void advance(const mjModel* m, const AeroNow& start, AeroState* as) const;

 private:
  AeroConfig config_;
  int fuselage_ = -1, frames_[2] = {-1, -1};
  int rotor_site_[kMaxRotors] = {-1, -1, -1, -1, -1, -1};
  double rotor_radius_m_ = 0.0;
  double air_density_kg_m3_ = 1.225;
};

}  // namespace dualhex::plugin
