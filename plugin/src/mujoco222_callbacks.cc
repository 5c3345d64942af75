// MuJoCo 2.2.2 registration: the only file that knows 2.2.2 has no plugin API.
//
// mjcb_act_dyn, mjcb_act_gain, mjcb_passive and mjcb_control are process-global pointers.
// They are installed once and dispatch on the mjModel pointer to the VehiclePlugin
// registered for it, so several models can be simulated at once in different threads.
// A MuJoCo 3 front end (mjpPlugin) would call the same VehiclePlugin methods.
#include <algorithm>
#include <atomic>
#include <mutex>
#include <shared_mutex>
#include <vector>

#include "dualhex/plugin/model_callbacks.h"
#include "dualhex/plugin/vehicle_plugin.h"

namespace dualhex::plugin {
namespace {

struct Entry {
  const mjModel* model;
  const VehiclePlugin* plugin;            // the dual-frame vehicle, or
  const ModelCallbacks* callbacks;        // any other (rigid_multirotor.h)
};

std::shared_mutex registry_mutex;
std::vector<Entry> registry;
std::atomic<unsigned long> registry_generation{1};

// Per-thread memo of the last lookup, so the callbacks (several per actuator per step)
// do not take the lock; a change of the registry invalidates it by its generation.
struct Memo {
  const mjModel* model = nullptr;
  const VehiclePlugin* plugin = nullptr;
  const ModelCallbacks* callbacks = nullptr;
  unsigned long generation = 0;
};
thread_local Memo memo;

const Memo& lookup_entry(const mjModel* m) {
  const unsigned long gen = registry_generation.load(std::memory_order_acquire);
  if (memo.model == m && memo.generation == gen) return memo;
  std::shared_lock<std::shared_mutex> lock(registry_mutex);
  const VehiclePlugin* found = nullptr;
  const ModelCallbacks* found_cb = nullptr;
  for (const Entry& e : registry)
    if (e.model == m) {
      found = e.plugin;
      found_cb = e.callbacks;
    }
  memo = Memo{m, found, found_cb, registry_generation.load(std::memory_order_acquire)};
  return memo;
}

mjtNum act_dyn(const mjModel* m, const mjData* d, int id) {
  const Memo& e = lookup_entry(m);
  return e.plugin ? e.plugin->act_dyn(m, d, id) : e.callbacks ? e.callbacks->act_dyn(m, d, id) : 0.0;
}
mjtNum act_gain(const mjModel* m, const mjData* d, int id) {
  const Memo& e = lookup_entry(m);
  return e.plugin ? e.plugin->act_gain(m, d, id) : e.callbacks ? e.callbacks->act_gain(m, d, id) : 0.0;
}
void passive(const mjModel* m, mjData* d) {
  const Memo& e = lookup_entry(m);
  if (e.plugin) e.plugin->passive(m, d);
  else if (e.callbacks) e.callbacks->passive(m, d);
}
void control(const mjModel* m, mjData* d) {
  const Memo& e = lookup_entry(m);
  if (e.plugin) e.plugin->control(m, d);
  else if (e.callbacks) e.callbacks->control(m, d);
}

void install_callbacks_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    mjcb_act_dyn = act_dyn;
    mjcb_act_gain = act_gain;
    mjcb_passive = passive;
    mjcb_control = control;
  });
}

}  // namespace

Registration::Registration(const mjModel* m, const VehiclePlugin* p) : model_(m) {
  install_callbacks_once();
  std::unique_lock<std::shared_mutex> lock(registry_mutex);
  registry.erase(std::remove_if(registry.begin(), registry.end(), [m](const Entry& e) { return e.model == m; }),
                 registry.end());
  registry.push_back(Entry{m, p, nullptr});
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}

Registration::~Registration() {
  std::unique_lock<std::shared_mutex> lock(registry_mutex);
  registry.erase(std::remove_if(registry.begin(), registry.end(), [this](const Entry& e) { return e.model == model_; }),
                 registry.end());
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace dualhex::plugin

namespace dualhex::plugin {
namespace {
void register_entry(const Entry& entry) {
  install_callbacks_once();
  std::unique_lock<std::shared_mutex> lock(registry_mutex);
  registry.erase(std::remove_if(registry.begin(), registry.end(),
                                [&entry](const Entry& e) { return e.model == entry.model; }),
                 registry.end());
  registry.push_back(entry);
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}
}  // namespace

CallbacksRegistration::CallbacksRegistration(const mjModel* m, const ModelCallbacks* c) : model_(m) {
  register_entry(Entry{m, nullptr, c});
}

CallbacksRegistration::~CallbacksRegistration() {
  std::unique_lock<std::shared_mutex> lock(registry_mutex);
  registry.erase(std::remove_if(registry.begin(), registry.end(), [this](const Entry& e) { return e.model == model_; }),
                 registry.end());
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace dualhex::plugin
