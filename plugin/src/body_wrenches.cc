#include "dualhex/plugin/body_wrenches.h"

namespace dualhex::plugin {
namespace {
constexpr mjtNum kZero[3] = {0, 0, 0};
}  // namespace

int BodyWrenches::slot(int body) {
  for (int k = 0; k < n_; ++k)
    if (body_[k] == body) return k;
  if (n_ == kMaxBodies) return -1;
  body_[n_] = body;
  return n_++;
}

void BodyWrenches::add_force_at(const mjModel* m, mjData* d, int body, const double force_W[3],
                                const double point_W[3]) {
  const int k = slot(body);
  if (k < 0) {
    mj_applyFT(m, d, force_W, kZero, point_W, body, d->qfrc_passive);
    return;
  }
  mjtNum r[3], moment[3];
  mju_sub3(r, point_W, d->xipos + 3 * body);
  mju_cross(moment, r, force_W);
  mju_addTo3(force_W_[k], force_W);
  mju_addTo3(torque_W_[k], moment);
}

void BodyWrenches::add_torque(const mjModel* m, mjData* d, int body, const double torque_W[3]) {
  const int k = slot(body);
  if (k < 0) {
    mj_applyFT(m, d, kZero, torque_W, d->xipos + 3 * body, body, d->qfrc_passive);
    return;
  }
  mju_addTo3(torque_W_[k], torque_W);
}

void BodyWrenches::apply(const mjModel* m, mjData* d) const {
  for (int k = 0; k < n_; ++k) {
    mj_applyFT(m, d, force_W_[k], torque_W_[k], d->xipos + 3 * body_[k], body_[k], d->qfrc_passive);
  }
}

}  // namespace dualhex::plugin
