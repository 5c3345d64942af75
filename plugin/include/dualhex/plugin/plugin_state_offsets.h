// Where each named part of the dualhex.vehicle instance's plugin_state sits, for code that is
// not C++ (Python through ctypes, C): the offsets follow PluginStateLayout and the structs,
// so a program that asks by name keeps working when a struct grows, where a hard-coded
// offset would silently write into the wrong field.
//
//   import ctypes; lib = ctypes.CDLL(dualhex.plugin_path())
//   lib.dualhex_plugin_state_offset.restype = ctypes.c_int
//   esc = m.plugin_stateadr[0] + lib.dualhex_plugin_state_offset(b"propulsion.esc_integral_A")
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

// Offset in doubles from the instance's m->plugin_stateadr, or -1 for an unknown name. Names:
// every entry of dualhex_plugin_state_names().
int dualhex_plugin_state_offset(const char* name);

// The known names, one per line, each with its length in doubles: "NAME SIZE\n...".
const char* dualhex_plugin_state_names(void);

// The slot of the engine plugin dualhex.vehicle in MuJoCo's plugin table (the value of
// m->plugin[i] for an instance of it), or -1 when it is not registered. Tells its instances
// apart from other plugins' in a model: Python's dualhex.feedforward() uses it.
int dualhex_vehicle_plugin_slot(void);

// The controller's status of instance `instance` of (m, d) at the last evaluation, as the
// controller_status plugin sensor gives it (plugin_sensors.h): out[0] saturated, out[1] roll/pitch
// reference clamped, out[2] lateral share, out[3] torque share, out[4] lost control. m and d are
// mjModel* and mjData* (void* here so that the header needs no MuJoCo). Returns 0, or -1 when
// the instance is not a dualhex.vehicle.
// The delay lines of instance `instance` of m (an mjModel*): after the fixed parts, at
// dualhex_plugin_state_offset("delay_lines"), *command_rows rows of DShot commands ([0] the last
// step's) then *telemetry_rows rows of eRPM readings ([0] the present speed's), 6 doubles a row.
// Returns 0, or -1 for a bad instance.
int dualhex_delay_lines(const void* m, int instance, int* command_rows, int* telemetry_rows);

int dualhex_controller_status(const void* m, const void* d, int instance, double out[5]);

#ifdef __cplusplus
}
#endif
