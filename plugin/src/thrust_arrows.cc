#include "dualhex/plugin/thrust_arrows.h"

namespace dualhex::plugin {

void add_thrust_arrows(const mjModel* m, const mjData* d, const RotorSet& rotors, const mjvOption* opt,
                       mjvScene* scn) {
  const float rgba[4] = {1.0f, 0.85f, 0.1f, 1.0f};
  for (int i = 0; i < rotors.count(); ++i) {
    const RotorIds& r = rotors.ids(i);
    // The group clamped to 0..mjNGROUP-1, as MuJoCo's own actuator decor does (engine_vis_visualize.c).
    const int group = mjMAX(0, mjMIN(mjNGROUP - 1, m->actuator_group[r.actuator]));
    if (opt && !opt->actuatorgroup[group]) continue;
    const double length = kThrustArrowMetresPerNewton * d->actuator_force[r.actuator];
    if (!(length > 1e-4)) continue;
    if (scn->ngeom >= scn->maxgeom) return;
    const mjtNum* p = d->site_xpos + 3 * r.site;
    const mjtNum* R = d->site_xmat + 9 * r.site;
    const mjtNum z[3] = {R[2], R[5], R[8]};
    const double lift = 0.025;  // just above the 4-inch prop disc (20 mm above the arm)
    const mjtNum from[3] = {p[0] + lift * z[0], p[1] + lift * z[1], p[2] + lift * z[2]};
    const mjtNum to[3] = {from[0] + length * z[0], from[1] + length * z[1], from[2] + length * z[2]};
    mjvGeom* g = scn->geoms + scn->ngeom++;
    mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    mjv_connector(g, mjGEOM_ARROW, 0.005, from, to);
  }
}

}  // namespace dualhex::plugin
