#include "dualhex/plugin/plugin_sensors.h"

#include <cstring>

namespace dualhex::plugin {

const PluginSensorInfo* plugin_sensor_by_name(const char* name) {
  if (!name) return nullptr;
  for (const PluginSensorInfo& s : kPluginSensors)
    if (std::strcmp(s.name, name) == 0) return &s;
  return nullptr;
}

}  // namespace dualhex::plugin
