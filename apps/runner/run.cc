#include "runner/run.h"
#include "runner/flight_core.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "runner/atomic_file.h"
#include "runner/flight_monitor.h"
#include "runner/metrics.h"
#include "runner/trace_writer.h"

namespace dualhex::runner {
namespace {

struct Verdict {
  bool pass = true;
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
};

Verdict check_expectations(const Scenario& sc, VehicleVariant variant, const std::map<std::string, double>& metrics) {
  Verdict v;
  for (const Expectation& e : sc.expectations) {
    nlohmann::ordered_json item;
    item["metric"] = e.metric;
    const auto it = metrics.find(e.metric);
    const bool imperfect = variant != VehicleVariant::kNominal;  // swept samples are not the nominal vehicle either
    const std::optional<double> max = imperfect && e.max_imperfect ? e.max_imperfect : e.max;
    const std::optional<double> min = imperfect && e.min_imperfect ? e.min_imperfect : e.min;
    bool ok = it != metrics.end();
    if (ok) {
      item["value"] = it->second;
      if (max) ok = ok && it->second <= *max;
      if (min) ok = ok && it->second >= *min;
    } else {
      item["value"] = nullptr;
      item["error"] = "unknown metric";
    }
    if (max) item["max"] = *max;
    if (min) item["min"] = *min;
    item["pass"] = ok;
    v.pass = v.pass && ok;
    v.items.push_back(item);
  }
  return v;
}

std::string fault_description(const RotorFault& f) {
  const std::string rotor = "rotor " + std::to_string(f.rotor);
  switch (f.kind) {
    case plugin::RotorFaultKind::kPropLoss: return rotor + " lost its propeller: no thrust, drag or prop inertia";
    case plugin::RotorFaultKind::kStall: return rotor + " stalled: motor locked at 0 rad/s";
    default: return rotor + " at " + std::to_string(int(std::lround(f.thrust_scale * 100))) + " % thrust";
  }
}

}  // namespace

const char* variant_name(VehicleVariant v) {
  switch (v) {
    case VehicleVariant::kImperfect: return "imperfect";
    case VehicleVariant::kSwept: return "swept";
    default: return "nominal";
  }
}

bool run_scenario(const Scenario& sc, VehicleVariant variant, const std::string& out_dir, RunResult* result,
                  std::string* error, const RunSinks& sinks) {
  std::unique_ptr<Simulation> sim = Simulation::create(sc, variant, error, sinks.models);
  if (!sim) return false;
  const bool files = sinks.write_files;
  const bool trace_file = files && sinks.write_trace;
  const std::filesystem::path dir(out_dir);
  TraceWriter trace;
  if (files) {
    if (!prepare_output_dir(out_dir, error)) return false;
    // A reused folder: the previous run's outputs go first, so that whatever this run leaves
    // (a new trace and summary, or nothing if it stops on bad input or is killed) is never a
    // stale summary next to a new trace.
    std::error_code ec;
    std::filesystem::remove(dir / "summary.json", ec);
    std::filesystem::remove(dir / "trace.csv", ec);
    if (trace_file && !trace.open((dir / "trace.csv").string(), error)) return false;
  }
  std::vector<double> row;  // one trace row, for the file and the sink alike

  const control::VehicleParams& p = sim->controller().params();
  MetricsAccumulator metrics(sc.settle_time_s, p.mass_kg, p.gravity_m_s2, p.tilt_limit_rad);
  if (sc.sensors.mode == plugin::SensingMode::kSensors) {
    std::vector<std::pair<double, double>> windows;
    for (const plugin::Dropout& w : sc.sensors.uwb_dropouts) windows.emplace_back(w.start_s, w.start_s + w.duration_s);
    metrics.set_dropouts(windows);
  }
  const plugin::VehicleModel& v = sim->plugin().vehicle();
  const long steps = sim->total_steps();
  const long trace_every = std::max(1L, std::lround(1.0 / (sc.trace_rate_hz * sc.timestep_s)));
  FlightMonitor monitor(sc, v);
  std::vector<bool> fault_reported(sc.faults.size(), false);
  const bool with_sensors = sc.sensors.mode == plugin::SensingMode::kSensors;
  std::vector<bool> stuck_reported(with_sensors ? sc.sensors.stuck.size() : 0, false);
  const auto wall_start = std::chrono::steady_clock::now();
  metrics.start_propulsion(sim->propulsion(), sim->time());
  // A pack run down to end_soc ends the flight there (a pilot would land; the simulation
  // stops): the last trace row is the state at that instant, and the summary says why the
  // flight ended (end_reason).
  std::optional<double> battery_end_t;
  long k = 0;
  for (;; ++k) {
    if (k % trace_every == 0 || k == steps || battery_end_t) {
      const Sample s = sim->sample();
      if (trace_file || sinks.trace) TraceWriter::row(s, &row);
      if (trace_file) trace.write_row(row);
      if (sinks.trace) sinks.trace(row);
      metrics.add(s);
      monitor.add_sample(s);
    }
    if (k == steps || battery_end_t || !sim->step()) break;
    const mjData* d = sim->data();
    const double tilt[4] = {d->qpos[v.top.roll_qpos], d->qpos[v.top.pitch_qpos], d->qpos[v.bottom.roll_qpos],
                            d->qpos[v.bottom.pitch_qpos]};
    metrics.add_hinges(tilt, sc.timestep_s);
    const plugin::PropulsionState ps = sim->propulsion();
    const plugin::PropulsionNow& now = sim->propulsion_now();
    metrics.add_propulsion(ps, now, d->time, sc.timestep_s);
    monitor.add_step(sim->model(), d);
    for (size_t f = 0; f < sc.faults.size(); ++f)
      if (!fault_reported[f] && d->time >= sc.faults[f].t_start_s) {
        fault_reported[f] = true;
        monitor.add_event(sc.faults[f].t_start_s, "rotor_failure", fault_description(sc.faults[f]));
      }
    for (size_t f = 0; f < stuck_reported.size(); ++f)
      if (!stuck_reported[f] && d->time + 1e-9 >= sc.sensors.stuck[f].start_s) {
        stuck_reported[f] = true;
        monitor.add_event(sc.sensors.stuck[f].start_s, "sensor_stuck",
                          std::string(plugin::kStuckSensorNames[static_cast<int>(sc.sensors.stuck[f].sensor)]) +
                              " frozen at its last reading");
      }
    if (ps.battery_soc <= sc.battery.end_soc) {
      battery_end_t = d->time;
      char detail[128];
      std::snprintf(detail, sizeof detail, "state of charge %.4f <= end_soc %.4f, battery %.3f V", ps.battery_soc,
                    sc.battery.end_soc, now.battery_V);
      monitor.add_event(d->time, "battery_depleted", detail);
    }
    if (sinks.observer) sinks.observer(*sim);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // MuJoCo's arena (<size memory>) too small for what the step needs is the model's problem,
  // not the flight's: bad input (exit 2), and no outputs (the trace is not committed).
  if (sim->divergence() && is_memory_error(sim->divergence()->cause)) {
    *error = sc.model_path + ": the model's memory is too small for this flight (at t=" +
             std::to_string(sim->divergence()->t_s) + " s): " + sim->divergence()->cause;
    return false;
  }
  if (trace_file && !trace.finish(error)) return false;

  std::map<std::string, double> m = metrics.finish(wall_s, sim->time());
  m["lost_control"] = monitor.lost_control() ? 1.0 : 0.0;
  m["ground_impact_speed_m_s"] = monitor.max_impact_speed_m_s();
  // Endurance: the flight time to the battery limit, or the whole flight when the pack
  // outlasted it (then endurance_s is a lower bound: battery_depleted says which).
  m["battery_depleted"] = battery_end_t ? 1.0 : 0.0;
  m["endurance_s"] = battery_end_t ? *battery_end_t : sim->time();
  Verdict verdict = check_expectations(sc, variant, m);
  const bool diverged = sim->divergence().has_value();
  // A flight that lost control does not pass unless the scenario expects it (a fault
  // scenario states its outcome with an expectation on lost_control).
  bool expects_outcome = false;
  for (const Expectation& e : sc.expectations) expects_outcome = expects_outcome || e.metric == "lost_control";
  const bool lost = monitor.lost_control() && !expects_outcome;
  result->diverged = diverged;
  result->pass = verdict.pass && !diverged && !lost;

  nlohmann::ordered_json& j = result->summary;
  j = nlohmann::ordered_json::object();
  j["scenario"] = sc.name;
  j["file"] = sc.file;
  j["vehicle"] = variant_name(variant);
  j["pass"] = result->pass;
  j["status"] = diverged ? "diverged" : lost ? "lost_control" : (verdict.pass ? "passed" : "failed");
  // How the flight ended: the scenario's duration, the battery limit (end_soc), or divergence.
  j["end_reason"] = diverged ? "diverged" : battery_end_t ? "battery" : "duration";
  if (diverged) {
    j["divergence"] = {{"t_s", sim->divergence()->t_s}, {"cause", sim->divergence()->cause}};
  }
  j["events"] = monitor.events_json();
  j["simulated_time_s"] = sim->time();
  j["steps"] = k;
  j["expectations"] = verdict.items;
  nlohmann::ordered_json jm = nlohmann::ordered_json::object();
  for (const auto& [name, value] : m)
    if (name != "wall_time_s" && name != "real_time_factor") jm[name] = value;
  j["metrics"] = jm;
  nlohmann::ordered_json gains = nlohmann::ordered_json::object();
  for (const auto& [name, value] : sc.gain_overrides) gains[name] = value;
  j["gain_overrides"] = gains;
  if (!sc.plugin_config.empty()) j["plugin_config"] = sc.plugin_config;
  // The only part of the summary that differs between identical runs.
  j["timing"] = {{"wall_time_s", m.at("wall_time_s")}, {"real_time_factor", m.at("real_time_factor")}};
  if (files && !write_file_atomically((dir / "summary.json").string(), j.dump(2) + "\n", error)) return false;

  std::ostringstream line;
  line << (diverged ? "DIVERGED" : lost ? "LOST CONTROL" : (result->pass ? "PASS" : "FAIL")) << " " << sc.name << " [" << variant_name(variant)
       << "] position RMS " << m.at("position_rms_m") * 1000.0 << " mm, max tilt " << m.at("max_frame_tilt_deg")
       << " deg, " << m.at("real_time_factor") << "x real time";
  if (diverged) line << " (at t=" << sim->divergence()->t_s << " s: " << sim->divergence()->cause << ")";
  for (const FlightEvent& e : monitor.events())
    if (e.type != "ground_contact") line << "\n  event at t=" << e.t_s << " s: " << e.type << " (" << e.detail << ")";
  for (const auto& item : verdict.items)
    if (!item["pass"].get<bool>())
      line << "\n  failed: " << item["metric"].get<std::string>() << " = "
           << (item["value"].is_null() ? std::string("?") : std::to_string(item["value"].get<double>()));
  result->verdict = line.str();
  return true;
}

}  // namespace dualhex::runner
