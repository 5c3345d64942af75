#include "runner/sweep.h"

#include <cmath>
#include <filesystem>
#include <functional>

#include "runner/xml_reader.h"

namespace dualhex::runner {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct ParamDef {
  const char* name;
  xml::Range range;
  std::function<void(Scenario&, double)> apply;
};

void scale_all(std::array<double, 6>& a, double s) {
  for (double& x : a) x *= s;
}

const std::vector<ParamDef>& param_table() {
  static const std::vector<ParamDef> table = {
      {"vehicle.mass_scale", xml::closed(0.5, 2.0, ""), [](Scenario& s, double v) { s.imperfections.mass_scale = v; }},
      {"vehicle.inertia_scale", xml::closed(0.5, 2.0, ""), [](Scenario& s, double v) { s.imperfections.inertia_scale = v; }},
      {"vehicle.com_offset_x", xml::closed(-0.05, 0.05, "m"), [](Scenario& s, double v) { s.imperfections.fuselage_com_offset_m.x() = v; }},
      {"vehicle.com_offset_y", xml::closed(-0.05, 0.05, "m"), [](Scenario& s, double v) { s.imperfections.fuselage_com_offset_m.y() = v; }},
      {"vehicle.com_offset_z", xml::closed(-0.05, 0.05, "m"), [](Scenario& s, double v) { s.imperfections.fuselage_com_offset_m.z() = v; }},
      {"vehicle.C_L_scale", xml::closed(0.5, 1.5, ""), [](Scenario& s, double v) { scale_all(s.imperfections.C_L_scale, v); }},
      {"vehicle.C_T_scale", xml::closed(0.5, 1.5, ""), [](Scenario& s, double v) { scale_all(s.imperfections.C_T_scale, v); }},
      {"vehicle.motor_tau_scale", xml::closed(0.2, 5.0, ""), [](Scenario& s, double v) { scale_all(s.imperfections.motor_tau_scale, v); }},
      {"initial.roll_deg", xml::closed(-90.0, 90.0, "deg"), [](Scenario& s, double v) { s.initial_euler_rad.x() = v * kDegToRad; }},
      {"initial.pitch_deg", xml::closed(-90.0, 90.0, "deg"), [](Scenario& s, double v) { s.initial_euler_rad.y() = v * kDegToRad; }},
      {"initial.yaw_deg", xml::closed(-360.0, 360.0, "deg"), [](Scenario& s, double v) { s.initial_euler_rad.z() = v * kDegToRad; }},
      {"push.scale", xml::closed(0.0, 100.0, ""), [](Scenario& s, double v) {
         for (Push& p : s.pushes) {
           p.force_W_N *= v;
           p.torque_W_Nm *= v;
         }
       }},
  };
  return table;
}

// A parameter name is valid if it is in the table or is "gain." + a controller gain.
bool known_param(const std::string& name, xml::Range* range) {
  for (const ParamDef& d : param_table())
    if (name == d.name) {
      *range = d.range;
      return true;
    }
  if (name.rfind("gain.", 0) == 0) {
    if (const GainField* g = control::find_gain_field(name.substr(5))) {
      *range = xml::Range{g->min, g->max, g->min_exclusive, false, g->unit};
      return true;
    }
  }
  return false;
}

std::string param_list() {
  std::string s;
  for (const ParamDef& d : param_table()) s += std::string(s.empty() ? "" : ", ") + d.name;
  return s + ", gain.<name> (dualhex-sim gains)";
}

unsigned long long splitmix64(unsigned long long x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<std::string> sweep_param_names() {
  std::vector<std::string> names;
  for (const ParamDef& d : param_table()) names.push_back(std::string(d.name) + " " + d.range.text());
  names.push_back("gain.<name> (ranges: dualhex-sim gains)");
  return names;
}

double sweep_uniform(unsigned long long seed, int sample, int param) {
  const unsigned long long h = splitmix64(splitmix64(splitmix64(seed) ^ (unsigned long long)sample) ^ (unsigned long long)param);
  return (h >> 11) * (1.0 / 9007199254740992.0);  // 53 random bits in [0, 1)
}

bool apply_sweep_param(Scenario& sc, const std::string& name, double value, std::string* error) {
  xml::Range range;
  if (!known_param(name, &range)) {
    *error = "sweep parameter '" + name + "' is unknown; allowed: " + param_list();
    return false;
  }
  if (!std::isfinite(value) || !range.contains(value)) {
    *error = "sweep parameter '" + name + "' = " + xml::fmt(value) + " is out of range; allowed: " + range.text();
    return false;
  }
  if (name.rfind("gain.", 0) == 0) {
    set_gain(sc.controller, name.substr(5), value);
    sc.gain_overrides[name.substr(5)] = value;
    return true;
  }
  for (const ParamDef& d : param_table())
    if (name == d.name) d.apply(sc, value);
  return true;
}

bool load_sweep(const std::string& path, Sweep* out, std::string* error) {
  try {
    tinyxml2::XMLDocument doc;
    xml::load_document(path, &doc);
    xml::Reader r(path);
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (root == nullptr || std::string(root->Name()) != "sweep")
      r.fail(root, root ? root->Name() : "(root)", "the root element must be <sweep>", "sweep");
    r.check_attributes(root, {"name", "scenario", "mode", "seed", "samples", "base"});
    r.check_children(root, {"param"});
    Sweep s;
    s.file = path;
    r.require(root, "name", "a name of [a-z0-9_]");
    r.name(root, "name", &s.name);
    r.require(root, "scenario", "the scenario file to vary (relative to this file)");
    std::filesystem::path base = root->Attribute("scenario");
    if (base.is_relative()) base = std::filesystem::path(path).parent_path() / base;
    std::string why;
    if (!load_scenario(base.string(), &s.base, &why))
      r.fail(root, "sweep/scenario", "the base scenario does not load: " + why, "a valid scenario file");
    s.random = r.choice(root, "mode", {"grid", "random"}) == 1;
    double seed = 1, samples = 0;
    if (r.number(root, "seed", xml::closed(0, 9007199254740992.0, ""), &seed)) s.seed = (unsigned long long)seed;
    if (s.random) {
      r.require(root, "samples", "the number of random samples, [1, 100000]");
      r.number(root, "samples", xml::closed(1, 100000, ""), &samples);
      if (samples != std::floor(samples)) r.fail(root, "sweep/samples", "must be a whole number", "[1, 100000]");
      s.samples = int(samples);
    } else if (root->Attribute("samples")) {
      r.fail(root, "sweep/samples", "only for mode=\"random\" (a grid has one run per combination)", "mode=\"random\"");
    }
    const int base_choice = r.choice(root, "base", {"nominal", "imperfect"});
    s.base_imperfect = base_choice == 1;
    long grid = 1;
    for (const tinyxml2::XMLElement* p = root->FirstChildElement("param"); p; p = p->NextSiblingElement("param")) {
      r.check_attributes(p, {"name", "values", "min", "max"});
      r.check_children(p, {});
      SweepParam sp;
      r.require(p, "name", param_list());
      sp.name = p->Attribute("name");
      xml::Range range;
      if (!known_param(sp.name, &range)) r.fail(p, "param/name", "'" + sp.name + "' is unknown", param_list());
      if (s.random) {
        if (p->Attribute("values")) r.fail(p, "param/values", "not used by mode=\"random\"", "min and max");
        r.require(p, "min", range.text());
        r.require(p, "max", range.text());
        r.number(p, "min", range, &sp.min);
        r.number(p, "max", range, &sp.max);
        if (sp.min > sp.max) r.fail(p, "param/min", xml::fmt(sp.min) + " is above max " + xml::fmt(sp.max), "min <= max");
      } else {
        if (p->Attribute("min") || p->Attribute("max")) r.fail(p, "param/min", "not used by mode=\"grid\"", "values");
        r.require(p, "values", "one or more numbers, each in " + range.text());
        r.numbers(p, "values", range, &sp.values);
        grid *= long(sp.values.size());
        if (grid > 100000) r.fail(p, "param/values", "the grid has more than 100000 runs", "<= 100000 combinations");
      }
      s.params.push_back(sp);
    }
    if (s.params.empty()) r.fail(root, "sweep/param", "no parameters", "one or more <param> elements");
    *out = s;
    return true;
  } catch (const xml::XmlError& e) {
    *error = e.message;
    return false;
  }
}

bool expand_sweep(const Sweep& sweep, std::vector<RunSpec>* runs, std::string* error) {
  long count = sweep.random ? sweep.samples : 1;
  if (!sweep.random)
    for (const SweepParam& p : sweep.params) count *= long(p.values.size());
  for (long i = 0; i < count; ++i) {
    RunSpec run;
    run.scenario = sweep.base;
    run.scenario.imperfections = sweep.base_imperfect ? plugin::imperfect_vehicle() : plugin::Imperfections{};
    run.variant = VehicleVariant::kSwept;
    run.seed = sweep.random ? sweep.seed : 0;
    long rest = i;
    std::vector<double> values(sweep.params.size());
    for (int k = int(sweep.params.size()) - 1; k >= 0; --k) {
      const SweepParam& p = sweep.params[k];
      if (sweep.random) {
        values[k] = p.min + (p.max - p.min) * sweep_uniform(sweep.seed, int(i), k);
      } else {
        values[k] = p.values[rest % long(p.values.size())];
        rest /= long(p.values.size());
      }
    }
    for (size_t k = 0; k < sweep.params.size(); ++k) {
      if (!apply_sweep_param(run.scenario, sweep.params[k].name, values[k], error)) {
        *error = sweep.file + ": sample " + std::to_string(i) + ": " + *error;
        return false;
      }
      run.params[sweep.params[k].name] = values[k];
    }
    char idx[16];
    std::snprintf(idx, sizeof idx, "%04ld", i);
    run.name = sweep.name + "_" + idx;
    runs->push_back(std::move(run));
  }
  return true;
}

}  // namespace dualhex::runner
