#include "dualhex/plugin/body_wrenches.h"

namespace dualhex::plugin {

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
    mjtNum f[3] = {force_W[0], force_W[1], force_W[2]}, t[3] = {0, 0, 0}, p[3] = {point_W[0], point_W[1], point_W[2]};
    mj_applyFT(m, d, f, t, p, body, d->qfrc_passive);
    return;
  }
  const mjtNum* c = d->xipos + 3 * body;
  const double r[3] = {point_W[0] - c[0], point_W[1] - c[1], point_W[2] - c[2]};
  double* f = force_W_[k];
  double* t = torque_W_[k];
  f[0] += force_W[0];
  f[1] += force_W[1];
  f[2] += force_W[2];
  t[0] += r[1] * force_W[2] - r[2] * force_W[1];
  t[1] += r[2] * force_W[0] - r[0] * force_W[2];
  t[2] += r[0] * force_W[1] - r[1] * force_W[0];
}

void BodyWrenches::add_torque(const mjModel* m, mjData* d, int body, const double torque_W[3]) {
  const int k = slot(body);
  if (k < 0) {
    mjtNum f[3] = {0, 0, 0}, t[3] = {torque_W[0], torque_W[1], torque_W[2]};
    mj_applyFT(m, d, f, t, d->xipos + 3 * body, body, d->qfrc_passive);
    return;
  }
  double* t = torque_W_[k];
  t[0] += torque_W[0];
  t[1] += torque_W[1];
  t[2] += torque_W[2];
}

void BodyWrenches::apply(const mjModel* m, mjData* d) const {
  for (int k = 0; k < n_; ++k) {
    mjtNum f[3] = {force_W_[k][0], force_W_[k][1], force_W_[k][2]};
    mjtNum t[3] = {torque_W_[k][0], torque_W_[k][1], torque_W_[k][2]};
    mj_applyFT(m, d, f, t, d->xipos + 3 * body_[k], body_[k], d->qfrc_passive);
  }
}

}  // namespace dualhex::plugin
