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

#include "dualhex/plugin/vehicle_plugin.h"

namespace dualhex::plugin {
namespace {

struct Entry {
  const mjModel* model;
  const VehiclePlugin* plugin;
};

std::shared_mutex registry_mutex;
std::vector<Entry> registry;
std::atomic<unsigned long> registry_generation{1};

// Per-thread memo of the last lookup, so the callbacks (several per actuator per step)
// do not take the lock; a change of the registry invalidates it by its generation.
struct Memo {
  const mjModel* model = nullptr;
  const VehiclePlugin* plugin = nullptr;
  unsigned long generation = 0;
};
thread_local Memo memo;

const VehiclePlugin* lookup(const mjModel* m) {
  const unsigned long gen = registry_generation.load(std::memory_order_acquire);
  if (memo.model == m && memo.generation == gen) return memo.plugin;
  std::shared_lock<std::shared_mutex> lock(registry_mutex);
  const VehiclePlugin* found = nullptr;
  for (const Entry& e : registry)
    if (e.model == m) found = e.plugin;
  memo = Memo{m, found, registry_generation.load(std::memory_order_acquire)};
  return found;
}

mjtNum act_dyn(const mjModel* m, const mjData* d, int id) {
  const VehiclePlugin* p = lookup(m);
  return p ? p->act_dyn(m, d, id) : 0.0;
}
mjtNum act_gain(const mjModel* m, const mjData* d, int id) {
  const VehiclePlugin* p = lookup(m);
  return p ? p->act_gain(m, d, id) : 0.0;
}
void passive(const mjModel* m, mjData* d) {
  if (const VehiclePlugin* p = lookup(m)) p->passive(m, d);
}
void control(const mjModel* m, mjData* d) {
  if (const VehiclePlugin* p = lookup(m)) p->control(m, d);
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
  registry.push_back(Entry{m, p});
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}

Registration::~Registration() {
  std::unique_lock<std::shared_mutex> lock(registry_mutex);
  registry.erase(std::remove_if(registry.begin(), registry.end(), [this](const Entry& e) { return e.model == model_; }),
                 registry.end());
  registry_generation.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace dualhex::plugin
