// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Saturation-aware, prioritised allocation of the omnidirectional tilt-rotor
// quadrotor: the incremental (differential) allocation of tilt-rotors
// (Kamel et al. 2018; Allenspach et al. 2020) solved as a box-constrained
// weighted least squares (Harkegard 2002, "Efficient active set algorithms
// for solving constrained least squares problems in aircraft control
// allocation"), around the actuators as they are.
//
// Actuators u = (f_1..f_4, alpha_1..alpha_4): rotor thrusts f_i = k_f
// omega_i^2 and tilts. The body wrench (B, rows Fx Fy Fz Mx My Mz) is
//
//   w(u) = sum_i f_i d_i(alpha_i),  d_i(a) = cos(a) A^v_i + sin(a) A^l_i
//
// (A^v_i, A^l_i: column i of vehicle.hpp's vertical and lateral matrices).
// Around u0 = (f_prev, alpha_now), the thrusts last commanded and the tilts
// as they are (measured), w(u0 + x) ~ w(u0) + J x with J = [d_i(alpha0_i),
// f0_i d_i'(alpha0_i)] (exact in f; in alpha to second order in the tilt
// step). Each step solves
//
//   min_x  |W (J x - (w_req - w(u0)))|^2 + |R (x - x_pref)|^2
//   s.t.   f_min - f0 <= x_f <= f_max - f0
//          max(alpha_min, alpha0 - rate T) - alpha0 <= x_alpha <= min(alpha_max, alpha0 + rate T) - alpha0
//
// W = diag(weights): the priorities (attitude moments first, then the
// vertical force, then the lateral force by default: weights 1, 1, 30, 1000,
// 1000, 1000 per N and N m); R a small regularisation towards x_pref = u_pref
// - u0, u_pref the static allocation's actuators (allocation.hpp, with the
// moment shares k), so that within the limits the result is the static
// allocation and the null space is not left to drift. T is the tilt
// horizon: a tilt can move at most rate x T from where it is (T = one
// period: the servo's rate limit over the period; longer T for a servo
// whose lag makes it follow its command slowly, see the omni_prio README).
// The solver is a primal active-set method on the 8 x 8 normal equations,
// at most max_iterations iterations, re-linearised up to `linearizations`
// times per solve with the step halved until the exact objective decreases;
// the pull towards u_pref is at most 0.02 rad and 0.5 N per linearisation.
// Fixed-size Eigen: no allocation, no exception. The wrench of the command, w(u) evaluated exactly, gives the
// unallocated wrench w_req - w(u).
//
// Near-singular configurations stay finite and smooth: a rotor with no
// thrust has no tilt column (its tilt only follows the regularisation), a
// tilt never jumps (it moves inside its window), and the preferred tilt is
// taken within pi of the present one (no 2 pi swing).
#pragma once

#include <array>

#include "omniquad/allocation.hpp"
#include "omniquad/vehicle.hpp"

namespace omniquad {

class PrioritizedAllocation {
 public:
  struct Options {
    /// W: per row Fx, Fy, Fz (1/N), Mx, My, Mz (1/(N m)); > 0.
    Vec6 weights = (Vec6() << 1.0, 1.0, 30.0, 1000.0, 1000.0, 1000.0).finished();
    double reg_thrust = 1e-2;  ///< R for a thrust step, 1/N
    double reg_tilt = 1e-2;    ///< R for a tilt step, 1/rad
    int max_iterations = 32;   ///< active-set iterations per linearisation
    int linearizations = 3;    ///< linearise, solve, step, at most this many times per solve
    /// Start from the preferred actuators clipped into the box when the exact
    /// objective is lower there than at u0 (a start from rest or far away).
    bool start_from_preferred = true;
    StaticAllocation::Mode preferred = StaticAllocation::Mode::kDamped;  ///< the static allocation preferred
  };

  /// What limited each actuator in the last solve.
  enum Limit : int {
    kFree = 0,
    kAtMin = -1,         ///< rotor at omega_min / tilt at alpha_min
    kAtMax = 1,          ///< rotor at omega_max / tilt at alpha_max
    kRateLow = -2,       ///< tilt at the low end of its rate window
    kRateHigh = 2,       ///< tilt at the high end of its rate window
  };

  struct Result {
    std::array<double, kRotors> omega{};   ///< rad/s
    std::array<double, kRotors> alpha{};   ///< rad
    std::array<double, kRotors> thrust{};  ///< N, k_f omega^2
    Vec6 achieved = Vec6::Zero();     ///< w(u) of the command, exactly
    Vec6 unallocated = Vec6::Zero();  ///< w_req - achieved
    std::array<int, kRotors> rotor_limit{};  ///< Limit
    std::array<int, kRotors> tilt_limit{};   ///< Limit
    int iterations = 0;
    bool converged = false;  ///< optimal within max_iterations
    bool saturated = false;  ///< a limit holds and the request is not met (|W unallocated| > tol)
  };

  /// Non-real-time. Throws omniexec::ConfigError for a vehicle the preferred
  /// static allocation refuses, or weights that are not finite and > 0.
  void configure(const VehicleParams& vehicle, const Options& options);

  /// Real-time: actuators for wrench w_req (B), moment shares k for the
  /// preferred static allocation, the tilts as they are `alpha_now` and the
  /// thrusts last commanded `thrust_prev` (N), the tilt horizon `horizon`
  /// (s, >= 0). Every input finite; the output always within the limits.
  void solve(const Vec6& w_req, const Eigen::Vector3d& k, const double* alpha_now, const double* thrust_prev,
             double horizon, Result& out) const noexcept;

  /// Real-time: w(u) of thrusts f and tilts alpha (B).
  Vec6 wrench_of(const double* thrust, const double* alpha) const noexcept;

  const StaticAllocation& preferred() const noexcept { return static_; }
  const Options& options() const noexcept { return options_; }
  const VehicleParams& vehicle() const noexcept { return static_.vehicle(); }

 public:
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  using Mat68 = Eigen::Matrix<double, 6, 8>;

 private:
  /// The box-constrained weighted least squares at one linearisation: the
  /// step x in [lb, ub] minimising |W (J x - dw)|^2 + |R (x - x_pref)|^2,
  /// warm-started from `held` (which it updates); counts iterations in `it`.
  Vec8 minimise(const Mat68& jac, const Vec6& dw, const Vec8& x_pref, const Vec8& lb, const Vec8& ub,
                std::array<int, 8>& held, int& it, bool& converged) const noexcept;

  /// The exact objective of actuators u (thrusts, then tilts).
  double objective(const Vec6& w_req, const Vec8& u, const Vec8& u_pref) const noexcept;

  StaticAllocation static_;
  Options options_;
  Mat64 av_ = Mat64::Zero();
  Mat64 al_ = Mat64::Zero();
  double f_min_ = 0.0;
  double f_max_ = 0.0;
};

}  // namespace omniquad
