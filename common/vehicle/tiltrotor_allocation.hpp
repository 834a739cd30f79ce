#pragma once
// Wrench allocation of a tiltrotor OMAV: six arms, each tilting its coaxial rotor pair about
// the arm's radial axis (what the flight controller below the impedance law does with the
// control wrench). Pure and allocation-free after construction.
//
// Arm k sits at r_k = L [cos a_k, sin a_k, 0] in S (azimuth a_k), with the radial tilt axis
// e_r,k and the tangential axis e_t,k = z_S x e_r,k. At tilt alpha_k the pair's thrust F_k
// acts along cos(alpha_k) z_S - sin(alpha_k) e_t,k. Writing it as two components in the tilt
// plane, y_k = -F_k sin(alpha_k) (along e_t,k) and z_k = F_k cos(alpha_k) (along z_S), the
// wrench at the CoM is linear in the 12 components u = [y_0, z_0, ..., y_5, z_5]:
//   w_S = A u,  A_k = [f_k; r_k x f_k + c_k f_k]  per unit component,
// where c_k is the pair's net drag moment per newton of thrust along the rotor axis [m].
// The static pseudo-inverse u = A^+ w (A^+ = A^T (A A^T)^-1, computed once) gives the
// minimum-norm components; alpha_k = atan2(-y_k, z_k), F_k = |(y_k, z_k)|.
//
// Saturation: gravity compensation has priority. The control part is scaled by the largest
// s in [0, 1] for which every arm stays within thrust_max_N (the command is then not the
// requested wrench: `saturated`, and `achieved_S` says what is rendered).

#include <array>

#include "math/lie.hpp"

namespace teleop::vehicle {

constexpr int kTiltArms = 6;

struct TiltrotorGeometry {
  std::array<double, kTiltArms> arm_azimuth_rad{};  // a_k of each arm in S [rad]
  double arm_length_m = 0.30;                        // CoM to tilt axis [m]
  std::array<double, kTiltArms> drag_m{};            // c_k: net drag moment / thrust [m], signed
  double thrust_max_N = 41.6;                        // per arm (both rotors) [N]
  double mass_kg = 4.5;                              // for gravity compensation [kg]
  double gravity_mps2 = 9.81;                        // |g| [m/s^2]
};

// The published OMAV: arms at 30 + k 60 deg.
TiltrotorGeometry omav_geometry();

using AllocationMatrix = Eigen::Matrix<double, 6, 2 * kTiltArms>;
using AllocationInverse = Eigen::Matrix<double, 2 * kTiltArms, 6>;

struct TiltrotorCommand {
  std::array<double, kTiltArms> tilt_rad{};   // arm tilt alpha_k [rad], unwrapped near the last one
  std::array<double, kTiltArms> thrust_N{};   // pair thrust F_k [N], >= 0
  math::Wrench achieved_S = math::Wrench::Zero();  // A u actually commanded, beyond gravity [N; N m]
  bool saturated = false;
};

class TiltrotorAllocation {
 public:
  explicit TiltrotorAllocation(const TiltrotorGeometry& g);

  const TiltrotorGeometry& geometry() const { return g_; }
  const AllocationMatrix& A() const { return A_; }
  const AllocationInverse& A_pinv() const { return A_pinv_; }

  // u_S: control wrench at the CoM in S beyond gravity [N; N m]; R_WS: the estimated
  // attitude (gravity compensation along -g in S); last_tilt_rad: the previous command (an
  // arm without thrust keeps its tilt; angles are unwrapped to the nearest equivalent).
  TiltrotorCommand allocate(const math::Wrench& u_S, const math::Mat3& R_WS,
                            const std::array<double, kTiltArms>& last_tilt_rad) const;

  // The wrench of arm tilts and thrusts at the CoM in S (A u of their components) [N; N m].
  math::Wrench wrench(const std::array<double, kTiltArms>& tilt_rad,
                      const std::array<double, kTiltArms>& thrust_N) const;

 private:
  double scale_within_limit(const Eigen::Matrix<double, 12, 1>& u_g,
                            const Eigen::Matrix<double, 12, 1>& u_c) const;

  TiltrotorGeometry g_;
  AllocationMatrix A_;
  AllocationInverse A_pinv_;
};

}  // namespace teleop::vehicle
