#include "runner/flight_monitor.h"

#include <cmath>
#include <cstdio>

#include "dualhex/controller/body_controller.h"
#include "dualhex/plugin/ideal_measurement.h"

namespace dualhex::runner {
namespace {
constexpr double kDeg = 57.29577951308232;
std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

void FlightMonitor::add_event(double t_s, const std::string& type, const std::string& detail) {
  events_.push_back(FlightEvent{t_s, type, detail});
}

void FlightMonitor::add_sample(const Sample& s) {
  if (lost_control_ || s.t_s + 1e-9 < sc_.settle_time_s) return;
  const double e_pos = (s.p_W - s.ref_p_W).norm();
  const control::Mat3 R = control::rotation_from_euler_zyx(s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
  const control::Mat3 R_ref =
      control::rotation_from_euler_zyx(s.ref_euler_rad.x(), s.ref_euler_rad.y(), s.ref_euler_rad.z());
  const double e_att = control::attitude_error_B(R, R_ref).norm() * kDeg;
  if (e_pos > kLostPosition_m || e_att > kLostAttitude_deg) {
    lost_control_ = true;
    add_event(s.t_s, "loss_of_control", fmt("position error %.3g m, attitude error %.3g deg", e_pos, e_att));
  }
}

void FlightMonitor::add_step(const mjModel* m, const mjData* d) {
  bool contact = false;
  for (int i = 0; i < d->ncon && !contact; ++i) {
    const int b1 = m->body_rootid[m->geom_bodyid[d->contact[i].geom1]];
    const int b2 = m->body_rootid[m->geom_bodyid[d->contact[i].geom2]];
    contact = b1 == v_.fuselage_body || b2 == v_.fuselage_body;
  }
  double p[3], vel[3];
  plugin::vehicle_com_W(m, d, v_, p, vel);
  if (contact) {
    if (airborne_) {
      const double speed = std::fabs(vz_prev_);
      const bool impact = speed > kImpactSpeed_m_s;
      max_impact_speed_ = std::fmax(max_impact_speed_, speed);
      add_event(d->time, impact ? "ground_impact" : "ground_contact", fmt("vertical speed %.3g m/s", speed));
      airborne_ = false;
    }
    last_contact_t_ = d->time;
  } else if (!airborne_ && d->time - last_contact_t_ >= kAirborneAfter_s) {
    airborne_ = true;
  }
  vz_prev_ = vel[2];
}

nlohmann::ordered_json FlightMonitor::events_json() const {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const FlightEvent& e : events_) a.push_back({{"t_s", e.t_s}, {"type", e.type}, {"detail", e.detail}});
  return a;
}

}  // namespace dualhex::runner
