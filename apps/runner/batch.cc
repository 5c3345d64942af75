#include "runner/batch.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <tinyxml2.h>

#include "runner/atomic_file.h"
#include "runner/run.h"

namespace dualhex::runner {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// The metrics batch.csv carries (all of them are in each run's summary.json).
const char* const kCsvMetrics[] = {"position_rms_m",     "position_max_m",          "attitude_rms_deg",
                                   "roll_pitch_max_deg", "max_frame_tilt_deg",      "hinge_limit_time_s",
                                   "rotor_saturation_fraction", "hover_thrust_ratio", "final_position_error_m"};

bool is_sweep_file(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return false;
  const tinyxml2::XMLElement* root = doc.RootElement();
  return root != nullptr && std::string(root->Name()) == "sweep";
}

// FNV-1a over the run list: shards of one list carry the same id, others do not.
std::string run_list_id(const std::vector<RunSpec>& runs) {
  unsigned long long h = 1469598103934665603ULL;
  auto mix = [&h](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;
  };
  for (const RunSpec& r : runs) {
    mix(r.name);
    mix(r.scenario.file);
    mix(variant_name(r.variant));
    for (const auto& [k, v] : r.params) {
      mix(k);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      mix(buf);
    }
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", h);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct Progress {
  std::mutex mutex;
  bool tty = ::isatty(2) != 0;
  size_t total = 0, done = 0, failed = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  void finished(const std::string& name, const std::string& status, double wall_s) {
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (status != "passed") ++failed;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = done > 0 ? elapsed / double(done) * double(total - done) : 0.0;
    if (tty) {
      std::fprintf(stderr, "\r[%zu/%zu] %zu failed, ETA %.0f s   ", done, total, failed, eta);
      if (done == total) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s %s (%.2f s), %zu failed, ETA %.0f s\n", done, total, status.c_str(),
                   name.c_str(), wall_s, failed, eta);
    }
    std::fflush(stderr);
  }
};

Json row_for(size_t index, const RunSpec& run, const RunResult* result, const std::string& error) {
  Json row;
  row["index"] = index;
  row["name"] = run.name;
  row["scenario"] = run.scenario.name;
  row["file"] = run.scenario.file;
  row["vehicle"] = variant_name(run.variant);
  row["seed"] = run.seed;
  Json params = Json::object();
  for (const auto& [k, v] : run.params) params[k] = v;
  row["params"] = params;
  if (result == nullptr) {
    row["pass"] = false;
    row["status"] = "error";
    row["error"] = error;
    row["metrics"] = Json::object();
    row["wall_time_s"] = 0.0;
    return row;
  }
  row["pass"] = result->pass;
  row["status"] = result->summary["status"];
  Json metrics = Json::object();
  for (const char* m : kCsvMetrics) metrics[m] = result->summary["metrics"][m];
  row["metrics"] = metrics;
  row["wall_time_s"] = result->summary["timing"]["wall_time_s"];
  return row;
}

bool write_outputs(const Json& batch, const fs::path& dir, std::string* error) {
  return write_file_atomically((dir / "batch.json").string(), batch.dump(2) + "\n", error) &&
         write_file_atomically((dir / "batch.csv").string(), batch_csv(batch), error);
}

void print_table(const Json& batch) {
  std::printf("%-32s %-9s %-9s %12s %10s %8s\n", "run", "vehicle", "status", "pos RMS mm", "tilt deg", "wall s");
  for (const Json& r : batch["runs"]) {
    const Json& m = r["metrics"];
    const double rms = m.contains("position_rms_m") ? m["position_rms_m"].get<double>() * 1e3 : 0.0;
    const double tilt = m.contains("max_frame_tilt_deg") ? m["max_frame_tilt_deg"].get<double>() : 0.0;
    std::printf("%-32s %-9s %-9s %12.3f %10.2f %8.2f\n", r["name"].get<std::string>().c_str(),
                r["vehicle"].get<std::string>().c_str(), r["status"].get<std::string>().c_str(), rms, tilt,
                r["wall_time_s"].get<double>());
  }
  std::printf("%zu runs, %zu passed\n", batch["runs"].size(),
              size_t(std::count_if(batch["runs"].begin(), batch["runs"].end(),
                                   [](const Json& r) { return r["pass"].get<bool>(); })));
}

}  // namespace

std::string batch_csv(const Json& batch) {
  std::vector<std::string> param_names = batch["param_names"].get<std::vector<std::string>>();
  std::ostringstream out;
  out << "index,name,scenario,vehicle,seed";
  for (const std::string& p : param_names) out << "," << csv_field(p);
  out << ",pass,status";
  for (const char* m : kCsvMetrics) out << "," << m;
  out << ",wall_time_s\n";
  for (const Json& r : batch["runs"]) {
    out << r["index"].get<size_t>() << "," << csv_field(r["name"]) << "," << csv_field(r["scenario"]) << ","
        << r["vehicle"].get<std::string>() << "," << r["seed"].get<unsigned long long>();
    for (const std::string& p : param_names)
      out << "," << (r["params"].contains(p) ? number(r["params"][p].get<double>()) : std::string());
    out << "," << (r["pass"].get<bool>() ? "true" : "false") << "," << r["status"].get<std::string>();
    for (const char* m : kCsvMetrics)
      out << "," << (r["metrics"].contains(m) && r["metrics"][m].is_number() ? number(r["metrics"][m].get<double>()) : "");
    out << "," << number(r["wall_time_s"].get<double>()) << "\n";
  }
  return out.str();
}

bool expand_inputs(const BatchOptions& o, std::vector<RunSpec>* runs, std::string* error) {
  for (const std::string& path : o.inputs) {
    if (is_sweep_file(path)) {
      Sweep sweep;
      if (!load_sweep(path, &sweep, error) || !expand_sweep(sweep, runs, error)) return false;
      continue;
    }
    Scenario sc;
    if (!load_scenario(path, &sc, error)) return false;
    std::vector<VehicleVariant> variants;
    if (o.both_vehicles) variants = {VehicleVariant::kNominal, VehicleVariant::kImperfect};
    else variants = {o.vehicle ? *o.vehicle : sc.variant};
    for (VehicleVariant v : variants) {
      RunSpec run;
      run.scenario = sc;
      run.variant = v;
      run.name = o.both_vehicles ? sc.name + "." + variant_name(v) : sc.name;
      runs->push_back(std::move(run));
    }
  }
  std::set<std::string> names;
  for (const RunSpec& r : *runs)
    if (!names.insert(r.name).second) {
      *error = "run name '" + r.name + "' appears twice in the batch (scenario names must be unique; " + r.scenario.file + ")";
      return false;
    }
  return true;
}

int run_batch(const BatchOptions& o, std::string* error) {
  if (o.jobs < 1 || o.jobs > 256) {
    *error = "-j " + std::to_string(o.jobs) + " is out of range; allowed: [1, 256]";
    return 2;
  }
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    *error = "--shard " + std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count) +
             " is out of range; allowed: I/N with 1 <= I <= N";
    return 2;
  }
  std::vector<RunSpec> all;
  if (!expand_inputs(o, &all, error)) return 2;
  if (all.empty()) {
    *error = "no runs: give scenario or sweep files";
    return 2;
  }
  if (!prepare_output_dir(o.out_dir, error)) return 2;
  std::vector<size_t> mine;  // strided slices: every shard gets a mix of the list
  for (size_t i = 0; i < all.size(); ++i)
    if (int(i % size_t(o.shard_count)) == o.shard_index - 1) mine.push_back(i);

  std::vector<Json> rows(mine.size());
  std::vector<std::string> errors(mine.size());
  std::vector<char> internal(mine.size(), 0);  // the run threw: not bad input, a failed run
  std::atomic<size_t> next{0};
  ModelCache models;  // each model file compiled once for all the runs
  Progress progress;
  progress.total = mine.size();
  auto worker = [&]() {
    for (size_t k = next++; k < mine.size(); k = next++) {
      const RunSpec& run = all[mine[k]];
      RunResult result;
      std::string err;
      bool ok = false;
      try {
        if (o.before_run) o.before_run(run);
        ok = run_scenario(run.scenario, run.variant, (fs::path(o.out_dir) / run.name).string(), &result, &err,
                          RunSinks{nullptr, nullptr, true, &models, o.write_traces});
      } catch (const std::exception& e) {
        err = std::string("internal error: ") + e.what();
        internal[k] = 1;
      } catch (...) {
        err = "internal error: an exception that is not a std::exception";
        internal[k] = 1;
      }
      rows[k] = row_for(mine[k], run, ok ? &result : nullptr, err);
      errors[k] = ok ? "" : err;
      progress.finished(run.name, rows[k]["status"], rows[k]["wall_time_s"]);
    }
  };
  std::vector<std::thread> threads;
  const int n_threads = std::min<int>(o.jobs, int(mine.size()));
  for (int t = 0; t < n_threads; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();

  std::set<std::string> param_names;
  for (const RunSpec& r : all)
    for (const auto& [k, v] : r.params) param_names.insert(k);
  Json batch;
  batch["run_list_id"] = run_list_id(all);
  batch["runs_total"] = all.size();
  batch["shard"] = {o.shard_index, o.shard_count};
  batch["param_names"] = std::vector<std::string>(param_names.begin(), param_names.end());
  batch["runs"] = rows;
  if (!write_outputs(batch, o.out_dir, error)) return 2;
  if (!o.quiet) print_table(batch);
  bool bad_input = false, all_pass = true;
  for (size_t k = 0; k < rows.size(); ++k) {
    if (!errors[k].empty()) {
      std::fprintf(stderr, "dualhex-sim: error: run %s: %s\n", rows[k]["name"].get<std::string>().c_str(), errors[k].c_str());
      bad_input = bad_input || !internal[k];
    }
    all_pass = all_pass && rows[k]["pass"].get<bool>();
  }
  if (bad_input) {
    *error = "some runs had bad input (above)";
    return 2;
  }
  return all_pass ? 0 : 1;
}

bool merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir, std::string* error) {
  Json merged;
  std::vector<Json> rows;
  std::set<int> shards_seen;
  for (const std::string& dir : dirs) {
    const fs::path file = fs::path(dir) / "batch.json";
    std::ifstream in(file);
    if (!in) {
      *error = file.string() + ": cannot read (is " + dir + " a batch or shard output folder?)";
      return false;
    }
    Json b;
    try {
      b = Json::parse(in);
    } catch (const std::exception& e) {
      *error = file.string() + ": not valid JSON: " + e.what();
      return false;
    }
    if (!b.contains("run_list_id") || !b.contains("runs") || !b.contains("shard")) {
      *error = file.string() + ": lacks run_list_id, shard or runs: not written by dualhex-sim batch";
      return false;
    }
    if (merged.is_null()) {
      merged = b;
      merged["runs"] = Json::array();
    } else if (b["run_list_id"] != merged["run_list_id"] || b["runs_total"] != merged["runs_total"]) {
      *error = file.string() + ": run list " + b["run_list_id"].get<std::string>() + " does not match " +
               merged["run_list_id"].get<std::string>() + " of " + dirs.front() + " (shards of different batches)";
      return false;
    }
    const int shard = b["shard"][0].get<int>();
    if (!shards_seen.insert(shard).second) {
      *error = file.string() + ": shard " + std::to_string(shard) + " given twice";
      return false;
    }
    for (const Json& r : b["runs"]) rows.push_back(r);
  }
  if (merged.is_null()) {
    *error = "no shard folders given";
    return false;
  }
  std::sort(rows.begin(), rows.end(), [](const Json& a, const Json& b) { return a["index"] < b["index"]; });
  const size_t total = merged["runs_total"].get<size_t>();
  std::string missing;
  size_t k = 0;
  for (size_t i = 0; i < total; ++i) {
    if (k < rows.size() && rows[k]["index"].get<size_t>() == i) {
      ++k;
      if (k < rows.size() && rows[k]["index"].get<size_t>() == i) {
        *error = "run " + std::to_string(i) + " appears in two shards";
        return false;
      }
    } else if (missing.size() < 200) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
  }
  if (!missing.empty()) {
    *error = "runs missing from the shards (index): " + missing + "; expected " + std::to_string(total) + " runs";
    return false;
  }
  merged["shard"] = {1, 1};
  merged["runs"] = rows;
  if (!prepare_output_dir(out_dir, error)) return false;
  return write_outputs(merged, out_dir, error);
}

}  // namespace dualhex::runner
