// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniquad/prioritized_allocation.hpp"


#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniquad {
namespace {

using Vec8 = PrioritizedAllocation::Vec8;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat68 = PrioritizedAllocation::Mat68;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A rotor below this fraction of its maximum thrust has no defined thrust
// direction: its preferred tilt is the present one.
constexpr double kZeroThrust = 1e-9;
// A step within this of a bound lands on it (relative to the bound's scale).
constexpr double kBoundTol = 1e-12;
// Below this tilt step (rad) one linearisation is enough (see solve()).
constexpr double kSmallTiltStep = 2e-3;
// The most the preference moves a tilt (rad) or a thrust (N) per linearisation.
constexpr double kPrefTilt = 0.02;
constexpr double kPrefThrust = 0.5;

// The free variables' part of H x = rhs (H symmetric positive definite:
// J^T W^2 J + R^2, R > 0), by a Cholesky factorisation of that block in
// place; held variables keep their value in x. Fixed loops over at most 8
// unknowns: Eigen's LLT runs its small fixed-size case through dynamic-size
// kernels, which cost most of this solver's time.
Vec8 solve_free(const Mat8& h, const Vec8& rhs, const Vec8& x, const std::array<int, 8>& held) noexcept {
  int idx[8];
  int n = 0;
  for (int j = 0; j < 8; ++j) {
    if (held[j] == 0) idx[n++] = j;
  }
  double l[8][8];
  double y[8];
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b <= a; ++b) l[a][b] = h(idx[a], idx[b]);
    y[a] = rhs[idx[a]];
  }
  for (int a = 0; a < n; ++a) {
    double d = l[a][a];
    for (int c = 0; c < a; ++c) d -= l[a][c] * l[a][c];
    d = std::sqrt(std::max(d, 1e-300));
    l[a][a] = d;
    for (int b = a + 1; b < n; ++b) {
      double v = l[b][a];
      for (int c = 0; c < a; ++c) v -= l[b][c] * l[a][c];
      l[b][a] = v / d;
    }
  }
  for (int a = 0; a < n; ++a) {  // L z = y
    double v = y[a];
    for (int c = 0; c < a; ++c) v -= l[a][c] * y[c];
    y[a] = v / l[a][a];
  }
  for (int a = n - 1; a >= 0; --a) {  // L^T x = z
    double v = y[a];
    for (int c = a + 1; c < n; ++c) v -= l[c][a] * y[c];
    y[a] = v / l[a][a];
  }
  Vec8 out = x;
  for (int a = 0; a < n; ++a) out[idx[a]] = y[a];
  return out;
}

}  // namespace

void PrioritizedAllocation::configure(const VehicleParams& vehicle, const Options& options) {
  for (int r = 0; r < 6; ++r) {
    if (!(std::isfinite(options.weights[r]) && options.weights[r] > 0.0)) {
      throw omniexec::ConfigError("priority weight " + std::to_string(r) + " = " +
                                  omniexec::format_double(options.weights[r]) + " must be finite and > 0");
    }
  }
  if (!(options.reg_thrust > 0.0 && options.reg_tilt > 0.0 && std::isfinite(options.reg_thrust) &&
        std::isfinite(options.reg_tilt))) {
    throw omniexec::ConfigError("the regularisations must be finite and > 0");
  }
  if (options.max_iterations < 1) throw omniexec::ConfigError("max_iterations must be >= 1");
  static_.configure(vehicle, options.preferred);
  options_ = options;
  av_ = vertical_matrix(vehicle);
  al_ = lateral_matrix(vehicle);
  f_min_ = vehicle.rotor.thrust(vehicle.rotor.omega_min);
  f_max_ = vehicle.rotor.max_thrust();
}

Vec6 PrioritizedAllocation::wrench_of(const double* thrust, const double* alpha) const noexcept {
  Vec6 w = Vec6::Zero();
  for (int i = 0; i < kRotors; ++i) {
    // w = sum_i f_i (cos(alpha_i) A^v_i + sin(alpha_i) A^l_i)
    w += thrust[i] * (std::cos(alpha[i]) * av_.col(i) + std::sin(alpha[i]) * al_.col(i));
  }
  return w;
}

PrioritizedAllocation::Vec8 PrioritizedAllocation::minimise(const Mat68& jac, const Vec6& dw, const Vec8& x_pref,
                                                          const Vec8& lb, const Vec8& ub, std::array<int, 8>& held,
                                                          int& it, bool& converged) const noexcept {
  // The QP: min 1/2 x' H x - g' x, H = J' W^2 J + R^2, g = J' W^2 (w_req - w0) + R^2 x_pref.
  const Mat68 wj = options_.weights.asDiagonal() * jac;
  const Vec6 wr = options_.weights.cwiseProduct(dw);
  Vec8 r2;
  r2.head<kRotors>().setConstant(options_.reg_thrust * options_.reg_thrust);
  r2.tail<kRotors>().setConstant(options_.reg_tilt * options_.reg_tilt);
  // lazyProduct: coefficient-wise products for these small fixed sizes (the
  // general GEMM path with its packing costs more than the arithmetic).
  Mat8 h = wj.transpose().lazyProduct(wj);
  h.diagonal() += r2;
  const Vec8 g = wj.transpose().lazyProduct(wr) + r2.cwiseProduct(x_pref);

  // Primal active set, each variable free (0) or held at its lower (-1) or
  // upper (+1) bound: warm-started from the held set of the previous
  // linearisation, the other variables at the preferred step clipped into
  // the box.
  Vec8 x;
  for (int j = 0; j < 8; ++j) {
    if (held[j] != 0) {
      x[j] = held[j] < 0 ? lb[j] : ub[j];
      continue;
    }
    x[j] = std::clamp(x_pref[j], lb[j], ub[j]);
    held[j] = x[j] <= lb[j] && x_pref[j] < lb[j] ? -1 : (x[j] >= ub[j] && x_pref[j] > ub[j] ? 1 : 0);
  }
  converged = false;
  for (int n = 0; n < options_.max_iterations; ++n, ++it) {
    // Minimise over the free variables with the held ones fixed.
    Vec8 rhs = g;
    for (int j = 0; j < 8; ++j) {
      if (held[j] == 0) continue;
      rhs -= h.col(j) * x[j];
    }
    const Vec8 xn = solve_free(h, rhs, x, held);
    // Step towards it as far as the box allows.
    double step = 1.0;
    int block = -1;
    int side = 0;
    for (int j = 0; j < 8; ++j) {
      if (held[j] != 0) continue;
      const double d = xn[j] - x[j];
      if (xn[j] < lb[j] - kBoundTol * (1.0 + std::abs(lb[j])) && d < 0.0) {
        const double t = (lb[j] - x[j]) / d;
        if (t < step) {
          step = t;
          block = j;
          side = -1;
        }
      } else if (xn[j] > ub[j] + kBoundTol * (1.0 + std::abs(ub[j])) && d > 0.0) {
        const double t = (ub[j] - x[j]) / d;
        if (t < step) {
          step = t;
          block = j;
          side = 1;
        }
      }
    }
    if (block >= 0) {
      x += std::max(0.0, step) * (xn - x);
      x[block] = side < 0 ? lb[block] : ub[block];
      held[block] = side;
      continue;
    }
    x = xn;
    // Optimal when every held variable's multiplier is >= 0: the gradient
    // pushes it against its bound. Otherwise free the most negative one.
    const Vec8 grad = h.lazyProduct(x) - g;
    int release = -1;
    double worst = -1e-12 * (1.0 + g.cwiseAbs().maxCoeff());
    for (int j = 0; j < 8; ++j) {
      if (held[j] == 0) continue;
      const double lambda = held[j] < 0 ? grad[j] : -grad[j];
      if (lambda < worst) {
        worst = lambda;
        release = j;
      }
    }
    if (release < 0) {
      converged = true;
      ++it;
      break;
    }
    held[release] = 0;
  }
  return x;
}

double PrioritizedAllocation::objective(const Vec6& w_req, const Vec8& u, const Vec8& u_pref) const noexcept {
  // |W (w_req - w(u))|^2 + |R (u - u_pref)|^2 with the exact model
  const Vec6 miss = options_.weights.cwiseProduct(w_req - wrench_of(u.data(), u.data() + kRotors));
  double reg = 0.0;
  for (int j = 0; j < 8; ++j) {
    const double r = (j < kRotors ? options_.reg_thrust : options_.reg_tilt) * (u[j] - u_pref[j]);
    reg += r * r;
  }
  return miss.squaredNorm() + reg;
}

void PrioritizedAllocation::solve(const Vec6& w_req, const Eigen::Vector3d& k, const double* alpha_now,
                                  const double* thrust_prev, double horizon, Result& out) const noexcept {
  const VehicleParams& v = static_.vehicle();
  const double a_min = v.servo.alpha_min;
  const double a_max = v.servo.alpha_max;
  const double window = v.servo.rate_limit * std::max(0.0, horizon);  // rate x T

  // The point of linearisation u0: thrusts last commanded, tilts as they are.
  Vec8 u0;
  for (int i = 0; i < kRotors; ++i) {
    u0[i] = std::clamp(thrust_prev[i], f_min_, f_max_);
    u0[kRotors + i] = std::clamp(alpha_now[i], a_min, a_max);
  }

  // The preferred actuators: the static allocation of w_req, each tilt
  // taken within pi of the present one.
  Vec4 f_v;
  Vec4 f_l;
  static_.split(w_req, k, f_v, f_l);
  Vec8 u_pref;
  for (int i = 0; i < kRotors; ++i) {
    const double f = std::sqrt(f_v[i] * f_v[i] + f_l[i] * f_l[i]);
    const double a0 = u0[kRotors + i];
    double a = a0;
    if (f > kZeroThrust * f_max_) a = a0 + std::remainder(std::atan2(f_l[i], f_v[i]) - a0, kTwoPi);
    u_pref[i] = std::clamp(f, f_min_, f_max_);
    u_pref[kRotors + i] = std::clamp(a, a_min, a_max);
  }

  // The box of u: thrust limits; each tilt within its window around where
  // it is, inside the servo range; which end the rate window sets.
  Vec8 lo;
  Vec8 hi;
  std::array<bool, kRotors> low_by_rate{};
  std::array<bool, kRotors> high_by_rate{};
  for (int i = 0; i < kRotors; ++i) {
    lo[i] = f_min_;
    hi[i] = f_max_;
    const double a0 = u0[kRotors + i];
    low_by_rate[i] = a0 - window > a_min;
    high_by_rate[i] = a0 + window < a_max;
    lo[kRotors + i] = low_by_rate[i] ? a0 - window : a_min;
    hi[kRotors + i] = high_by_rate[i] ? a0 + window : a_max;
  }

  // Sequential linearisation: solve the linearised problem at u, step, and
  // linearise again where the step ended (the same box): a wide tilt window
  // then converges instead of overshooting from step to step.
  // Start where the exact objective is lower: at u0, or at the preferred
  // actuators clipped into the box (inside the tilt window too, so within
  // what the servos reach). From rest or far from a good point (zero thrust,
  // where the tilts have no effect yet) the linearisation alone can stall.
  Vec8 u = u0;
  const Vec8 u_clipped = u_pref.cwiseMax(lo).cwiseMin(hi);
  if (options_.start_from_preferred && objective(w_req, u_clipped, u_pref) < objective(w_req, u0, u_pref)) {
    u = u_clipped;
  }
  std::array<int, 8> held{};
  int it = 0;
  out.converged = false;
  for (int pass = 0; pass < options_.linearizations; ++pass) {
    Mat68 jac;
    Vec6 w0 = Vec6::Zero();
    for (int i = 0; i < kRotors; ++i) {
      const double c = std::cos(u[kRotors + i]);
      const double s = std::sin(u[kRotors + i]);
      const Vec6 d = c * av_.col(i) + s * al_.col(i);        // d_i(alpha)
      const Vec6 d_prime = -s * av_.col(i) + c * al_.col(i);  // d_i'(alpha)
      jac.col(i) = d;
      jac.col(kRotors + i) = u[i] * d_prime;
      w0 += u[i] * d;
    }
    const Vec8 lb = lo - u;
    const Vec8 ub = hi - u;
    // The pull towards the preferred actuators, at most kPrefTilt and
    // kPrefThrust per linearisation: the null space moves a little each
    // period and the request is met first (a long move along the curved
    // null space at once would miss it by its curvature).
    Vec8 pull = u_pref - u;
    for (int i = 0; i < kRotors; ++i) {
      pull[i] = std::clamp(pull[i], -kPrefThrust, kPrefThrust);
      pull[kRotors + i] = std::clamp(pull[kRotors + i], -kPrefTilt, kPrefTilt);
    }
    bool converged = false;
    Vec8 x = minimise(jac, w_req - w0, pull, lb, ub, held, it, converged);
    out.converged = converged;
    // A small tilt step: the linear model is exact to f |x_alpha|^2 / 2
    // (2.5e-5 N at full thrust): take it, done.
    if (x.tail<kRotors>().cwiseAbs().maxCoeff() < kSmallTiltStep) {
      u += x;
      break;
    }
    // Take the step, halved until the exact objective decreases (the box is
    // convex: every point of the step is inside): no overshoot, no cycle
    // from one period to the next.
    const double now = objective(w_req, u, u_pref);
    double t = 1.0;
    bool taken = false;
    for (int half = 0; half < 6 && !taken; ++half, t *= 0.5) {
      const Vec8 trial = u + t * x;
      if (objective(w_req, trial, u_pref) <= now) {
        u = trial;
        taken = true;
      }
    }
    if (!taken) {
      // No decrease along it: the request alone (no pull), a Gauss-Newton
      // step of the weighted wrench error, if that decreases it.
      x = minimise(jac, w_req - w0, Vec8::Zero(), lb, ub, held, it, converged);
      t = 1.0;
      for (int half = 0; half < 6 && !taken; ++half, t *= 0.5) {
        const Vec8 trial = u + t * x;
        if (objective(w_req, trial, u_pref) <= now) {
          u = trial;
          taken = true;
        }
      }
    }
    if (!taken || x.cwiseAbs().maxCoeff() < 1e-12) break;
  }
  out.iterations = it;

  // The command, inside the box whatever the rounding.
  bool limited = false;
  for (int i = 0; i < kRotors; ++i) {
    out.thrust[i] = std::clamp(u[i], lo[i], hi[i]);
    out.omega[i] = std::sqrt(out.thrust[i] / v.rotor.k_f);
    out.alpha[i] = std::clamp(u[kRotors + i], lo[kRotors + i], hi[kRotors + i]);
    out.rotor_limit[i] = held[i] < 0 ? kAtMin : (held[i] > 0 ? kAtMax : kFree);
    const int ht = held[kRotors + i];
    out.tilt_limit[i] = ht < 0 ? (low_by_rate[i] ? kRateLow : kAtMin) : (ht > 0 ? (high_by_rate[i] ? kRateHigh : kAtMax) : kFree);
    limited = limited || held[i] != 0 || ht != 0;
  }
  out.achieved = wrench_of(out.thrust.data(), out.alpha.data());
  out.unallocated = w_req - out.achieved;
  const double scale = 1.0 + options_.weights.cwiseProduct(w_req).norm();
  out.saturated = limited && options_.weights.cwiseProduct(out.unallocated).norm() > 1e-6 * scale;
}

}  // namespace omniquad
