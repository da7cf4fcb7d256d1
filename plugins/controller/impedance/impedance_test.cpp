// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "impedance" controller through the real loader
// (PluginHarness) with the real vehicle file: ports, refusals, the hover /
// feed-forward wrench at zero error, the sign and magnitude of every error
// term, e_R against the rotation vector, the estimate term (dropped with
// M_v = M, used as the formula says with M_v != M), non-finite inputs, and
// closed loops with an ideal rigid body showing the target impedance
// M_v a + D_v e_vel + K_v e_pose = tau_ext.
//
//   tau_a = M a_ref + C nu + g - M M_v^-1 (D_v e_vel + K_v e_pose) + (M M_v^-1 - I) tau_ext_hat

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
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

std::string config_error(const std::string& params_yaml) {
  return omniquad::test::config_error("impedance", params_yaml);
}

TEST(ImpedanceController, DescriptorAndPorts) {
  PluginHarness h("impedance", "{}", options());
  EXPECT_STREQ(h.descriptor().name, "impedance");
  EXPECT_STREQ(h.descriptor().category, "controller");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].name, "state");
  EXPECT_EQ(in[0].type, SignalType::State);
  EXPECT_FALSE(in[0].optional);
  EXPECT_EQ(in[1].name, "reference");
  EXPECT_EQ(in[1].type, SignalType::Reference);
  EXPECT_EQ(in[2].name, "wrench_est");
  EXPECT_EQ(in[2].type, SignalType::Wrench);
  EXPECT_TRUE(in[2].optional);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "wrench_cmd");
  EXPECT_EQ(out[0].type, SignalType::Wrench);
  bool has_body_mass = false;
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.name == "body_mass") has_body_mass = p.vehicle_key == "body.mass";
  }
  EXPECT_TRUE(has_body_mass) << "the shared vehicle parameters are declared";
}

TEST(ImpedanceController, RefusesBadParameters) {
  std::string e = config_error("{stiffness: [1, 2, 3]}");
  expect_contains(e, "stiffness");
  expect_contains(e, "got 3");
  e = config_error("{damping: [1, 1, 1, 1, 1, -2]}");
  expect_contains(e, "damping");
  expect_contains(e, "-2");
  e = config_error("{virtual_inertia: [-1, 0, 0, 0, 0, 0]}");
  expect_contains(e, "virtual_inertia");
  expect_contains(e, "-1");
  // 0.001 kg < 2.1 kg / 100
  e = config_error("{virtual_inertia: [0.001, 0, 0, 0, 0, 0]}");
  expect_contains(e, "virtual_inertia[0] (x) = 0.001 is below 1/100 of the vehicle's 2.1");
  e = config_error("{virtual_inertia: [0, 0, 0, 0, 0, 1e-5]}");
  expect_contains(e, "virtual_inertia[5] (yaw) = 1e-05 is below 1/100");
  e = config_error("{gravity: -9.81}");
  expect_contains(e, "gravity");
  expect_contains(e, "-9.81");
  e = config_error("{use_estimate: 3}");
  expect_contains(e, "use_estimate");
  e = config_error("{body_mass: 0}");  // the shared vehicle parameters' declaration
  expect_contains(e, "params.body_mass: 0 is outside (0, 1000]");
  EXPECT_EQ(config_error("{}"), "<no error>");
  EXPECT_EQ(config_error("{virtual_inertia: [1, 2, 3, 0.1, 0.2, 0.3], use_estimate: false}"),
            "<no error>");
}

// At zero error (reference = state, rates included) the command is exactly
// the model terms: f_B = m R^T (a_ref + g e_z), tau_B = w x J w (the
// rotational feed-forward J (-w x w_d) vanishes since w_d = w). This holds
// for any M_v (the feedback term is zero and wrench_est is zero here).
TEST(ImpedanceController, HoverAndFeedForwardWrenchAtZeroError) {
  const Vehicle veh = vehicle();
  for (const char* params : {"{}", "{virtual_inertia: [4.2, 1, 3, 0.05, 0.5, 0.2]}"}) {
    SCOPED_TRACE(params);
    PluginHarness h("impedance", params, options());
    h.configure();
    h.activate();
    State& x = h.input<State>("state");
    Reference& r = h.input<Reference>("reference");
    const Eigen::Quaterniond q = rpy(0.3, -0.2, 1.1);
    const Vec3 p(1.0, 2.0, 3.0), v(0.5, -1.0, 0.2), w(0.4, -0.7, 1.2), a(0.3, -0.1, 0.5);
    set3(x.p_WB, p);
    setq(x.q_WB, q);
    set3(x.v_WB_W, v);
    set3(x.w_WB_B, w);
    set3(r.p_WB, p);
    setq(r.q_WB, q);
    set3(r.v_WB_W, v);
    set3(r.w_WB_B, w);  // reference B = B, so w_ref = w
    set3(r.a_WB_W, a);
    h.step();
    const Mat3 R = q.toRotationMatrix();
    expect_wrench(h.output<Wrench>("wrench_cmd"), veh.m * R.transpose() * (a + kG * Vec3::UnitZ()),
                  w.cross(veh.J * w));
  }
}

// Position error along x_W with the body yawed +90 deg: R^T x_W = -y_B, so
// e_p = (0, -0.1, 0) and the body-y stiffness acts: f_B = -K e_p + m g e_z
// = (0, 20 * 0.1, m g). A z error of +0.2 m gives f_z = m g - 30 * 0.2.
TEST(ImpedanceController, PositionErrorWithYawedBody) {
  const Vehicle veh = vehicle();
  PluginHarness h("impedance", "{stiffness: [10, 20, 30, 1, 2, 3], damping: [0, 0, 0, 0, 0, 0]}",
                  options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  const Eigen::Quaterniond yaw90 = rpy(0, 0, std::numbers::pi / 2);
  setq(x.q_WB, yaw90);
  setq(r.q_WB, yaw90);
  set3(r.p_WB, Vec3(1.0, -1.0, 2.0));
  set3(x.p_WB, Vec3(1.1, -1.0, 2.0));
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), Vec3(0.0, 2.0, veh.m * kG), Vec3::Zero());
  set3(x.p_WB, Vec3(1.0, -1.0, 2.2));
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), Vec3(0.0, 0.0, veh.m * kG - 6.0), Vec3::Zero());
}

// Velocity error +0.2 m/s along y_W with the body yawed +90 deg: R^T y_W = x_B,
// so e_v = (0.2, 0, 0) and f_B = -D e_v + m g e_z = (-4 * 0.2, 0, m g).
TEST(ImpedanceController, VelocityErrorWithYawedBody) {
  const Vehicle veh = vehicle();
  PluginHarness h("impedance", "{stiffness: [0, 0, 0, 0, 0, 0], damping: [4, 5, 6, 0, 0, 0]}",
                  options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  setq(x.q_WB, rpy(0, 0, std::numbers::pi / 2));
  setq(r.q_WB, rpy(0, 0, std::numbers::pi / 2));
  set3(r.v_WB_W, Vec3(0.5, 0.0, 0.0));
  set3(x.v_WB_W, Vec3(0.5, 0.2, 0.0));
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), Vec3(-0.8, 0.0, veh.m * kG), Vec3::Zero());
}

// e_R for R = R_ref Exp(phi) is sin|phi| phi/|phi| = phi + O(|phi|^3): the
// torque is -K_R e_R (J J_v^-1 = I with M_v = M, w = 0). |phi| = 2.7e-3 rad,
// so the third-order remainder is below |phi|^3 / 6 = 3.3e-9 rad, times
// K_R <= 3: kTolFirstOrder = 1e-8 N m. For a finite rotation about one axis
// the sine is exact: 0.5 rad about z gives tau_z = -K_z sin(0.5).
TEST(ImpedanceController, AttitudeErrorIsRotationVector) {
  constexpr double kTolFirstOrder = 1e-8;
  const Vehicle veh = vehicle();
  PluginHarness h("impedance", "{stiffness: [0, 0, 0, 1, 2, 3], damping: [0, 0, 0, 0, 0, 0]}",
                  options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  const Eigen::Quaterniond q_ref = rpy(0.2, 0.1, -0.4);
  const Vec3 phi(1e-3, -2e-3, 1.5e-3);
  setq(r.q_WB, q_ref);
  setq(x.q_WB, q_ref * Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized())));
  h.step();
  const Wrench& w = h.output<Wrench>("wrench_cmd");
  const Vec3 f_hover = veh.m * kG * (q_ref * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                   phi.norm(), phi.normalized())))
                                        .toRotationMatrix()
                                        .transpose()
                                        .col(2);
  expect_wrench(w, f_hover, -Vec3(1, 2, 3).cwiseProduct(phi), kTolFirstOrder);
  EXPECT_LT(w.tau[0], 0.0);  // a positive rotation about x is pushed back
  // Finite rotation about z: exact sine.
  setq(r.q_WB, Eigen::Quaterniond::Identity());
  setq(x.q_WB, rpy(0, 0, 0.5));
  h.step();
  EXPECT_NEAR(w.tau[0], 0.0, kTol);
  EXPECT_NEAR(w.tau[1], 0.0, kTol);
  EXPECT_NEAR(w.tau[2], -3.0 * std::sin(0.5), kTol);
}

// Rate error and the rotational feed-forward: R = R_ref (yaw 0.3), w_ref =
// (0, 0, 1) in ref. B = w_d_B, w = (0.3, -0.2, 0.5): e_w = w - w_d and
// tau = J (-w x w_d) + w x J w - D_rot e_w.
TEST(ImpedanceController, RateErrorAndRotationalFeedForward) {
  const Vehicle veh = vehicle();
  PluginHarness h("impedance", "{stiffness: [0, 0, 0, 0, 0, 0], damping: [0, 0, 0, 1, 2, 3]}",
                  options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  setq(x.q_WB, rpy(0, 0, 0.3));
  setq(r.q_WB, rpy(0, 0, 0.3));
  const Vec3 w(0.3, -0.2, 0.5), w_d(0.0, 0.0, 1.0);
  set3(x.w_WB_B, w);
  set3(r.w_WB_B, w_d);
  h.step();
  const Vec3 tau = veh.J * (-w.cross(w_d)) + w.cross(veh.J * w) - Vec3(1, 2, 3).cwiseProduct(w - w_d);
  expect_wrench(h.output<Wrench>("wrench_cmd"), veh.m * kG * rpy(0, 0, 0.3).toRotationMatrix().transpose().col(2), tau);
}

// Errors on every axis at once, for the estimate tests below.
void set_errors(PluginHarness& h) {
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  setq(x.q_WB, rpy(0.1, -0.05, 0.7));
  setq(r.q_WB, rpy(0.0, 0.0, 0.6));
  set3(x.p_WB, Vec3(0.2, -0.1, 1.3));
  set3(r.p_WB, Vec3(0.0, 0.0, 1.0));
  set3(x.v_WB_W, Vec3(0.1, 0.3, -0.2));
  set3(x.w_WB_B, Vec3(0.2, -0.4, 0.3));
  set3(r.w_WB_B, Vec3(0.0, 0.0, 0.1));
  set3(r.a_WB_W, Vec3(0.5, 0.0, -0.3));
}

// With M_v = M (0 = the vehicle's own, or the same values written out) the
// estimate drops out: a large wrench_est leaves the output bit-identical.
TEST(ImpedanceController, EstimateDropsOutWithMvEqualM) {
  const Vehicle veh = vehicle();
  char explicit_mv[256];
  std::snprintf(explicit_mv, sizeof explicit_mv, "{virtual_inertia: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]}",
                veh.m, veh.m, veh.m, veh.J(0, 0), veh.J(1, 1), veh.J(2, 2));
  for (const char* params : {"{}", static_cast<const char*>(explicit_mv)}) {
    SCOPED_TRACE(params);
    PluginHarness h("impedance", params, options());
    h.configure();
    h.activate();
    set_errors(h);
    h.step();
    const Wrench without = h.output<Wrench>("wrench_cmd");
    Wrench& est = h.input<Wrench>("wrench_est");
    set3(est.f, Vec3(5.0, -3.0, 2.0));
    set3(est.tau, Vec3(0.4, -0.2, 0.1));
    est.frame = 1;
    h.step();
    const Wrench& with = h.output<Wrench>("wrench_cmd");
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(with.f[i], without.f[i]);
      EXPECT_EQ(with.tau[i], without.tau[i]);
    }
  }
}

// With M_v != M the estimate enters as (M M_v^-1 - I) tau_ext_hat and the
// feedback is scaled by M M_v^-1: computed here from the errors (paper eq. 3)
// and the formula, with wrench_est given in B (frame 1) and in W (frame 0).
// use_estimate: false drops it.
TEST(ImpedanceController, EstimateUsedAsTheFormulaSays) {
  const Vehicle veh = vehicle();
  const Eigen::Matrix<double, 6, 1> mv = (Eigen::Matrix<double, 6, 1>() << 4.2, 1.05, 2.1, 0.05, 0.2, 0.5).finished();
  const Eigen::Matrix<double, 6, 1> D = (Eigen::Matrix<double, 6, 1>() << 12, 13, 14, 1.5, 1.6, 1.7).finished();
  const Eigen::Matrix<double, 6, 1> K = (Eigen::Matrix<double, 6, 1>() << 20, 21, 22, 6, 7, 8).finished();
  const std::string gains = "virtual_inertia: [4.2, 1.05, 2.1, 0.05, 0.2, 0.5], damping: [12, 13, 14, 1.5, 1.6, 1.7], stiffness: [20, 21, 22, 6, 7, 8]";
  PluginHarness h("impedance", "{" + gains + "}", options());
  PluginHarness off("impedance", "{" + gains + ", use_estimate: false}", options());
  for (PluginHarness* p : {&h, &off}) {
    p->configure();
    p->activate();
    set_errors(*p);
  }
  // Expected, from the definitions.
  const State& x = h.input<State>("state");
  const Reference& r = h.input<Reference>("reference");
  const Mat3 R = Eigen::Quaterniond(x.q_WB[0], x.q_WB[1], x.q_WB[2], x.q_WB[3]).toRotationMatrix();
  const Mat3 Rr = Eigen::Quaterniond(r.q_WB[0], r.q_WB[1], r.q_WB[2], r.q_WB[3]).toRotationMatrix();
  const Mat3 A = Rr.transpose() * R - R.transpose() * Rr;
  const Vec3 e_p = R.transpose() * (get3(x.p_WB) - get3(r.p_WB));
  const Vec3 e_R = 0.5 * Vec3(A(2, 1), A(0, 2), A(1, 0));
  const Vec3 e_v = R.transpose() * (get3(x.v_WB_W) - get3(r.v_WB_W));
  const Vec3 w = get3(x.w_WB_B);
  const Vec3 w_d = R.transpose() * Rr * get3(r.w_WB_B);
  const Vec3 e_w = w - w_d;
  const Vec3 h_lin = D.head<3>().cwiseProduct(e_v) + K.head<3>().cwiseProduct(e_p);
  const Vec3 h_rot = D.tail<3>().cwiseProduct(e_w) + K.tail<3>().cwiseProduct(e_R);
  const Vec3 g_lin = Vec3::Constant(veh.m).cwiseQuotient(mv.head<3>());  // m / m_v
  const Mat3 G_rot = veh.J * mv.tail<3>().cwiseInverse().asDiagonal();   // J J_v^-1
  const Vec3 f_hat_B(5.0, -3.0, 2.0), tau_hat_B(0.4, -0.2, 0.1);
  const Vec3 f0 = veh.m * R.transpose() * (get3(r.a_WB_W) + kG * Vec3::UnitZ()) - g_lin.cwiseProduct(h_lin);
  const Vec3 t0 = veh.J * (-w.cross(w_d)) + w.cross(veh.J * w) - G_rot * h_rot;
  const Vec3 f1 = f0 + (g_lin - Vec3::Ones()).cwiseProduct(f_hat_B);
  const Vec3 t1 = t0 + (G_rot - Mat3::Identity()) * tau_hat_B;
  // The estimate term is not negligible here.
  ASSERT_GT((f1 - f0).norm(), 1.0);
  ASSERT_GT((t1 - t0).norm(), 0.1);

  for (PluginHarness* p : {&h, &off}) {
    Wrench& est = p->input<Wrench>("wrench_est");
    set3(est.f, f_hat_B);
    set3(est.tau, tau_hat_B);
    est.frame = 1;
    p->step();
  }
  expect_wrench(h.output<Wrench>("wrench_cmd"), f1, t1);
  expect_wrench(off.output<Wrench>("wrench_cmd"), f0, t0);
  // The same estimate expressed in W (frame 0) gives the same command.
  Wrench& est = h.input<Wrench>("wrench_est");
  set3(est.f, R * f_hat_B);
  set3(est.tau, R * tau_hat_B);
  est.frame = 0;
  h.step();
  expect_wrench(h.output<Wrench>("wrench_cmd"), f1, t1);
}

// A non-finite (or unusable) input holds the last good output; a good
// input afterwards gives the fresh command again.
TEST(ImpedanceController, NonFiniteInputHoldsLastGoodOutput) {
  PluginHarness h("impedance", "{virtual_inertia: [4.2, 4.2, 4.2, 0, 0, 0]}", options());
  h.configure();
  h.activate();
  set_errors(h);
  h.step();
  const Wrench good = h.output<Wrench>("wrench_cmd");
  ASSERT_GT(std::abs(good.f[0]), 0.1);
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  Wrench& est = h.input<Wrench>("wrench_est");
  const auto expect_held = [&](const char* what) {
    h.step();
    const Wrench& w = h.output<Wrench>("wrench_cmd");
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(w.f[i], good.f[i]) << what;
      EXPECT_EQ(w.tau[i], good.tau[i]) << what;
    }
  };
  // Each fault alone, then the state is moved so a fresh command would differ.
  x.v_WB_W[1] = std::nan("");
  x.p_WB[0] += 1.0;
  expect_held("NaN velocity");
  x.v_WB_W[1] = 0.3;
  x.w_WB_B[2] = std::numeric_limits<double>::infinity();
  expect_held("inf rate");
  x.w_WB_B[2] = 0.3;
  const double qw = r.q_WB[0];
  for (double& c : r.q_WB) c *= 0.0;
  expect_held("zero reference quaternion");
  r.q_WB[0] = qw;
  set_errors(h);
  x.p_WB[0] += 1.0;
  est.f[2] = std::nan("");
  expect_held("NaN estimate (used: M_v != M)");
  est.f[2] = 0.0;
  est.frame = 7;
  expect_held("estimate in an unknown frame");
  est.frame = 1;
  h.step();
  EXPECT_NE(h.output<Wrench>("wrench_cmd").f[0], good.f[0]) << "recovers with good inputs";
}

// --------------------------------------------------------------- closed loops
// An ideal rigid body (the model the controller assumes: actuator wrench
// applied exactly, no lag), integrated with RK4 in 4 sub-steps per 1 ms
// controller period, the command held over the period.
struct Body {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 w = Vec3::Zero();
};

void integrate(Body& b, const Vehicle& veh, const Vec3& f_B, const Vec3& tau_B,
               const Vec3& f_ext_W, double dt) {
  struct D {
    Vec3 p, v;
    Eigen::Vector4d q;
    Vec3 w;
  };
  const auto deriv = [&](const Vec3& v, const Eigen::Vector4d& qv, const Vec3& w) {
    const Eigen::Quaterniond q(qv[0], qv[1], qv[2], qv[3]);
    const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
    D d;
    d.p = v;
    d.v = (q.normalized() * f_B + f_ext_W) / veh.m - kG * Vec3::UnitZ();
    d.q = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
    d.w = veh.J.inverse() * (tau_B - w.cross(veh.J * w));
    return d;
  };
  constexpr int kSub = 4;
  const double h = dt / kSub;
  for (int s = 0; s < kSub; ++s) {
    const Eigen::Vector4d q0(b.q.w(), b.q.x(), b.q.y(), b.q.z());
    const D k1 = deriv(b.v, q0, b.w);
    const D k2 = deriv(b.v + 0.5 * h * k1.v, q0 + 0.5 * h * k1.q, b.w + 0.5 * h * k1.w);
    const D k3 = deriv(b.v + 0.5 * h * k2.v, q0 + 0.5 * h * k2.q, b.w + 0.5 * h * k2.w);
    const D k4 = deriv(b.v + h * k3.v, q0 + h * k3.q, b.w + h * k3.w);
    b.p += h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    b.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    const Eigen::Vector4d q1 = q0 + h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    b.q = Eigen::Quaterniond(q1[0], q1[1], q1[2], q1[3]).normalized();
    b.w += h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
  }
}

void write_state(State& x, const Body& b) {
  set3(x.p_WB, b.p);
  setq(x.q_WB, b.q);
  set3(x.v_WB_W, b.v);
  set3(x.w_WB_B, b.w);
}

// Step response x(t) of m_v x'' + d x' + k x = F from rest: the target
// impedance along one axis (complex roots cover every damping ratio).
double step_response(double m_v, double d, double k, double F, double t) {
  using C = std::complex<double>;
  const C disc = std::sqrt(C(d * d - 4.0 * m_v * k, 0.0));
  const C r1 = (-d + disc) / (2.0 * m_v);
  const C r2 = (-d - disc) / (2.0 * m_v);
  if (std::abs(r1 - r2) < 1e-9) {  // critically damped
    const double r = r1.real();
    return F / k * (1.0 - (1.0 - r * t) * std::exp(r * t));
  }
  return F / k * (1.0 - ((r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1)).real());
}

// A 5 N push along x_W on a level body holding the origin: the displacement
// follows the target impedance m_v x'' + D x' + K x = F, with D = 12.6 N s/m
// and K = 18.9 N/m (defaults) and three virtual masses: m_v = m (critically
// damped, no estimate needed), m_v = m / 2 (overdamped, zeta 1.41) and
// m_v = 4 m (underdamped, zeta 0.5), the last two with an ideal estimate
// wrench_est = the true push in B. The command is held over each 1 ms period,
// a delay of about half a period: kTolLoop = 1 mm on a 0.26 m response.
// Without the estimate (use_estimate: false) the loop is m x'' + (m/m_v)(D x'
// + K x) = F instead: static deflection F m_v / (m K).
TEST(ImpedanceController, ClosedLoopPushFollowsTargetImpedance) {
  constexpr double kTolLoop = 1e-3;
  constexpr double kPush = 5.0;
  constexpr double kD = 12.6, kK = 18.9;
  const Vehicle veh = vehicle();
  struct Case {
    double m_v;
    bool estimate;
  };
  for (const Case c : {Case{veh.m, true}, Case{veh.m / 2, true}, Case{4 * veh.m, true},
                       Case{4 * veh.m, false}}) {
    SCOPED_TRACE("m_v = " + std::to_string(c.m_v) + (c.estimate ? " with" : " without") +
                 " estimate");
    char params[200];
    std::snprintf(params, sizeof params, "{virtual_inertia: [%.17g, %.17g, %.17g, 0, 0, 0], use_estimate: %s}",
                  c.m_v, c.m_v, c.m_v, c.estimate ? "true" : "false");
    PluginHarness h("impedance", params, options());
    h.configure();
    h.activate();
    State& x = h.input<State>("state");
    Wrench& est = h.input<Wrench>("wrench_est");
    est.frame = 1;
    const Wrench& cmd = h.output<Wrench>("wrench_cmd");
    Body b;
    double max_err = 0.0;
    constexpr double kDt = 1e-3;
    constexpr int kSteps = 12000;
    for (int k = 0; k < kSteps; ++k) {
      write_state(x, b);
      set3(est.f, b.q.conjugate() * Vec3(kPush, 0, 0));  // ideal estimate, in B
      h.step();
      integrate(b, veh, get3(cmd.f), get3(cmd.tau), Vec3(kPush, 0, 0), kDt);
      const double t = (k + 1) * kDt;
      if (c.estimate) {
        max_err = std::max(max_err, std::abs(b.p.x() - step_response(c.m_v, kD, kK, kPush, t)));
      }
    }
    EXPECT_LT(max_err, kTolLoop);
    EXPECT_NEAR(b.p.y(), 0.0, 1e-9);
    EXPECT_NEAR(b.p.z(), 0.0, 1e-9);
    EXPECT_NEAR(b.q.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-9);
    // After 12 s every case has settled (slowest pole: 1/s or faster).
    const double expected_static = c.estimate ? kPush / kK : kPush * c.m_v / (veh.m * kK);
    EXPECT_NEAR(b.p.x(), expected_static, kTolLoop);
  }
}

// The hover_step manoeuvre on the ideal body with the default gains: from
// (0, 0, 1) m, yaw 0, step to (1.0, 0.5, 1.5) m and yaw +0.5 rad, then a
// 5 N push along y_W for 2 s. With M_v = M the closed loop per axis is
// m e'' + D e' + K e = f_ext: omega_n = sqrt(18.9 / 2.1) = 3 rad/s, zeta = 1
// on position; on attitude omega_n = sqrt(K / J) = 7.8 (roll), 7.9 (pitch),
// 5.7 (yaw) rad/s, zeta 0.98 to 1.02. So: no overshoot beyond the nonlinear
// attitude coupling (kOvershoot 1 %), a push deflection of 5 / 18.9 = 0.265 m
// times (1 - 7 e^-6) = 0.983 after 2 s, and errors below 1 mm / 1 mrad at the
// end. (The same manoeuvre with the real plant, allocator and estimator is
// reported in README.md.)
TEST(ImpedanceController, HoverStepWithDefaultGainsIsWellDamped) {
  constexpr double kOvershoot = 0.01;
  constexpr double kDt = 1e-3;
  const Vehicle veh = vehicle();
  PluginHarness h("impedance", "{}", options());
  h.configure();
  h.activate();
  State& x = h.input<State>("state");
  Reference& r = h.input<Reference>("reference");
  const Wrench& cmd = h.output<Wrench>("wrench_cmd");
  Body b;
  b.p = Vec3(0, 0, 1);
  set3(r.p_WB, b.p);
  const Vec3 target(1.0, 0.5, 1.5);
  const Vec3 dir = (target - b.p).normalized();
  double max_along = 0.0, max_yaw = 0.0, max_push = 0.0;
  for (int k = 0; k < 12000; ++k) {
    const double t = k * kDt;
    if (k == 1000) {
      set3(r.p_WB, target);
      setq(r.q_WB, rpy(0, 0, 0.5));
    }
    const bool push = t >= 6.0 && t < 8.0;
    write_state(x, b);
    h.step();
    integrate(b, veh, get3(cmd.f), get3(cmd.tau), push ? Vec3(0, 5, 0) : Vec3::Zero(), kDt);
    if (k >= 1000 && t < 6.0) {
      max_along = std::max(max_along, (b.p - Vec3(0, 0, 1)).dot(dir));
      const Eigen::AngleAxisd aa(b.q);
      max_yaw = std::max(max_yaw, aa.angle() * aa.axis().z());
    }
    if (push) max_push = std::max(max_push, b.p.y() - target.y());
  }
  const double step = (target - Vec3(0, 0, 1)).norm();
  EXPECT_LT(max_along, step * (1 + kOvershoot));
  EXPECT_LT(max_yaw, 0.5 * (1 + kOvershoot));
  EXPECT_NEAR(max_push, 5.0 / 18.9 * (1 - 7 * std::exp(-6.0)), 2e-3);
  EXPECT_LT((b.p - target).norm(), 1e-3);
  EXPECT_LT(b.q.angularDistance(rpy(0, 0, 0.5)), 1e-3);
}

}  // namespace
}  // namespace omniexec
