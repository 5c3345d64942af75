// Runs a scenario to the end: streams trace.csv, accumulates the metrics, checks the
// expectations and writes summary.json (both atomically, in OUT_DIR).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/scenario.h"
#include "runner/simulation.h"

namespace dualhex::runner {

struct RunResult {
  bool pass = false;
  bool diverged = false;
  nlohmann::ordered_json summary;
  std::string verdict;  // one line for the terminal
};

// Called after each physics step (e.g. the renderer grabbing frames); may be empty.
using StepObserver = std::function<void(Simulation&)>;

// Each trace row's values (TraceWriter::header() order, TraceWriter::row()): the doubles
// trace.csv is printed from. The vector is reused: copy what you keep.
using TraceSink = std::function<void(const std::vector<double>& row)>;

// What a caller receives besides, or instead of, the files (the Python bindings).
struct RunSinks {
  StepObserver observer;     // may be empty
  TraceSink trace;           // may be empty
  bool write_files = true;   // false: out_dir is not used; nothing is written
  ModelCache* models = nullptr;  // a batch's compiled models (model_loader.h); null: compile the file
  bool write_trace = true;   // false: summary.json only (with write_files); metrics are the same
};

// Returns false with *error on bad input (nothing written then). A flight that fails its
// expectations or diverges is a successful run with pass == false.
bool run_scenario(const Scenario& sc, VehicleVariant variant, const std::string& out_dir, RunResult* result,
                  std::string* error, const RunSinks& sinks);
inline bool run_scenario(const Scenario& sc, VehicleVariant variant, const std::string& out_dir, RunResult* result,
                         std::string* error, const StepObserver& observer = nullptr) {
  return run_scenario(sc, variant, out_dir, result, error, RunSinks{observer, nullptr, true});
}

const char* variant_name(VehicleVariant v);

}  // namespace dualhex::runner
