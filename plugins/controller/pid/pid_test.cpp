// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "pid" controller through the real loader (PluginHarness):
// ports, refusals of bad parameters, each term against hand-computed values,
// the clamp, the limit, kp_scale at run time, and a closed loop with the
// "msd" plant converging to the reference.
//
//   f = s Kp e + clamp(sum Ki e dt, +-i_max) + Kd (v_ref - v) + m a_ref + m g e_z,
//   |f| <= f_max,  e = p_ref - p.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

using omniexec::HarnessOptions;
using omniexec::PluginHarness;

// Sums of a few products of exact binary fractions: exact in double, but
// leave room for a different association order.
constexpr double kTol = 1e-12;

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("pid", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

void set3(double (&dst)[3], double x, double y, double z) {
  dst[0] = x;
  dst[1] = y;
  dst[2] = z;
}

void expect_force(const Wrench& w, double x, double y, double z, double tol = kTol) {
  EXPECT_NEAR(w.f[0], x, tol);
  EXPECT_NEAR(w.f[1], y, tol);
  EXPECT_NEAR(w.f[2], z, tol);
  EXPECT_EQ(w.tau[0], 0.0);
  EXPECT_EQ(w.tau[1], 0.0);
  EXPECT_EQ(w.tau[2], 0.0);
  EXPECT_EQ(w.frame, 0.0);
}

TEST(PidController, DescriptorAndPorts) {
  PluginHarness h("pid");
  EXPECT_STREQ(h.descriptor().name, "pid");
  EXPECT_STREQ(h.descriptor().category, "controller");
  EXPECT_STREQ(h.descriptor().version, "1.0.0");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "state");
  EXPECT_EQ(in[0].type, SignalType::State);
  EXPECT_EQ(in[1].name, "reference");
  EXPECT_EQ(in[1].type, SignalType::Reference);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "wrench_cmd");
  EXPECT_EQ(out[0].type, SignalType::Wrench);
  bool kp_scale_tunable = false;
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.name == "kp_scale") {
      kp_scale_tunable = p.tunable;
    } else {
      EXPECT_FALSE(p.tunable) << p.name;
    }
  }
  EXPECT_TRUE(kp_scale_tunable);
}

TEST(PidController, RefusesBadParameters) {
  std::string e = config_error("{kp: [1, 2]}");
  expect_contains(e, "kp");
  expect_contains(e, "got 2");
  e = config_error("{kp: [1, -3, 1]}");
  expect_contains(e, "kp");
  expect_contains(e, "-3");
  e = config_error("{kd: [0, 0, -0.25]}");
  expect_contains(e, "kd");
  expect_contains(e, "-0.25");
  e = config_error("{ki: [-1, 0, 0]}");
  expect_contains(e, "ki");
  e = config_error("{force_limit: 0}");
  expect_contains(e, "params.force_limit: 0 is outside (0, inf], finite (parameter 'force_limit' of plugin pid, unit N)");
  e = config_error("{force_limit: -5}");
  expect_contains(e, "force_limit");
  expect_contains(e, "-5");
  e = config_error("{integral_limit: -1}");
  expect_contains(e, "integral_limit");
  e = config_error("{mass: -2}");
  expect_contains(e, "mass");
  expect_contains(e, "-2");
  e = config_error("{kp_scale: 250}");
  expect_contains(e, "kp_scale");
  expect_contains(e, "250");
  e = config_error("{mass: 0, gravity: 9.81}");
  expect_contains(e, "gravity = 9.81");
  expect_contains(e, "mass = 0");
  EXPECT_EQ(config_error("{kp: [1, 2, 3], ki: [0, 0, 0], kd: [0, 0, 0]}"), "<no error>");
}

// P term: Kp = (2, 3, 4), e = p_ref - p = (1, -2, 0.5) -> f = (2, -6, 2).
TEST(PidController, ProportionalTerm) {
  PluginHarness h("pid", "{kp: [2, 3, 4], ki: [0, 0, 0], kd: [0, 0, 0], mass: 0}");
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").p_WB, 1.5, -1.0, 0.75);
  set3(h.input<State>("state").p_WB, 0.5, 1.0, 0.25);
  h.step();
  expect_force(h.output<Wrench>("wrench_cmd"), 2.0, -6.0, 2.0);
}

// D term on the velocity error: Kd = (1, 2, 3), v_ref - v = (0.5, 0.25, -1)
// -> f = (0.5, 0.5, -3).
TEST(PidController, DerivativeTerm) {
  PluginHarness h("pid", "{kp: [0, 0, 0], ki: [0, 0, 0], kd: [1, 2, 3], mass: 0}");
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").v_WB_W, 1.0, 0.0, -0.5);
  set3(h.input<State>("state").v_WB_W, 0.5, -0.25, 0.5);
  h.step();
  expect_force(h.output<Wrench>("wrench_cmd"), 0.5, 0.5, -3.0);
}

// I term at 100 Hz (dt = 0.01 s): after n steps with a constant error e,
// i = n Ki e dt. Ki = (1, 2, 0.5), e = (0.1, 0.1, -0.2), n = 50:
// i = (0.05, 0.1, -0.05) N (integral_limit 10 N is not reached).
TEST(PidController, IntegralTerm) {
  HarnessOptions opts;
  opts.rate_hz = 100.0;
  PluginHarness h("pid", "{kp: [0, 0, 0], ki: [1, 2, 0.5], kd: [0, 0, 0], mass: 0}", opts);
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").p_WB, 0.1, 0.1, -0.2);
  const Wrench& w = h.output<Wrench>("wrench_cmd");
  for (int n = 1; n <= 50; ++n) {
    h.step();
    ASSERT_NEAR(w.f[0], n * 1.0 * 0.1 * 0.01, kTol) << "n = " << n;
  }
  expect_force(w, 0.05, 0.1, -0.05);
  // activate() clears the integrator.
  h.activate(h.time());
  expect_force(w, 0.0, 0.0, 0.0);
}

// The integral term is clamped per axis to +-integral_limit, and unwinds
// from the clamp as soon as the error changes sign (no hidden windup).
// Ki = 10, e = 1 on x and -1 on y at 1 kHz: i grows 0.01 N per step and
// reaches the 0.5 N clamp after 50 steps; after 1000 steps it is still
// 0.5 N. Then e = -1 on x: the first step gives 0.5 - 0.01 = 0.49 N.
TEST(PidController, IntegratorClamp) {
  PluginHarness h("pid", "{kp: [0, 0, 0], ki: [10, 10, 10], kd: [0, 0, 0], mass: 0, "
                         "integral_limit: 0.5}");
  h.configure();
  h.activate();
  Reference& ref = h.input<Reference>("reference");
  set3(ref.p_WB, 1.0, -1.0, 0.0);
  const Wrench& w = h.output<Wrench>("wrench_cmd");
  for (int n = 0; n < 1000; ++n) h.step();
  expect_force(w, 0.5, -0.5, 0.0);
  set3(ref.p_WB, -1.0, -1.0, 0.0);
  h.step();
  expect_force(w, 0.49, -0.5, 0.0);
}

// The force limit acts on the norm and keeps the direction:
// Kp = 100, e = (1, 1, 0) -> (100, 100, 0), |f| = 141.4 > 50 ->
// f = 50 / sqrt(2) (1, 1, 0).
TEST(PidController, ForceLimitKeepsDirection) {
  PluginHarness h("pid", "{kp: [100, 100, 100], ki: [0, 0, 0], kd: [0, 0, 0], mass: 0, "
                         "force_limit: 50}");
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").p_WB, 1.0, 1.0, 0.0);
  h.step();
  const double c = 50.0 / std::sqrt(2.0);
  expect_force(h.output<Wrench>("wrench_cmd"), c, c, 0.0);
  // Below the limit nothing changes: e = (0.3, 0, 0.4) -> (30, 0, 40), |f| = 50.
  set3(h.input<Reference>("reference").p_WB, 0.3, 0.0, 0.4);
  h.step();
  expect_force(h.output<Wrench>("wrench_cmd"), 30.0, 0.0, 40.0);
}

// Feed-forward: m a_ref + m g e_z with m = 2, a_ref = (1, 0, -1),
// g = 9.81 -> f = (2, 0, -2 + 19.62).
TEST(PidController, FeedForwardAndGravity) {
  PluginHarness h("pid", "{kp: [0, 0, 0], ki: [0, 0, 0], kd: [0, 0, 0], mass: 2, gravity: 9.81}");
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").a_WB_W, 1.0, 0.0, -1.0);
  h.step();
  expect_force(h.output<Wrench>("wrench_cmd"), 2.0, 0.0, -2.0 + 2.0 * 9.81);
}

// kp_scale scales the P term at run time (timeline `param` event):
// Kp = (2, 2, 2), e = (1, 0, -1): f = (2, 0, -2), then (1, 0, -1) at 0.5,
// then (6, 0, -6) at 3. Out-of-range and untunable parameters are refused.
TEST(PidController, KpScaleTunableAtRunTime) {
  PluginHarness h("pid", "{kp: [2, 2, 2], ki: [0, 0, 0], kd: [0, 0, 0], mass: 0}");
  h.configure();
  h.activate();
  set3(h.input<Reference>("reference").p_WB, 1.0, 0.0, -1.0);
  const Wrench& w = h.output<Wrench>("wrench_cmd");
  h.step();
  expect_force(w, 2.0, 0.0, -2.0);
  EXPECT_TRUE(h.set_param("kp_scale", 0.5));
  h.step();
  expect_force(w, 1.0, 0.0, -1.0);
  EXPECT_TRUE(h.set_param("kp_scale", 3.0));
  h.step();
  expect_force(w, 6.0, 0.0, -6.0);
  // The harness (like the executive) checks range and tunability first.
  EXPECT_THROW(h.set_param("kp_scale", -1.0), ConfigError);
  EXPECT_THROW(h.set_param("kp", 1.0), ConfigError);
  // The plugin refuses on its own too.
  EXPECT_FALSE(h.task()->set_param("kp_scale", std::nan("")));
  EXPECT_FALSE(h.task()->set_param("kp_scale", 1000.0));
  EXPECT_FALSE(h.task()->set_param("kd", 1.0));
  h.step();
  expect_force(w, 6.0, 0.0, -6.0);
}

// A non-finite input is no command: zero force, the integrator held.
TEST(PidController, NonFiniteInputIsNoCommand) {
  PluginHarness h("pid", "{kp: [1, 1, 1], ki: [1, 1, 1], kd: [1, 1, 1], mass: 0}");
  h.configure();
  h.activate();
  Reference& ref = h.input<Reference>("reference");
  set3(ref.p_WB, 1.0, 1.0, 1.0);
  const Wrench& w = h.output<Wrench>("wrench_cmd");
  h.step();  // e = 1: f = 1 + 0.001 = 1.001 per axis
  expect_force(w, 1.001, 1.001, 1.001);
  h.input<State>("state").v_WB_W[1] = std::nan("");
  h.step();
  expect_force(w, 0.0, 0.0, 0.0);
  h.input<State>("state").v_WB_W[1] = 0.0;
  h.step();  // the integral resumes from 0.001: 1 + 0.002
  expect_force(w, 1.002, 1.002, 1.002);
}

// Closed loop pid + msd, both at 1 kHz, stepped in the executive's order
// (controller, then plant with the command of this tick) by copying the
// signals. Plant: m = 1 kg, k = 4 N/m, c = 1 N s/m, anchor at the origin,
// gravity 9.81 m/s^2. Controller: Kp = 40, Ki = 20, Kd = 10, gravity
// compensation m g. Reference p_ref = (1, -0.5, 2), at rest.
// The spring pulls towards the origin with k p_ref = (4, -2, 8) N at the
// target; only the integral can supply it (Ki > 0), so the steady-state
// error is zero. The closed loop m s^3 + (c + Kd) s^2 + (k + Kp) s + Ki is
// stable (Hurwitz: (c + Kd)(k + Kp) = 484 > m Ki = 20) with its slowest
// pole near -Ki / (k + Kp) = -0.46 1/s, so after 30 s the error is about
// e^(-14) of the initial 2.3 m, ~2e-6 m; kTol = 1e-4 m leaves margin for
// the one-tick command delay and the other poles.
TEST(PidController, ClosedLoopWithMsdConvergesToReference) {
#ifndef OMNIEXEC_HAVE_MSD
  GTEST_SKIP() << "the msd plugin is not part of this build";
#else
  constexpr double kTol = 1e-4;
  PluginHarness plant("msd", "{mass: 1, stiffness: 4, damping: 1, gravity: 9.81}");
  PluginHarness pid("pid", "{kp: [40, 40, 40], ki: [20, 20, 20], kd: [10, 10, 10], mass: 1, "
                           "gravity: 9.81, integral_limit: 50, force_limit: 200}");
  plant.configure();
  pid.configure();
  plant.activate(0.0);
  pid.activate(0.0);
  Reference& ref = pid.input<Reference>("reference");
  set3(ref.p_WB, 1.0, -0.5, 2.0);
  ref.q_WB[0] = 1.0;
  const State& x = plant.output<State>("state");
  State& x_in = pid.input<State>("state");
  const Wrench& f = pid.output<Wrench>("wrench_cmd");
  Wrench& f_in = plant.input<Wrench>("wrench_cmd");
  for (int k = 0; k < 30000; ++k) {
    x_in = x;
    pid.step();
    f_in = f;
    ASSERT_TRUE(plant.step()) << plant.plant()->failure_reason();
  }
  EXPECT_NEAR(x.p_WB[0], 1.0, kTol);
  EXPECT_NEAR(x.p_WB[1], -0.5, kTol);
  EXPECT_NEAR(x.p_WB[2], 2.0, kTol);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x.v_WB_W[i], 0.0, kTol);
  // At rest on target the command holds the spring and gravity:
  // f = k p_ref + m g e_z = (4, -2, 8 + 9.81).
  EXPECT_NEAR(f.f[0], 4.0, 1e-2);
  EXPECT_NEAR(f.f[1], -2.0, 1e-2);
  EXPECT_NEAR(f.f[2], 8.0 + 9.81, 1e-2);
#endif
}

}  // namespace
}  // namespace omniexec
