#include "dualhex/controller/interference_compensation.h"

#include "dualhex/physics/aerodynamics.h"
#include "dualhex/physics/propulsion_data.h"

namespace dualhex::control {

std::array<physics::InterferenceFactor, 6> predicted_interference(const VehicleParams& p, const Mat3& R_BT, const Mat3& R_BBf,
                                                      const double* top_thrust_N, const Vec3& v_B) {
  const physics::PropulsionDataSet& data = physics::propulsion_data();
  const double R = 0.5 * data.prop.diameter_m, rho = data.prop.air_density_kg_m3;
  // The top rotors once, then their slipstreams on each bottom rotor.
  Vec3 pos_t[3], axis_t[3], air[3];
  double v_h[3];
  for (int j = 0; j < 3; ++j) {
    const Vec2& rt = p.top.r_rotor_F[static_cast<std::size_t>(j)];
    pos_t[j] = p.top.p_pivot_B + R_BT * Vec3(rt.x(), rt.y(), 0.0);
    axis_t[j] = R_BT.col(2);
    air[j] = -v_B;
    v_h[j] = physics::induced_velocity_hover_m_s(top_thrust_N[j], R, rho);
  }
  std::array<physics::InterferenceFactor, 6> f{};
  for (int i = 0; i < 3; ++i) {
    const Vec2& rb = p.bottom.r_rotor_F[static_cast<std::size_t>(i)];
    const Vec3 pos_b = p.bottom.p_pivot_B + R_BBf * Vec3(rb.x(), rb.y(), 0.0);
    f[static_cast<std::size_t>(3 + i)] = physics::slipstream_interference(pos_t, axis_t, v_h, air, 3, R, pos_b, R_BBf.col(2));
  }
  return f;
}

}  // namespace dualhex::control
