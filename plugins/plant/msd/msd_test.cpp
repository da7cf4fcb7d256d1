// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "msd" plant through the real loader (PluginHarness): ports,
// refusals of bad parameters, and numbers against closed-form solutions of
//   m p'' = -k (p - p0) - c p' + f - m g e_z,
// per axis a damped harmonic oscillator about the equilibrium
//   p_eq = p0 + (f - m g e_z) / k.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

using omniexec::HarnessOptions;
using omniexec::PluginHarness;

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("msd", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

// One axis of an underdamped oscillator x'' = -(k/m)(x - x_eq) - (c/m) x',
// from (x0, v0) at s = 0:
//   x = x_eq + e^(-sigma s) (A cos(wd s) + B sin(wd s)),
//   sigma = c / (2 m), wd = sqrt(k/m - sigma^2), A = x0 - x_eq, B = (v0 + sigma A) / wd,
//   v = e^(-sigma s) ((wd B - sigma A) cos(wd s) - (sigma B + wd A) sin(wd s)).
struct Axis {
  double x;
  double v;
};

Axis damped(double m, double k, double c, double x_eq, Axis start, double s) {
  const double sigma = c / (2.0 * m);
  const double wd = std::sqrt(k / m - sigma * sigma);
  const double a = start.x - x_eq;
  const double b = (start.v + sigma * a) / wd;
  const double decay = std::exp(-sigma * s);
  return {x_eq + decay * (a * std::cos(wd * s) + b * std::sin(wd * s)),
          decay * ((wd * b - sigma * a) * std::cos(wd * s) - (sigma * b + wd * a) * std::sin(wd * s))};
}

TEST(MsdPlant, DescriptorAndPorts) {
  PluginHarness h("msd");
  EXPECT_STREQ(h.descriptor().name, "msd");
  EXPECT_STREQ(h.descriptor().category, "plant");
  EXPECT_STREQ(h.descriptor().version, "1.0.0");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Plant);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "wrench_cmd");
  EXPECT_EQ(in[0].type, SignalType::Wrench);
  EXPECT_FALSE(in[0].optional);
  EXPECT_EQ(in[1].name, "external_wrench");
  EXPECT_EQ(in[1].type, SignalType::Wrench);
  EXPECT_TRUE(in[1].optional);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "state");
  EXPECT_EQ(out[0].type, SignalType::State);
  EXPECT_EQ(out[1].name, "truth_wrench");
  EXPECT_EQ(out[1].type, SignalType::Wrench);
  // Every parameter states its unit.
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

TEST(MsdPlant, RefusesBadParameters) {
  std::string e = config_error("{mass: -1}");
  expect_contains(e, "mass");
  expect_contains(e, "-1");
  e = config_error("{mass: 0}");
  expect_contains(e, "params.mass: 0 is outside (0, inf], finite (parameter 'mass' of plugin msd, unit kg)");
  e = config_error("{stiffness: -2.5}");
  expect_contains(e, "stiffness");
  expect_contains(e, "-2.5");
  e = config_error("{damping: -0.5}");
  expect_contains(e, "damping");
  expect_contains(e, "-0.5");
  e = config_error("{anchor: [1, 2]}");
  expect_contains(e, "anchor");
  expect_contains(e, "got 2");
  e = config_error("{gravity: -9.81}");
  expect_contains(e, "gravity");
  expect_contains(e, "-9.81");
  e = config_error("{rtol: 0}");
  expect_contains(e, "rtol");
  e = config_error("{atol: -1e-9}");
  expect_contains(e, "atol");
  expect_contains(e, "-1e-09");
  e = config_error("{stifness: 3}");
  expect_contains(e, "stifness");
  EXPECT_EQ(config_error("{mass: 2, stiffness: 0, damping: 0}"), "<no error>");
}

// Free response from an initial state given by the scenario: m = 2 kg,
// k = 8 N/m, c = 0.8 N s/m (sigma = 0.2 1/s, wd = sqrt(4 - 0.04) rad/s),
// anchor (0.5, -1, 2), no force, over 5 s in 1 ms ticks.
// The inputs never change, so CVODE integrates straight through; with
// rtol 1e-10 / atol 1e-12 the measured error is 2.5e-12; kTol = 1e-9.
TEST(MsdPlant, FreeResponseMatchesDampedOscillator) {
  constexpr double kTol = 1e-9;
  constexpr double kM = 2.0;
  constexpr double kK = 8.0;
  constexpr double kC = 0.8;
  const std::array<double, 3> anchor{0.5, -1.0, 2.0};
  HarnessOptions opts;
  opts.has_initial_state = true;
  opts.initial_state.p_WB[0] = 0.6;
  opts.initial_state.p_WB[1] = -1.2;
  opts.initial_state.p_WB[2] = 2.3;
  opts.initial_state.v_WB_W[0] = 0.05;
  opts.initial_state.v_WB_W[1] = 0.0;
  opts.initial_state.v_WB_W[2] = -0.1;
  opts.initial_state.q_WB[0] = 1.0;
  PluginHarness h("msd",
                  "{mass: 2, stiffness: 8, damping: 0.8, anchor: [0.5, -1, 2], "
                  "rtol: 1e-10, atol: 1e-12}",
                  opts);
  h.configure();
  h.activate(0.0);
  const State& s = h.output<State>("state");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.p_WB[i], opts.initial_state.p_WB[i]);
    EXPECT_EQ(s.v_WB_W[i], opts.initial_state.v_WB_W[i]);
  }
  double max_err = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
    const double t = k * 1e-3;
    ASSERT_DOUBLE_EQ(h.time(), t);
    for (int i = 0; i < 3; ++i) {
      const Axis exact = damped(kM, kK, kC, anchor[i],
                                {opts.initial_state.p_WB[i], opts.initial_state.v_WB_W[i]}, t);
      max_err = std::max(max_err, std::abs(s.p_WB[i] - exact.x));
      max_err = std::max(max_err, std::abs(s.v_WB_W[i] - exact.v));
    }
  }
  EXPECT_LT(max_err, kTol);
  // A point mass: the orientation stays identity, no rotation.
  EXPECT_EQ(s.q_WB[0], 1.0);
  EXPECT_EQ(s.q_WB[1], 0.0);
  EXPECT_EQ(s.q_WB[2], 0.0);
  EXPECT_EQ(s.q_WB[3], 0.0);
  EXPECT_EQ(s.w_WB_B[0], 0.0);
  EXPECT_EQ(s.w_WB_B[1], 0.0);
  EXPECT_EQ(s.w_WB_B[2], 0.0);
}

// Static deflection: a constant command f = (1, -2, 3) N, an external force
// (0, 0.5, -1) N and gravity 9.81 m/s^2 on m = 1 kg, k = 50 N/m,
// c = 20 N s/m, anchor (0.5, 0, 1). Equilibrium:
//   p_eq = p0 + (f_cmd + f_ext - m g e_z) / k = (0.52, -0.03, 1 + (2 - 9.81) / 50).
// Overdamped (zeta = c / (2 sqrt(k m)) = 1.41): slow pole
// -(zeta - sqrt(zeta^2 - 1)) sqrt(k/m) = -2.93 1/s, so after 15 s the
// transient is e^(-44) of its ~0.2 m start: far below kTol = 1e-7, which is
// itself the integration error bound at the default tolerances (1e-6/1e-8).
TEST(MsdPlant, StaticDeflectionUnderConstantForce) {
  constexpr double kTol = 1e-7;
  PluginHarness h("msd", "{mass: 1, stiffness: 50, damping: 20, anchor: [0.5, 0, 1], gravity: 9.81}");
  h.configure();
  Wrench& cmd = h.input<Wrench>("wrench_cmd");
  Wrench& ext = h.input<Wrench>("external_wrench");
  cmd.f[0] = 1.0;
  cmd.f[1] = -2.0;
  cmd.f[2] = 3.0;
  ext.f[1] = 0.5;
  ext.f[2] = -1.0;
  h.activate(0.0);
  for (int k = 0; k < 15000; ++k) ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
  const State& s = h.output<State>("state");
  EXPECT_NEAR(s.p_WB[0], 0.5 + 1.0 / 50.0, kTol);
  EXPECT_NEAR(s.p_WB[1], 0.0 + (-2.0 + 0.5) / 50.0, kTol);
  EXPECT_NEAR(s.p_WB[2], 1.0 + (3.0 - 1.0 - 9.81) / 50.0, kTol);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.v_WB_W[i], 0.0, kTol);
}

// truth_wrench reports the external force applied over the last period, in
// W, and nothing of the command.
TEST(MsdPlant, TruthWrenchReportsExternalForce) {
  PluginHarness h("msd");
  h.configure();
  h.activate(0.0);
  const Wrench& truth = h.output<Wrench>("truth_wrench");
  EXPECT_EQ(truth.f[0], 0.0);
  h.input<Wrench>("wrench_cmd").f[0] = 4.0;
  Wrench& ext = h.input<Wrench>("external_wrench");
  ext.f[0] = -1.5;
  ext.f[2] = 2.5;
  ext.tau[1] = 7.0;  // torques are ignored by a point mass
  ASSERT_TRUE(h.step());
  EXPECT_EQ(truth.f[0], -1.5);
  EXPECT_EQ(truth.f[1], 0.0);
  EXPECT_EQ(truth.f[2], 2.5);
  EXPECT_EQ(truth.tau[1], 0.0);
  EXPECT_EQ(truth.frame, 0.0);
}

// A piecewise-constant command changed every 50 ticks (what a controller
// does) against the exact solution, continued segment by segment from the
// exact state at each change: m = 2, k = 8, c = 0.4, forces up to 6 N.
// With the default restart_on_input_change the error stays at the level of
// the tolerances (rtol 1e-10: measured 1.1e-10, kTol 1e-8). Without it
// CVODE's history straddles each jump: measured 3.8e-7 for these numbers;
// kTolNoRestart = 2e-6 bounds it, and the run must still be accurate (not
// "wrong by metres", which stepping across the changes would give).
struct PiecewiseRun {
  double max_err = 0.0;
  bool ok = true;
};

PiecewiseRun run_piecewise(bool restart) {
  constexpr double kM = 2.0;
  constexpr double kK = 8.0;
  constexpr double kC = 0.4;
  PluginHarness h("msd", std::string("{mass: 2, stiffness: 8, damping: 0.4, rtol: 1e-10, "
                                     "atol: 1e-12, restart_on_input_change: ") +
                             (restart ? "true" : "false") + "}");
  h.configure();
  h.activate(0.0);
  Wrench& cmd = h.input<Wrench>("wrench_cmd");
  const State& s = h.output<State>("state");
  const std::array<std::array<double, 3>, 4> forces{
      {{1.0, -2.0, 0.5}, {-3.0, 0.0, 6.0}, {2.0, 4.0, -1.0}, {0.0, -5.0, 0.0}}};
  std::array<Axis, 3> start{};  // exact state at the segment start (origin at rest)
  PiecewiseRun run;
  for (int segment = 0; segment < 40 && run.ok; ++segment) {
    const auto& f = forces[segment % forces.size()];
    for (int i = 0; i < 3; ++i) cmd.f[i] = f[i];
    for (int k = 1; k <= 50 && run.ok; ++k) {
      run.ok = h.step();
      for (int i = 0; i < 3; ++i) {
        const Axis exact = damped(kM, kK, kC, f[i] / kK, start[i], k * 1e-3);
        run.max_err = std::max(run.max_err, std::abs(s.p_WB[i] - exact.x));
        run.max_err = std::max(run.max_err, std::abs(s.v_WB_W[i] - exact.v));
        if (k == 50) start[i] = exact;
      }
    }
  }
  return run;
}

TEST(MsdPlant, PiecewiseForceWithRestartIsAtTolerance) {
  constexpr double kTol = 1e-8;
  const PiecewiseRun run = run_piecewise(true);
  ASSERT_TRUE(run.ok);
  EXPECT_LT(run.max_err, kTol);
}

TEST(MsdPlant, PiecewiseForceWithoutRestartStaysAccurate) {
  constexpr double kTolNoRestart = 2e-6;
  const PiecewiseRun run = run_piecewise(false);
  ASSERT_TRUE(run.ok);
  EXPECT_LT(run.max_err, kTolNoRestart);
}

// A non-finite command is no command (zero force): the plant keeps running
// and stays at rest at the anchor.
TEST(MsdPlant, NonFiniteCommandIsNoForce) {
  PluginHarness h("msd", "{anchor: [0, 0, 0]}");
  h.configure();
  h.activate(0.0);
  Wrench& cmd = h.input<Wrench>("wrench_cmd");
  cmd.f[0] = std::nan("");
  cmd.f[1] = 1.0;  // dropped with the rest of the wrench
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
  const State& s = h.output<State>("state");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.p_WB[i], 0.0);
    EXPECT_EQ(s.v_WB_W[i], 0.0);
  }
}

// activate() restarts from the initial state (origin at rest here).
TEST(MsdPlant, ActivateRestarts) {
  PluginHarness h("msd");
  h.configure();
  h.activate(0.0);
  h.input<Wrench>("wrench_cmd").f[2] = 5.0;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(h.step());
  const State& s = h.output<State>("state");
  EXPECT_GT(s.p_WB[2], 0.01);
  h.input<Wrench>("wrench_cmd").f[2] = 0.0;
  h.activate(0.0);
  EXPECT_EQ(s.p_WB[2], 0.0);
  EXPECT_EQ(s.v_WB_W[2], 0.0);
  ASSERT_TRUE(h.step());
  EXPECT_EQ(s.p_WB[2], 0.0);
}

// A system far too stiff for Adams within CVODE's step budget
// (sqrt(k/m) = 1e9 rad/s): advance() returns false and failure_reason()
// carries CVODE's flag and the time.
TEST(MsdPlant, SolverFailureIsReported) {
  HarnessOptions opts;
  opts.has_initial_state = true;
  opts.initial_state.p_WB[0] = 1e-3;
  opts.initial_state.q_WB[0] = 1.0;
  PluginHarness h("msd", "{mass: 1e-6, stiffness: 1e12, damping: 0}", opts);
  h.configure();
  h.activate(0.0);
  EXPECT_FALSE(h.step());
  const std::string why = h.plant()->failure_reason();
  expect_contains(why, "msd at t = ");
  expect_contains(why, "CV_");
}

}  // namespace
}  // namespace omniexec
