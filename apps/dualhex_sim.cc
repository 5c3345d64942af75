// dualhex-sim: headless simulation of dual-frame hexacopter scenarios.
//   dualhex-sim run SCENARIO.xml --out DIR [--vehicle nominal|imperfect]
//   dualhex-sim check SCENARIO.xml...      (parse and validate only)
//   dualhex-sim gains                      (list the tunable gains and their ranges)
// Exit codes: 0 every expectation holds, 1 an expectation failed or the flight diverged,
// 2 bad input (file, field or option), with a message naming it; nothing is written then.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "runner/run.h"
#include "runner/scenario.h"

namespace {

using dualhex::runner::Scenario;
using dualhex::runner::VehicleVariant;

constexpr int kExitPass = 0, kExitFail = 1, kExitBadInput = 2;

int bad_input(const std::string& msg) {
  std::cerr << "dualhex-sim: error: " << msg << "\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dualhex-sim: headless simulator of the dual-frame hexacopter (MuJoCo 2.2.2).\n"
      "Exit codes: 0 pass, 1 an expectation failed or the flight diverged, 2 bad input."};
  app.require_subcommand(1);

  std::string scenario_path, out_dir, vehicle = "";
  CLI::App* run = app.add_subcommand("run", "Fly one scenario; write DIR/trace.csv and DIR/summary.json");
  run->add_option("scenario", scenario_path, "Scenario file (scenarios/README.md)")->required();
  run->add_option("--out,-o", out_dir, "Output directory (created if missing)")->required();
  run->add_option("--vehicle", vehicle, "nominal or imperfect (overrides the scenario's <vehicle variant>)")
      ->check(CLI::IsMember({"nominal", "imperfect"}));
  bool quiet = false;
  run->add_flag("--quiet,-q", quiet, "Print only the verdict line");

  std::vector<std::string> check_paths;
  CLI::App* check = app.add_subcommand("check", "Parse and validate scenario files without flying them");
  check->add_option("scenarios", check_paths, "Scenario files")->required();

  CLI::App* gains = app.add_subcommand("gains", "List the controller gains a scenario may override");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  if (*gains) {
    for (const auto& g : dualhex::runner::gain_fields())
      std::printf("%-40s [%g, %g] %s\n", g.name.c_str(), g.min, g.max, g.unit.c_str());
    return kExitPass;
  }
  if (*check) {
    int rc = kExitPass;
    for (const std::string& path : check_paths) {
      Scenario sc;
      std::string error;
      if (!dualhex::runner::load_scenario(path, &sc, &error)) {
        std::cerr << "dualhex-sim: error: " << error << "\n";
        rc = kExitBadInput;
      } else {
        std::printf("ok %s (%s)\n", path.c_str(), sc.name.c_str());
      }
    }
    return rc;
  }

  Scenario sc;
  std::string error;
  if (!dualhex::runner::load_scenario(scenario_path, &sc, &error)) return bad_input(error);
  VehicleVariant variant = sc.variant;
  if (vehicle == "imperfect") variant = VehicleVariant::kImperfect;
  if (vehicle == "nominal") variant = VehicleVariant::kNominal;
  dualhex::runner::RunResult result;
  if (!dualhex::runner::run_scenario(sc, variant, out_dir, &result, &error)) return bad_input(error);
  std::printf("%s\n", result.verdict.c_str());
  if (!quiet) std::printf("outputs: %s/trace.csv %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  return result.pass ? kExitPass : kExitFail;
}
