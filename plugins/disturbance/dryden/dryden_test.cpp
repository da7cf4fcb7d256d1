// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The "dryden" task through the real loader: the turbulence's variance per
// axis is MIL-F-8785C's sigma^2 and its correlation time L / V (long runs,
// bounds from the effective number of independent samples); the drag is
// 1/2 rho C_d A |v_air| v_air against the vehicle's own velocity; the gust
// is a 1-cosine of its amplitude and length; the same seed gives the same
// wind; step() allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

TEST(Dryden, TurbulenceHasTheStandardsIntensityAndScale) {
  // h = 10 m = 32.8 ft, W20 = 10 m/s: sigma_w = 1 m/s, sigma_u = sigma_v =
  // 1 / (0.177 + 0.000823 * 32.81)^0.4 = 1.888 m/s; L_u = 32.81 / 0.204^1.2 ft
  // = 221.2 ft = 67.4 m, L_w = 10 m; mean wind 5 m/s along x: V = 5 m/s.
  PluginHarness h("dryden", "{mean_wind: [5, 0, 0], wind_at_6m: 10, altitude: 10, drag_area: 0}");
  h.activate();
  const double c = 0.177 + 0.000823 * (10 / 0.3048);
  const double sigma_u = 1.0 / std::pow(c, 0.4);
  const double L_u = (10 / 0.3048) / std::pow(c, 1.2) * 0.3048;
  std::vector<double> u, w;
  const int n = 3000000;  // 3000 s at 1 kHz: 220 correlation times of u, 1500 of w
  for (int k = 0; k < n; ++k) {
    h.step();
    const Wrench& wind = h.output<Wrench>("wind");
    u.push_back(wind.f[0] - 5.0);
    w.push_back(wind.f[2]);
  }
  auto var = [](const std::vector<double>& x) {
    double s = 0, ss = 0;
    for (double v : x) {
      s += v;
      ss += v * v;
    }
    const double m = s / x.size();
    return ss / x.size() - m * m;
  };
  // Effective samples about T / (2 tau): relative standard error of the
  // variance sqrt(2 / n_eff); bound 4.5 of those.
  const double tau_u = L_u / 5.0, tau_w = 10.0 / 5.0;
  EXPECT_NEAR(std::sqrt(var(u)), sigma_u, sigma_u * 0.5 * 4.5 * std::sqrt(2.0 / (3000.0 / (2 * tau_u))));
  EXPECT_NEAR(std::sqrt(var(w)), 1.0, 0.5 * 4.5 * std::sqrt(2.0 / (3000.0 / (2 * tau_w))));
  // u's correlation at lag tau_u is exp(-1) for the first-order form.
  const int lag = static_cast<int>(tau_u * 1000);
  double r = 0;
  for (int k = 0; k + lag < n; k += 7) r += u[k] * u[k + lag];
  r /= (n - lag) / 7.0;
  EXPECT_NEAR(r / var(u), std::exp(-1.0), 0.12);
  std::printf("sigma_u %.3f (MIL-F-8785C %.3f), sigma_w %.3f (1.000), correlation of u at L_u / V %.3f (%.3f)\n",
              std::sqrt(var(u)), sigma_u, std::sqrt(var(w)), r / var(u), std::exp(-1.0));
}

TEST(Dryden, DragOnTheRelativeAirVelocity) {
  PluginHarness h("dryden", "{mean_wind: [4, 0, 0], drag_area: 0.05, air_density: 1.2}");
  h.activate();
  State& x = h.input<State>("state");
  x.v_WB_W[0] = 1.0;  // flying downwind at 1 m/s: the air at 3 m/s relative
  h.step();
  const Wrench& f = h.output<Wrench>("external_wrench");
  EXPECT_EQ(f.frame, kWrenchInWorld);
  EXPECT_NEAR(f.f[0], 0.5 * 1.2 * 0.05 * 3.0 * 3.0, 1e-12);
  EXPECT_EQ(f.f[1], 0.0);
  x.v_WB_W[0] = 6.0;  // faster than the wind: drag against the motion
  h.step();
  EXPECT_NEAR(f.f[0], -0.5 * 1.2 * 0.05 * 2.0 * 2.0, 1e-12);
}

TEST(Dryden, AOneCosineGust) {
  // 3 m/s over 10 m carried at V = 5 m/s: 2 s long from t = 1 s, peak at 2 s.
  PluginHarness h("dryden", "{mean_wind: [0, 5, 0], gust_amplitude: 3, gust_length: 10, gust_at: 1.0, drag_area: 0}");
  h.activate();
  double peak = 0, peak_t = 0;
  for (int k = 0; k <= 4000; ++k) {
    h.step();
    const double g = h.output<Wrench>("wind").f[1] - 5.0;
    if (k < 1000 || k > 3000) {
      EXPECT_NEAR(g, 0.0, 1e-12) << k;
    }
    if (g > peak) {
      peak = g;
      peak_t = k * 1e-3;
    }
    EXPECT_EQ(h.output<Wrench>("wind").f[0], 0.0);  // along the mean wind only
  }
  EXPECT_NEAR(peak, 3.0, 1e-9);
  EXPECT_NEAR(peak_t, 2.0, 1e-9);
}

TEST(Dryden, TheSameSeedTheSameWind) {
  auto run = [](std::uint64_t seed) {
    HarnessOptions o;
    o.seed = seed;
    PluginHarness h("dryden", "{wind_at_6m: 8}", o);
    h.activate();
    std::vector<double> out;
    for (int k = 0; k < 100; ++k) {
      h.step();
      out.push_back(h.output<Wrench>("wind").f[2]);
    }
    return out;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(Dryden, StepAllocatesNothing) {
  PluginHarness h("dryden", "{wind_at_6m: 8, gust_amplitude: 2, gust_at: 0.1}");
  h.activate();
  EXPECT_EQ(test::allocations_during([&] { for (int k = 0; k < 2000; ++k) h.step(); }), 0);
}

}  // namespace
}  // namespace omniexec
