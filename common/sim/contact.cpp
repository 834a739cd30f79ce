#include "sim/contact.hpp"

#include <cmath>

#include "sim/omav.hpp"

namespace teleop::sim {

ContactResult contact(const WallParams& wall, const ToolParams& tool, const OmavState& state) {
  ContactResult out;
  const math::Mat3& R_WS = state.X_WS.R;
  out.p_tip_W = state.X_WS.p + R_WS * tool.r_ST_S;
  out.v_tip_W = state.v_W + R_WS * state.w_S.cross(tool.r_ST_S);

  const double signed_distance = wall.normal_W.dot(out.p_tip_W - wall.point_W);
  if (signed_distance >= 0.0) return out;

  const double depth = -signed_distance;
  const double v_n = wall.normal_W.dot(out.v_tip_W);  // > 0: leaving the wall
  const double f_n = wall.stiffness_N_per_m * depth - wall.damping_Ns_per_m * v_n;
  out.penetration_m = depth;
  // Penalty contact with damping would pull when the tip leaves fast; a wall cannot.
  if (f_n <= 0.0) {
    out.in_contact = true;
    return out;
  }
  const Vec3 v_t = out.v_tip_W - v_n * wall.normal_W;
  const double slip = v_t.norm();
  Vec3 f_t = -wall.viscous_Ns_per_m * v_t;
  if (slip > 1e-12) {
    f_t -= wall.mu_coulomb * f_n * std::tanh(slip / wall.slip_speed_eps_mps) * (v_t / slip);
  }
  out.in_contact = true;
  out.f_tip_W = f_n * wall.normal_W + f_t;
  out.wrench_ext_S = wrench_at_com(R_WS.transpose() * out.f_tip_W, tool.r_ST_S);
  return out;
}

}  // namespace teleop::sim
