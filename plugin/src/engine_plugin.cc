// The mjpPlugin front ends of VehiclePlugin and RigidMultirotor: MuJoCo's callbacks, each
// forwarding to the object kept in d->plugin_data[instance]. One template serves both.
#include "dualhex/plugin/engine_plugin.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <iterator>
#include <string>
#include <vector>

#include "dualhex/controller/settings_fields.h"

#include "dualhex/plugin/plugin_config.h"
#include "dualhex/plugin/rigid_multirotor.h"
#include "dualhex/plugin/sensor_fields.h"
#include "dualhex/plugin/thrust_arrows.h"
#include "dualhex/plugin/vehicle_plugin.h"

namespace dualhex::plugin {
namespace {

// The config keys: plugin/README.md documents each with unit, default and range. MuJoCo's
// compiler rejects any other key of an instance, naming it. The vehicle also takes every
// controller gain by its name in control::gain_fields() (vehicle_keys() below).
// The rotor, motor, ESC and battery keys (rotor_set.cc reads them), for both plugins.
const char* const kRotorKeys[] = {"thrust_coefficient", "omega_max", "tau_esc", "rotor_inertia", "prop_inertia",
                                  "motor_kv", "motor_resistance", "motor_no_load_current", "motor_no_load_voltage",
                                  "current_limit", "motor_pole_pairs", "active_braking", "command_latency",
                                  "telemetry_latency", "telemetry_jitter", "battery_cells", "battery_capacity",
                                  "battery_resistance", "battery_cell_ocv", "battery_soc", "gyroscopic",
                                  "thrust_scale", "motor_tau_scale"};
const char* const kVehicleOnlyKeys[] = {"mode", "position_rate", "attitude_rate", "frame_rate", "sensing",
                                        "sensor_seed", "noise_bandwidth", "aero.interference", "aero.rotor_drag",
                                        "aero.inflow", "aero.ground_effect", "aero.airframe_drag",
                                        "aero.ground_height", "wind.mean", "wind.turbulence", "wind.seed"};

// The vehicle's keys: the fixed ones, the gains' names, and the sensor models' parameters
// (stored for the process: MuJoCo keeps the pointers).
const std::vector<const char*>& vehicle_keys() {
  static const std::vector<std::string> sensor_keys = [] {
    std::vector<std::string> k;
    for (const SensorField& f : sensor_fields()) {
      if (f.group == SensorField::Group::kUwb) k.push_back(std::string("uwb.") + f.name);
      else
        for (const char* imu : kImuNames) k.push_back(std::string("imu.") + imu + "." + f.name);
    }
    return k;
  }();
  static const std::vector<const char*> keys = [] {
    std::vector<const char*> k(std::begin(kVehicleOnlyKeys), std::end(kVehicleOnlyKeys));
    k.insert(k.end(), std::begin(kRotorKeys), std::end(kRotorKeys));
    for (const control::GainField& g : control::gain_fields()) k.push_back(g.name.c_str());
    for (const std::string& name : sensor_keys) k.push_back(name.c_str());
    return k;
  }();
  return keys;
}

// MuJoCo 4 skips the PASSIVE compute of every plugin when m->opt.disableflags has both
// mjDSBL_SPRING and mjDSBL_DAMPER (engine_passive.c), and that compute is where the vehicle's
// controller, rotor model and air forces run. One warning per flag newly set in the model,
// per mjData (*warned: the flags already reported). Checked at init and at every compute.
void warn_disabled_passive(const mjModel* m, int instance, int* warned) {
  const int flags = m->opt.disableflags & (mjDSBL_SPRING | mjDSBL_DAMPER);
  if (!(flags & ~*warned)) return;
  *warned |= flags;
  const mjpPlugin* plugin = mjp_getPluginAtSlot(m->plugin[instance]);
  const std::string where = ConfigReader(m, instance, plugin && plugin->name ? plugin->name : "?").where();
  if (flags == (mjDSBL_SPRING | mjDSBL_DAMPER)) {
    mju_warning("%s: m->opt.disableflags has mjDSBL_SPRING and mjDSBL_DAMPER set: MuJoCo then skips the plugin's "
                "PASSIVE compute, so the vehicle gets no forces from it (controller, rotor speeds, reaction torques "
                "and air forces are not computed); clear either flag",
                where.c_str());
  } else {
    mju_warning("%s: m->opt.disableflags has %s set: the vehicle's forces still run, but with %s also set MuJoCo "
                "skips the plugin's PASSIVE compute and the vehicle gets no forces from it",
                where.c_str(), flags == mjDSBL_SPRING ? "mjDSBL_SPRING" : "mjDSBL_DAMPER",
                flags == mjDSBL_SPRING ? "mjDSBL_DAMPER" : "mjDSBL_SPRING");
  }
}

template <class P>
P* object(const mjData* d, int instance) {
  return reinterpret_cast<P*>(d->plugin_data[instance]);
}

template <class P>
struct Glue {
  static int nstate(const mjModel* m, int instance) { return P::state_size(m, instance); }

  // Builds the object into d->plugin_data[instance]; false and the reason in `reason` if not.
  static bool start(const mjModel* m, mjData* d, int instance, char* reason, size_t size) {
    std::string error;
    std::unique_ptr<P> p;
    try {
      p = P::create(m, d, instance, &error);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (!p) {
      std::snprintf(reason, size, "%s", error.c_str());
      return false;
    }
    p->reset_state(d->plugin_state + m->plugin_stateadr[instance]);
    warn_disabled_passive(m, instance, &p->passive_flags_warned);
    d->plugin_data[instance] = reinterpret_cast<uintptr_t>(p.release());
    return true;
  }
  // A bad model: the reason is MuJoCo's error itself, so the user reads it once. (A warning
  // before returning -1 is what MuJoCo asks for, but its compiler then prints that warning
  // twice after "plugin->init failed for plugin id 0".) mju_error does not return (MuJoCo's
  // error handlers throw, longjmp or exit), so what mj_initPlugin frees after a -1 is freed
  // here first: d, and the instances before this one (their destroy callbacks run too).
  static int init(const mjModel* m, mjData* d, int instance) {
    char reason[sizeof(mjLogMessage{}.subject)] = "";
    if (start(m, d, instance, reason, sizeof(reason))) return 0;
    d->nplugin = instance;  // the instances initialised so far (mj_initPlugin sets d->plugin[i] in order)
    mj_deleteData(d);
    mju_error("%s", reason);
    std::abort();  // an error handler returned: d is gone, so MuJoCo cannot be handed a -1
  }
  static void destroy(mjData* d, int instance) {
    delete object<P>(d, instance);
    d->plugin_data[instance] = 0;
  }
  // mj_copyData has copied plugin_state; the per-mjData settings follow it here.
  static void copy(mjData* dest, const mjModel*, const mjData* src, int instance) {
    *object<P>(dest, instance) = *object<P>(src, instance);
  }
  // plugin_data is the object (null if MuJoCo resets before init has run: init then sets
  // the state itself).
  static void reset(const mjModel*, mjtNum* state, void* data, int) {
    if (const P* p = static_cast<const P*>(data)) p->reset_state(state);
  }
  // Each stage is P's (vehicle_plugin.h and rigid_multirotor.h say what runs where): compute
  // writes derived values only, advance changes the state.
  static void compute(const mjModel* m, mjData* d, int instance, int capability) {
    const P* p = object<P>(d, instance);
    warn_disabled_passive(m, instance, &p->passive_flags_warned);  // flags set after mj_makeData
    if (capability == mjPLUGIN_PASSIVE) {
      p->compute_passive(m, d);
    } else if (capability == mjPLUGIN_ACTUATOR) {
      p->compute_actuator(m, d);
    } else if constexpr (P::kHasSensors) {
      if (capability == mjPLUGIN_SENSOR) p->compute_sensors(m, d);
    }
  }
  static int nsensordata(const mjModel* m, int instance, int sensor_id) {
    if constexpr (P::kHasSensors) return P::sensor_size(m, instance, sensor_id);
    return 0;
  }
  static void act_dot(const mjModel* m, mjData* d, int instance) { object<P>(d, instance)->compute_act_dot(m, d); }
  static void advance(const mjModel* m, mjData* d, int instance) { object<P>(d, instance)->advance(m, d); }
  static void visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) {
    add_thrust_arrows(m, d, object<P>(d, instance)->rotors(), opt, scn);
  }

  static void register_as(const char* name, const char* const* keys, int nkeys) {
    mjpPlugin p;
    mjp_defaultPlugin(&p);
    p.name = name;
    p.nattribute = nkeys;
    p.attributes = keys;
    p.capabilityflags = mjPLUGIN_ACTUATOR | mjPLUGIN_PASSIVE;
    if constexpr (P::kHasSensors) {
      p.capabilityflags |= mjPLUGIN_SENSOR;
      // Acceleration stage: the IMUs' ideal specific force needs it; the sensor models
      // sampled earlier in the step (PASSIVE compute).
      p.needstage = mjSTAGE_ACC;
      p.nsensordata = nsensordata;
    }
    p.nstate = nstate;
    p.init = init;
    p.destroy = destroy;
    p.copy = copy;
    p.reset = reset;
    p.compute = compute;
    p.advance = advance;
    p.visualize = visualize;
    p.actuator_act_dot = act_dot;
    mjp_registerPlugin(&p);  // an identical second registration is accepted
  }
};

}  // namespace

void register_engine_plugins() {
  const std::vector<const char*>& keys = vehicle_keys();
  Glue<VehiclePlugin>::register_as(kVehiclePluginName, keys.data(), static_cast<int>(keys.size()));
  Glue<RigidMultirotor>::register_as(kRigidPluginName, kRotorKeys, static_cast<int>(std::size(kRotorKeys)));
}

int find_plugin_instance(const mjModel* m, const char* plugin_name) {
  int slot = -1;
  if (!mjp_getPlugin(plugin_name, &slot)) return -1;
  for (int i = 0; i < m->nplugin; ++i)
    if (m->plugin[i] == slot) return i;
  return -1;
}

bool is_plugin_instance(const mjModel* m, int instance, const char* plugin_name) {
  int slot = -1;
  return instance >= 0 && instance < m->nplugin && mjp_getPlugin(plugin_name, &slot) && m->plugin[instance] == slot;
}

int find_plugin_instance(const mjModel* m, const char* plugin_name, const char* instance_name) {
  const int i = instance_name ? mj_name2id(m, mjOBJ_PLUGIN, instance_name) : -1;
  return is_plugin_instance(m, i, plugin_name) ? i : -1;
}

mjPLUGIN_LIB_INIT(dualhex_plugin) { register_engine_plugins(); }

}  // namespace dualhex::plugin
