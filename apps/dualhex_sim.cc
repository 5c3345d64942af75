// dualhex-sim: headless simulation of dual-frame hexacopter scenarios.
//   dualhex-sim run SCENARIO.xml --out DIR [--vehicle nominal|imperfect]
//   dualhex-sim check SCENARIO.xml...      (parse and validate only)
//   dualhex-sim batch INPUT.xml... --out DIR [-j N] [--shard I/N] (scenarios and sweeps)
//   dualhex-sim merge SHARD_DIR... --out DIR                 (join shard outputs)
//   dualhex-sim gains                      (list the tunable gains and their ranges)
//   dualhex-sim --version                  (dualhex and MuJoCo versions, the models' folder)
// Exit codes: 0 every expectation holds, 1 an expectation failed or the flight diverged,
// 2 bad input (file, field or option), with a message naming it; nothing is written then.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include "cli_exit.h"
#include "dualhex/version.h"

#include "runner/batch.h"
#include "runner/data_dirs.h"
#include "runner/simulation.h"
#include "runner/run.h"
#include "runner/scenario.h"

namespace {

using dualhex::runner::Scenario;
using dualhex::runner::VehicleVariant;

using dualhex::apps::kExitBadInput;
using dualhex::apps::kExitFail;
using dualhex::apps::kExitPass;

int bad_input(const std::string& msg) {
  std::cerr << "dualhex-sim: error: " << msg << "\n";
  return kExitBadInput;
}

// The MuJoCo built against (the header) and the one running (the loaded libmujoco): they
// must be the same version, which the SONAME libmujoco.so.X.Y.Z already demands.
std::string version_text() {
  return std::string("dualhex ") + DUALHEX_VERSION + "\nMuJoCo " + DUALHEX_MUJOCO_VERSION +
         " (built against), " + mj_versionString() + " (running)\nmodels and scenarios: " +
         dualhex::runner::data_dir();
}

}  // namespace

int cli_main(int argc, char** argv);

// No exception ever leaves the program (issue 15): one that escapes a subcommand is reported
// as an internal error and the run as failed (exit 1), with whatever it had written committed
// or discarded by its atomic files.
int main(int argc, char** argv) {
  try {
    return cli_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dualhex-sim: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "dualhex-sim: internal error: an exception that is not a std::exception\n";
  }
  return kExitFail;
}

int cli_main(int argc, char** argv) {
  CLI::App app{
      "dualhex-sim: headless simulator of the dual-frame hexacopter (MuJoCo 4, engine plugin dualhex.vehicle).\n"
      "Exit codes: 0 pass, 1 an expectation failed or the flight diverged, 2 bad input."};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text, "Print the dualhex and MuJoCo versions and exit");

  std::string scenario_path, out_dir, vehicle = "";
  CLI::App* run = app.add_subcommand("run", "Fly one scenario; write DIR/trace.csv and DIR/summary.json");
  run->add_option("scenario", scenario_path, "Scenario file (scenarios/README.md)")->required();
  run->add_option("--out,-o", out_dir, "Output directory (created if missing)")->required();
  run->add_option("--vehicle", vehicle, "nominal or imperfect (overrides the scenario's <vehicle variant>)")
      ->check(CLI::IsMember({"nominal", "imperfect"}));
  bool quiet = false;
  run->add_flag("--quiet,-q", quiet, "Print only the verdict line");
  std::vector<std::string> gain_overrides;
  run->add_option("--gain", gain_overrides,
                  "NAME=VALUE: override a controller gain after the scenario's own (repeatable; "
                  "names and ranges: dualhex-sim gains). The ablation test switches features off this way.");
  std::vector<std::string> config_overrides;
  run->add_option("--config", config_overrides,
                  "KEY=VALUE: set a config key of the model's dualhex.vehicle plugin instance (repeatable; "
                  "keys and ranges: plugin/README.md), e.g. tau_esc=0 for an open-loop ESC.");

  std::vector<std::string> check_paths;
  CLI::App* check = app.add_subcommand("check", "Parse and validate scenario files without flying them");
  check->add_option("scenarios", check_paths, "Scenario files")->required();

  CLI::App* gains = app.add_subcommand("gains", "List the controller gains a scenario may override");
  CLI::App* params = app.add_subcommand("params", "List the parameters a sweep may vary");

  dualhex::runner::BatchOptions batch_opts;
  std::string shard = "1/1", batch_vehicle;
  CLI::App* batch = app.add_subcommand(
      "batch", "Fly many scenarios and sweep samples, N at a time; write DIR/<run>/, DIR/batch.csv, DIR/batch.json");
  batch->add_option("inputs", batch_opts.inputs, "Scenario files and sweep files (<sweep> root)")->required();
  batch->add_option("--out,-o", batch_opts.out_dir, "Output directory")->required();
  batch->add_option("-j,--jobs", batch_opts.jobs, "Runs at a time (threads), 1..256")->default_val(1);
  batch->add_option("--shard", shard, "Run only the I-th of N slices of the run list (1-based), e.g. 2/4")
      ->default_val("1/1");
  batch->add_option("--vehicle", batch_vehicle, "nominal or imperfect for every plain scenario")
      ->check(CLI::IsMember({"nominal", "imperfect"}));
  batch->add_flag("--both-vehicles", batch_opts.both_vehicles,
                  "Fly each plain scenario twice, on the nominal and on the imperfect vehicle");
  batch->add_flag("--quiet,-q", batch_opts.quiet, "No final table");
  bool no_trace = false;
  batch->add_flag("--no-trace", no_trace,
                  "Write each run's summary.json only, no trace.csv (a 30 s flight's trace is 2.8 MB)");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Join shard outputs (batch.json) into one batch.csv/batch.json");
  merge->add_option("dirs", merge_dirs, "Shard output directories")->required();
  merge->add_option("--out,-o", merge_out, "Output directory")->required();

  if (const std::optional<int> rc = dualhex::apps::parse_or_exit(app, argc, argv)) return *rc;

  if (*gains) {
    for (const auto& g : dualhex::runner::gain_fields())
      std::printf("%-40s [%g, %g] %s\n", g.name.c_str(), g.min, g.max, g.unit.c_str());
    return kExitPass;
  }
  if (*params) {
    for (const std::string& p : dualhex::runner::sweep_param_names()) std::printf("%s\n", p.c_str());
    return kExitPass;
  }
  if (*batch) {
    int i = 0, n = 0;
    char extra = 0;
    if (std::sscanf(shard.c_str(), "%d/%d%c", &i, &n, &extra) != 2)
      return bad_input("--shard '" + shard + "' is not I/N; allowed: 1 <= I <= N, e.g. 1/4");
    batch_opts.shard_index = i;
    batch_opts.shard_count = n;
    if (batch_vehicle == "imperfect") batch_opts.vehicle = VehicleVariant::kImperfect;
    if (batch_vehicle == "nominal") batch_opts.vehicle = VehicleVariant::kNominal;
    batch_opts.write_traces = !no_trace;
    std::string error;
    const int rc = dualhex::runner::run_batch(batch_opts, &error);
    if (rc == kExitBadInput) return bad_input(error);
    return rc;
  }
  if (*merge) {
    std::string error;
    if (!dualhex::runner::merge_batches(merge_dirs, merge_out, &error)) return bad_input(error);
    std::printf("merged %zu shard folders into %s/batch.csv and batch.json\n", merge_dirs.size(), merge_out.c_str());
    return kExitPass;
  }
  if (*check) {
    int rc = kExitPass;
    for (const std::string& path : check_paths) {
      Scenario sc;
      std::string error;
      // The scenario, then the simulation a run would start (its model, the plugin, the
      // sensors): a bad config key or a missing body is found here, not at the start of a flight.
      const bool ok = dualhex::runner::load_scenario(path, &sc, &error) &&
                      dualhex::runner::Simulation::create(sc, sc.variant, &error) != nullptr;
      if (!ok) {
        std::cerr << "dualhex-sim: error: " << error << "\n";
        rc = kExitBadInput;
      } else {
        std::printf("ok %s (%s; model %s)\n", path.c_str(), sc.name.c_str(), sc.model_path.c_str());
      }
    }
    return rc;
  }

  Scenario sc;
  std::string error;
  if (!dualhex::runner::load_scenario(scenario_path, &sc, &error)) return bad_input(error);
  for (const std::string& g : gain_overrides)
    if (!dualhex::runner::override_gain(g, &sc, &error)) return bad_input("--gain '" + g + "': " + error);
  for (const std::string& c : config_overrides)
    if (!dualhex::runner::override_plugin_config(c, &sc, &error)) return bad_input("--config '" + c + "': " + error);
  VehicleVariant variant = sc.variant;
  if (vehicle == "imperfect") variant = VehicleVariant::kImperfect;
  if (vehicle == "nominal") variant = VehicleVariant::kNominal;
  dualhex::runner::RunResult result;
  if (!dualhex::runner::run_scenario(sc, variant, out_dir, &result, &error)) return bad_input(error);
  std::printf("%s\n", result.verdict.c_str());
  if (!quiet) std::printf("outputs: %s/trace.csv %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  return result.pass ? kExitPass : kExitFail;
}
