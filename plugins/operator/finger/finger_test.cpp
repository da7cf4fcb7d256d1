// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "finger" operator through the real loader (PluginHarness):
// ports, refusals, the scripted profiles, the stick's step response against
// the closed form of the coupled finger + stick (eq. 5 + 6), the stick alone
// after the finger lets go (eq. 6), the feedback torque's effect, the
// mechanical stop and a non-finite feedback.
//
//   in contact:  (M_fing + M_adm) w' + (D_fing + D_adm) w = tau_muscle + tau_fb
//   let go:       M_adm w' + D_adm w = tau_fb

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

using omniexec::PluginHarness;

// Exponentials and a few products of numbers of order 1: rounding only.
constexpr double kTol = 1e-12;
constexpr double kDt = 1e-3;  // harness base period [s]

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("finger", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

// J w' + D w = u from (theta0, w0) over time s, u constant:
//   w(s) = u/D + (w0 - u/D) e^(-s D/J),  theta(s) = theta0 + (u/D) s + (w0 - u/D) (J/D) (1 - e^(-s D/J))
struct Closed {
  double theta, w;
};
Closed closed_form(double J, double D, double u, double theta0, double w0, double s) {
  const double a = D / J, w_inf = u / D;
  const double e = std::exp(-a * s);
  return {theta0 + w_inf * s + (w0 - w_inf) * (1.0 - e) / a, w_inf + (w0 - w_inf) * e};
}

TEST(Finger, DescriptorAndPorts) {
  PluginHarness h("finger");
  EXPECT_STREQ(h.descriptor().name, "finger");
  EXPECT_STREQ(h.descriptor().category, "operator");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  ASSERT_EQ(h.spec().inputs().size(), 1u);
  EXPECT_EQ(h.spec().inputs()[0].name, "haptic_feedback");
  EXPECT_EQ(h.spec().inputs()[0].type, SignalType::HapticFeedback);
  EXPECT_TRUE(h.spec().inputs()[0].optional);
  ASSERT_EQ(h.spec().outputs().size(), 1u);
  EXPECT_EQ(h.spec().outputs()[0].name, "sticks");
  EXPECT_EQ(h.spec().outputs()[0].type, SignalType::Sticks);
  for (const auto& p : h.spec().params()) EXPECT_FALSE(p.doc.empty()) << p.name;
}

TEST(Finger, RefusesBadParameters) {
  std::string e = config_error("{profile_rx: wiggle}");
  expect_contains(e, "params.profile_rx: 'wiggle' is not one of hold, step, ramp, sine, back_and_forth");
  e = config_error("{period: [1, 1, 0, 1, 1, 1]}");
  expect_contains(e, "params.period[2]: 0 is outside [0.001, 1e+06]");
  e = config_error("{stick_inertia: [0, 1e-4, 1e-4, 1e-4]}");
  expect_contains(e, "0 is outside [1e-07, 1]");
  e = config_error("{amplitude: [1, 2]}");
  expect_contains(e, "expected 6 numbers, got 2");
  e = config_error("{release_at: [-1, 0, 0, 0]}");
  expect_contains(e, "-1 is outside [0, inf]");
  EXPECT_EQ(config_error("{profile_roll: sine, amplitude: [0, 0, 0, 0, 0.1, 0]}"), "<no error>");
}

// The body's roll and pitch are the profiles themselves: read them back.
TEST(Finger, ProfileShapes) {
  struct Shape {
    const char* name;
    double at[4];        // sample times [s]
    double expected[4];  // value / A at those times (A = 0.2, period 0.4 s, start 0.1 s, duration 0.8 s)
  };
  const double r2 = std::numbers::sqrt2;
  const Shape shapes[] = {
      {"hold", {0.0, 0.05, 0.5, 0.95}, {1, 1, 1, 1}},
      {"step", {0.05, 0.1, 0.5, 0.95}, {0, 1, 1, 0}},  // on in [0.1, 0.9)
      {"ramp", {0.05, 0.2, 0.4, 0.6}, {0, 0.25, 0.75, 1}},
      {"sine", {0.05, 0.2, 0.3, 0.4}, {0, 1, 0, -1}},
      // clamp(sqrt2 sin(2 pi tau / 0.4)): tau = 0.05 -> sqrt2 sin(pi/4) = 1; tau = 0.025 -> sqrt2 sin(pi/8)
      {"back_and_forth", {0.125, 0.15, 0.2, 0.35}, {r2 * std::sin(std::numbers::pi / 8), 1, 1, -1}},
  };
  for (const Shape& sh : shapes) {
    PluginHarness h("finger", std::string("{profile_roll: ") + sh.name +
                                  ", amplitude: [0, 0, 0, 0, 0.2, 0], period: [1, 1, 1, 1, 0.4, 1],"
                                  " start: [0, 0, 0, 0, 0.1, 0], duration: [0, 0, 0, 0, 0.8, 0]}");
    h.configure();
    h.activate();
    const Sticks& s = h.output<Sticks>("sticks");
    int next = 0;
    for (int k = 0; k <= 1000 && next < 4; ++k) {
      const double t = h.time();
      h.step();
      if (std::abs(t - sh.at[next]) < 1e-9) {
        EXPECT_NEAR(s.body[0], 0.2 * sh.expected[next], kTol) << sh.name << " at " << t;
        EXPECT_EQ(s.body[1], 0.0);
        EXPECT_EQ(s.valid, 1.0);
        ++next;
      }
    }
    EXPECT_EQ(next, 4) << sh.name;
  }
}

// A muscle step of 0.12 N m on the left stick's y axis at t0 = 0.1 s (a tick
// boundary), no feedback: the coupled finger + stick has J = M_fing + M_adm,
// D = D_fing + D_adm; at every tick the output is the closed form.
TEST(Finger, StepResponseMatchesTheClosedForm) {
  PluginHarness h("finger",
                  "{profile_ly: step, amplitude: [0, 0.12, 0, 0, 0, 0], start: [0, 0.1, 0, 0, 0, 0],"
                  " finger_inertia: [1e-4, 1.5e-4, 1e-4, 1e-4], finger_damping: [0.02, 0.03, 0.02, 0.02],"
                  " stick_inertia: [2e-4, 2.5e-4, 2e-4, 2e-4], stick_damping: [0.01, 0.005, 0.01, 0.01],"
                  " stick_stop: 1.5}");  // 3.43 rad/s for 0.3 s: 1.03 rad, inside the stop
  h.configure();
  h.activate();
  const double J = 1.5e-4 + 2.5e-4, D = 0.03 + 0.005;
  const Sticks& s = h.output<Sticks>("sticks");
  for (int k = 0; k <= 400; ++k) {
    h.step();
    const double t = k * kDt;
    const Closed c = t < 0.1 ? Closed{0, 0} : closed_form(J, D, 0.12, 0, 0, t - 0.1);
    ASSERT_NEAR(s.left[1], c.theta, kTol) << t;
    ASSERT_NEAR(s.rate[1], c.w, kTol) << t;
    EXPECT_EQ(s.left[0], 0.0);
    EXPECT_EQ(s.right[0], 0.0);
    EXPECT_EQ(s.right[1], 0.0);
  }
  // The final rate approaches tau / D = 3.43 rad/s: a free stick (no spring)
  // is a velocity source, which is why the host's recentering spring matters.
  EXPECT_NEAR(s.rate[1], 0.12 / D, 1e-6);
}

// The feedback torque acts on the stick (finger in contact, muscle zero);
// after release_at only the stick's own admittance (eq. 6) remains.
TEST(Finger, FeedbackAndRelease) {
  PluginHarness h("finger", "{release_at: [inf, inf, 0.2, inf]}");
  h.configure();
  h.activate();
  h.input<HapticFeedback>("haptic_feedback").tau[2] = -0.05;  // on rx
  const Sticks& s = h.output<Sticks>("sticks");
  const double J_c = 1e-4 + 2e-4, D_c = 0.02 + 0.01;  // in contact
  const double J_a = 2e-4, D_a = 0.01;                // let go
  Closed at_release{0, 0};
  for (int k = 0; k <= 500; ++k) {
    h.step();
    const double t = k * kDt;
    Closed c;
    if (t <= 0.2 + 1e-12) {
      c = closed_form(J_c, D_c, -0.05, 0, 0, t);
      at_release = c;
    } else {
      c = closed_form(J_a, D_a, -0.05, at_release.theta, at_release.w, t - 0.2);
    }
    if (s.right[0] <= -0.5) break;  // the stop (tested below)
    ASSERT_NEAR(s.right[0], c.theta, 1e-11) << t;
    ASSERT_NEAR(s.rate[2], c.w, 1e-10) << t;
  }
}

TEST(Finger, MechanicalStop) {
  PluginHarness h("finger", "{profile_rx: hold, amplitude: [0, 0, 0.3, 0, 0, 0], stick_stop: 0.4}");
  h.configure();
  h.activate();
  const Sticks& s = h.output<Sticks>("sticks");
  for (int k = 0; k < 1000; ++k) h.step();  // 0.3 N m / 0.03 N m s/rad = 10 rad/s: at the stop
  EXPECT_EQ(s.right[0], 0.4);
  EXPECT_EQ(s.rate[2], 0.0);
}

TEST(Finger, NonFiniteFeedbackPushesNothing) {
  PluginHarness h("finger");
  h.configure();
  h.activate();
  h.input<HapticFeedback>("haptic_feedback").tau[0] = std::nan("");
  for (int k = 0; k < 10; ++k) h.step();
  const Sticks& s = h.output<Sticks>("sticks");
  EXPECT_EQ(s.left[0], 0.0);
  EXPECT_EQ(s.rate[0], 0.0);
  EXPECT_EQ(s.valid, 1.0);
}

}  // namespace
}  // namespace omniexec
