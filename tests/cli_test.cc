// The executables as a user meets them: bad input of every kind gives exit code 2, a message
// naming the file (and field), and no output; usage errors likewise; a killed run leaves no
// summary.json claiming success; the same inputs give byte-identical outputs run after run.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const std::string kSim = DUALHEX_SIM_BIN;
const std::string kRender = DUALHEX_RENDER_BIN;
const fs::path kSource = DUALHEX_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string err;
};

// Runs a shell command, capturing stderr; returns the exit code.
Result run(const std::string& cmd) {
  const fs::path err = fs::temp_directory_path() / ("dualhex_cli_err_" + std::to_string(::getpid()));
  const int status = std::system((cmd + " >/dev/null 2>" + err.string() + " </dev/null").c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  fs::remove(err);
  return r;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("dualhex_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// Every broken scenario file and every scenario on a broken model: exit 2, a message that
// names the broken file, and no output folder created. (The parser's messages are checked
// field by field in scenario_parser_test; the models' in plugin_test.)
TEST(CliBadInput, EveryCorpusFileExitsTwoAndWritesNothing) {
  int files = 0;
  for (const char* folder : {"scenarios", "model_scenarios"}) {
    for (const auto& entry : fs::directory_iterator(kSource / "tests" / "bad_inputs" / folder)) {
      if (entry.path().extension() != ".xml") continue;
      ++files;
      const fs::path out = temp_dir("bad");
      const Result r = run(kSim + " run " + entry.path().string() + " --out " + out.string());
      EXPECT_EQ(r.code, 2) << entry.path() << "\n" << r.err;
      EXPECT_FALSE(fs::exists(out)) << entry.path() << ": output folder created for bad input";
      const std::string named = std::string(folder) == "model_scenarios"
                                    ? "models/" + entry.path().filename().string()
                                    : entry.path().filename().string();
      EXPECT_NE(r.err.find(named), std::string::npos) << "message does not name " << named << ":\n" << r.err;
      EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
      // `check` finds it too (it loads the model and starts the plugin), with the same message.
      const Result c = run(kSim + " check " + entry.path().string());
      EXPECT_EQ(c.code, 2) << "check: " << entry.path() << "\n" << c.err;
      EXPECT_NE(c.err.find(named), std::string::npos) << "check does not name " << named << ":\n" << c.err;
      fs::remove_all(out);
    }
  }
  EXPECT_GE(files, 62);  // the corpus: 50 scenario files + 12 model variants
}

// A model the plugin refuses: the reason once in stderr (issue 24 item 8; MuJoCo used to
// print it twice after "plugin->init failed"), with the file, the instance, the key and the range.
TEST(CliBadInput, PluginReasonAppearsOnce) {
  struct Case {
    const char* file;
    std::string reason;
  };
  const Case cases[] = {
      {"negative_time_constant", "plugin 'dualhex.vehicle', instance 'dualhex': config key 'tau_esc' = -0.006 is out of "
                                 "range; allowed: [0, 1] s"},
  };
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  for (const Case& c : cases) {
    const fs::path scenario = kSource / "tests" / "bad_inputs" / "model_scenarios" / (std::string(c.file) + ".xml");
    const fs::path out = temp_dir("once");
    for (const std::string& cmd : {kSim + " check " + scenario.string(),
                                   kSim + " run " + scenario.string() + " --out " + out.string()}) {
      const Result r = run(cmd);
      EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
      EXPECT_EQ(count(r.err, c.reason), 1) << cmd << "\n" << r.err;
      EXPECT_EQ(count(r.err, "config key '"), 1) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find("models/" + std::string(c.file) + ".xml"), std::string::npos) << r.err;
    }
    fs::remove_all(out);
  }
}

// Usage errors are bad input too (exit 2), the same way in both executables.
TEST(CliBadInput, UsageErrorsExitTwo) {
  const std::string circle = (kSource / "scenarios" / "paper_circle.xml").string();
  const std::string cases[] = {
      kSim,                                           // no subcommand
      kSim + " fly " + circle,                        // unknown subcommand
      kSim + " run " + circle,                        // missing --out
      kSim + " run " + circle + " --out /tmp/x --colour red",  // unknown flag
      kSim + " run " + circle + " --out /tmp/x --vehicle broken",  // bad value
      kSim + " run /nonexistent.xml --out /tmp/x",    // missing file
      kSim + " batch " + circle + " --out /tmp/x -j 0",
      kSim + " batch " + circle + " --out /tmp/x --shard 3/2",
      kSim + " merge /nonexistent --out /tmp/x",
      kSim + " run " + circle + " --out /tmp/x --config tau_esc=",  // an empty value would fly the default
      kRender,
      kRender + " " + circle,                          // no -o
      kRender + " " + circle + " -o /tmp/x.mp4 --preset ultra",
      kRender + " " + circle + " -o /tmp/x.mp4 --width -5",
      kRender + " /nonexistent.xml -o /tmp/x.mp4",
  };
  for (const std::string& c : cases) EXPECT_EQ(run(c).code, 2) << c;
}

// An output folder that cannot be written: exit 2 naming it, before flying.
TEST(CliBadInput, UnwritableOutputDirectory) {
  const std::string circle = (kSource / "scenarios" / "paper_circle.xml").string();
  for (const std::string& c : {kSim + " run " + circle + " --out /proc/dualhex_out",
                               kSim + " batch " + circle + " --out /proc/dualhex_out",
                               kRender + " " + circle + " -o /proc/dualhex_out/x.mp4"}) {
    const Result r = run(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.err;
    EXPECT_NE(r.err.find("/proc/dualhex_out"), std::string::npos) << r.err;
  }
}

// --config KEY=VALUE sets a config key of the model's plugin instance: a value out of range, an
// unknown key or a malformed pair exits 2 with the plugin's (or the parser's) message and writes
// nothing; the file's own value written again changes nothing (same bytes); another value
// changes the flight and the summary records it.
TEST(CliPluginConfig, OverridesTheModelsInstance) {
  const std::string file = (kSource / "scenarios" / "tilted_hover_roll.xml").string();
  struct Bad {
    std::string arg, says;
  };
  for (const Bad& c : {Bad{"tau_esc=-1", "allowed: [0, 1] s"}, Bad{"no_such_key=1", "no_such_key"},
                       Bad{"=1", "not KEY=VALUE"}, Bad{"tau_esc", "not KEY=VALUE"}}) {
    const fs::path out = temp_dir("cfg_bad");
    const Result r = run(kSim + " run " + file + " --out " + out.string() + " --config " + c.arg);
    EXPECT_EQ(r.code, 2) << c.arg << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.arg << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << c.arg;
  }
  const fs::path plain = temp_dir("cfg_plain"), same = temp_dir("cfg_same"), other = temp_dir("cfg_other");
  ASSERT_EQ(run(kSim + " run " + file + " --out " + plain.string()).code, 0);
  ASSERT_EQ(run(kSim + " run " + file + " --out " + same.string() + " --config tau_esc=0.006").code, 0);
  run(kSim + " run " + file + " --out " + other.string() + " --config tau_esc=0.012");
  EXPECT_TRUE(read(plain / "trace.csv") == read(same / "trace.csv"));
  EXPECT_FALSE(read(plain / "trace.csv") == read(other / "trace.csv"));
  const nlohmann::json j = nlohmann::json::parse(read(other / "summary.json"));
  EXPECT_EQ(j.at("plugin_config").at("tau_esc"), "0.012");
  for (const fs::path& d : {plain, same, other}) fs::remove_all(d);
}

// A run killed half-way leaves no trace.csv or summary.json (they appear only when complete).
TEST(CliIntegrity, KilledRunLeavesNoSummary) {
  const fs::path out = temp_dir("kill");
  const std::string circle = (kSource / "scenarios" / "paper_circle.xml").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(kSim.c_str(), kSim.c_str(), "run", circle.c_str(), "--out", out.c_str(), "--quiet", (char*)nullptr);
    ::_exit(127);
  }
  // Wait until the run has started writing (its folder exists), then kill it hard.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(fs::exists(out)) << "the run never started";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed; the test proves nothing";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trace.csv"));
  fs::remove_all(out);
}

// A flight the battery ends is a completed run: exit 0 when its expectations hold (1 when
// one fails), the summary says it ended on the battery, and the trace and summary are written.
TEST(CliOutcome, BatteryEndedFlightExitsByItsExpectations) {
  const fs::path dir = temp_dir("battery");
  fs::create_directories(dir);
  auto scenario = [&](const std::string& name, const std::string& expect) {
    const fs::path file = dir / (name + ".xml");
    std::ofstream(file) << "<scenario name=\"" << name << "\"><model file=\"" << (kSource / "models" / "scene.xml").string()
                        << "\"/><simulation duration=\"3\"/><initial position=\"0 0 1.5\"/>"
                        << "<reference><setpoint position=\"0 0 1.5\"/></reference>"
                        << "<battery initial_soc=\"0.205\" end_soc=\"0.2\"/>" << expect << "</scenario>";
    return file.string();
  };
  const std::string ok = scenario("ends", "<expect metric=\"battery_depleted\" min=\"1\"/>");
  const Result r = run(kSim + " run " + ok + " --out " + (dir / "ok").string());
  EXPECT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read(dir / "ok" / "summary.json"));
  EXPECT_EQ(j["end_reason"], "battery");
  EXPECT_LT(j["simulated_time_s"].get<double>(), 3.0);
  EXPECT_TRUE(fs::exists(dir / "ok" / "trace.csv"));
  const std::string longer = scenario("longer", "<expect metric=\"endurance_s\" min=\"3\"/>");
  EXPECT_EQ(run(kSim + " run " + longer + " --out " + (dir / "fail").string()).code, 1);
  fs::remove_all(dir);
}

// Same inputs, same outputs: two processes flying the imperfect circle write identical
// trace.csv and summary.json (but for its timing object), compared by content hash.
TEST(CliIntegrity, SameInputsGiveByteIdenticalOutputs) {
  const std::string circle = (kSource / "scenarios" / "paper_circle.xml").string();
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b");
  ASSERT_EQ(run(kSim + " run " + circle + " --vehicle imperfect --out " + a.string()).code, 0);
  ASSERT_EQ(run(kSim + " run " + circle + " --vehicle imperfect --out " + b.string()).code, 0);
  const std::string ta = read(a / "trace.csv"), tb = read(b / "trace.csv");
  ASSERT_GT(ta.size(), 100000u);
  EXPECT_EQ(std::hash<std::string>{}(ta), std::hash<std::string>{}(tb));
  EXPECT_TRUE(ta == tb);
  auto summary = [](const fs::path& p) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(read(p / "summary.json"));
    j.erase("timing");
    return j.dump();
  };
  EXPECT_EQ(summary(a), summary(b));
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
