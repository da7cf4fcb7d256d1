// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The static allocation as a library (allocation.hpp), without a plugin:
// a reachable wrench is made exactly in every mode (checked with the
// forward model wrench_from_actuators), k_yaw is the share of the yaw
// moment made by the tilts, a rotor without thrust keeps its tilt, limits
// clip and say so, and a vehicle that cannot make every wrench is refused.
#include "omniquad/allocation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "omniexec/plugin.hpp"

namespace omniquad {
namespace {

using Mode = StaticAllocation::Mode;
constexpr double kTol = 1e-9;  // N, N m: rounding of a few dozen operations on O(10) numbers

/// Uniform in [lo, hi) from the raw 64-bit engine (53 bits), independent of
/// the standard library's distributions.
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// A wrench well inside the default vehicle's envelope: hover thrust plus
/// up to 5 N lateral and 0.5 N m about each axis.
Vec6 reachable(std::mt19937_64& rng, const VehicleParams& v) {
  Vec6 w;
  w << uniform(rng, -5, 5), uniform(rng, -5, 5), v.total_mass() * 9.81 + uniform(rng, -3, 3),
      uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5);
  return w;
}

// kDamped and kPinv make every row; kDampedLsq makes Fz and the moments
// exactly (the vertical forces take the rest) and compromises the lateral
// force for the roll and pitch rows it cannot free (README: rank).
TEST(StaticAllocation, MakesAReachableWrenchExactlyInEveryMode) {
  const VehicleParams v;  // the defaults (= scenarios/vehicles/omniquad.yaml)
  std::mt19937_64 rng(7);
  for (Mode mode : {Mode::kDamped, Mode::kDampedLsq, Mode::kPinv}) {
    StaticAllocation a;
    a.configure(v, mode);
    for (int n = 0; n < 200; ++n) {
      const Vec6 w = reachable(rng, v);
      const Eigen::Vector3d k(0, 0, uniform(rng, 0, 1));
      Vec4 f_v, f_l;
      a.split(w, k, f_v, f_l);
      double omega[kRotors], alpha[kRotors], prev[kRotors] = {0, 0, 0, 0};
      ASSERT_FALSE(a.to_actuators(f_v, f_l, prev, omega, alpha)) << "mode " << int(mode) << " sample " << n;
      const Vec6 made = wrench_from_actuators(v, omega, alpha);
      const Vec6 err = made - w;
      const double rows = mode == Mode::kDampedLsq ? err.tail<4>().norm() : err.norm();
      EXPECT_LT(rows, kTol * w.norm()) << "mode " << int(mode) << "\n" << made << "\n" << w;
    }
  }
}

TEST(StaticAllocation, KYawIsTheShareOfTheYawMomentMadeByTheTilts) {
  const VehicleParams v;
  StaticAllocation a;
  a.configure(v, Mode::kDamped);
  const Mat64 al = lateral_matrix(v);
  Vec6 w;
  w << 0, 0, v.total_mass() * 9.81, 0, 0, 0.4;  // hover with 0.4 N m of yaw
  for (double k_yaw : {0.0, 0.3, 1.0}) {
    Vec4 f_v, f_l;
    a.split(w, Eigen::Vector3d(0, 0, k_yaw), f_v, f_l);
    // The lateral forces' yaw moment (row Mz of A^l F_l) is k_yaw Mz.
    EXPECT_NEAR((al * f_l)[5], k_yaw * 0.4, kTol) << "k_yaw " << k_yaw;
  }
}

TEST(StaticAllocation, ARotorWithoutThrustKeepsItsTiltAndLimitsClip) {
  const VehicleParams v;
  StaticAllocation a;
  a.configure(v, Mode::kPinv);
  Vec4 f_v = Vec4::Zero(), f_l = Vec4::Zero();
  double omega[kRotors], alpha[kRotors];
  const double prev[kRotors] = {0.1, -0.2, 0.3, -0.4};
  EXPECT_FALSE(a.to_actuators(f_v, f_l, prev, omega, alpha));
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(alpha[i], prev[i]);  // no direction from zero thrust: no servo swing
    EXPECT_EQ(omega[i], v.rotor.omega_min);
  }
  f_v << 1e4, 1, 1, 1;  // far beyond one rotor's thrust
  EXPECT_TRUE(a.to_actuators(f_v, f_l, prev, omega, alpha));
  EXPECT_EQ(omega[0], v.rotor.omega_max);
  bool saturated = false;
  EXPECT_NEAR(a.wrap_or_clip(v.servo.alpha_max + 0.5, saturated), v.servo.alpha_max + 0.5 - 2 * M_PI, kTol);
  EXPECT_FALSE(saturated);  // wrapped by 2 pi into the range: not a clip
}

TEST(StaticAllocation, RefusesAVehicleThatCannotMakeEveryWrench) {
  VehicleParams v;
  v.spin = {1, 1, 1, 1};  // equal spins: the vertical forces make no yaw
  StaticAllocation a;
  try {
    a.configure(v, Mode::kDamped);
    FAIL() << "accepted";
  } catch (const omniexec::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("has rank 3 < 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omniquad
