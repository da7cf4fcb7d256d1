// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "pd_geometric" controller through the real loader
// (PluginHarness) with the real vehicle file: ports, refusals, the hover /
// feed-forward wrench at zero error, the sign and magnitude of each term,
// e_R against the rotation vector, the integrators and their clamps, the
// optional disturbance feed-forward, non-finite inputs, and the cross-check
// against the impedance controller with matched gains.
//
//   f_W   = m (a_ref - K_p e_p - K_d e_v + g e_z) + i_f,   f_B = R^T f_W
//   tau_B = -K_R e_R - K_w e_w + w x J w - J (w x w_d_B) + i_t

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/test_support.hpp"

namespace omniexec {
namespace {

using namespace omniquad::test;  // vehicle(), options(), rpy(), set3(), ...
using Vehicle = omniquad::test::VehicleNumbers;

using omniexec::HarnessOptions;
using omniexec::PluginHarness;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Sums of a few products of numbers of order 1..100: rounding only.
constexpr double kTol = 1e-12;
constexpr double kG = 9.81;  // the plugin's default gravity [m/s^2]

void expect_wrench(const Wrench& w, const Vec3& f, const Vec3& tau, double tol = kTol) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(w.f[i], f[i], tol) << "f[" << i << "]";
    EXPECT_NEAR(w.tau[i], tau[i], tol) << "tau[" << i << "]";
  }
  EXPECT_EQ(w.frame, 1.0);
}

// Only the gains under test: every gain zero unless `params` (a YAML map's
// entries, "kp: [1, 2, 3], ...") gives it (a key is given once: duplicate
// keys are refused).
std::string zero_gains_but(const std::string& params) {
  std::string out = "{" + params;
  for (const char* gain : {"kp", "kd", "ki", "k_R", "k_w", "ki_R"}) {
    if (params.find(std::string(gain) + ":") == std::string::npos) out += std::string(", ") + gain + ": [0, 0, 0]";
  }
  return out + "}";
}

std::string config_error(const std::string& params_yaml) {
  return omniquad::test::config_error("pd_geometric", params_yaml);
}

TEST(PdGeometricController, DescriptorAndPorts) {
  PluginHarness h("pd_geometric", "{}", options());
  EXPECT_STREQ(h.descriptor().name, "pd_geometric");
  EXPECT_STREQ(h.descriptor().category, "controller");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].name, "state");
  EXPECT_EQ(in[1].name, "reference");
  EXPECT_EQ(in[2].name, "wrench_est");
  EXPECT_EQ(in[2].type, SignalType::Wrench);
  EXPECT_TRUE(in[2].optional);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "wrench_cmd");
  EXPECT_EQ(out[0].type, SignalType::Wrench);
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

TEST(PdGeometricController, RefusesBadParameters) {
  std::string e = config_error("{kp: [1, 2]}");
  expect_contains(e, "kp");
  expect_contains(e, "got 2");
  e = config_error("{kd: [1, -0.5, 1]}");
  expect_contains(e, "kd");
  expect_contains(e, "-0.5");
  e = config_error("{k_R: [1, 1, -3]}");
  expect_contains(e, "k_R");
  expect_contains(e, "-3");
  e = config_error("{ki_R: [-1, 0, 0]}");
  expect_contains(e, "ki_R");
  e = config_error("{integral_limit: -1}");
  expect_contains(e, "integral_limit");
  e = config_error("{attitude_integral_limit: -0.5}");
  expect_contains(e, "attitude_integral_limit");
  e = config_error("{gravity: 200}");
  expect_contains(e, "gravity");
  expect_contains(e, "200");
  e = config_error("{arm_group_mass: -0.2}");
  expect_contains(e, "arm_group_mass");
  EXPECT_EQ(config_error("{}"), "<no error>");
}

// At zero error the command is exactly the model terms:
// f_B = m R^T (a_ref + g e_z), tau_B = w x J w (the feed-forward
// -J (w x w_d) vanishes since w_d = w).
TEST(PdGeometricController, HoverAndFeedForwardWrenchAtZeroError) {
  const Vehicle veh = vehicle();
  PluginHarness h("pd_geometric", "{ki: [1, 1, 1], ki_R: [1, 1, 1]}", options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  const Eigen::Quaterniond q = rpy(-0.4, 0.25, 2.0);
  const Vec3 p(1.0, -2.0, 0.5), v(0.2, 0.1, -0.3), w(-0.6, 0.2, 0.9), a(-0.2, 0.4, 1.0);
  set3(x.p_WB, p);
  setq(x.q_WB, q);
  set3(x.v_WB_W, v);
  set3(x.w_WB_B, w);
  set3(r.p_WB, p);
  setq(r.q_WB, q);
  set3(r.v_WB_W, v);
  set3(r.w_WB_B, w);
  set3(r.a_WB_W, a);
  for (int k = 0; k < 3; ++k) {  // the integrators stay at zero
    h.step();
    const Mat3 R = q.toRotationMatrix();
    expect_wrench(h.output<Wrench>("wrench_cmd"),
                  veh.m * R.transpose() * (a + kG * Vec3::UnitZ()), w.cross(veh.J * w));
  }
}

// Position error +0.1 m along x_W with the body yawed +90 deg: the gain is
// per axis of W (kp_x = 1), f_W = -m 1 0.1 x_W + m g z_W, and in B
// R^T x_W = -y_B: f_B = (0, 0.1 m, m g). Velocity error +0.2 m/s along y_W:
// f_W = -m kd_y 0.2 y_W, R^T y_W = x_B: f_B = (-0.2 m kd_y, 0, m g).
TEST(PdGeometricController, TranslationalErrorsWithYawedBody) {
  const Vehicle veh = vehicle();
  PluginHarness h("pd_geometric", zero_gains_but("kp: [1, 2, 3], kd: [4, 5, 6]"), options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  setq(x.q_WB, rpy(0, 0, std::numbers::pi / 2));
  setq(r.q_WB, rpy(0, 0, std::numbers::pi / 2));
  set3(x.p_WB, Vec3(0.1, 0.0, 0.0));
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), Vec3(0.0, 0.1 * veh.m, veh.m * kG), Vec3::Zero());
  set3(x.p_WB, Vec3::Zero());
  set3(x.v_WB_W, Vec3(0.0, 0.2, 0.0));
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), Vec3(-0.2 * veh.m * 5.0, 0.0, veh.m * kG),
                Vec3::Zero());
}

// e_R for R = R_ref Exp(phi) is phi + O(|phi|^3) (|phi|^3 / 6 = 3.3e-9 rad
// here, times K_R <= 3: kTolFirstOrder = 1e-8 N m); tau = -K_R e_R. A finite
// rotation of 0.5 rad about z gives exactly -K_z sin(0.5). A rate error with
// w_ref = (0, 0, 1): tau = -K_w e_w + w x J w - J (w x w_d).
TEST(PdGeometricController, AttitudeAndRateTerms) {
  constexpr double kTolFirstOrder = 1e-8;
  const Vehicle veh = vehicle();
  PluginHarness h("pd_geometric", zero_gains_but("k_R: [1, 2, 3], k_w: [0.5, 0.25, 2]"),
                  options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  const Wrench& cmd = h.output<Wrench>("wrench_cmd");
  const Eigen::Quaterniond q_ref = rpy(0.2, 0.1, -0.4);
  const Vec3 phi(1e-3, -2e-3, 1.5e-3);
  const Eigen::Quaterniond q = q_ref * Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized()));
  setq(r.q_WB, q_ref);
  setq(x.q_WB, q);
  h.step();
  expect_wrench(cmd, veh.m * kG * q.toRotationMatrix().transpose().col(2),
                -Vec3(1, 2, 3).cwiseProduct(phi), kTolFirstOrder);
  setq(r.q_WB, Eigen::Quaterniond::Identity());
  setq(x.q_WB, rpy(0, 0, 0.5));
  h.step();
  EXPECT_NEAR(cmd.tau[2], -3.0 * std::sin(0.5), kTol);
  // Rate error and Lee's feed-forward, R = R_ref.
  setq(r.q_WB, rpy(0, 0, 0.3));
  setq(x.q_WB, rpy(0, 0, 0.3));
  const Vec3 w(0.3, -0.2, 0.5), w_d(0, 0, 1);
  set3(x.w_WB_B, w);
  set3(r.w_WB_B, w_d);
  h.step();
  expect_wrench(cmd, veh.m * kG * Vec3::UnitZ(),
                -Vec3(0.5, 0.25, 2).cwiseProduct(w - w_d) + w.cross(veh.J * w) - veh.J * w.cross(w_d));
}

// Integrators at 100 Hz (dt = 0.01 s), level body: a constant e_p = (0.1, 0,
// 0) m gives i_f,x = -n m ki_x e dt = -n 2.1 2 0.1 0.01 = -0.0042 n N until
// the 0.1 N clamp (after 24 steps: -0.1008 -> -0.1); e_R = (0, 0, sin 0.2)
// gives i_t,z = -n ki_R,z sin(0.2) dt until the 0.01 N m clamp. activate()
// clears them; they unwind as soon as the error changes sign.
TEST(PdGeometricController, IntegratorsAndClamps) {
  const Vehicle veh = vehicle();
  PluginHarness h("pd_geometric",
                  zero_gains_but("ki: [2, 0, 0], ki_R: [0, 0, 0.5], integral_limit: 0.1, "
                                 "attitude_integral_limit: 0.01"),
                  options(100.0));
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  const Wrench& cmd = h.output<Wrench>("wrench_cmd");
  set3(x.p_WB, Vec3(0.1, 0, 0));
  setq(x.q_WB, rpy(0, 0, 0.2));
  const double df = veh.m * 2.0 * 0.1 * 0.01;
  const double dt_z = 0.5 * std::sin(0.2) * 0.01;
  const Mat3 R_BW = rpy(0, 0, 0.2).toRotationMatrix().transpose();
  for (int n = 1; n <= 40; ++n) {
    h.step();
    const Vec3 i_f(std::max(-n * df, -0.1), 0, 0);
    const double i_t = std::max(-n * dt_z, -0.01);
    expect_wrench(cmd, R_BW * (i_f + veh.m * kG * Vec3::UnitZ()), Vec3(0, 0, i_t));
  }
  // Error changes sign: the integral unwinds at once from the clamp.
  set3(x.p_WB, Vec3(-0.1, 0, 0));
  setq(x.q_WB, Eigen::Quaterniond::Identity());
  h.step();
  expect_wrench(cmd, Vec3(-0.1 + df, 0, veh.m * kG), Vec3(0, 0, -0.01));
  h.activate(h.time());
  h.step();
  expect_wrench(cmd, Vec3(df, 0, veh.m * kG), Vec3::Zero());
}

// use_estimate: true subtracts the estimated external wrench (in B, or in W
// rotated into B); false (default) ignores it.
TEST(PdGeometricController, OptionalDisturbanceFeedForward) {
  const Vehicle veh = vehicle();
  PluginHarness on("pd_geometric", "{use_estimate: true}", options());
  PluginHarness off("pd_geometric", "{}", options());
  const Eigen::Quaterniond q = rpy(0.1, 0.2, 0.3);
  const Vec3 f_hat(2.0, -1.0, 0.5), tau_hat(0.1, 0.2, -0.3);
  for (PluginHarness* h : {&on, &off}) {
    h->configure();
    h->activate();
    setq(h->input<State>("state").q_WB, q);
    setq(h->input<Reference>("reference").q_WB, q);
    Wrench& est = h->input<Wrench>("wrench_est");
    set3(est.f, f_hat);
    set3(est.tau, tau_hat);
    est.frame = 1;
    h->step();
  }
  const Vec3 hover = veh.m * kG * q.toRotationMatrix().transpose().col(2);
  expect_wrench(on.output<Wrench>("wrench_cmd"), hover - f_hat, -tau_hat);
  expect_wrench(off.output<Wrench>("wrench_cmd"), hover, Vec3::Zero());
  Wrench& est = on.input<Wrench>("wrench_est");
  set3(est.f, q * f_hat);
  set3(est.tau, q * tau_hat);
  est.frame = 0;  // in W
  on.step();
  expect_wrench(on.output<Wrench>("wrench_cmd"), hover - f_hat, -tau_hat);
}

// A non-finite input holds the last good output and the integrators.
TEST(PdGeometricController, NonFiniteInputHoldsLastGoodOutput) {
  const Vehicle veh = vehicle();
  PluginHarness h("pd_geometric", zero_gains_but("ki: [1, 1, 1]"), options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  set3(x.p_WB, Vec3(-1, 0, 0));
  const Wrench& cmd = h.output<Wrench>("wrench_cmd");
  h.step();  // i_f,x = m 1 1 0.001
  const double df = veh.m * 0.001;
  expect_wrench(cmd, Vec3(df, 0, veh.m * kG), Vec3::Zero());
  x.p_WB[2] = std::nan("");
  h.step();
  expect_wrench(cmd, Vec3(df, 0, veh.m * kG), Vec3::Zero());
  x.p_WB[2] = 0;
  for (double& c : x.q_WB) c = 0;  // not a rotation
  h.step();
  expect_wrench(cmd, Vec3(df, 0, veh.m * kG), Vec3::Zero());
  x.q_WB[0] = 1;
  h.step();  // the integral resumes from df
  expect_wrench(cmd, Vec3(2 * df, 0, veh.m * kG), Vec3::Zero());
}

// With M_v = M, K_v = m [kp; .] and D_v = m [kd; .] on position and the
// same attitude gains, the impedance controller and pd_geometric command the
// same wrench (isotropic position gains make the body-frame and world-frame
// PD identical): 50 seeded pseudo-random states and references. The two
// differ by the association order of the products only.
TEST(PdGeometricController, MatchesImpedanceWithMatchedGains) {
#ifndef OMNIEXEC_HAVE_IMPEDANCE
  GTEST_SKIP() << "the impedance plugin is not part of this build";
#else
  constexpr double kTolCross = 1e-10;
  const Vehicle veh = vehicle();
  PluginHarness pd("pd_geometric", "{kp: [9, 9, 9], kd: [6, 6, 6], k_R: [6, 7, 4], k_w: [1.5, 1.8, 1.4]}",
                   options());
  char imp_params[256];
  std::snprintf(imp_params, sizeof imp_params,
                "{stiffness: [%.17g, %.17g, %.17g, 6, 7, 4], damping: [%.17g, %.17g, %.17g, 1.5, 1.8, 1.4]}",
                9 * veh.m, 9 * veh.m, 9 * veh.m, 6 * veh.m, 6 * veh.m, 6 * veh.m);
  PluginHarness imp("impedance", imp_params, options());
  for (PluginHarness* h : {&pd, &imp}) {
    h->configure();
    h->activate();
  }
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto rv = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  for (int k = 0; k < 50; ++k) {
    const Eigen::Quaterniond q = rpy(0.5 * u(rng), 0.5 * u(rng), 3 * u(rng));
    const Eigen::Quaterniond q_ref = rpy(0.5 * u(rng), 0.5 * u(rng), 3 * u(rng));
    const Vec3 p = rv(), v = rv(), w = rv(), p_ref = rv(), v_ref = rv(), w_ref = rv(), a_ref = rv();
    for (PluginHarness* h : {&pd, &imp}) {
      State& x = h->input<State>("state");
      Reference& r = h->input<Reference>("reference");
      set3(x.p_WB, p);
      setq(x.q_WB, q);
      set3(x.v_WB_W, v);
      set3(x.w_WB_B, w);
      set3(r.p_WB, p_ref);
      setq(r.q_WB, q_ref);
      set3(r.v_WB_W, v_ref);
      set3(r.w_WB_B, w_ref);
      set3(r.a_WB_W, a_ref);
      h->step();
    }
    const Wrench& a = pd.output<Wrench>("wrench_cmd");
    expect_wrench(imp.output<Wrench>("wrench_cmd"), get3(a.f), get3(a.tau), kTolCross);
  }
#endif
}

}  // namespace
}  // namespace omniexec
