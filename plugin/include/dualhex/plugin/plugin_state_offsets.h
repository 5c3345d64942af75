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

#ifdef __cplusplus
}
#endif
