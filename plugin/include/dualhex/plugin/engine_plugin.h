// Loading and finding dualhex's engine plugins.
//
// libdualhex_plugin registers "dualhex.vehicle" and "dualhex.rigid" with MuJoCo when it is
// loaded (mjPLUGIN_LIB_INIT in engine_plugin.cc): linking it into a program, dlopen, or
// mj_loadPluginLibrary / mujoco.mj_loadPluginLibrary(path) all do that. It installs no
// mjcb_* callback and no MuJoCo error or log handler: those belong to the program.
#pragma once

#include <cstdint>

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

// Registers both plugins (idempotent; the library's constructor already did it).
void register_engine_plugins();

// The first instance of the plugin named `plugin_name` in m, or -1 (also when the plugin
// is not registered in this process).
int find_plugin_instance(const mjModel* m, const char* plugin_name);

// The object MuJoCo keeps in d->plugin_data for that instance, or null.
template <class T>
T* plugin_object(const mjModel* m, const mjData* d, const char* plugin_name) {
  const int i = find_plugin_instance(m, plugin_name);
  return i < 0 ? nullptr : reinterpret_cast<T*>(d->plugin_data[i]);
}

// Whether instance `instance` of m is one of the plugin named `plugin_name`.
bool is_plugin_instance(const mjModel* m, int instance, const char* plugin_name);

// The instance of that plugin named `instance_name` (its full name, attach prefix included,
// e.g. "a/dualhex"), or -1.
int find_plugin_instance(const mjModel* m, const char* plugin_name, const char* instance_name);

// The object of instance `instance` when it is one of that plugin, else null.
template <class T>
T* plugin_object(const mjModel* m, const mjData* d, const char* plugin_name, int instance) {
  return is_plugin_instance(m, instance, plugin_name) ? reinterpret_cast<T*>(d->plugin_data[instance]) : nullptr;
}

}  // namespace dualhex::plugin
