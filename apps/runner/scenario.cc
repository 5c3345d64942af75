// Scenario file parser (format: scenarios/README.md). Strict: unknown elements or
// attributes, malformed numbers, non-finite values and out-of-range values are errors with
// "FILE:LINE: ELEMENT/ATTRIBUTE: problem; allowed: RANGE". No MuJoCo here.
#include "runner/scenario.h"

#include "dualhex/plugin/sensor_fields.h"
#include "runner/metric_names.h"
#include "runner/xml_reader.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <set>
#include <sstream>
#include <utility>

namespace dualhex::runner {
namespace {

namespace fs = std::filesystem;
using xml::any_finite;
using xml::at_least;
using xml::closed;
using xml::fmt;
using xml::is_name;
using xml::join;
using xml::kMaxNameLength;
using xml::left_open;
using xml::parse_number;
using xml::Range;
using xml::split_ws;
using xml::trim;
using control::ControllerSettings;
using control::PidGains;
using control::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMaxSteps = 1e8;

// ---------------------------------------------------------------------------------------
// Ranges and their text.

Range range_of(const GainField& f) { return Range{f.min, f.max, f.min_exclusive, false, f.unit}; }

// Metric names end in their SI unit (energy_J, peak_motor_current_A): upper case is allowed
// in them, unlike in scenario names (which name output folders).
const char* const kMetricNameRule = "1 to 100 characters of [A-Za-z0-9_] (a key of the summary's metrics)";
bool is_metric_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxNameLength) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// ---------------------------------------------------------------------------------------
// The parser. Errors are thrown as xml::XmlError inside and caught in load_scenario.

class Parser : public xml::Reader {
 public:
  using Reader::Reader;

  void parse(const tinyxml2::XMLDocument& doc, Scenario* s);

 private:
  void parse_model(const tinyxml2::XMLElement* root, const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_simulation(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_initial(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_reference(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_controller(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_imperfections(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_push(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_fault(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_battery(const tinyxml2::XMLElement* e, Scenario* s) const;
  void parse_air(const tinyxml2::XMLElement* root, Scenario* s) const;
  void parse_sensors(const tinyxml2::XMLElement* e, Scenario* s) const;
  // The attributes of one sensor element from plugin::sensor_fields(), into each target
  // (an IMU index, or -1 for the UWB).
  void sensor_numbers(const tinyxml2::XMLElement* e, plugin::SensorField::Group group, plugin::SensorConfig& c,
                      const std::vector<int>& targets) const;
  void parse_expect(const tinyxml2::XMLElement* e, Scenario* s) const;
  void keyframes(const tinyxml2::XMLElement* list, const char* child, std::vector<control::Keyframe>* out,
                 const std::function<control::Vec3(const tinyxml2::XMLElement*)>& value) const;
};

const Range kPosition = closed(-1000.0, 1000.0, "m");
const Range kDuration = left_open(0.0, 3600.0, "s");
const Range kRate = left_open(0.0, 10000.0, "Hz");
const Range kTime = at_least(0.0, "s");

void Parser::parse(const tinyxml2::XMLDocument& doc, Scenario* s) {
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr) fail(nullptr, "scenario", "no root element", "<scenario name=\"...\"> ... </scenario>");
  if (std::strcmp(root->Name(), "scenario") != 0)
    fail(root, root->Name(), "the root element must be <scenario>", "scenario");
  check_attributes(root, {"name", "description"});
  check_children(root, {"model", "simulation", "vehicle", "imperfections", "initial", "reference", "controller",
                        "sensors", "push", "fault", "battery", "wind", "gust", "aerodynamics", "expect"});
  require(root, "name", "1 to " + std::to_string(kMaxNameLength) + " characters of [a-z0-9_]");
  name(root, "name", &s->name);
  if (const char* d = root->Attribute("description")) s->description = d;

  // The named imperfect set; <imperfections> overrides parts of it.
  s->imperfections = plugin::imperfect_vehicle();

  parse_model(root, single(root, "model"), s);
  const tinyxml2::XMLElement* sim = single(root, "simulation");
  if (sim != nullptr) parse_simulation(sim, s);
  if (const tinyxml2::XMLElement* e = single(root, "vehicle")) {
    check_attributes(e, {"variant"});
    check_children(e, {});
    const int v = choice(e, "variant", {"nominal", "imperfect"});
    if (v >= 0) s->variant = v == 0 ? VehicleVariant::kNominal : VehicleVariant::kImperfect;
  }
  if (const tinyxml2::XMLElement* e = single(root, "imperfections")) parse_imperfections(e, s);
  if (const tinyxml2::XMLElement* e = single(root, "initial")) parse_initial(e, s);
  const tinyxml2::XMLElement* ref = single(root, "reference");
  if (ref == nullptr)
    fail(root, "scenario/reference", "missing (required)", "one <reference> with one path element");
  parse_reference(ref, s);
  const tinyxml2::XMLElement* ctl = single(root, "controller");
  if (ctl != nullptr) parse_controller(ctl, s);
  for (const tinyxml2::XMLElement* e = root->FirstChildElement("push"); e; e = e->NextSiblingElement("push"))
    parse_push(e, s);
  for (const tinyxml2::XMLElement* e = root->FirstChildElement("fault"); e; e = e->NextSiblingElement("fault"))
    parse_fault(e, s);
  if (const tinyxml2::XMLElement* e = single(root, "battery")) parse_battery(e, s);
  parse_air(root, s);
  for (const tinyxml2::XMLElement* e = root->FirstChildElement("expect"); e; e = e->NextSiblingElement("expect"))
    parse_expect(e, s);
  if (const tinyxml2::XMLElement* e = single(root, "sensors")) {
    parse_sensors(e, s);
    // Checks that depend on the timestep and on several elements at once.
    const std::string why = plugin::validate_sensor_config(s->sensors, s->estimator, s->timestep_s);
    if (!why.empty()) fail(e, "sensors", why, "rates <= 1/timestep, uwb latency within the estimator's history");
  }

  // A loop cannot run faster than the physics (checked here: the timestep and the rates may
  // come from different elements, or from the defaults).
  const double physics_hz = 1.0 / s->timestep_s;
  const std::pair<const char*, double> rates[3] = {{"position_rate", s->controller.position_rate_hz},
                                                   {"attitude_rate", s->controller.attitude_rate_hz},
                                                   {"frame_rate", s->controller.frame_rate_hz}};
  for (const auto& [attr, hz] : rates) {
    if (hz * s->timestep_s > 1.0 + 1e-9) {
      const bool written = ctl != nullptr && ctl->Attribute(attr) != nullptr;
      fail(written ? ctl : (sim != nullptr ? sim : root), std::string("controller/") + attr,
           fmt(hz) + " Hz" + (written ? "" : " (default)") + " is faster than the physics (1/timestep = " +
               fmt(physics_hz) + " Hz)",
           left_open(0.0, std::min(10000.0, physics_hz), "Hz").text());
    }
  }
}

void Parser::parse_model(const tinyxml2::XMLElement* root, const tinyxml2::XMLElement* e, Scenario* s) const {
  std::string model_file = "../models/scene.xml";
  const std::string allowed = "an existing, readable MJCF file (relative paths: from the scenario file's directory)";
  if (e != nullptr) {
    check_attributes(e, {"file"});
    check_children(e, {});
    if (const char* f = e->Attribute("file")) {
      model_file = f;
      if (trim(model_file).empty()) fail(e, "model/file", "empty path", allowed);
    }
  }
  fs::path p(model_file);
  if (p.is_relative()) {
    fs::path dir = fs::path(file()).parent_path();
    p = dir / p;
  }
  p = p.lexically_normal();
  const tinyxml2::XMLElement* where = e != nullptr ? e : root;
  std::error_code ec;
  if (!fs::exists(p, ec)) fail(where, "model/file", "model file " + p.string() + " does not exist", allowed);
  if (!fs::is_regular_file(p, ec)) fail(where, "model/file", "model file " + p.string() + " is not a regular file", allowed);
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail(where, "model/file", "model file " + p.string() + " cannot be read (" + std::strerror(err) + ")", allowed);
  }
  s->model_path = p.string();
}

void Parser::parse_simulation(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"duration", "timestep", "trace_rate", "settle_time"});
  check_children(e, {});
  number(e, "duration", kDuration, &s->duration_s);
  number(e, "timestep", closed(1e-5, 0.01, "s"), &s->timestep_s);
  number(e, "trace_rate", kRate, &s->trace_rate_hz);
  const Range settle{0.0, s->duration_s, false, true, "s (below the duration)"};
  if (!number(e, "settle_time", settle, &s->settle_time_s) && !settle.contains(s->settle_time_s))
    fail(e, "simulation/settle_time", fmt(s->settle_time_s) + " is out of range", settle.text());
  const double steps = s->duration_s / s->timestep_s;
  if (steps > kMaxSteps)
    fail(e, e->Attribute("duration") ? "simulation/duration" : "simulation/timestep",
         "absurd size: " + fmt(s->duration_s) + " s at " + fmt(s->timestep_s) + " s is " + fmt(steps) + " steps",
         "duration / timestep <= " + fmt(kMaxSteps) + " steps");
}

void Parser::parse_imperfections(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"com_offset", "C_L_scale", "C_T_scale", "motor_tau_scale", "rotor_inertia_scale",
                       "top_inertia_scale", "bottom_inertia_scale", "top_com_offset", "bottom_com_offset",
                       "hinge_friction"});
  check_children(e, {});
  plugin::Imperfections& imp = s->imperfections;
  vec3(e, "com_offset", closed(-0.1, 0.1, "m"), &imp.fuselage_com_offset_m);
  const Range scale = left_open(0.0, 10.0, "");
  array6(e, "C_L_scale", scale, &imp.C_L_scale);
  array6(e, "C_T_scale", scale, &imp.C_T_scale);
  array6(e, "motor_tau_scale", scale, &imp.motor_tau_scale);
  array6(e, "rotor_inertia_scale", scale, &imp.rotor_inertia_scale);
  vec3(e, "top_inertia_scale", scale, &imp.frame_inertia_scale[0]);
  vec3(e, "bottom_inertia_scale", scale, &imp.frame_inertia_scale[1]);
  vec3(e, "top_com_offset", closed(-0.05, 0.05, "m"), &imp.frame_com_offset_m[0]);
  vec3(e, "bottom_com_offset", closed(-0.05, 0.05, "m"), &imp.frame_com_offset_m[1]);
  number(e, "hinge_friction", closed(0.0, 1.0, "N m"), &imp.hinge_friction_Nm);
}

void Parser::parse_initial(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"position", "attitude", "velocity", "on_ground", "rotors_at_hover"});
  check_children(e, {});
  vec3(e, "position", kPosition, &s->initial_position_W);
  double att[3];
  if (vector(e, "attitude", 3, closed(-360.0, 360.0, "deg"), att)) {
    // Roll and pitch have the tighter range; vector() checked the common one.
    for (int i = 0; i < 2; ++i)
      if (std::fabs(att[i]) > 90.0)
        fail(e, "initial/attitude", fmt(att[i]) + (i == 0 ? " (roll)" : " (pitch)") + " is out of range",
             "roll, pitch in [-90, 90] deg, yaw in [-360, 360] deg");
    s->initial_euler_rad = Vec3(att[0], att[1], att[2]) * kDegToRad;
  }
  vec3(e, "velocity", closed(-50.0, 50.0, "m/s"), &s->initial_velocity_W);
  boolean(e, "on_ground", &s->start_on_ground);
  boolean(e, "rotors_at_hover", &s->start_rotors_at_hover);
}

void Parser::keyframes(const tinyxml2::XMLElement* list, const char* child, std::vector<control::Keyframe>* out,
                       const std::function<control::Vec3(const tinyxml2::XMLElement*)>& value) const {
  check_attributes(list, {});
  out->clear();
  for (const tinyxml2::XMLElement* k = list->FirstChildElement(child); k; k = k->NextSiblingElement(child)) {
    control::Keyframe kf;
    require(k, "t", kTime.text());
    number(k, "t", kTime, &kf.t_s);
    if (!out->empty() && !(kf.t_s > out->back().t_s))
      fail(k, field(k, "t"), fmt(kf.t_s) + " is not after the previous " + child + "'s " + fmt(out->back().t_s),
           "strictly increasing times >= 0 s");
    kf.value = value(k);
    out->push_back(kf);
  }
  if (out->empty())
    fail(list, std::string(list->Name()) + "/" + child, "no <" + std::string(child) + "> given", "at least one");
}

void Parser::parse_reference(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {});
  check_children(e, {"setpoint", "circle", "line", "figure_eight", "waypoints", "attitude"});
  control::ReferenceSpec& r = s->reference;
  const tinyxml2::XMLElement* path = nullptr;
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::strcmp(c->Name(), "attitude") == 0) continue;
    if (path != nullptr)
      fail(c, std::string("reference/") + c->Name(),
           "a second path element (the first is <" + std::string(path->Name()) + "> at line " +
               std::to_string(path->GetLineNum()) + ")",
           "exactly one of setpoint, circle, line, figure_eight, waypoints");
    path = c;
  }
  if (path == nullptr)
    fail(e, "reference", "no path element", "exactly one of setpoint, circle, line, figure_eight, waypoints");

  const std::string kind = path->Name();
  const tinyxml2::XMLElement* p = path;
  if (kind == "setpoint") {
    r.path = control::PathType::kSetpoint;
    check_attributes(p, {"position"});
    check_children(p, {});
    vec3(p, "position", kPosition, &r.setpoint_W);
  } else if (kind == "circle" || kind == "figure_eight") {
    const bool circle = kind == "circle";
    r.path = circle ? control::PathType::kCircle : control::PathType::kFigureEight;
    const char* size_attr = circle ? "radius" : "size";
    if (circle) check_attributes(p, {"center", "radius", "period", "phase"});
    else check_attributes(p, {"center", "size", "period", "phase"});
    check_children(p, {});
    vec3(p, "center", kPosition, &r.center_W);
    number(p, size_attr, left_open(0.0, 100.0, "m"), &r.radius_m);
    double period = 0.0;
    if (number(p, "period", kDuration, &period)) r.angular_rate_rad_s = 2.0 * kPi / period;
    double phase = 0.0;
    if (number(p, "phase", closed(-360.0, 360.0, "deg"), &phase)) r.phase_rad = phase * kDegToRad;
  } else if (kind == "line") {
    r.path = control::PathType::kLine;
    check_attributes(p, {"from", "to", "start", "duration"});
    check_children(p, {});
    vec3(p, "from", kPosition, &r.from_W);
    vec3(p, "to", kPosition, &r.to_W);
    number(p, "start", kTime, &r.t_start_s);
    number(p, "duration", kDuration, &r.duration_s);
  } else {  // waypoints
    r.path = control::PathType::kWaypoints;
    check_children(p, {"waypoint"});
    keyframes(p, "waypoint", &r.waypoints, [this](const tinyxml2::XMLElement* k) -> Vec3 {
      check_attributes(k, {"t", "position"});
      check_children(k, {});
      require(k, "position", "3 numbers, each in " + kPosition.text());
      Vec3 v = Vec3::Zero();
      vec3(k, "position", kPosition, &v);
      return v;
    });
  }

  if (const tinyxml2::XMLElement* a = single(e, "attitude")) {
    check_children(a, {"key"});
    keyframes(a, "key", &r.attitude, [this](const tinyxml2::XMLElement* k) -> Vec3 {
      check_attributes(k, {"t", "roll", "pitch", "yaw"});
      check_children(k, {});
      double roll = 0.0, pitch = 0.0, yaw = 0.0;
      number(k, "roll", closed(-90.0, 90.0, "deg"), &roll);
      number(k, "pitch", closed(-90.0, 90.0, "deg"), &pitch);
      number(k, "yaw", closed(-360.0, 360.0, "deg"), &yaw);
      return Vec3(roll * kDegToRad, pitch * kDegToRad, yaw * kDegToRad);
    });
  }
}

void Parser::parse_controller(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"position_rate", "attitude_rate", "frame_rate", "mixer", "paper_k"});
  check_children(e, {"gain"});
  ControllerSettings& c = s->controller;
  number(e, "position_rate", kRate, &c.position_rate_hz);
  number(e, "attitude_rate", kRate, &c.attitude_rate_hz);
  number(e, "frame_rate", kRate, &c.frame_rate_hz);
  const int mode = choice(e, "mixer", {"exact", "paper"});
  if (mode >= 0) c.mixer.mode = mode == 0 ? control::MixerMode::kExact : control::MixerMode::kPaper;
  number(e, "paper_k", left_open(0.0, 10.0, ""), &c.mixer.paper_k);

  std::map<std::string, int> seen;  // name -> line
  for (const tinyxml2::XMLElement* g = e->FirstChildElement("gain"); g; g = g->NextSiblingElement("gain")) {
    check_attributes(g, {"name", "value"});
    check_children(g, {});
    require(g, "name", "a name from gain_fields() (dualhex-sim --help, scenarios/README.md)");
    const std::string gname = g->Attribute("name");
    const GainField* entry = control::find_gain_field(gname);
    if (entry == nullptr)
      fail(g, "gain/name", "unknown gain \"" + gname + "\"", "a name from gain_fields() (dualhex-sim --help, scenarios/README.md)");
    if (seen.count(gname) != 0)
      fail(g, "gain/name", "gain \"" + gname + "\" given twice (first at line " + std::to_string(seen[gname]) + ")",
           "each gain at most once");
    seen[gname] = g->GetLineNum();
    const Range r = range_of(*entry);
    std::string allowed = r.text() + (entry->integer ? ", whole numbers" : "");
    require(g, "value", allowed);
    const std::string text = trim(g->Attribute("value"));
    double v = 0.0;
    if (!parse_number(text, &v))
      fail(g, "gain/value", "\"" + text + "\" is not a finite number (gain " + gname + ")", allowed);
    if (!r.contains(v)) fail(g, "gain/value", text + " is out of range for " + gname, allowed);
    if (entry->integer && v != std::floor(v))
      fail(g, "gain/value", text + " is not a whole number (gain " + gname + ")", allowed);
    control::set_gain(c, gname, v);
    s->gain_overrides[gname] = v;
  }
}

void Parser::parse_push(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"start", "duration", "force", "torque"});
  check_children(e, {});
  Push p;
  number(e, "start", kTime, &p.t_start_s);
  require(e, "duration", kDuration.text());
  number(e, "duration", kDuration, &p.duration_s);
  vec3(e, "force", closed(-100.0, 100.0, "N"), &p.force_W_N);
  vec3(e, "torque", closed(-10.0, 10.0, "N m"), &p.torque_W_Nm);
  s->pushes.push_back(p);
}

void Parser::parse_fault(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"rotor", "start", "type", "thrust_scale"});
  check_children(e, {});
  RotorFault f;
  double rotor = 0;
  require(e, "rotor", "1 to 6");
  number(e, "rotor", closed(1, 6, ""), &rotor);
  if (rotor != std::floor(rotor)) fail(e, field(e, "rotor"), "must be a whole number", "1 to 6");
  f.rotor = int(rotor);
  require(e, "start", kTime.text());
  number(e, "start", kTime, &f.t_start_s);
  const int kind = choice(e, "type", {kFaultTypeNames[0], kFaultTypeNames[1], kFaultTypeNames[2]});
  if (kind >= 0) f.kind = static_cast<plugin::RotorFaultKind>(kind);
  // A lost prop and a locked motor have no partial thrust: a scale there would be ignored,
  // so it is refused rather than silently dropped.
  if (f.kind != plugin::RotorFaultKind::kThrust && e->Attribute("thrust_scale") != nullptr)
    fail(e, field(e, "thrust_scale"),
         std::string("not allowed with type=\"") + kFaultTypeNames[kind] + "\" (it makes no thrust)",
         "thrust_scale only with type=\"thrust\" (the default)");
  number(e, "thrust_scale", closed(0.0, 1.0, ""), &f.thrust_scale);
  for (const RotorFault& other : s->faults)
    if (other.rotor == f.rotor) fail(e, field(e, "rotor"), "rotor " + std::to_string(f.rotor) + " has a fault already", "one fault per rotor");
  s->faults.push_back(f);
}

void Parser::parse_battery(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"initial_soc", "end_soc"});
  check_children(e, {});
  BatterySettings& b = s->battery;
  double soc = 1.0;
  if (number(e, "initial_soc", left_open(0.0, 1.0, "(state of charge)"), &soc)) b.initial_soc = soc;
  // end_soc must leave charge to fly on; without initial_soc it is checked against a full pack
  // (a model whose config starts below end_soc ends its flight at the first step, with the event).
  const Range end{0.0, b.initial_soc.value_or(1.0), false, true,
                  b.initial_soc ? "(state of charge, below initial_soc)" : "(state of charge, below 1)"};
  number(e, "end_soc", end, &b.end_soc);
}

void Parser::parse_air(const tinyxml2::XMLElement* root, Scenario* s) const {
  AirSettings& air = s->air;
  if (const tinyxml2::XMLElement* e = single(root, "aerodynamics")) {
    check_attributes(e, {"interference", "rotor_drag", "inflow", "ground_effect", "airframe_drag"});
    check_children(e, {});
    std::optional<bool>* fields[] = {&air.interference, &air.rotor_drag, &air.inflow, &air.ground_effect,
                                     &air.airframe_drag};
    const char* names[] = {"interference", "rotor_drag", "inflow", "ground_effect", "airframe_drag"};
    for (int k = 0; k < 5; ++k) {
      const int v = choice(e, names[k], {"false", "true"});
      if (v >= 0) *fields[k] = v == 1;
    }
  }
  const tinyxml2::XMLElement* wind = single(root, "wind");
  const tinyxml2::XMLElement* gust = root->FirstChildElement("gust");
  if (!wind && !gust) return;
  physics::WindSettings w;
  if (wind) {
    check_attributes(wind, {"mean", "turbulence", "seed"});
    check_children(wind, {});
    vec3(wind, "mean", closed(-50.0, 50.0, "m/s"), &w.mean_W);
    const int t = choice(wind, "turbulence", {"none", "light", "moderate", "severe"});
    if (t >= 0) w.turbulence = static_cast<physics::Turbulence>(t);
    double seed = 1.0;
    if (number(wind, "seed", closed(0.0, 9007199254740992.0, "(a whole number)"), &seed)) {
      if (seed != std::floor(seed)) fail(wind, field(wind, "seed"), "is not a whole number", "a whole number in [0, 2^53]");
      w.seed = static_cast<std::uint64_t>(seed);
    }
  }
  for (; gust; gust = gust->NextSiblingElement("gust")) {
    check_attributes(gust, {"start", "duration", "amplitude"});
    check_children(gust, {});
    if (w.gust_count == physics::kMaxGusts)
      fail(gust, "scenario/gust", "more than " + std::to_string(physics::kMaxGusts) + " gusts",
           "at most " + std::to_string(physics::kMaxGusts));
    physics::Gust& g = w.gusts[w.gust_count++];
    require(gust, "start", "a time in s");
    require(gust, "duration", "a duration in s");
    require(gust, "amplitude", "vx vy vz in m/s");
    number(gust, "start", closed(0.0, 1e6, "s"), &g.start_s);
    number(gust, "duration", left_open(0.0, 1e6, "s"), &g.duration_s);
    vec3(gust, "amplitude", closed(-50.0, 50.0, "m/s"), &g.amplitude_m_s);
  }
  air.wind = w;
}

// The attribute names of a sensor element: `extra`, then the table's.
std::vector<std::string> sensor_attributes(plugin::SensorField::Group group, std::vector<std::string> extra) {
  for (const plugin::SensorField& f : plugin::sensor_fields())
    if (f.group == group) extra.push_back(f.name);
  return extra;
}

void Parser::sensor_numbers(const tinyxml2::XMLElement* e, plugin::SensorField::Group group, plugin::SensorConfig& c,
                            const std::vector<int>& targets) const {
  for (const plugin::SensorField& f : plugin::sensor_fields()) {
    if (f.group != group) continue;
    const Range r = f.lo_open ? left_open(f.lo, f.hi, f.unit) : closed(f.lo, f.hi, f.unit);
    double v = 0.0;
    if (!number(e, f.name, r, &v)) continue;
    if (f.integer && v != std::floor(v))
      fail(e, std::string(e->Name()) + "/" + f.name, fmt(v) + " is not a whole number",
           "whole numbers in [" + fmt(f.lo) + ", " + fmt(f.hi) + "]");
    for (int t : targets) f.set(c, t, v * f.to_si);
  }
}

void Parser::parse_sensors(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"mode", "seed", "noise_bandwidth"});
  check_children(e, {"uwb", "imu", "dropout", "stuck", "estimator"});
  plugin::SensorConfig& c = s->sensors;
  const int mode = choice(e, "mode", {"ideal", "sensors"});
  if (mode >= 0) c.mode = mode == 0 ? plugin::SensingMode::kIdeal : plugin::SensingMode::kSensors;
  double seed = 0.0;
  if (number(e, "seed", closed(0.0, 9007199254740992.0, ""), &seed)) {
    if (seed != std::floor(seed)) fail(e, "sensors/seed", fmt(seed) + " is not a whole number", "whole numbers in [0, 2^53]");
    c.seed = static_cast<std::uint64_t>(seed);
  }
  number(e, "noise_bandwidth", left_open(0.0, 0.5, "(fraction of each sensor's rate)"), &c.noise_bandwidth_fraction);

  if (const tinyxml2::XMLElement* u = single(e, "uwb")) {
    check_attributes(u, sensor_attributes(plugin::SensorField::Group::kUwb, {}));
    check_children(u, {});
    sensor_numbers(u, plugin::SensorField::Group::kUwb, c, {-1});
  }
  std::map<int, int> imu_seen;  // index -> line
  for (const tinyxml2::XMLElement* m = e->FirstChildElement("imu"); m; m = m->NextSiblingElement("imu")) {
    check_attributes(m, sensor_attributes(plugin::SensorField::Group::kImu, {"body"}));
    check_children(m, {});
    require(m, "body", "fuselage, top, bottom, frames");
    const int body = choice(m, "body", {"fuselage", "top", "bottom", "frames"});
    std::vector<int> targets = body == 3 ? std::vector<int>{1, 2} : std::vector<int>{body};
    for (int t : targets) {
      if (imu_seen.count(t) != 0)
        fail(m, "imu/body", "IMU " + std::string(t == 0 ? "fuselage" : t == 1 ? "top" : "bottom") +
                                " configured twice (first at line " + std::to_string(imu_seen[t]) + ")",
             "each IMU at most once");
      imu_seen[t] = m->GetLineNum();
    }
    sensor_numbers(m, plugin::SensorField::Group::kImu, c, targets);
  }
  for (const tinyxml2::XMLElement* d = e->FirstChildElement("dropout"); d; d = d->NextSiblingElement("dropout")) {
    check_attributes(d, {"sensor", "start", "duration"});
    check_children(d, {});
    require(d, "sensor", "uwb");
    choice(d, "sensor", {"uwb"});
    plugin::Dropout w;
    require(d, "start", kTime.text());
    number(d, "start", kTime, &w.start_s);
    require(d, "duration", kDuration.text());
    number(d, "duration", kDuration, &w.duration_s);
    c.uwb_dropouts.push_back(w);
  }
  std::map<int, int> stuck_seen;  // sensor -> line
  const std::string stuck_names = "uwb, fuselage_gyro, top_gyro, bottom_gyro, fuselage_accel, top_accel, bottom_accel";
  for (const tinyxml2::XMLElement* k = e->FirstChildElement("stuck"); k; k = k->NextSiblingElement("stuck")) {
    check_attributes(k, {"sensor", "start"});
    check_children(k, {});
    require(k, "sensor", stuck_names);
    const int which = choice(k, "sensor", {"fuselage_gyro", "top_gyro", "bottom_gyro", "fuselage_accel", "top_accel",
                                           "bottom_accel", "uwb"});
    if (stuck_seen.count(which) != 0)
      fail(k, "stuck/sensor",
           std::string(plugin::kStuckSensorNames[which]) + " is stuck already (line " +
               std::to_string(stuck_seen[which]) + ")",
           "each sensor at most once");
    stuck_seen[which] = k->GetLineNum();
    plugin::Stuck f;
    f.sensor = static_cast<plugin::StuckSensor>(which);
    require(k, "start", kTime.text());
    number(k, "start", kTime, &f.start_s);
    c.stuck.push_back(f);
  }
  if (const tinyxml2::XMLElement* x = single(e, "estimator")) {
    check_attributes(x, {"attitude_kp", "attitude_ki", "frame_kp", "frame_ki", "kf_rate", "accel_noise", "bias_walk",
                         "delay_compensation", "fuse_velocity", "acceleration_reference"});
    check_children(x, {});
    control::EstimatorSettings& es = s->estimator;
    const Range g = closed(0.0, 1000.0, "1/s");
    number(x, "attitude_kp", g, &es.fuselage.kp);
    number(x, "attitude_ki", closed(0.0, 1000.0, "1/s^2"), &es.fuselage.ki);
    number(x, "frame_kp", g, &es.frame.kp);
    number(x, "frame_ki", closed(0.0, 1000.0, "1/s^2"), &es.frame.ki);
    number(x, "kf_rate", left_open(0.0, 10000.0, "Hz"), &es.kf_rate_hz);
    if (es.kf_rate_hz * s->timestep_s > 1.0 + 1e-9)
      fail(x, "estimator/kf_rate", fmt(es.kf_rate_hz) + " Hz is faster than the physics", "<= 1/timestep");
    number(x, "accel_noise", left_open(0.0, 100.0, "m/s^2/sqrt(Hz)"), &es.accel_noise_m_s2_rthz);
    number(x, "bias_walk", closed(0.0, 100.0, "m/s^3/sqrt(Hz)"), &es.accel_bias_walk_m_s3_rthz);
    boolean(x, "delay_compensation", &es.delay_compensation);
    boolean(x, "fuse_velocity", &es.fuse_uwb_velocity);
    boolean(x, "acceleration_reference", &es.kf_acceleration_reference);
  }
}

void Parser::parse_expect(const tinyxml2::XMLElement* e, Scenario* s) const {
  check_attributes(e, {"metric", "max", "min", "max_imperfect", "min_imperfect"});
  check_children(e, {});
  Expectation x;
  x.line = e->GetLineNum();
  require(e, "metric", kMetricNameRule);
  x.metric = e->Attribute("metric");
  if (!is_metric_name(x.metric)) fail(e, "expect/metric", "\"" + x.metric + "\" is not a valid metric name", kMetricNameRule);
  double v = 0.0;
  if (number(e, "max", any_finite(), &v)) x.max = v;
  if (number(e, "min", any_finite(), &v)) x.min = v;
  if (number(e, "max_imperfect", any_finite(), &v)) x.max_imperfect = v;
  if (number(e, "min_imperfect", any_finite(), &v)) x.min_imperfect = v;
  if (!x.max && !x.min) fail(e, "expect/max", "neither max nor min given", "at least one of max, min");
  if (x.max && x.min && *x.min > *x.max)
    fail(e, "expect/min", fmt(*x.min) + " is above max " + fmt(*x.max), "min <= max");
  if (x.max_imperfect && x.min_imperfect && *x.min_imperfect > *x.max_imperfect)
    fail(e, "expect/min_imperfect", fmt(*x.min_imperfect) + " is above max_imperfect " + fmt(*x.max_imperfect),
         "min_imperfect <= max_imperfect");
  // Last, so that a malformed limit is reported as such first.
  const std::vector<std::string>& known = metric_names();
  if (std::find(known.begin(), known.end(), x.metric) == known.end()) {
    std::string all;
    for (const std::string& n : known) all += (all.empty() ? "" : ", ") + n;
    fail(e, "expect/metric", "\"" + x.metric + "\" is not a metric of the summary", all);
  }
  s->expectations.push_back(x);
}

}  // namespace

bool override_gain(const std::string& g, Scenario* sc, std::string* error) {
  const size_t eq = g.find('=');
  const GainField* entry = eq == std::string::npos ? nullptr : control::find_gain_field(g.substr(0, eq));
  if (entry == nullptr) {
    *error = "not NAME=VALUE with a gain NAME; allowed: the names of `dualhex-sim gains`";
    return false;
  }
  const Range r = range_of(*entry);
  const std::string allowed = r.text() + (entry->integer ? ", whole numbers" : "");
  double v = 0.0;
  if (!parse_number(trim(g.substr(eq + 1)), &v) || !r.contains(v) || (entry->integer && v != std::floor(v))) {
    *error = "value not allowed for " + entry->name + "; allowed: " + allowed;
    return false;
  }
  control::set_gain(sc->controller, entry->name, v);
  sc->gain_overrides[entry->name] = v;
  return true;
}

bool override_plugin_config(const std::string& g, Scenario* sc, std::string* error) {
  const size_t eq = g.find('=');
  const std::string key = eq == std::string::npos ? "" : trim(g.substr(0, eq));
  const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
  });
  if (!key_ok) {
    *error = "not KEY=VALUE with a config KEY of letters, digits, '.' and '_'; allowed: the keys of plugin/README.md";
    return false;
  }
  const std::string value = trim(g.substr(eq + 1));
  if (value.empty()) {
    *error = "'" + key + "' has an empty value; allowed: KEY=VALUE with the value (plugin/README.md lists each key's range)";
    return false;
  }
  sc->plugin_config[key] = value;
  return true;
}

bool load_scenario_text(const std::string& text, const std::string& name, Scenario* out, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  try {
    tinyxml2::XMLDocument doc;
    const tinyxml2::XMLError rc = doc.Parse(text.data(), text.size());
    if (rc != tinyxml2::XML_SUCCESS) {
      std::string msg = name;
      if (doc.ErrorLineNum() > 0) msg += ":" + std::to_string(doc.ErrorLineNum());
      msg += ": malformed XML: ";
      msg += doc.ErrorStr() ? doc.ErrorStr() : doc.ErrorName();
      *error = xml::one_line(msg);
      return false;
    }
    Scenario s;
    s.file = name;
    Parser(name).parse(doc, &s);
    if (out != nullptr) *out = std::move(s);
    return true;
  } catch (const xml::XmlError& e) {
    *error = e.message;
  } catch (const std::exception& e) {
    *error = name + ": internal error while reading the scenario: " + e.what();
  } catch (...) {
    *error = name + ": internal error while reading the scenario";
  }
  return false;
}

bool load_scenario(const std::string& path, Scenario* out, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  std::string text;
  try {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      *error = path + ": cannot read scenario file: " + std::strerror(EISDIR);
      return false;
    }
    errno = 0;
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (fp == nullptr) {
      *error = path + ": cannot read scenario file: " + std::strerror(errno);
      return false;
    }
    // The whole file, read to its end (also from a pipe).
    char buf[65536];
    errno = 0;
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, fp)) > 0) text.append(buf, n);
    const bool read_failed = std::ferror(fp) != 0;
    const int read_errno = errno;
    std::fclose(fp);
    if (read_failed) {
      *error = path + ": cannot read scenario file: " + std::strerror(read_errno != 0 ? read_errno : EIO);
      return false;
    }
  } catch (const std::exception& e) {
    *error = path + ": internal error while reading the scenario: " + e.what();
    return false;
  }
  return load_scenario_text(text, path, out, error);
}

}  // namespace dualhex::runner
