#include "dualhex/plugin/instance_names.h"

namespace dualhex::plugin {

std::string instance_prefix(const mjModel* m, int instance) {
  if (instance < 0 || instance >= m->nplugin) return "";
  const char* name = mj_id2name(m, mjOBJ_PLUGIN, instance);
  if (!name) return "";
  const std::string s(name);
  const size_t slash = s.rfind('/');
  return slash == std::string::npos ? "" : s.substr(0, slash + 1);
}

int find_in_instance(const mjModel* m, int instance, mjtObj type, const char* name) {
  return mj_name2id(m, type, (instance_prefix(m, instance) + name).c_str());
}

}  // namespace dualhex::plugin
