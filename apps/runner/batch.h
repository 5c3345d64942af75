// Batches: many runs (scenario files and sweep samples) N at a time in threads of one
// process, each with its own mjModel/mjData; one table of results. Sharding splits the run
// list for clusters, and merge joins the shards' tables again.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/sweep.h"

namespace dualhex::runner {

struct BatchOptions {
  std::vector<std::string> inputs;   // scenario files and sweep files (root element <sweep>)
  std::string out_dir;
  int jobs = 1;
  int shard_index = 1, shard_count = 1;  // run the shard_index-th of shard_count slices (1-based)
  std::optional<VehicleVariant> vehicle; // overrides the scenarios' variant (not sweep samples)
  bool both_vehicles = false;            // each plain scenario on the nominal and the imperfect vehicle
  bool quiet = false;                    // no final table
  // false: each run writes summary.json only. A 30 s paper circle's trace.csv is 2.8 MB, so a
  // 1000-run Monte Carlo keeps 2.8 GB of traces; the metrics and batch tables are the same.
  bool write_traces = true;
  // Called before each run in its worker (tests inject a failure with it: an exception from
  // a run must cost that run only, never the batch's table).
  std::function<void(const RunSpec&)> before_run;
};

// The full, ordered run list of the inputs (before sharding). Names are unique.
bool expand_inputs(const BatchOptions& o, std::vector<RunSpec>* runs, std::string* error);

// Runs the batch; writes DIR/<name>/{trace.csv,summary.json} (trace.csv unless write_traces is
// false), DIR/batch.csv, DIR/batch.json.
// Returns the exit code: 0 all passed, 1 a run failed or diverged, 2 bad input (*error set).
int run_batch(const BatchOptions& o, std::string* error);

// Joins shard outputs into OUT/batch.csv and OUT/batch.json. False with *error when a shard
// is missing, duplicated, or from another run list.
bool merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir, std::string* error);

// batch.csv from the rows of batch.json (one function, so merged and unsharded tables agree).
std::string batch_csv(const nlohmann::ordered_json& batch);

}  // namespace dualhex::runner
