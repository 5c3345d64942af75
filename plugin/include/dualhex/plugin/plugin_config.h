// Reading an engine plugin instance's <config> values (strings in the MJCF) into typed
// settings, each checked against its allowed range. A bad value yields a message naming the
// plugin, the instance, the key, the value and the allowed range; the plugin's init then
// reports it as MuJoCo's error (mju_error), so mj_loadXML fails with that message, once.
// MuJoCo compiles value="" to the same bytes as an absent key: an empty value cannot be told
// from the default here.
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

class ConfigReader {
 public:
  ConfigReader(const mjModel* m, int instance, std::string plugin_name);

  // A number in [lo, hi] (open ends when lo_open / hi_open). Absent key: *out keeps the default.
  bool number(const char* key, double lo, double hi, const char* unit, double* out, bool lo_open = false,
              bool hi_open = false);
  // n numbers separated by spaces, each in [lo, hi] (lo open when lo_open). Absent: unchanged.
  bool numbers(const char* key, int n, double lo, double hi, const char* unit, double* out, bool lo_open = false);
  // As number(), and a whole number.
  bool whole_number(const char* key, double lo, double hi, const char* unit, double* out);
  // "true"/"false" (also 1/0).
  bool boolean(const char* key, bool* out);
  // One of the listed words; *out is its index.
  bool choice(const char* key, const std::vector<std::string>& words, int* out);

  // A value that passed its own range but breaks a rule between keys: fails with that rule.
  bool reject(const char* key, const std::string& allowed);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  // "plugin 'dualhex.vehicle', instance 'dualhex'"
  std::string where() const;

 private:
  bool fail(const std::string& message);
  const mjModel* m_;
  int instance_;
  std::string plugin_name_;
  std::string error_;
};

// The name of plugin instance i in m ("" when unnamed).
std::string plugin_instance_name(const mjModel* m, int instance);

}  // namespace dualhex::plugin
