// Batch runner, sweeps, shards and merge (apps/runner/batch.h, sweep.h).
// Known answers: byte equality of outputs (the determinism contract), the physics of a
// heavier vehicle (hover thrust = new m g), and the sweep's own definition of its samples.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "runner/batch.h"
#include "runner/model_loader.h"
#include "runner/run.h"
#include "runner/sweep.h"

namespace fs = std::filesystem;
using namespace dualhex::runner;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

// batch.csv without its last column (wall time, the one value that differs between runs).
std::string without_wall_time(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

std::string summary_without_timing(const fs::path& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(read(p));
  j.erase("timing");
  return j.dump();
}

class BatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualhex_batch_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string model = std::string(DUALHEX_SOURCE_DIR) + "/models/scene.xml";
    // Two short flights: a hover with a push, and a yaw turn.
    write(dir_ / "hover.xml", "<scenario name=\"hover\"><model file=\"" + model + "\"/>"
          "<simulation duration=\"3\" settle_time=\"2\"/><initial position=\"0 0 1.5\"/>"
          "<reference><setpoint position=\"0 0 1.5\"/></reference>"
          "<push start=\"1\" duration=\"0.3\" force=\"1 0 0\"/>"
          "<expect metric=\"max_frame_tilt_deg\" max=\"20\"/></scenario>");
    write(dir_ / "yaw.xml", "<scenario name=\"yaw\"><model file=\"" + model + "\"/>"
          "<simulation duration=\"2\"/><initial position=\"0 0 1.5\"/>"
          "<reference><setpoint position=\"0 0 1.5\"/><attitude><key t=\"0\" roll=\"0\" pitch=\"0\" yaw=\"0\"/>"
          "<key t=\"1.5\" roll=\"0\" pitch=\"0\" yaw=\"90\"/></attitude></reference></scenario>");
    write(dir_ / "mass.xml", "<sweep name=\"mass\" scenario=\"hover.xml\" mode=\"grid\">"
          "<param name=\"vehicle.mass_scale\" values=\"0.9 1.1\"/></sweep>");
    write(dir_ / "random.xml", "<sweep name=\"rnd\" scenario=\"hover.xml\" mode=\"random\" seed=\"7\" samples=\"3\">"
          "<param name=\"vehicle.C_L_scale\" min=\"0.97\" max=\"1.03\"/>"
          "<param name=\"initial.roll_deg\" min=\"-2\" max=\"2\"/></sweep>");
  }
  void TearDown() override { fs::remove_all(dir_); }

  BatchOptions options(const std::string& out, int jobs) const {
    BatchOptions o;
    o.inputs = {(dir_ / "hover.xml").string(), (dir_ / "yaw.xml").string(), (dir_ / "mass.xml").string(),
                (dir_ / "random.xml").string()};
    o.out_dir = (dir_ / out).string();
    o.jobs = jobs;
    o.quiet = true;
    return o;
  }

  fs::path dir_;
};

// Results are bitwise identical whatever the thread count: every trace.csv byte for byte,
// every summary.json but its timing object.
TEST_F(BatchTest, OneAndTwoThreadsGiveByteIdenticalOutputs) {
  std::string error;
  ASSERT_EQ(run_batch(options("j1", 1), &error), 0) << error;
  ASSERT_EQ(run_batch(options("j2", 2), &error), 0) << error;
  const std::vector<std::string> runs = {"hover", "yaw", "mass_0000", "mass_0001", "rnd_0000", "rnd_0001", "rnd_0002"};
  for (const std::string& r : runs) {
    const std::string a = read(dir_ / "j1" / r / "trace.csv"), b = read(dir_ / "j2" / r / "trace.csv");
    ASSERT_GT(a.size(), 1000u) << r;
    EXPECT_TRUE(a == b) << r << ": trace.csv differs between -j1 and -j2";
    EXPECT_EQ(summary_without_timing(dir_ / "j1" / r / "summary.json"),
              summary_without_timing(dir_ / "j2" / r / "summary.json")) << r;
  }
  EXPECT_EQ(without_wall_time(read(dir_ / "j1" / "batch.csv")), without_wall_time(read(dir_ / "j2" / "batch.csv")));
}

// A batch compiles each model once and copies it for every run (ModelCache); its runs must be
// the runs dualhex-sim run makes alone, which compile the file: the same trace.csv bytes.
TEST_F(BatchTest, BatchRunsEqualLoneRuns) {
  std::string error;
  ASSERT_EQ(run_batch(options("batch", 1), &error), 0) << error;
  for (const std::string& r : {"hover", "yaw"}) {
    Scenario sc;
    ASSERT_TRUE(load_scenario((dir_ / (r + ".xml")).string(), &sc, &error)) << error;
    RunResult result;
    ASSERT_TRUE(run_scenario(sc, VehicleVariant::kNominal, (dir_ / ("lone_" + r)).string(), &result, &error)) << error;
    EXPECT_TRUE(read(dir_ / "batch" / r / "trace.csv") == read(dir_ / ("lone_" + r) / "trace.csv")) << r;
  }
}

// --no-trace (BatchOptions::write_traces = false): no trace.csv anywhere, and the same
// summaries and tables as a batch that writes them.
TEST_F(BatchTest, NoTraceWritesTheSameSummariesOnly) {
  std::string error;
  ASSERT_EQ(run_batch(options("traced", 2), &error), 0) << error;
  BatchOptions o = options("summaries", 2);
  o.write_traces = false;
  ASSERT_EQ(run_batch(o, &error), 0) << error;
  for (const std::string& r : {"hover", "yaw", "mass_0000", "rnd_0002"}) {
    EXPECT_FALSE(fs::exists(dir_ / "summaries" / r / "trace.csv")) << r;
    EXPECT_EQ(summary_without_timing(dir_ / "traced" / r / "summary.json"),
              summary_without_timing(dir_ / "summaries" / r / "summary.json")) << r;
  }
  EXPECT_EQ(without_wall_time(read(dir_ / "traced" / "batch.csv")), without_wall_time(read(dir_ / "summaries" / "batch.csv")));
}

// An exception inside one run (injected before it starts) costs that run only: the batch
// finishes the others, writes its table with the failed run's row ("error", "internal
// error: ..."), and exits 1 (a failed run), not 2 (bad input), never with a crash.
TEST_F(BatchTest, AnExceptionInOneRunKeepsTheBatchTable) {
  BatchOptions o = options("throw", 2);
  o.before_run = [](const RunSpec& run) {
    if (run.name == "yaw") throw std::runtime_error("injected by the test");
  };
  std::string error;
  EXPECT_EQ(run_batch(o, &error), 1) << error;
  const std::string csv = read(dir_ / "throw" / "batch.csv");
  EXPECT_NE(csv.find(",yaw,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",hover,"), std::string::npos) << csv;
  const nlohmann::json b = nlohmann::json::parse(read(dir_ / "throw" / "batch.json"));
  int errors = 0, passed = 0;
  for (const auto& r : b["runs"]) {
    if (r["name"] == "yaw") {
      EXPECT_EQ(r["status"], "error");
      EXPECT_NE(r["error"].get<std::string>().find("internal error: injected by the test"), std::string::npos);
      ++errors;
    } else if (r["pass"].get<bool>()) {
      ++passed;
    }
  }
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(passed, 6);  // hover, the two mass samples and the three random ones
}

// Two shards merged equal the unsharded batch; merging the wrong things is a clear error.
TEST_F(BatchTest, ShardsMergeToTheUnshardedBatch) {
  std::string error;
  ASSERT_EQ(run_batch(options("all", 2), &error), 0) << error;
  BatchOptions s1 = options("s1", 1), s2 = options("s2", 1);
  s1.shard_index = 1; s1.shard_count = 2;
  s2.shard_index = 2; s2.shard_count = 2;
  ASSERT_EQ(run_batch(s1, &error), 0) << error;
  ASSERT_EQ(run_batch(s2, &error), 0) << error;
  ASSERT_TRUE(merge_batches({(dir_ / "s2").string(), (dir_ / "s1").string()}, (dir_ / "merged").string(), &error)) << error;
  EXPECT_EQ(without_wall_time(read(dir_ / "merged" / "batch.csv")), without_wall_time(read(dir_ / "all" / "batch.csv")));
  // Each run is in exactly one shard, and its trace equals the unsharded one.
  for (const std::string& r : {"hover", "yaw", "mass_0000", "rnd_0002"}) {
    const bool in1 = fs::exists(dir_ / "s1" / r), in2 = fs::exists(dir_ / "s2" / r);
    EXPECT_NE(in1, in2) << r;
    EXPECT_TRUE(read(dir_ / (in1 ? "s1" : "s2") / r / "trace.csv") == read(dir_ / "all" / r / "trace.csv")) << r;
  }
  // A missing shard names the missing runs.
  EXPECT_FALSE(merge_batches({(dir_ / "s1").string()}, (dir_ / "m2").string(), &error));
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir_ / "m2" / "batch.csv"));
  // The same shard twice.
  EXPECT_FALSE(merge_batches({(dir_ / "s1").string(), (dir_ / "s1").string()}, (dir_ / "m3").string(), &error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
  // A shard of another run list.
  BatchOptions other = options("other", 1);
  other.inputs.pop_back();
  other.shard_index = 2; other.shard_count = 2;
  ASSERT_EQ(run_batch(other, &error), 0) << error;
  EXPECT_FALSE(merge_batches({(dir_ / "s1").string(), (dir_ / "other").string()}, (dir_ / "m4").string(), &error));
  EXPECT_NE(error.find("does not match"), std::string::npos) << error;
  // Not a batch folder.
  EXPECT_FALSE(merge_batches({dir_.string()}, (dir_ / "m5").string(), &error));
  EXPECT_NE(error.find("batch.json"), std::string::npos) << error;
}

// A heavier vehicle hovers with a larger thrust sum, close to its new m g: the thrust ratio
// against the nominal m g equals the mass scale. 0.5 %: the push at t = 1 s is over by the
// settle time (2 s), and the residual transient is well below that.
TEST_F(BatchTest, MassSweepHoversAtTheNewWeight) {
  std::string error;
  BatchOptions o = options("mass", 2);
  o.inputs = {(dir_ / "mass.xml").string()};
  ASSERT_EQ(run_batch(o, &error), 0) << error;
  const nlohmann::json b = nlohmann::json::parse(read(dir_ / "mass" / "batch.json"));
  ASSERT_EQ(b["runs"].size(), 2u);
  for (const auto& r : b["runs"]) {
    const double scale = r["params"]["vehicle.mass_scale"];
    EXPECT_NEAR(r["metrics"]["hover_thrust_ratio"].get<double>(), scale, 0.005 * scale) << r["name"];
  }
  const std::string csv = read(dir_ / "mass" / "batch.csv");
  EXPECT_NE(csv.find("vehicle.mass_scale"), std::string::npos);
  EXPECT_NE(csv.find(",0.9,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1.1,"), std::string::npos) << csv;
}

// A random sample depends only on (seed, index): the same seed reproduces it, more samples
// do not change the first ones, another seed changes them; values stay within [min, max].
TEST_F(BatchTest, RandomSamplesAreReproducible) {
  Sweep s;
  std::string error;
  ASSERT_TRUE(load_sweep((dir_ / "random.xml").string(), &s, &error)) << error;
  std::vector<RunSpec> a, b, c;
  ASSERT_TRUE(expand_sweep(s, &a, &error)) << error;
  s.samples = 6;
  ASSERT_TRUE(expand_sweep(s, &b, &error)) << error;
  s.seed = 8;
  ASSERT_TRUE(expand_sweep(s, &c, &error)) << error;
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 6u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].params, b[i].params) << i;
    EXPECT_NE(a[i].params.at("vehicle.C_L_scale"), c[i].params.at("vehicle.C_L_scale")) << i;
    const double cl = a[i].params.at("vehicle.C_L_scale");
    EXPECT_GE(cl, 0.97);
    EXPECT_LE(cl, 1.03);
    for (double k : a[i].scenario.imperfections.C_L_scale) EXPECT_EQ(k, cl);
  }
}

// Bad sweep files are rejected with file, line and field.
TEST_F(BatchTest, BadSweepsNameTheField) {
  struct Case { const char* text; const char* expect; };
  const Case cases[] = {
      {"<sweep name=\"x\" scenario=\"hover.xml\"><param name=\"vehicle.wings\" values=\"1\"/></sweep>", "param/name"},
      {"<sweep name=\"x\" scenario=\"hover.xml\"><param name=\"vehicle.mass_scale\" values=\"3\"/></sweep>", "param/values"},
      {"<sweep name=\"x\" scenario=\"hover.xml\" mode=\"random\"><param name=\"vehicle.mass_scale\" min=\"1\" max=\"1.1\"/></sweep>", "sweep/samples"},
      {"<sweep name=\"x\" scenario=\"nope.xml\"><param name=\"vehicle.mass_scale\" values=\"1\"/></sweep>", "sweep/scenario"},
      {"<sweep name=\"x\" scenario=\"hover.xml\" colour=\"red\"><param name=\"vehicle.mass_scale\" values=\"1\"/></sweep>", "sweep/colour"},
      {"<sweep name=\"x\" scenario=\"hover.xml\"></sweep>", "sweep/param"},
      {"<sweep name=\"x\" scenario=\"hover.xml\"><param name=\"gain.body.kp_position.x\" values=\"-1\"/></sweep>", "param/values"},
      {"<sweep name=\"x\" scenario=\"hover.xml\"><param", "malformed XML"},
  };
  for (const Case& c : cases) {
    write(dir_ / "bad.xml", c.text);
    Sweep s;
    std::string error;
    EXPECT_FALSE(load_sweep((dir_ / "bad.xml").string(), &s, &error)) << c.text;
    EXPECT_NE(error.find("bad.xml"), std::string::npos) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "want '" << c.expect << "' in: " << error;
  }
  BatchOptions o = options("bad", 1);
  o.shard_index = 3;
  o.shard_count = 2;
  std::string error;
  EXPECT_EQ(run_batch(o, &error), 2);
  EXPECT_NE(error.find("--shard"), std::string::npos) << error;
}

}  // namespace

namespace {
// The batch's model cache (model_loader.h) hands out copies equal to a fresh compile: every
// byte of the model's buffer and of its sizes (mjModel's arrays all live in the buffer), the
// timestep as asked; another plugin config is another model; a failed load is not kept.
TEST(ModelCache, CopiesEqualAFreshCompile) {
  const std::string scene = std::string(DUALHEX_SOURCE_DIR) + "/models/scene.xml";
  std::string error;
  ModelCache cache;
  mjModel* fresh = load_model(scene, 0.001, &error);
  ASSERT_NE(fresh, nullptr) << error;
  for (int k = 0; k < 2; ++k) {  // the first load compiles, the second copies
    mjModel* m = cache.load(scene, 0.001, &error);
    ASSERT_NE(m, nullptr) << error;
    EXPECT_EQ(m->nbuffer, fresh->nbuffer);
    EXPECT_EQ(m->nq, fresh->nq);
    EXPECT_EQ(m->nplugin, fresh->nplugin);
    EXPECT_EQ(std::memcmp(m->buffer, fresh->buffer, static_cast<size_t>(fresh->nbuffer)), 0) << "load " << k;
    mj_deleteModel(m);
  }
  // Compiled at each timestep (the plugin's delay lines are sized from it): at 2 ms the 1 kHz
  // frame loop of the file is refused, naming the key; with the loops at 500 Hz it compiles.
  EXPECT_EQ(cache.load(scene, 0.002, &error), nullptr);
  EXPECT_NE(error.find("config key 'frame_rate' = 1000 is out of range; allowed: (0, 500] Hz"), std::string::npos)
      << error;
  error.clear();
  mjModel* coarse = cache.load(scene, 0.002, &error, {{"frame_rate", "500"}});
  ASSERT_NE(coarse, nullptr) << error;
  EXPECT_EQ(coarse->opt.timestep, 0.002);
  mj_deleteModel(coarse);
  // tau_esc is a dualhex.vehicle config key: the cache must not hand out the default model.
  mjModel* edited = cache.load(scene, 0.001, &error, {{"tau_esc", "0.01"}});
  ASSERT_NE(edited, nullptr) << error;
  EXPECT_NE(std::memcmp(edited->buffer, fresh->buffer, static_cast<size_t>(fresh->nbuffer)), 0);
  mj_deleteModel(edited);
  mj_deleteModel(fresh);
  error.clear();
  EXPECT_EQ(cache.load("/nonexistent/model.xml", 0.001, &error), nullptr);
  EXPECT_NE(error.find("/nonexistent/model.xml"), std::string::npos) << error;
}
}  // namespace
