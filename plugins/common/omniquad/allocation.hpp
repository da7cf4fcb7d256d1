// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Static control allocation of the omnidirectional tilt-rotor quadrotor
// (the paper, section II-C, eq. 4; Kamel et al. 2018), as a library apart
// from any plugin (PX4 keeps ControlAllocation/ so): the allocator plugins
// (plugins/allocator/omni_static), the vehicle tool (omniexec-omniquad
// envelope) and the tests link it. The commanded body wrench w = [F; M]
// (frame B) is linear in the vertical and lateral rotor forces
//
//   w = A^v F_v + A^l F_l,   F_v,i = f_i cos alpha_i,  F_l,i = f_i sin alpha_i
//
// (vehicle.hpp: A^v, A^l, 6x4 each, rows Fx Fy Fz Mx My Mz). Modes:
//
//   kDamped, eq. 4 read as moment sharing, force rows exact:
//     F_l = argmin | A^l_M F_l - K M |  subject to  A^l_xy F_l = [Fx; Fy]   (min. norm)
//         = P_f [Fx; Fy] + P_m K M,   K = diag(k_roll, k_pitch, k_yaw)
//     F_v = inv(A^v_zM) ([Fz; M] - A^l_M F_l)
//   kDampedLsq, eq. 4 as the plain least-squares formula (DESIGN.md):
//     F_l = pinv(A^l_xyM) [Fx; Fy; K M],  F_v as above
//   kPinv, the k-free reference:
//     [F_v; F_l] = pinv([A^v A^l]) w
//
// (A^l_xy: rows Fx Fy of A^l; A^l_M: rows Mx My Mz; A^l_xyM: the five rows
// Fx Fy Mx My Mz; A^v_zM: rows Fz Mx My Mz of A^v.) Then per rotor
//
//   f_i = sqrt(F_v,i^2 + F_l,i^2),  omega_i = sqrt(f_i / k_f),  alpha_i = atan2(F_l,i, F_v,i)
//
// alpha_i wrapped by 2 pi into the servo range when that reaches it, omega_i
// and alpha_i clipped to their limits otherwise (saturated).
//
// Rank (plugins/allocator/omni_static/README.md): in this planar X layout
// A^l's roll row is -k_m times its Fy row and its pitch row -k_m times its
// Fx row, so the lateral forces' roll and pitch moments are fixed by the
// lateral force: k_roll and k_pitch change nothing in kDamped, and in
// kDampedLsq they trade lateral force for (little) moment. Only k_yaw acts
// freely.
//
// configure() computes every matrix (non-real-time, may throw); split() and
// to_actuators() are real-time (fixed-size, no allocation, noexcept).
#pragma once

#include <string_view>

#include "omniquad/vehicle.hpp"

namespace omniquad {

/// Non-real-time: declare the moment shares k_roll, k_pitch, k_yaw (unit 1,
/// [0, 1], tunable; defaults 0, 0, 1) of the allocator plugins, and read them.
void declare_moment_shares(omniexec::PluginSpec& spec);
Eigen::Vector3d read_moment_shares(const omniexec::Params& params);

/// Non-real-time: declare the allocators' optional input `disarm` (a
/// scalar, e.g. a supervisor's: value >= 0.5 stops the rotors; 0, and an
/// unconnected input, flies) and bind it (nullptr when unconnected).
void declare_disarm_input(omniexec::PluginSpec& spec);
const omniexec::Scalar* bind_disarm_input(const omniexec::Ports& ports);
/// Real-time: the rotors must stop (the disarm input says so).
inline bool disarmed(const omniexec::Scalar* disarm) noexcept { return disarm != nullptr && disarm->value >= 0.5; }

/// Real-time: set the moment share named `name` ("k_roll", "k_pitch",
/// "k_yaw") of k to `value` in [0, 1]; false (k unchanged) for another name
/// or value. The allocator plugins' set_param().
bool set_moment_share(Eigen::Vector3d& k, std::string_view name, double value) noexcept;

class StaticAllocation {
 public:
  enum class Mode { kDamped, kDampedLsq, kPinv };

  /// Non-real-time: the matrices for `vehicle` (its geometry, rotor and servo
  /// parameters). Throws omniexec::ConfigError when the vehicle cannot make
  /// every wrench in this mode (a rank below what the mode needs).
  void configure(const VehicleParams& vehicle, Mode mode);

  /// Real-time: the rotor forces [F_v; F_l] of wrench `w` (B), with the
  /// moment shares k = (k_roll, k_pitch, k_yaw) in [0, 1] (unused in kPinv).
  void split(const Vec6& w, const Eigen::Vector3d& k, Vec4& f_v, Vec4& f_l) const noexcept;

  /// Real-time: rotor speeds and tilts of the rotor forces, clipped to the
  /// limits; a rotor with (almost) no thrust keeps its tilt `alpha_prev[i]`
  /// (no servo swing from the sign of a rounding residue). Returns true when
  /// a value had to be clipped (beyond rounding).
  bool to_actuators(const Vec4& f_v, const Vec4& f_l, const double* alpha_prev, double* omega,
                    double* alpha) const noexcept;

  /// Real-time: alpha when it is in the servo range, else alpha +- 2 pi when
  /// that is, else the nearer limit (angular distance), flagging `saturated`.
  double wrap_or_clip(double alpha, bool& saturated) const noexcept;

  /// The command before any good input: rotors at omega_min, tilts at 0 (or
  /// where wrap_or_clip puts 0). No thrust, not hover.
  void rest_command(double* omega, double* alpha) const noexcept;

  Mode mode() const noexcept { return mode_; }
  const VehicleParams& vehicle() const noexcept { return vehicle_; }

 private:
  Mode mode_ = Mode::kDamped;
  VehicleParams vehicle_;
  Eigen::Matrix4d av_zm_inv_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 3, 4> al_m_ = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 4, 2> p_f_ = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Matrix<double, 4, 3> p_m_ = Eigen::Matrix<double, 4, 3>::Zero();
  Eigen::Matrix<double, 8, 6> pinv_ = Eigen::Matrix<double, 8, 6>::Zero();
  double zero_thrust_ = 0.0;
};

}  // namespace omniquad
