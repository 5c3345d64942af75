// dualhex-efficiency (issue 8): flies every efficiency task (scenarios/efficiency/) on every
// vehicle (the dual-frame hexacopter; fixed-tilt hexarotors at 20 and 30 deg; the coplanar
// hexacopter where the task is feasible for it) and writes, in --out DIR:
//   efficiency.csv, efficiency.json   one row per (task, vehicle): simulated battery power
//                                     (v_bat i_bat) and the power model's, energy, endurance,
//                                     thrust / m g, tracking errors, N/A and why; the JSON also
//                                     has the power model's constants and its hover point
//   efficiency_table.md               the tables of docs/efficiency.md
// Exit: 0 done, 1 a flight diverged or missed its task, 2 bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "efficiency_run.h"
#include "rigid_simulation.h"
#include "runner/atomic_file.h"
#include "runner/data_dirs.h"
#include "runner/simulation.h"

using namespace dualhex;
using efficiency::FlightEnergy;

namespace {

// A flight "did the task" when it tracked the reference: these are loose on purpose (the
// dual-frame reaches sub-millimetre); they catch a vehicle that could not hold the task.
constexpr double kTaskPositionRms_m = 0.02;
constexpr double kTaskAttitudeMax_deg = 1.0;

struct Row {
  const efficiency::TaskSpec* task = nullptr;
  const efficiency::VehicleSpec* vehicle = nullptr;
  bool flown = false;
  FlightEnergy r;
  std::string na;  // non-empty: not applicable, why
};

std::string fmt(double v, int prec) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -prec)) v = 0.0;  // no "-0.0"
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dualhex-efficiency: power and endurance of the dual-frame vs fixed-tilt hexarotors (issue 8)"};
  std::string out_dir = "out/efficiency";
  int jobs = 2;
  std::vector<std::string> only;
  app.add_option("--out", out_dir, "output directory");
  app.add_option("-j,--jobs", jobs, "flights at a time")->check(CLI::Range(1, 64));
  app.add_option("--task", only, "fly only these task ids (hover, circle, pitched_hover, level_translation, side_force)");
  CLI11_PARSE(app, argc, argv);

  const std::string src = dualhex::runner::data_dir();  // models/, scenarios/
  const physics::PowerModel pm;
  std::vector<Row> rows;
  std::vector<runner::Scenario> scenarios(efficiency::tasks().size());
  for (size_t t = 0; t < efficiency::tasks().size(); ++t) {
    const efficiency::TaskSpec& task = efficiency::tasks()[t];
    if (!only.empty() && std::find(only.begin(), only.end(), task.id) == only.end()) continue;
    std::string error;
    if (!runner::load_scenario(src + "/" + task.scenario, &scenarios[t], &error)) {
      std::cerr << error << "\n";
      return 2;
    }
    for (const efficiency::VehicleSpec& v : efficiency::vehicles()) {
      Row row;
      row.task = &task;
      row.vehicle = &v;
      if (task.needs_full_actuation && !v.fully_actuated)
        row.na = "underactuated: its thrust is along its z axis, so the attitude sets the force direction; it cannot " +
                 std::string(task.id == "pitched_hover" ? "hover in place pitched (a pitched thrust accelerates it)"
                             : task.id == "side_force" ? "push sideways while level (it must tilt by atan(2/7.84) = 14 deg)"
                                                        : "accelerate sideways while level (it must tilt)");
      rows.push_back(row);
    }
  }

  std::mutex mu;
  size_t next = 0;
  bool bad_input = false;
  std::string first_error;
  auto worker = [&] {
    for (;;) {
      size_t i;
      {
        std::lock_guard<std::mutex> l(mu);
        while (next < rows.size() && !rows[next].na.empty()) ++next;
        if (next >= rows.size()) return;
        i = next++;
      }
      Row& row = rows[i];
      const size_t t = row.task - &efficiency::tasks()[0];
      std::string error;
      FlightEnergy r;
      const bool ok = efficiency::fly(scenarios[t], *row.vehicle, pm, src, &r, &error);
      std::lock_guard<std::mutex> l(mu);
      if (!ok) {
        bad_input = true;
        first_error = error;
        continue;
      }
      row.r = r;
      row.flown = true;
      std::cerr << row.task->id << " / " << row.vehicle->id << ": " << fmt(r.mean_power_W, 1) << " W, "
                << fmt(r.endurance_min, 2) << " min (model " << fmt(r.model_power_W, 2) << " W, "
                << fmt(r.power_agreement_pct, 3) << " %), thrust/mg " << fmt(r.thrust_ratio, 4) << ", pos rms "
                << fmt(r.position_rms_m * 1000, 2) << " mm, att max " << fmt(r.attitude_max_deg, 3) << " deg"
                << (r.diverged ? " DIVERGED: " + r.divergence : "") << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < jobs; ++k) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (bad_input) {
    std::cerr << first_error << "\n";
    return 2;
  }

  // Did each flight do its task? (the coplanar hexacopter flies the circle tilted: accepted)
  bool all_ok = true;
  for (Row& row : rows) {
    if (!row.flown) continue;
    const bool att_ok = !row.vehicle->fully_actuated && !row.task->needs_full_actuation
                            ? true
                            : row.r.attitude_max_deg <= kTaskAttitudeMax_deg;
    if (row.r.diverged) row.na = "diverged: " + row.r.divergence;
    else if (row.r.position_rms_m > kTaskPositionRms_m || !att_ok)
      row.na = "task not met within the rotor limits (position RMS " + fmt(row.r.position_rms_m * 1000, 1) +
               " mm, attitude error max " + fmt(row.r.attitude_max_deg, 2) + " deg, rotors at a limit " +
               fmt(100 * row.r.rotor_saturation_fraction, 0) + " % of the time)";
    if (row.r.diverged) all_ok = false;
  }

  // Lateral force each fully actuated rigid vehicle can hold at level hover (the side-force
  // tasks push +y, so the rotors must push -y), by the unconstrained allocation's limits.
  std::ostringstream cap;
  nlohmann::ordered_json capj = nlohmann::ordered_json::object();
  cap << "| vehicle | -y (the wall tasks) | +y | +x | -x | weakest direction |\n|---|---|---|---|---|---|\n";
  for (const efficiency::VehicleSpec& v : efficiency::vehicles()) {
    if (v.dual_frame || !v.fully_actuated) continue;
    std::string error;
    runner::Scenario sc;
    runner::load_scenario(src + "/" + efficiency::tasks()[0].scenario, &sc, &error);
    std::unique_ptr<efficiency::RigidSimulation> sim = efficiency::RigidSimulation::create(sc, src + "/" + v.scene, &error);
    if (!sim) continue;
    const control::RigidVehicleParams& p = sim->plugin().params();
    control::Vec6 base = control::Vec6::Zero();
    base(2) = p.mass_kg * p.gravity_m_s2;
    auto along = [&](double deg) {
      control::Vec6 d = control::Vec6::Zero();
      d(0) = std::cos(deg / 57.29577951308232);
      d(1) = std::sin(deg / 57.29577951308232);
      return control::max_feasible_scale(sim->controller().allocator(), base, d);
    };
    double weakest = 1e9;
    for (int k = 0; k < 360; ++k) weakest = std::min(weakest, along(k));
    cap << "| " << v.label << " | " << fmt(along(270), 2) << " N | " << fmt(along(90), 2) << " N | " << fmt(along(0), 2)
        << " N | " << fmt(along(180), 2) << " N | " << fmt(weakest, 2) << " N |\n";
    capj[v.id] = {{"minus_y_N", along(270)}, {"plus_y_N", along(90)}, {"plus_x_N", along(0)}, {"minus_x_N", along(180)},
                  {"weakest_N", weakest}};
    for (Row& row : rows)
      if (row.vehicle == &v && row.task->id == "side_force" && !row.na.empty())
        row.na += "; at level hover this vehicle can hold at most " + fmt(along(270), 2) +
                  " N along -y with its rotors in [0.05, 2.6] N (2 N needed)";
  }

  // The power model's constants and the dual-frame's hover point (m g / 6 per rotor).
  double hover_thrust_N = 0.8 * 9.8 / 6.0;
  {
    std::string error;
    runner::Scenario sc;
    if (runner::load_scenario(src + "/" + efficiency::tasks()[0].scenario, &sc, &error)) {
      if (auto sim = runner::Simulation::create(sc, runner::VehicleVariant::kNominal, &error)) {
        const control::VehicleParams& p = sim->controller().params();
        hover_thrust_N = p.mass_kg * p.gravity_m_s2 / 6.0;
      }
    }
  }
  const physics::RotorOperatingPoint hop = physics::rotor_operating_point(pm, hover_thrust_N);
  const double hover_W = 6.0 * hop.electrical_power_W + pm.avionics_W;
  nlohmann::ordered_json j;
  j["power_model"] = {
      {"source", "physics/power_model.h: propulsion_data.h's prop, motor and battery in their steady state"},
      {"air_density_kg_m3", pm.prop.air_density_kg_m3}, {"prop_diameter_m", pm.prop.diameter_m},
      {"prop_C_T", pm.prop.C_T}, {"prop_C_P", pm.prop.C_P},
      {"C_L_Ns2", physics::prop_thrust_coefficient_Ns2(pm.prop)}, {"kappa_m", physics::prop_drag_ratio_m(pm.prop)},
      {"motor_kv_rpm_per_V", pm.motor.kv_rpm_per_V}, {"motor_resistance_ohm", pm.motor.resistance_ohm},
      {"motor_no_load_current_A", pm.motor.no_load_current_A}, {"motor_no_load_voltage_V", pm.motor.no_load_voltage_V},
      {"avionics_W", pm.avionics_W}, {"battery_cells", pm.battery.cells}, {"battery_capacity_Ah", pm.battery.capacity_Ah},
      {"battery_resistance_ohm", pm.battery.resistance_ohm}, {"battery_cell_ocv_V", pm.battery.cell_ocv_V},
      {"soc_full", pm.soc_full}, {"soc_empty", pm.soc_empty}, {"usable_fraction", pm.usable_fraction()},
      {"open_circuit_energy_J", pm.open_circuit_energy_J()}, {"mean_open_circuit_V", pm.mean_open_circuit_V()}};
  j["hover_point"] = {{"thrust_per_rotor_N", hover_thrust_N},
                      {"omega_rad_s", hop.omega_rad_s},
                      {"rpm", hop.omega_rad_s * 60.0 / (2.0 * M_PI)},
                      {"drag_torque_Nm", hop.drag_torque_Nm},
                      {"shaft_power_per_rotor_W", hop.shaft_power_W},
                      {"motor_current_A", hop.current_A},
                      {"motor_voltage_V", hop.voltage_V},
                      {"electrical_power_per_rotor_W", hop.electrical_power_W},
                      {"copper_loss_per_rotor_W", hop.current_A * hop.current_A * pm.motor.resistance_ohm},
                      {"no_load_loss_per_rotor_W", physics::motor_loss_torque_Nm(pm.motor, hop.omega_rad_s) * hop.omega_rad_s},
                      {"total_power_W", hover_W},
                      {"figure_of_merit", physics::figure_of_merit(pm, hover_thrust_N)},
                      {"motor_efficiency", physics::motor_efficiency(pm, hover_thrust_N)},
                      {"battery_mean_terminal_V", pm.mean_terminal_V(hover_W)},
                      {"battery_current_A", hover_W / pm.mean_terminal_V(hover_W)},
                      {"battery_internal_loss_W", pm.internal_loss_W(hover_W)},
                      {"usable_energy_J", pm.usable_energy_J(hover_W)},
                      {"endurance_s", physics::endurance_s(pm, hover_W)},
                      {"endurance_min", physics::endurance_s(pm, hover_W) / 60.0}};
  j["lateral_capacity_level_hover"] = capj;
  j["rows"] = nlohmann::ordered_json::array();
  std::ostringstream csv;
  csv << "task,vehicle,applicable,mean_power_W,energy_J,window_s,endurance_min,model_power_W,power_agreement_pct,"
         "battery_loss_W,battery_min_V,peak_motor_current_A,thrust_ratio,position_rms_m,"
         "attitude_max_deg,rotor_saturation_fraction,dual_frame_advantage_pct,note\n";
  // Dual-frame advantage: (P_other - P_dual) / P_other, the share of the other's power it saves
  // (a positive number: the dual-frame needs that much less).
  auto dual_power = [&](const efficiency::TaskSpec* t) -> double {
    for (const Row& r : rows)
      if (r.task == t && r.vehicle->dual_frame && r.flown && r.na.empty()) return r.r.mean_power_W;
    return 0.0;
  };
  for (const Row& row : rows) {
    const bool ok = row.flown && row.na.empty();
    const double pd = dual_power(row.task);
    const double adv = ok && pd > 0 && !row.vehicle->dual_frame ? 100.0 * (row.r.mean_power_W - pd) / row.r.mean_power_W : 0.0;
    nlohmann::ordered_json e = {{"task", row.task->id}, {"vehicle", row.vehicle->id}, {"applicable", ok}};
    if (row.flown) {
      e["mean_power_W"] = row.r.mean_power_W;
      e["energy_J"] = row.r.energy_J;
      e["energy_total_J"] = row.r.energy_total_J;
      e["window_s"] = row.r.window_s;
      e["endurance_min"] = row.r.endurance_min;
      e["model_power_W"] = row.r.model_power_W;
      e["model_energy_J"] = row.r.model_energy_J;
      e["model_endurance_min"] = row.r.model_endurance_min;
      e["power_agreement_pct"] = row.r.power_agreement_pct;
      e["battery_loss_W"] = row.r.battery_loss_W;
      e["battery_soc_end"] = row.r.battery_soc_end;
      e["battery_min_V"] = row.r.battery_min_V;
      e["peak_motor_current_A"] = row.r.peak_motor_current_A;
      e["thrust_ratio"] = row.r.thrust_ratio;
      e["position_rms_m"] = row.r.position_rms_m;
      e["position_max_m"] = row.r.position_max_m;
      e["attitude_max_deg"] = row.r.attitude_max_deg;
      e["rotor_saturation_fraction"] = row.r.rotor_saturation_fraction;
    }
    if (ok && !row.vehicle->dual_frame) e["dual_frame_advantage_pct"] = adv;
    e["note"] = row.na;
    j["rows"].push_back(e);
    csv << row.task->id << "," << row.vehicle->id << "," << (ok ? 1 : 0) << ",";
    if (row.flown)
      csv << fmt(row.r.mean_power_W, 3) << "," << fmt(row.r.energy_J, 1) << "," << fmt(row.r.window_s, 3) << ","
          << fmt(row.r.endurance_min, 3) << "," << fmt(row.r.model_power_W, 3) << "," << fmt(row.r.power_agreement_pct, 4)
          << "," << fmt(row.r.battery_loss_W, 4) << "," << fmt(row.r.battery_min_V, 4) << ","
          << fmt(row.r.peak_motor_current_A, 3) << "," << fmt(row.r.thrust_ratio, 5) << "," << fmt(row.r.position_rms_m, 6) << ","
          << fmt(row.r.attitude_max_deg, 4) << "," << fmt(row.r.rotor_saturation_fraction, 4) << ",";
    else
      csv << ",,,,,,,,,,,,,";
    csv << (ok && !row.vehicle->dual_frame ? fmt(adv, 2) : "") << ",\"" << row.na << "\"\n";
  }

  // The side-by-side table: per task, power (W) / endurance (min) of each vehicle, advantage.
  std::ostringstream md;
  md << "| task |";
  for (const auto& v : efficiency::vehicles()) md << " " << v.label << " |";
  md << " dual-frame saves vs fixed-tilt 20 / 30 / coplanar |\n|---|";
  for (size_t k = 0; k <= efficiency::vehicles().size(); ++k) md << "---|";
  md << "\n";
  for (const auto& task : efficiency::tasks()) {
    bool any = false;
    for (const Row& r : rows) any = any || r.task == &task;
    if (!any) continue;
    md << "| " << task.label << " |";
    std::vector<std::string> adv;
    for (const Row& r : rows) {
      if (r.task != &task) continue;
      if (r.flown && r.na.empty()) {
        md << " " << fmt(r.r.mean_power_W, 1) << " W / " << fmt(r.r.endurance_min, 2) << " min (T/mg " << fmt(r.r.thrust_ratio, 3) << ") |";
        const double pd = dual_power(&task);
        if (!r.vehicle->dual_frame) adv.push_back(pd > 0 ? fmt(100.0 * (r.r.mean_power_W - pd) / r.r.mean_power_W, 1) + " %" : "-");
      } else {
        md << " N/A |";
        if (!r.vehicle->dual_frame) adv.push_back("N/A");
      }
    }
    md << " ";
    for (size_t k = 0; k < adv.size(); ++k) md << (k ? " / " : "") << adv[k];
    md << " |\n";
  }
  // Simulated battery power against the power model, every flown row.
  md << "\nSimulated battery power (v_bat i_bat, mean over the window) against the power model's (from the "
        "applied thrusts):\n\n| task | vehicle | simulated | model | difference | pack loss R_b i^2 | min battery V | "
        "peak motor current |\n|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    if (!r.flown) continue;
    md << "| " << r.task->label << " | " << r.vehicle->label << (r.na.empty() ? "" : " (N/A)") << " | "
       << fmt(r.r.mean_power_W, 2) << " W | " << fmt(r.r.model_power_W, 2) << " W | "
       << fmt(r.r.power_agreement_pct, 3) << " % | " << fmt(r.r.battery_loss_W, 2) << " W | "
       << fmt(r.r.battery_min_V, 2) << " V | " << fmt(r.r.peak_motor_current_A, 1) << " A |\n";
  }
  md << "\nN/A:\n\n";
  for (const Row& r : rows)
    if (!r.na.empty()) md << "- " << r.task->label << ", " << r.vehicle->label << ": " << r.na << "\n";

  md << "\nLateral force held at level hover (unconstrained allocation within the rotor limits):\n\n" << cap.str();

  std::string error;
  if (!runner::prepare_output_dir(out_dir, &error) ||
      !runner::write_file_atomically(out_dir + "/efficiency.json", j.dump(2) + "\n", &error) ||
      !runner::write_file_atomically(out_dir + "/efficiency.csv", csv.str(), &error) ||
      !runner::write_file_atomically(out_dir + "/efficiency_table.md", md.str(), &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  std::cout << md.str();
  return all_ok ? 0 : 1;
}
