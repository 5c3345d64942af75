#include "efficiency_run.h"

#include <algorithm>
#include <cmath>

#include "rigid_simulation.h"
#include "runner/simulation.h"

namespace dualhex::efficiency {
namespace {
constexpr double kDeg = 57.29577951308232;

// Accumulates one flight, step by step (power) and at the trace rate (errors).
struct Accumulator {
  double settle, mg, dt;
  physics::PowerModel pm;
  double e_model_total = 0, e_model_win = 0, t_win = 0, thrust_sum = 0;
  double e_bat_prev = 0, e_bat_win_start = 0, e_bat_last = 0, loss_win = 0;
  bool in_window = false;
  double v_min = 1e300, i_peak = 0, soc_end = 0;
  long steps_win = 0, sat_steps = 0, samples = 0;
  double pos_sq = 0, pos_max = 0, att_max = 0;

  // After a physics step: the thrusts it applied and the propulsion state it advanced.
  void step(double t_after, const double* thrust, int n, double f_max, const plugin::PropulsionState& ps,
            const plugin::PropulsionNow& now) {
    const double P = physics::electrical_power_W(pm, thrust, n);
    e_model_total += P * dt;
    e_bat_last = ps.battery_energy_J;
    soc_end = ps.battery_soc;
    const double e_before = e_bat_prev;
    e_bat_prev = ps.battery_energy_J;
    if (t_after - dt + 1e-9 < settle) return;
    if (!in_window) {
      in_window = true;
      e_bat_win_start = e_before;
    }
    e_model_win += P * dt;
    loss_win += pm.battery.resistance_ohm * now.battery_current_A * now.battery_current_A * dt;
    v_min = std::min(v_min, now.battery_V);
    for (int i = 0; i < n; ++i) i_peak = std::max(i_peak, std::fabs(now.current_A[i]));
    t_win += dt;
    ++steps_win;
    double sum = 0.0;
    bool sat = false;
    for (int i = 0; i < n; ++i) {
      sum += thrust[i];
      sat = sat || thrust[i] >= f_max * (1.0 - 1e-6);
    }
    thrust_sum += sum;
    if (sat) ++sat_steps;
  }
  void sample(double t, const control::Vec3& p, const control::Vec3& p_ref, const control::Mat3& R,
              const control::Mat3& R_ref) {
    if (t + 1e-9 < settle) return;
    const double e = (p - p_ref).norm();
    pos_sq += e * e;
    pos_max = std::max(pos_max, e);
    att_max = std::max(att_max, control::attitude_error_B(R, R_ref).norm());
    ++samples;
  }
  void finish(FlightEnergy* out) const {
    out->window_s = t_win;
    out->energy_J = e_bat_last - e_bat_win_start;
    out->energy_total_J = e_bat_last;
    out->mean_power_W = t_win > 0 ? out->energy_J / t_win : 0.0;
    out->endurance_min = physics::endurance_s(pm, out->mean_power_W) / 60.0;
    out->battery_loss_W = t_win > 0 ? loss_win / t_win : 0.0;
    out->battery_soc_end = soc_end;
    out->battery_min_V = steps_win > 0 ? v_min : 0.0;
    out->peak_motor_current_A = i_peak;
    out->model_energy_J = e_model_win;
    out->model_power_W = t_win > 0 ? e_model_win / t_win : 0.0;
    out->model_endurance_min = physics::endurance_s(pm, out->model_power_W) / 60.0;
    out->power_agreement_pct = out->model_power_W > 0 ? 100.0 * (out->mean_power_W - out->model_power_W) / out->model_power_W : 0.0;
    out->thrust_ratio = steps_win > 0 ? thrust_sum / steps_win / mg : 0.0;
    out->position_rms_m = samples > 0 ? std::sqrt(pos_sq / samples) : 0.0;
    out->position_max_m = pos_max;
    out->attitude_max_deg = att_max * kDeg;
    out->rotor_saturation_fraction = steps_win > 0 ? double(sat_steps) / steps_win : 0.0;
  }
};

control::Mat3 ref_rotation(const runner::Scenario& sc, double t) {
  const control::ReferenceSample r = control::evaluate_reference(sc.reference, t);
  return control::rotation_from_euler_zyx(r.euler_rad.x(), r.euler_rad.y(), r.euler_rad.z());
}

}  // namespace

const std::vector<VehicleSpec>& vehicles() {
  static const std::vector<VehicleSpec> v = {
      {"dual_frame", "dual-frame", "", 0.0, true, true},
      {"fixed_tilt_20", "fixed-tilt 20 deg", "models/fixed_tilt_scene_20.xml", 20.0, false, true},
      {"fixed_tilt_30", "fixed-tilt 30 deg", "models/fixed_tilt_scene_30.xml", 30.0, false, true},
      {"coplanar", "coplanar hexacopter", "models/coplanar_scene.xml", 0.0, false, false},
  };
  return v;
}

const std::vector<TaskSpec>& tasks() {
  static const std::vector<TaskSpec> t = {
      {"hover", "hover", "scenarios/efficiency/hover.xml", false},
      {"circle", "paper circle", "scenarios/efficiency/circle.xml", false},
      {"pitched_hover", "hover pitched 10 deg", "scenarios/efficiency/pitched_hover.xml", true},
      {"level_translation", "level translation", "scenarios/efficiency/level_translation.xml", true},
      {"side_force", "2 N side force, level", "scenarios/efficiency/side_force.xml", true},
      {"side_force_1n", "1 N side force, level", "scenarios/efficiency/side_force_1n.xml", true},
  };
  return t;
}

bool fly(const runner::Scenario& sc, const VehicleSpec& v, const physics::PowerModel& pm,
         const std::string& source_dir, FlightEnergy* out, std::string* error) {
  out->task = sc.name;
  out->vehicle = v.id;
  const long trace_every = std::max(1L, std::lround(1.0 / (sc.trace_rate_hz * sc.timestep_s)));
  if (v.dual_frame) {
    std::unique_ptr<runner::Simulation> sim = runner::Simulation::create(sc, runner::VehicleVariant::kNominal, error);
    if (!sim) return false;
    const control::VehicleParams& p = sim->controller().params();
    Accumulator acc{sc.settle_time_s, p.mass_kg * p.gravity_m_s2, sc.timestep_s, pm};
    acc.e_bat_prev = sim->propulsion().battery_energy_J;
    const auto& ids = sim->plugin().vehicle().rotor_ids;
    const long n = sim->total_steps();
    for (long k = 0; k < n; ++k) {
      if (!sim->step()) break;
      double f[6];
      for (int i = 0; i < 6; ++i) f[i] = sim->data()->actuator_force[ids[i].actuator];
      acc.step(sim->time(), f, 6, p.thrust_max_N(), sim->propulsion(), sim->propulsion_now());
      if ((k + 1) % trace_every == 0) {
        const runner::Sample s = sim->sample();
        acc.sample(s.t_s, s.p_W, s.ref_p_W, control::rotation_from_euler_zyx(s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z()),
                   ref_rotation(sc, s.t_s));
      }
    }
    if (sim->divergence()) {
      out->diverged = true;
      out->divergence = sim->divergence()->cause;
    }
    acc.finish(out);
    return true;
  }
  runner::Scenario rsc = sc;
  if (!v.fully_actuated) {
    // The coplanar hexacopter translates by tilting: its attitude loop is its lateral
    // actuator and must be several times faster than the shared velocity loop (8 1/s). With
    // the dual-frame's attitude gains (6 1/s, rate 16 1/s) it circles in a 1 Hz limit cycle
    // of +-25 deg; doubled (12 1/s, rate 40 1/s) it tracks the circle to a millimetre.
    // Its rotors act on the body directly (no frame tilt in between), so it affords them.
    rsc.controller.body.kp_attitude.x() = 12.0;
    rsc.controller.body.kp_attitude.y() = 12.0;
    rsc.controller.body.rate_xy.kp = 40.0;
  }
  std::unique_ptr<RigidSimulation> sim = RigidSimulation::create(rsc, source_dir + "/" + v.scene, error);
  if (!sim) return false;
  const control::RigidVehicleParams& p = sim->plugin().params();
  Accumulator acc{sc.settle_time_s, p.mass_kg * p.gravity_m_s2, sc.timestep_s, pm};
  acc.e_bat_prev = sim->propulsion().battery_energy_J;
  const long n = sim->total_steps();
  for (long k = 0; k < n; ++k) {
    if (!sim->step()) break;
    const std::array<double, 6> f = sim->applied_thrust_N();
    acc.step(sim->time(), f.data(), sim->plugin().rotor_count(), p.thrust_max_N(), sim->propulsion(),
             sim->plugin().propulsion_now());
    if ((k + 1) % trace_every == 0) {
      const control::Measurement m = sim->measure();
      acc.sample(sim->time(), m.p_W, control::evaluate_reference(sc.reference, sim->time()).p_W, m.R_WB,
                 ref_rotation(sc, sim->time()));
    }
  }
  if (sim->divergence()) {
    out->diverged = true;
    out->divergence = *sim->divergence();
  }
  acc.finish(out);
  return true;
}

}  // namespace dualhex::efficiency
