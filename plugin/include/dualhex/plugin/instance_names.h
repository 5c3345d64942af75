// Names of the elements a plugin instance relies on, inside its own vehicle.
//
// MjSpec.attach(child, prefix="a/") renames every element of the child, the plugin instance
// included ("dualhex" -> "a/dualhex"). The instance's name thus carries the prefix of its
// vehicle: everything up to and including its last '/' ("a/dualhex" -> "a/", "dualhex" -> "").
// The plugins find their bodies, joints, sites, actuators and sensors under that prefix, so
// that one model can hold several vehicles.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

// The attach prefix of plugin instance `instance` ("" for an unprefixed or unnamed instance,
// or for an instance id out of range).
std::string instance_prefix(const mjModel* m, int instance);

// The id of the element of `type` named prefix + `name` (the instance's vehicle), or -1.
int find_in_instance(const mjModel* m, int instance, mjtObj type, const char* name);

}  // namespace dualhex::plugin
