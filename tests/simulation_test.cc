// Numerical faults and flight outcomes through the runner: divergence is detected and
// reported (never silently reset), the trace up to it is kept, a lost vehicle is reported as
// such, and MuJoCo's errors become exceptions instead of the handler that waits on stdin.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "runner/mujoco_errors.h"
#include "runner/run.h"

namespace fs = std::filesystem;
using namespace dualhex::runner;

namespace {

class SimulationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualhex_sim_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scenario hover(const std::string& extra = "") {
    const fs::path file = dir_ / "hover.xml";
    std::ofstream(file) << "<scenario name=\"hover\"><model file=\"" << DUALHEX_SOURCE_DIR
                        << "/models/scene.xml\"/><simulation duration=\"2\"/><initial position=\"0 0 1.5\"/>"
                        << "<reference><setpoint position=\"0 0 1.5\"/></reference>" << extra << "</scenario>";
    Scenario sc;
    std::string error;
    EXPECT_TRUE(load_scenario(file.string(), &sc, &error)) << error;
    return sc;
  }

  nlohmann::json summary(const std::string& out) {
    std::ifstream in(dir_ / out / "summary.json");
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
};

// A NaN in the state at t = 0.5 s: MuJoCo would reset the state and carry on; the runner stops,
// reports "diverged" with the time and the cause, and keeps the trace up to that point.
TEST_F(SimulationTest, NanInTheStateIsReportedAsDivergence) {
  RunResult r;
  std::string error;
  bool injected = false;
  const StepObserver inject = [&](Simulation& sim) {
    if (!injected && sim.time() >= 0.5) {
      sim.data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
      injected = true;
    }
  };
  ASSERT_TRUE(run_scenario(hover(), VehicleVariant::kNominal, (dir_ / "nan").string(), &r, &error, inject)) << error;
  EXPECT_TRUE(r.diverged);
  EXPECT_FALSE(r.pass);
  const nlohmann::json j = summary("nan");
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_NEAR(j["divergence"]["t_s"].get<double>(), 0.5, 0.0015);  // the step that found the NaN
  EXPECT_FALSE(j["divergence"]["cause"].get<std::string>().empty());
  // The trace holds the flight up to the divergence: 100 Hz rows from 0 to 0.5 s.
  std::ifstream trace(dir_ / "nan" / "trace.csv");
  std::string line, last;
  int rows = 0;
  std::getline(trace, line);
  while (std::getline(trace, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 51);
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), 0.5, 1e-9);
}

// A flight that loses control passes no scenario that did not ask for it.
TEST_F(SimulationTest, LossOfControlFailsAScenarioThatDidNotExpectIt) {
  RunResult r;
  std::string error;
  Scenario sc = hover("<push start=\"0.5\" duration=\"1\" force=\"0 10 0\"/>");
  ASSERT_TRUE(run_scenario(sc, VehicleVariant::kNominal, (dir_ / "lost").string(), &r, &error)) << error;
  EXPECT_FALSE(r.pass);
  const nlohmann::json j = summary("lost");
  EXPECT_EQ(j["status"], "lost_control");
  EXPECT_EQ(j["metrics"]["lost_control"], 1.0);
  ASSERT_FALSE(j["events"].empty());
  EXPECT_EQ(j["events"][0]["type"], "loss_of_control");
}

// A rotor lost in hover: the run keeps going to its end and reports the failure, the loss
// of control and the impact with the floor at a speed of free-fall order (from 1.5 m:
// at most sqrt(2 g h) = 5.4 m/s; more than 1 m/s).
TEST_F(SimulationTest, RotorFailureIsReportedWithTheImpact) {
  RunResult r;
  std::string error;
  Scenario sc = hover("<fault rotor=\"5\" start=\"0.5\"/>");
  ASSERT_TRUE(run_scenario(sc, VehicleVariant::kNominal, (dir_ / "fault").string(), &r, &error)) << error;
  const nlohmann::json j = summary("fault");
  EXPECT_NEAR(j["simulated_time_s"].get<double>(), 2.0, 1e-6);
  std::vector<std::string> types;
  for (const auto& e : j["events"]) types.push_back(e["type"]);
  ASSERT_GE(types.size(), 3u) << j["events"].dump();
  EXPECT_EQ(types[0], "rotor_failure");
  EXPECT_NE(std::find(types.begin(), types.end(), "loss_of_control"), types.end());
  EXPECT_NE(std::find(types.begin(), types.end(), "ground_impact"), types.end());
  const double impact = j["metrics"]["ground_impact_speed_m_s"];
  EXPECT_GT(impact, 1.0);
  EXPECT_LT(impact, std::sqrt(2 * 9.8 * 1.5) + 0.5);
}

// mju_error with the project's handlers: a catchable exception with MuJoCo's message.
TEST(MujocoErrors, ErrorThrowsInsteadOfWaitingOnStdin) {
  dualhex::runner::install_error_handlers();
  try {
    mju_error("dualhex test error");
    FAIL() << "mju_error returned";
  } catch (const dualhex::runner::MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("dualhex test error"), std::string::npos);
  }
}

}  // namespace
