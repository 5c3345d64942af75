// _core.run and _core.batch: runner::run_scenario and runner::run_batch as dualhex-sim calls
// them, with the GIL released while they simulate. run() also takes every trace row in memory
// (runner::RunSinks): the doubles trace.csv is printed from, not the text read back.
#include <algorithm>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.h"
#include "runner/batch.h"
#include "runner/run.h"
#include "runner/scenario.h"
#include "runner/trace_writer.h"

namespace dualhex::python {
namespace {

namespace nb = nanobind;
using runner::Scenario;
using runner::VehicleVariant;
using TraceArray = nb::ndarray<nb::numpy, double, nb::ndim<2>, nb::c_contig>;

// The --vehicle choice of dualhex-sim; nullopt keeps the scenario's own variant.
std::optional<VehicleVariant> parse_vehicle(const std::optional<std::string>& vehicle) {
  if (!vehicle) return std::nullopt;
  if (*vehicle == "nominal") return VehicleVariant::kNominal;
  if (*vehicle == "imperfect") return VehicleVariant::kImperfect;
  throw nb::value_error(("vehicle '" + *vehicle + "' is not allowed; allowed: nominal, imperfect").c_str());
}

// rows (row-major, `cols` wide) as a (cols, rows) array: each column contiguous, so that
// dualhex.run's trace mapping hands out plain 1-D views.
TraceArray columns_of(const std::vector<double>& rows, size_t cols) {
  const size_t n = cols == 0 ? 0 : rows.size() / cols;
  double* data = new double[cols * n > 0 ? cols * n : 1];
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < cols; ++k) data[k * n + i] = rows[i * cols + k];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return TraceArray(data, {cols, n}, owner);
}

// One flight. Returns (summary as JSON text, pass, verdict line, trace columns x rows).
// Bad input: ValueError with the runner's message (nothing written). out_dir None: no files.
nb::tuple run(const Scenario& sc, const std::optional<std::string>& vehicle, const std::optional<std::string>& out_dir) {
  static const std::string header = runner::TraceWriter::header();
  const VehicleVariant variant = parse_vehicle(vehicle).value_or(sc.variant);
  runner::RunResult result;
  std::string error, internal;
  std::vector<double> rows;
  size_t cols = 0;
  // Room for the whole trace up front (a row per trace period and per step at most, the first
  // and the last), so the flight does not pause for reallocations; up to 128 MB, past which
  // the vector grows as it must.
  const double rate_hz = std::min(sc.trace_rate_hz, 1.0 / sc.timestep_s);
  const size_t columns = static_cast<size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  const double expected = (sc.duration_s * rate_hz + 2.0) * static_cast<double>(columns);
  rows.reserve(static_cast<size_t>(std::min(expected, 16.0 * 1024 * 1024)));
  runner::RunSinks sinks;
  sinks.write_files = out_dir.has_value();
  sinks.trace = [&](const std::vector<double>& row) {
    cols = row.size();
    rows.insert(rows.end(), row.begin(), row.end());
  };
  bool ok = false;
  {
    nb::gil_scoped_release release;
    // No exception may cross the released GIL into nanobind: it is turned into a message
    // here and raised once the GIL is held again.
    try {
      ok = runner::run_scenario(sc, variant, out_dir.value_or(""), &result, &error, sinks);
    } catch (const std::exception& e) {
      internal = e.what();
    } catch (...) {
      internal = "an exception that is not a std::exception";
    }
  }
  if (!internal.empty()) throw std::runtime_error("dualhex: internal error: " + internal);
  if (!ok) throw nb::value_error(error.c_str());
  TraceArray trace = columns_of(rows, cols);
  return nb::make_tuple(result.summary.dump(), result.pass, result.verdict, trace);
}

// runner::run_batch; returns (exit code 0/1/2 as dualhex-sim batch, error text).
nb::tuple batch(const std::vector<std::string>& inputs, const std::string& out_dir, int jobs, int shard_index,
                int shard_count, const std::optional<std::string>& vehicle, bool both_vehicles, bool quiet,
                bool traces) {
  runner::BatchOptions o;
  o.inputs = inputs;
  o.out_dir = out_dir;
  o.jobs = jobs;
  o.shard_index = shard_index;
  o.shard_count = shard_count;
  o.vehicle = parse_vehicle(vehicle);
  o.both_vehicles = both_vehicles;
  o.quiet = quiet;
  o.write_traces = traces;
  std::string error, internal;
  int rc = 2;
  {
    nb::gil_scoped_release release;
    try {
      rc = runner::run_batch(o, &error);
    } catch (const std::exception& e) {
      internal = e.what();
    } catch (...) {
      internal = "an exception that is not a std::exception";
    }
  }
  if (!internal.empty()) throw std::runtime_error("dualhex: internal error: " + internal);
  return nb::make_tuple(rc, error);
}

}  // namespace

void bind_run(nb::module_& m) {
  m.def("run", &run, nb::arg("scenario"), nb::arg("vehicle").none() = nb::none(), nb::arg("out_dir").none() = nb::none(),
        "runner::run_scenario: (summary JSON, pass, verdict, trace[columns, rows])");
  m.def("batch", &batch, nb::arg("inputs"), nb::arg("out_dir"), nb::arg("jobs") = 1, nb::arg("shard_index") = 1,
        nb::arg("shard_count") = 1, nb::arg("vehicle").none() = nb::none(), nb::arg("both_vehicles") = false,
        nb::arg("quiet") = true, nb::arg("traces") = true, "runner::run_batch: (exit code, error)");
}

}  // namespace dualhex::python
