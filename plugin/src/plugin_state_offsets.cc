#include "dualhex/plugin/plugin_state_offsets.h"

#include <cstddef>
#include <cstring>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/plugin/vehicle_plugin.h"

namespace dualhex::plugin {
namespace {

struct Entry {
  const char* name;
  int offset;  // doubles from plugin_stateadr
  int size;    // doubles
};

constexpr int doubles(std::size_t bytes) { return static_cast<int>(bytes / sizeof(double)); }
#define DUALHEX_FIELD(base, Struct, field, name) \
  Entry{name, base + doubles(offsetof(Struct, field)), doubles(sizeof(Struct::field))}

using L = PluginStateLayout;
const Entry kEntries[] = {
    {"rotor_run", L::kRotorRun, kRotorRunStateDoubles},
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, thrust_scale, "rotor_run.thrust_scale"),
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, motor_tau_scale, "rotor_run.motor_tau_scale"),
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, inertia_scale, "rotor_run.inertia_scale"),
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, fault_time_s, "rotor_run.fault_time_s"),
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, fault_thrust_scale, "rotor_run.fault_thrust_scale"),
    DUALHEX_FIELD(L::kRotorRun, RotorRunState, fault_kind, "rotor_run.fault_kind"),
    {"feedforward", L::kFeedforward, doubles(sizeof(ReferenceFeedforward))},
    DUALHEX_FIELD(L::kFeedforward, ReferenceFeedforward, v_W, "feedforward.v_W"),
    DUALHEX_FIELD(L::kFeedforward, ReferenceFeedforward, a_W, "feedforward.a_W"),
    DUALHEX_FIELD(L::kFeedforward, ReferenceFeedforward, w_B, "feedforward.w_B"),
    DUALHEX_FIELD(L::kFeedforward, ReferenceFeedforward, dw_B_rad_s2, "feedforward.dw_B_rad_s2"),
    {"propulsion", L::kPropulsion, kPropulsionCoreDoubles},
    DUALHEX_FIELD(L::kPropulsion, PropulsionState, primed, "propulsion.primed"),
    DUALHEX_FIELD(L::kPropulsion, PropulsionState, esc_integral_A, "propulsion.esc_integral_A"),
    DUALHEX_FIELD(L::kPropulsion, PropulsionState, battery_soc, "propulsion.battery_soc"),
    {"aero", L::kAero, L::kController - L::kAero},
    {"controller", L::kController, L::kSensor - L::kController},
    {"sensor", L::kSensor, L::kEstimator - L::kSensor},
    {"estimator", L::kEstimator, L::kDelayLines - L::kEstimator},
    // The delay lines' rows follow (their number is the model's: dualhex_delay_lines).
    {"delay_lines", L::kDelayLines, 0},
};
#undef DUALHEX_FIELD

}  // namespace
}  // namespace dualhex::plugin

extern "C" int dualhex_plugin_state_offset(const char* name) {
  if (!name) return -1;
  for (const auto& e : dualhex::plugin::kEntries)
    if (std::strcmp(e.name, name) == 0) return e.offset;
  return -1;
}

extern "C" const char* dualhex_plugin_state_names(void) {
  static const std::string text = [] {
    std::string t;
    for (const auto& e : dualhex::plugin::kEntries) t += std::string(e.name) + " " + std::to_string(e.size) + "\n";
    return t;
  }();
  return text.c_str();
}

extern "C" int dualhex_vehicle_plugin_slot(void) {
  int slot = -1;
  if (!mjp_getPlugin("dualhex.vehicle", &slot)) return -1;
  return slot;
}

extern "C" int dualhex_controller_status(const void* model, const void* data, int instance, double out[5]) {
  const auto* m = static_cast<const mjModel*>(model);
  const auto* d = static_cast<const mjData*>(data);
  const dualhex::plugin::VehiclePlugin* p = dualhex::plugin::VehiclePlugin::of(m, const_cast<mjData*>(d), instance);
  if (!p) return -1;
  p->controller_status(m, d, out);
  return 0;
}

extern "C" int dualhex_delay_lines(const void* model, int instance, int* command_rows, int* telemetry_rows) {
  const auto* m = static_cast<const mjModel*>(model);
  if (!m || instance < 0 || instance >= m->nplugin) return -1;
  const dualhex::plugin::DelayLines rows = dualhex::plugin::delay_lines(m, instance);
  if (command_rows) *command_rows = rows.command_rows;
  if (telemetry_rows) *telemetry_rows = rows.telemetry_rows;
  return 0;
}
