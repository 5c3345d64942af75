// Issue 24 item 8, "say it, don't swallow it": what the plugin tells the user about a model it
// cannot serve as written. The disabled-passive warning (mjDSBL_SPRING / mjDSBL_DAMPER, at init
// and when set at run time, once per mjData), the reason of a failed init once in mj_loadXML's
// error (and in mj_makeData's, outside the compiler), and the
// thrust arrows following the actuator groups.
//
// Warnings are expected here: a log handler collects them (MuJoCo 4 sends mju_warning to the
// log handler, not to test_util.h's failing mju_user_warning).
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dualhex/plugin/engine_plugin.h"
#include "test_util.h"

namespace {

using dualhex::test::DataPtr;
using dualhex::test::MakeData;
using dualhex::test::ModelPtr;
using dualhex::test::ReadSourceFile;

// Linked, not loaded with mj_loadPluginLibrary: register explicitly (a second registration is harmless).
const bool kRegistered = (dualhex::plugin::register_engine_plugins(), true);

std::vector<std::string> g_warnings;
// Errors throw (MuJoCo's error handlers must not return), warnings are collected.
void CollectWarning(const mjLogMessage* msg) {
  if (msg->level == mjLOG_ERROR) throw std::runtime_error(msg->subject);
  if (msg->level == mjLOG_WARNING) g_warnings.emplace_back(msg->subject);
}

// Collects MuJoCo's warnings while alive.
struct WarningCollector {
  mjfLogHandler previous;
  WarningCollector() : previous(mju_setLogHandler(CollectWarning)) { g_warnings.clear(); }
  ~WarningCollector() {
    mju_setLogHandler(previous);
    g_warnings.clear();
  }
  int count(const std::string& text) const {
    int n = 0;
    for (const std::string& w : g_warnings) n += w.find(text) != std::string::npos;
    return n;
  }
};

int Occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// models/scene.xml with models/dualhex.xml edited (find, replace); the compiler's error in *error.
ModelPtr LoadScene(const std::vector<std::pair<std::string, std::string>>& edits, std::string* error,
                   const std::string& scene_option = "") {
  std::string vehicle = ReadSourceFile("models/dualhex.xml");
  for (const auto& [from, to] : edits) {
    const size_t at = vehicle.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) vehicle.replace(at, from.size(), to);
  }
  std::string scene = ReadSourceFile("models/scene.xml");
  if (!scene_option.empty()) {
    const std::string option = "<option timestep=\"0.001\" gravity=\"0 0 -9.8\" integrator=\"Euler\"/>";
    const size_t at = scene.find(option);
    EXPECT_NE(at, std::string::npos);
    if (at != std::string::npos) scene.replace(at, option.size(), scene_option);
  }
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_addBufferVFS(vfs.get(), "scene.xml", scene.data(), static_cast<int>(scene.size()));
  mj_addBufferVFS(vfs.get(), "dualhex.xml", vehicle.data(), static_cast<int>(vehicle.size()));
  char buf[2000] = "";
  mjModel* m = mj_loadXML("scene.xml", vfs.get(), buf, sizeof(buf));
  mj_deleteVFS(vfs.get());
  *error = buf;
  return ModelPtr(m);
}

// ---------------------------------------------------------------------------------------
// 1. mjDSBL_SPRING and mjDSBL_DAMPER: MuJoCo skips PASSIVE plugin compute when both are set.

TEST(PluginWarnings, DisabledPassiveFlagsInTheModelWarnOnceAtInit) {
  WarningCollector w;
  std::string error;
  ModelPtr m = LoadScene({}, &error,
                         "<option timestep=\"0.001\" gravity=\"0 0 -9.8\" integrator=\"Euler\">"
                         "<flag spring=\"disable\" damper=\"disable\"/></option>");
  ASSERT_NE(m, nullptr) << error;
  ASSERT_EQ(m->opt.disableflags & (mjDSBL_SPRING | mjDSBL_DAMPER), mjDSBL_SPRING | mjDSBL_DAMPER);
  g_warnings.clear();  // the compiler's own trial mjData (its warnings are not the user's)
  DataPtr d = MakeData(m.get());
  ASSERT_NE(d, nullptr);
  for (int n = 0; n < 100; ++n) mj_step(m.get(), d.get());
  ASSERT_EQ(g_warnings.size(), 1u) << (g_warnings.empty() ? "" : g_warnings[0]);
  const std::string& msg = g_warnings[0];
  std::cout << "[ warning ] " << msg << "\n";
  for (const char* says : {"plugin 'dualhex.vehicle', instance 'dualhex'", "mjDSBL_SPRING", "mjDSBL_DAMPER",
                           "skips the plugin's PASSIVE compute", "no forces"})
    EXPECT_NE(msg.find(says), std::string::npos) << says << "\n" << msg;
  // One flag: said too (the forces still run, and what the other flag would do).
  m->opt.disableflags = mjDSBL_DAMPER;
  g_warnings.clear();
  DataPtr one = MakeData(m.get());
  for (int n = 0; n < 10; ++n) mj_step(m.get(), one.get());
  ASSERT_EQ(g_warnings.size(), 1u);
  EXPECT_NE(g_warnings[0].find("mjDSBL_DAMPER set: the vehicle's forces still run"), std::string::npos) << g_warnings[0];
  EXPECT_NE(g_warnings[0].find("with mjDSBL_SPRING also set"), std::string::npos) << g_warnings[0];
  // No flag: no warning.
  m->opt.disableflags = 0;
  g_warnings.clear();
  DataPtr none = MakeData(m.get());
  for (int n = 0; n < 10; ++n) mj_step(m.get(), none.get());
  EXPECT_TRUE(g_warnings.empty()) << g_warnings[0];
}

TEST(PluginWarnings, DisabledPassiveFlagsSetAtRunTimeWarnOncePerData) {
  WarningCollector w;
  std::string error;
  ModelPtr m = LoadScene({}, &error);
  ASSERT_NE(m, nullptr) << error;
  DataPtr a = MakeData(m.get()), b = MakeData(m.get());
  for (int n = 0; n < 10; ++n) mj_step(m.get(), a.get());
  ASSERT_TRUE(g_warnings.empty()) << g_warnings[0];
  m->opt.disableflags |= mjDSBL_SPRING | mjDSBL_DAMPER;  // after compile, on the mjModel
  for (int n = 0; n < 100; ++n) mj_step(m.get(), a.get());
  ASSERT_EQ(g_warnings.size(), 1u);
  EXPECT_NE(g_warnings[0].find("instance 'dualhex'"), std::string::npos) << g_warnings[0];
  EXPECT_NE(g_warnings[0].find("mjDSBL_SPRING and mjDSBL_DAMPER set"), std::string::npos) << g_warnings[0];
  // The other mjData says it once too, the first one no more.
  for (int n = 0; n < 100; ++n) mj_step(m.get(), b.get()), mj_step(m.get(), a.get());
  EXPECT_EQ(g_warnings.size(), 2u);
}

// ---------------------------------------------------------------------------------------
// 3. The reason of a failed init once in mj_loadXML's error.

// A failed init: the reason once (it was twice, after "plugin->init failed for plugin id 0").
TEST(PluginValidation, InitFailureReasonAppearsOnce) {
  WarningCollector w;
  std::string error;
  ModelPtr m = LoadScene({{"<config key=\"tau_esc\" value=\"0.006\"/>", "<config key=\"tau_esc\" value=\"-0.006\"/>"}},
                         &error);
  EXPECT_EQ(m, nullptr);
  const std::string reason = "config key 'tau_esc' = -0.006 is out of range; allowed: [0, 1] s";
  EXPECT_EQ(Occurrences(error, reason), 1) << error;
  EXPECT_EQ(w.count(reason), 0);
}

// ---------------------------------------------------------------------------------------
// 4. Thrust arrows follow the rotors' actuator group, clamped to 0..mjNGROUP-1 like MuJoCo's.

int ThrustArrows(const mjModel* m, mjData* d, const mjvOption& opt) {
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 2000);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
  int n = 0;
  for (int i = 0; i < scn.ngeom; ++i)
    n += scn.geoms[i].type == mjGEOM_ARROW && scn.geoms[i].objtype == mjOBJ_UNKNOWN && scn.geoms[i].objid == -1;
  mjv_freeScene(&scn);
  return n;
}

TEST(PluginVisualize, ThrustArrowsFollowTheActuatorGroup) {
  std::string error;
  ModelPtr m = LoadScene({}, &error);
  ASSERT_NE(m, nullptr) << error;
  DataPtr d = MakeData(m.get());
  for (int n = 0; n < 200; ++n) mj_step(m.get(), d.get());  // hover: every rotor thrusts
  std::vector<int> rotors;
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_plugin[a] >= 0) rotors.push_back(a);
  ASSERT_EQ(rotors.size(), 6u);
  mjvOption opt;
  mjv_defaultOption(&opt);
  const int group = m->actuator_group[rotors[0]];
  ASSERT_EQ(ThrustArrows(m.get(), d.get(), opt), 6);
  opt.actuatorgroup[group] = 0;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 0);
  mjv_defaultOption(&opt);
  // Out of range: clamped, as MuJoCo does (9 -> mjNGROUP-1, -3 -> 0).
  for (int a : rotors) m->actuator_group[a] = 9;
  opt.actuatorgroup[mjNGROUP - 1] = 0;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 0);
  opt.actuatorgroup[mjNGROUP - 1] = 1;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 6);
  for (int a : rotors) m->actuator_group[a] = -3;
  opt.actuatorgroup[0] = 0;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 0);
  opt.actuatorgroup[0] = 1;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 6);
  // One rotor's group off: its arrow alone goes.
  m->actuator_group[rotors[2]] = 3;
  opt.actuatorgroup[3] = 0;
  EXPECT_EQ(ThrustArrows(m.get(), d.get(), opt), 5);
}

}  // namespace
