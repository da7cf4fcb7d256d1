// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The prioritised allocation as a library (prioritized_allocation.hpp):
// every limit holds for seeded random requests inside and outside the
// envelope; within the feasible set the weighted error is no worse than an
// independent reference (a projected-gradient solve of the same problem,
// and a brute-force search of the actuator box with the exact model);
// within the limits it makes what the static allocation makes; the
// priorities show (beyond the envelope the moments are kept and the lateral
// force is given up); zero thrust and downward requests stay finite and
// smooth; solve() allocates nothing.
#include "omniquad/prioritized_allocation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <limits>
#include <numbers>
#include <random>

#include "support/alloc_counter.hpp"

namespace omniquad {
namespace {

constexpr double kPeriod = 0.001;  // s: one period at 1 kHz

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

PrioritizedAllocation make(const PrioritizedAllocation::Options& o = {}) {
  PrioritizedAllocation a;
  a.configure(VehicleParams{}, o);
  return a;
}

const Eigen::Vector3d kShares(0.0, 0.0, 1.0);

Vec6 hover_wrench() {
  Vec6 w = Vec6::Zero();
  w[2] = VehicleParams{}.total_mass() * 9.81;
  return w;
}

// The actuators of the static allocation of w (a start at which w is met).
void static_actuators(const PrioritizedAllocation& a, const Vec6& w, double* f, double* alpha) {
  Vec4 fv;
  Vec4 fl;
  a.preferred().split(w, kShares, fv, fl);
  for (int i = 0; i < kRotors; ++i) {
    f[i] = std::hypot(fv[i], fl[i]);
    alpha[i] = std::atan2(fl[i], fv[i]);
  }
}

// Run solve() n times, each from the previous command (the actuators follow
// it exactly): the steady state of a request.
PrioritizedAllocation::Result settle(const PrioritizedAllocation& a, const Vec6& w, double* f, double* alpha,
                                     double horizon, int n) {
  PrioritizedAllocation::Result r;
  for (int k = 0; k < n; ++k) {
    a.solve(w, kShares, alpha, f, horizon, r);
    for (int i = 0; i < kRotors; ++i) {
      f[i] = r.thrust[i];
      alpha[i] = r.alpha[i];
    }
  }
  return r;
}

double weighted_error(const PrioritizedAllocation& a, const Vec6& w, const double* f, const double* alpha) {
  return a.options().weights.cwiseProduct(w - a.wrench_of(f, alpha)).norm();
}

TEST(PrioritizedAllocation, WithinTheLimitsItMakesWhatTheStaticAllocationMakes) {
  const PrioritizedAllocation a = make();
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    Vec6 w = hover_wrench();
    w[0] += uniform(rng, -5, 5);
    w[1] += uniform(rng, -5, 5);
    w[2] += uniform(rng, -3, 3);
    for (int j = 3; j < 6; ++j) w[j] = uniform(rng, -0.5, 0.5);
    double f[kRotors];
    double alpha[kRotors];
    static_actuators(a, w, f, alpha);
    PrioritizedAllocation::Result r;
    a.solve(w, kShares, alpha, f, kPeriod, r);
    EXPECT_TRUE(r.converged) << n;
    EXPECT_FALSE(r.saturated) << n;
    EXPECT_LT(r.unallocated.norm(), 1e-9) << n;
    for (int i = 0; i < kRotors; ++i) {
      EXPECT_NEAR(r.thrust[i], f[i], 1e-9) << n;
      EXPECT_NEAR(r.alpha[i], alpha[i], 1e-9) << n;
      EXPECT_EQ(r.rotor_limit[i], PrioritizedAllocation::kFree);
      EXPECT_EQ(r.tilt_limit[i], PrioritizedAllocation::kFree);
    }
  }
  // From hover, a lateral request is reached in steps the servo can make,
  // then met exactly.
  double f[kRotors];
  double alpha[kRotors];
  static_actuators(a, hover_wrench(), f, alpha);
  Vec6 w = hover_wrench();
  w[0] = 4.0;
  const auto first = settle(a, w, f, alpha, kPeriod, 1);
  EXPECT_TRUE(first.saturated);  // one period of tilt is not enough for 4 N
  const auto r = settle(a, w, f, alpha, kPeriod, 200);
  EXPECT_LT(r.unallocated.norm(), 1e-9);
  EXPECT_FALSE(r.saturated);
}

TEST(PrioritizedAllocation, EveryLimitHoldsForRandomRequestsInAndOutOfTheEnvelope) {
  const PrioritizedAllocation a = make();
  const VehicleParams& v = a.vehicle();
  const double f_max = v.rotor.max_thrust();
  std::mt19937_64 rng(11);
  for (int n = 0; n < 2000; ++n) {
    Vec6 w;
    const double scale = n % 2 == 0 ? 1.0 : 4.0;  // every other one far outside
    w << uniform(rng, -30, 30) * scale, uniform(rng, -30, 30) * scale, uniform(rng, -20, 60) * scale,
        uniform(rng, -6, 6) * scale, uniform(rng, -6, 6) * scale, uniform(rng, -10, 10) * scale;
    double f[kRotors];
    double alpha[kRotors];
    for (int i = 0; i < kRotors; ++i) {
      f[i] = uniform(rng, 0, f_max);
      alpha[i] = uniform(rng, v.servo.alpha_min, v.servo.alpha_max);
    }
    const double horizon = n % 3 == 0 ? kPeriod : uniform(rng, 0, 0.1);
    PrioritizedAllocation::Result r;
    a.solve(w, kShares, alpha, f, horizon, r);
    const double window = v.servo.rate_limit * horizon;
    for (int i = 0; i < kRotors; ++i) {
      ASSERT_TRUE(std::isfinite(r.omega[i]) && std::isfinite(r.alpha[i])) << n;
      EXPECT_GE(r.omega[i], v.rotor.omega_min) << n;
      EXPECT_LE(r.omega[i], v.rotor.omega_max) << n;
      EXPECT_GE(r.alpha[i], v.servo.alpha_min) << n;
      EXPECT_LE(r.alpha[i], v.servo.alpha_max) << n;
      EXPECT_LE(std::abs(r.alpha[i] - alpha[i]), window + 1e-12) << n << " rotor " << i;
    }
    EXPECT_TRUE(r.unallocated.allFinite()) << n;
    EXPECT_LE(r.iterations, a.options().max_iterations * a.options().linearizations);
  }
}

// The same problem solved independently: the linearised weighted least
// squares (J from vehicle.hpp's matrices) minimised on every face of the
// box. The active-set result is no worse (to 1e-9 of the objective), and
// with a one-period window (where the linearisation is
// exact to 1e-5) its exact weighted error is no worse than the best of
// 20000 random actuator settings inside the box.
TEST(PrioritizedAllocation, NoWorseThanAnIndependentReference) {
  PrioritizedAllocation::Options one;  // one linearisation at u0: the problem below exactly
  one.linearizations = 1;
  one.start_from_preferred = false;
  const PrioritizedAllocation a = make(one);
  const VehicleParams& v = a.vehicle();
  const Mat64 av = vertical_matrix(v);
  const Mat64 al = lateral_matrix(v);
  const Vec6 wt = a.options().weights;
  const double f_max = v.rotor.max_thrust();
  std::mt19937_64 rng(5);
  for (int n = 0; n < 30; ++n) {
    Vec6 w;
    w << uniform(rng, -40, 40), uniform(rng, -40, 40), uniform(rng, -10, 70), uniform(rng, -8, 8),
        uniform(rng, -8, 8), uniform(rng, -12, 12);
    double f0[kRotors];
    double a0[kRotors];
    for (int i = 0; i < kRotors; ++i) {
      f0[i] = uniform(rng, 0.2 * f_max, 0.8 * f_max);
      a0[i] = uniform(rng, -1.0, 1.0);
    }
    const double horizon = kPeriod;
    PrioritizedAllocation::Result r;
    a.solve(w, kShares, a0, f0, horizon, r);
    ASSERT_TRUE(r.converged) << n;

    // The linearised problem, written again here.
    Eigen::Matrix<double, 6, 8> jac;
    Vec6 w0 = Vec6::Zero();
    Eigen::Matrix<double, 8, 1> lb, ub, x_pref;
    double fp[kRotors];
    double ap[kRotors];
    static_actuators(a, w, fp, ap);
    const double win = v.servo.rate_limit * horizon;
    for (int i = 0; i < kRotors; ++i) {
      const Vec6 d = std::cos(a0[i]) * av.col(i) + std::sin(a0[i]) * al.col(i);
      jac.col(i) = d;
      jac.col(4 + i) = f0[i] * (-std::sin(a0[i]) * av.col(i) + std::cos(a0[i]) * al.col(i));
      w0 += f0[i] * d;
      lb[i] = -f0[i];
      ub[i] = f_max - f0[i];
      lb[4 + i] = -win;
      ub[4 + i] = win;
      x_pref[i] = std::min(fp[i], f_max) - f0[i];
      x_pref[4 + i] = std::remainder(ap[i] - a0[i], 2 * M_PI);
    }
    const double rf = a.options().reg_thrust, ra = a.options().reg_tilt;
    auto objective = [&](const Eigen::Matrix<double, 8, 1>& x) {
      double reg = 0;
      for (int j = 0; j < 8; ++j) reg += std::pow((j < 4 ? rf : ra) * (x[j] - x_pref[j]), 2);
      return wt.cwiseProduct(jac * x - (w - w0)).squaredNorm() + reg;
    };
    // Brute force over the faces of the box: each variable free, at its
    // lower or at its upper bound (3^8 = 6561 faces); on each, the
    // minimiser over the free variables; the best one inside the box is
    // the optimum.
    Eigen::Matrix<double, 8, 8> hess = (wt.asDiagonal() * jac).transpose() * (wt.asDiagonal() * jac);
    Eigen::Matrix<double, 8, 1> grad0 = (wt.asDiagonal() * jac).transpose() * wt.cwiseProduct(w - w0);
    for (int j = 0; j < 8; ++j) {
      const double r2 = std::pow(j < 4 ? rf : ra, 2);
      hess(j, j) += r2;
      grad0[j] += r2 * x_pref[j];
    }
    Eigen::Matrix<double, 8, 1> x = Eigen::Matrix<double, 8, 1>::Zero();
    double best_objective = std::numeric_limits<double>::infinity();
    for (int face = 0; face < 6561; ++face) {
      int code = face;
      Eigen::Matrix<double, 8, 8> a_face = hess;
      Eigen::Matrix<double, 8, 1> b_face = grad0;
      Eigen::Matrix<double, 8, 1> fixed = Eigen::Matrix<double, 8, 1>::Zero();
      std::array<int, 8> kind{};
      for (int j = 0; j < 8; ++j, code /= 3) kind[j] = code % 3;  // 0 free, 1 lower, 2 upper
      for (int j = 0; j < 8; ++j) {
        if (kind[j] != 0) fixed[j] = kind[j] == 1 ? lb[j] : ub[j];
      }
      b_face -= hess * fixed;
      for (int j = 0; j < 8; ++j) {
        if (kind[j] == 0) continue;
        a_face.row(j).setZero();
        a_face.col(j).setZero();
        a_face(j, j) = 1.0;
        b_face[j] = 0.0;
      }
      Eigen::Matrix<double, 8, 1> cand = a_face.ldlt().solve(b_face) + fixed;
      bool inside = true;
      for (int j = 0; j < 8; ++j) inside = inside && cand[j] >= lb[j] - 1e-12 && cand[j] <= ub[j] + 1e-12;
      if (!inside) continue;
      const double obj = objective(cand);
      if (obj < best_objective) {
        best_objective = obj;
        x = cand;
      }
    }
    Eigen::Matrix<double, 8, 1> x_solver;
    for (int i = 0; i < kRotors; ++i) {
      x_solver[i] = r.thrust[i] - f0[i];
      x_solver[4 + i] = r.alpha[i] - a0[i];
    }
    EXPECT_LE(objective(x_solver), objective(x) + 1e-9 * (1 + objective(x))) << n;

    // Brute force over the box with the exact model.
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 20000; ++s) {
      double f[kRotors];
      double al_s[kRotors];
      for (int i = 0; i < kRotors; ++i) {
        f[i] = uniform(rng, 0, f_max);
        al_s[i] = a0[i] + uniform(rng, -win, win);
      }
      best = std::min(best, weighted_error(a, w, f, al_s));
    }
    EXPECT_LE(weighted_error(a, w, r.thrust.data(), r.alpha.data()), best + 1e-6) << n;
  }
}

// Beyond the envelope (a 45 N lateral force with a yaw moment, where about
// 30 N can be made), at steady state: the moments are kept and the lateral
// force is given up; the static allocation clipped actuator by actuator
// loses the moments too.
TEST(PrioritizedAllocation, BeyondTheEnvelopeTheMomentsAreKeptAndTheLateralForceGivenUp) {
  const PrioritizedAllocation a = make();
  Vec6 w = hover_wrench();
  w[0] = 45.0;
  w[5] = 1.0;
  double f[kRotors];
  double alpha[kRotors];
  static_actuators(a, hover_wrench(), f, alpha);
  const auto r = settle(a, w, f, alpha, 0.036, 400);
  EXPECT_TRUE(r.saturated);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.unallocated.tail<3>().norm(), 0.01);  // N m: the moments first
  EXPECT_LT(std::abs(r.unallocated[2]), 0.05);      // N: Fz next
  EXPECT_GT(r.unallocated[0], 5.0);                 // N: the lateral force goes
  bool at_limit = false;
  for (int i = 0; i < kRotors; ++i) at_limit = at_limit || r.rotor_limit[i] == PrioritizedAllocation::kAtMax;
  EXPECT_TRUE(at_limit);
  // The static allocation clipped to the limits.
  Vec4 fv;
  Vec4 fl;
  a.preferred().split(w, kShares, fv, fl);
  double omega_s[kRotors];
  double alpha_s[kRotors];
  const double prev[kRotors] = {0, 0, 0, 0};
  a.preferred().to_actuators(fv, fl, prev, omega_s, alpha_s);
  double thrust_s[kRotors];
  for (int i = 0; i < kRotors; ++i) thrust_s[i] = a.vehicle().rotor.thrust(omega_s[i]);
  const Vec6 miss_static = w - a.wrench_of(thrust_s, alpha_s);
  EXPECT_GT(miss_static.tail<3>().norm(), 10 * r.unallocated.tail<3>().norm() + 0.1);
}

// No thrust asked: the rotors go to their minimum, every value stays
// finite and a rotor without thrust keeps its tilt. A downward force, which
// the rotors can only make turned past 90 deg: the tilts turn there
// smoothly, no more than their window per period, never by a jump.
TEST(PrioritizedAllocation, ZeroThrustAndDownwardRequestsStayFiniteAndSmooth) {
  const PrioritizedAllocation a = make();
  for (double fz : {0.0, -20.0}) {
    Vec6 w = Vec6::Zero();
    w[2] = fz;
    double f[kRotors];
    double alpha[kRotors];
    static_actuators(a, hover_wrench(), f, alpha);
    double miss = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 1000; ++k) {
      const double before[kRotors] = {alpha[0], alpha[1], alpha[2], alpha[3]};
      const auto r = settle(a, w, f, alpha, kPeriod, 1);
      for (int i = 0; i < kRotors; ++i) {
        ASSERT_TRUE(std::isfinite(r.alpha[i]) && std::isfinite(r.omega[i]));
        EXPECT_LE(std::abs(r.alpha[i] - before[i]), a.vehicle().servo.rate_limit * kPeriod + 1e-12);
      }
      miss = r.unallocated.norm();
    }
    if (fz == 0.0) {
      EXPECT_LT(miss, 1e-9);
      for (int i = 0; i < kRotors; ++i) {
        EXPECT_NEAR(f[i], 0.0, 1e-9);
        EXPECT_NEAR(alpha[i], 0.0, 1e-6);  // the hover tilt, kept
      }
    } else {
      EXPECT_LT(miss, 0.5);  // N: made, rotors turned over
      for (int i = 0; i < kRotors; ++i) EXPECT_GT(std::abs(alpha[i]), std::numbers::pi / 2);
    }
  }
}

// From rest (no thrust: the tilts have no effect yet) a lateral force with
// no vertical one, which needs the rotors turned by 1.4 to 1.8 rad: with a
// window that allows it, made in one period (the start at the preferred
// actuators); with one period's window, the tilts turn at the servo's rate
// and the force is made once they are there.
TEST(PrioritizedAllocation, FromRestALateralForceIsMade) {
  const PrioritizedAllocation a = make();
  Vec6 w = Vec6::Zero();
  w[1] = 5.0;
  double f[kRotors] = {0, 0, 0, 0};
  double alpha[kRotors] = {0, 0, 0, 0};
  const auto r = settle(a, w, f, alpha, 10.0, 1);
  EXPECT_LT(r.unallocated.norm(), 1e-9);
  for (int i = 0; i < kRotors; ++i) {
    f[i] = 0;
    alpha[i] = 0;
  }
  const auto slow = settle(a, w, f, alpha, kPeriod, 400);
  EXPECT_LT(slow.unallocated.norm(), 1e-6);
}

TEST(PrioritizedAllocation, SolveAllocatesNothing) {
  const PrioritizedAllocation a = make();
  double f[kRotors];
  double alpha[kRotors];
  static_actuators(a, hover_wrench(), f, alpha);
  Vec6 w = hover_wrench();
  w[0] = 60.0;
  PrioritizedAllocation::Result r;
  const long before = omniexec::test::g_allocations.load();
  omniexec::test::t_counting = true;
  for (int k = 0; k < 100; ++k) a.solve(w, kShares, alpha, f, 0.036, r);
  omniexec::test::t_counting = false;
  EXPECT_EQ(omniexec::test::g_allocations.load() - before, 0);
}

TEST(PrioritizedAllocation, RefusesBadWeights) {
  PrioritizedAllocation::Options o;
  o.weights[3] = 0.0;
  EXPECT_THROW(make(o), omniexec::ConfigError);
  o.weights[3] = std::nan("");
  EXPECT_THROW(make(o), omniexec::ConfigError);
}

}  // namespace
}  // namespace omniquad
