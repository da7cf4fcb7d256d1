// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "momentum" external wrench estimator through the real loader
// (PluginHarness) with the real vehicle file. The inputs are synthetic but
// consistent with the rigid-body dynamics: the test moves a body under a
// known actuator wrench and a known external wrench, in closed form where it
// can (constant force, rotation about a principal axis), and feeds its state
// and rotor speeds / tilt angles to the estimator.
//
//   p = [m v_WB_W ; J w_B],  rhs = [R_WB f_a_B - m g e_z ; tau_a_B - w_B x (J w_B)]
//   w_hat = K_I (p(t) - p(0) - int_0^t (rhs + w_hat) ds),  d/dt w_hat = K_I (w_ext - w_hat)
//
// Discretised with the trapezoid rule, so whenever rhs is constant (or linear
// in time) over each period the estimate follows the Tustin first-order
// step w_hat_n = (1 - a^n) w_ext exactly, a = (1 - K dt / 2) / (1 + K dt / 2).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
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
using Vec6 = Eigen::Matrix<double, 6, 1>;

constexpr double kG = 9.81;   // the plugin's default gravity [m/s^2]
constexpr double kDt = 1e-3;  // the harness's default period [s]

// The body's motion at one instant, written to the estimator's inputs.
// All rotors at the same speed omega with zero tilt: f_a_B = (0, 0, 4 k_f
// omega^2) and tau_a_B = 0 (the moments of the four arms cancel by the X
// symmetry, the drag torques by the alternating spin).
struct Sample {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 v_W = Vec3::Zero();
  Vec3 w_B = Vec3::Zero();
  double omega = 0.0;
};

void write(PluginHarness& h, const Sample& s) {
  State& x = h.input<State>("state");
  x.q_WB[0] = s.q.w();
  x.q_WB[1] = s.q.x();
  x.q_WB[2] = s.q.y();
  x.q_WB[3] = s.q.z();
  for (int i = 0; i < 3; ++i) {
    x.v_WB_W[i] = s.v_W[i];
    x.w_WB_B[i] = s.w_B[i];
  }
  ActuatorState& a = h.input<ActuatorState>("actuator_state");
  a.count = 4;
  for (int i = 0; i < 4; ++i) {
    a.omega[i] = s.omega;
    a.alpha[i] = 0.0;
  }
}

Vec3 force(const PluginHarness& h) {
  const Wrench& w = h.output<Wrench>("wrench_est");
  return Vec3(w.f[0], w.f[1], w.f[2]);
}
Vec3 torque(const PluginHarness& h) {
  const Wrench& w = h.output<Wrench>("wrench_est");
  return Vec3(w.tau[0], w.tau[1], w.tau[2]);
}

// Constant external force f_W (in W) and torque tau about principal body
// axis `axis` (in B), rotors at omega, starting at rest with attitude q0.
// Closed form: w_B(t) = tau / J_aa t e_axis, R(t) = R0 Exp(tau t^2 / (2 J_aa)
// e_axis); with the thrust along z_B and the rotation about z (or the rotors
// off) R f_a_B is constant, so v_W(t) = (R0 f_a_B + f_W - m g e_z) / m t.
Sample closed_form(const Vehicle& veh, const Eigen::Quaterniond& q0, const Vec3& f_W, int axis,
                   double tau, double omega, double t) {
  Sample s;
  const double J = veh.J(axis, axis);
  s.w_B = Vec3::Unit(axis) * (tau / J * t);
  s.q = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(tau * t * t / (2.0 * J), Vec3::Unit(axis)));
  const Vec3 f_a_W = q0 * Vec3(0, 0, 4.0 * veh.k_f * omega * omega);
  s.v_W = (f_a_W + f_W - veh.m * kG * Vec3::UnitZ()) / veh.m * t;
  s.omega = omega;
  return s;
}

std::string config_error(const std::string& params_yaml, double rate_hz = 0.0) {
  return omniquad::test::config_error("momentum", params_yaml, rate_hz);
}

TEST(MomentumEstimator, DescriptorAndPorts) {
  PluginHarness h("momentum", "{}", options());
  EXPECT_STREQ(h.descriptor().name, "momentum");
  EXPECT_STREQ(h.descriptor().category, "estimator");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].name, "state");
  EXPECT_EQ(in[0].type, SignalType::State);
  EXPECT_EQ(in[1].name, "actuator_cmd_prev");
  EXPECT_EQ(in[1].type, SignalType::ActuatorCommand);
  EXPECT_TRUE(in[1].optional);
  EXPECT_EQ(in[2].name, "actuator_state");
  EXPECT_EQ(in[2].type, SignalType::ActuatorState);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "wrench_est");
  EXPECT_EQ(out[0].type, SignalType::Wrench);
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

TEST(MomentumEstimator, RefusesBadParameters) {
  std::string e = config_error("{k_i: [1, 2, 3]}");
  expect_contains(e, "k_i");
  expect_contains(e, "got 3");
  e = config_error("{k_i: [1, 1, 1, -1, 1, 1]}");
  expect_contains(e, "k_i");
  expect_contains(e, "-1");
  // 2000 1/s at 1 kHz: K_I dt = 2
  e = config_error("{k_i: [10, 10, 10, 2000, 10, 10]}");
  expect_contains(e, "k_i[3] = 2000 1/s with the task period 0.001 s gives K_I dt = 2 > 1");
  // 300 1/s is fine at 1 kHz but not at 250 Hz (K_I dt = 1.2)
  EXPECT_EQ(config_error("{k_i: [300, 10, 10, 10, 10, 10]}"), "<no error>");
  e = config_error("{k_i: [300, 10, 10, 10, 10, 10]}", 250.0);
  expect_contains(e, "k_i[0] = 300 1/s with the task period 0.004 s gives K_I dt = 1.2 > 1");
  e = config_error("{gravity: -1}");
  expect_contains(e, "gravity");
  e = config_error("{rotor_k_f: 0}");  // the shared vehicle parameters' own check
  expect_contains(e, "params.rotor_k_f: 0 is outside (0, 1]");
  EXPECT_EQ(config_error("{}"), "<no error>");
}

// A constant external wrench is recovered to 1 % within 5 / K_I s
// (continuous: e^-5 = 0.67 %), and while rhs is constant over each period
// (rotation about z with vertical thrust, or rotors off) every axis follows
// the discrete first-order law (1 - a^n) w_ext exactly; the tolerance
// kTolLaw = 1e-9 (relative) covers rounding of p - p0 - I only. Per-axis
// gains K_I = (5, 10, 20, 8, 16, 32) 1/s.
TEST(MomentumEstimator, ConstantExternalWrenchIsRecovered) {
  constexpr double kTolLaw = 1e-9;
  const Vehicle veh = vehicle();
  const Vec6 K = (Vec6() << 5, 10, 20, 8, 16, 32).finished();
  struct Case {
    const char* name;
    Eigen::Quaterniond q0;
    int axis;
    double tau;
    double omega;
  };
  const Case cases[] = {
      {"yaw torque, hover-level thrust", Eigen::Quaterniond::Identity(), 2, 0.05, 1400.0},
      {"roll torque, rotors off", Eigen::Quaterniond::Identity(), 0, 0.03, 0.0},
      {"pitch torque from a tilted start, rotors off", rpy(0.2, 0.0, 0.4), 1, -0.04, 0.0},
  };
  const Vec3 f_ext_W(1.5, -2.0, 0.8);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    PluginHarness h("momentum", "{k_i: [5, 10, 20, 8, 16, 32]}", options());
    h.configure();
    h.activate();
    Vec6 w_ext;
    w_ext << f_ext_W, Vec3::Unit(c.axis) * c.tau;
    const int n_max = static_cast<int>(std::lround(5.0 / (K.minCoeff() * kDt)));
    for (int n = 0; n <= n_max; ++n) {
      const double t = h.time();
      const Sample s = closed_form(veh, c.q0, f_ext_W, c.axis, c.tau, c.omega, t);
      write(h, s);
      h.step();
      // The estimate, back in W for the force (the test knows R).
      Vec6 est;
      est << s.q * force(h), torque(h);
      for (int i = 0; i < 6; ++i) {
        const double x = K[i] * kDt;
        const double a = (1 - x / 2) / (1 + x / 2);
        const double law = (1 - std::pow(a, n)) * w_ext[i];
        ASSERT_NEAR(est[i], law, kTolLaw * (1 + std::abs(w_ext[i]))) << "axis " << i << ", n " << n;
        // 1 % within 5 / K_I s, on every axis (the zero ones stay at rounding level).
        if (n == std::lround(5.0 / (K[i] * kDt))) {
          EXPECT_LE(std::abs(est[i] - w_ext[i]), 0.01 * std::abs(w_ext[i]) + 1e-12) << "axis " << i;
        }
      }
    }
    EXPECT_EQ(h.output<Wrench>("wrench_est").frame, 1.0);
  }
}

// Time-varying rhs: a roll torque tips the vehicle while its rotors thrust
// T = 4 k_f omega^2 along z_B, so R f_a_B = T (0, -sin psi, cos psi) turns in
// W with psi = tau t^2 / (2 J_xx). v_W(t) = (int_0^t R f_a ds + (f_ext -
// m g e_z) t) / m, the integral by composite Simpson (200 panels a period,
// error ~ 1e-15 N s). The trapezoid rule on rhs is then not exact, but the
// estimate still reaches 1 % within 5 / K_I s (K_I = 10 1/s everywhere).
TEST(MomentumEstimator, RecoveredWhileThrustTurnsInW) {
  const Vehicle veh = vehicle();
  PluginHarness h("momentum", "{}", options());  // K_I = 10 1/s
  h.configure();
  h.activate();
  const double omega = 1400.0, tau = 0.03;
  const double T = 4.0 * veh.k_f * omega * omega;
  const double Jxx = veh.J(0, 0);
  const Vec3 f_ext_W(-1.0, 0.5, 2.0);
  const auto f_a_W = [&](double s) {
    const double psi = tau * s * s / (2.0 * Jxx);
    return Vec3(0.0, -T * std::sin(psi), T * std::cos(psi));
  };
  Vec3 impulse = Vec3::Zero();  // int_0^t R f_a ds
  double t_prev = 0.0;
  for (int n = 0; n <= 500; ++n) {
    const double t = h.time();
    constexpr int kPanels = 200;
    const double hs = (t - t_prev) / kPanels;
    for (int j = 0; j < kPanels; ++j) {
      const double a = t_prev + j * hs;
      impulse += hs / 6.0 * (f_a_W(a) + 4.0 * f_a_W(a + hs / 2) + f_a_W(a + hs));
    }
    t_prev = t;
    Sample s;
    s.q = Eigen::Quaterniond(Eigen::AngleAxisd(tau * t * t / (2.0 * Jxx), Vec3::UnitX()));
    s.w_B = Vec3(tau / Jxx * t, 0.0, 0.0);
    s.v_W = (impulse + (f_ext_W - veh.m * kG * Vec3::UnitZ()) * t) / veh.m;
    s.omega = omega;
    write(h, s);
    h.step();
    if (n == 500) {  // t = 0.5 s = 5 / K_I
      EXPECT_LE((s.q * force(h) - f_ext_W).norm(), 0.01 * f_ext_W.norm());
      EXPECT_LE((torque(h) - Vec3(tau, 0, 0)).norm(), 0.01 * tau);
    }
  }
}

// No external wrench: hovering (rotors at the hover speed omega_h =
// sqrt(m g / (4 k_f)), at rest, yawed) and turning at a constant yaw rate
// the estimate stays at rounding level (kTolZero = 1e-9 N, N m).
TEST(MomentumEstimator, ZeroWhileHoveringAndTurning) {
  constexpr double kTolZero = 1e-9;
  const Vehicle veh = vehicle();
  const double omega_h = std::sqrt(veh.m * kG / (4.0 * veh.k_f));
  for (const double yaw_rate : {0.0, 1.0}) {
    SCOPED_TRACE("yaw rate " + std::to_string(yaw_rate));
    PluginHarness h("momentum", "{}", options());
    h.configure();
    h.activate();
    for (int n = 0; n < 3000; ++n) {
      Sample s;
      s.q = rpy(0, 0, 0.7 + yaw_rate * h.time());
      s.w_B = Vec3(0, 0, yaw_rate);
      s.omega = omega_h;
      write(h, s);
      h.step();
      ASSERT_LT(force(h).norm(), kTolZero) << "n " << n;
      ASSERT_LT(torque(h).norm(), kTolZero) << "n " << n;
    }
  }
}

// No external wrench, torque-free tumbling in free fall (rotors off):
// w_B(0) = (1, 0.5, 2) rad/s is not about a principal axis, so J w_dot =
// -w x J w makes w vary; the test integrates Euler's equations and the
// attitude with RK4 (20 sub-steps a period, error far below 1e-12). The
// estimator's gyroscopic term must cancel the change of J w: the residual is
// the trapezoid rule's error on int w x J w, about dt^2 / 12 |d^2/dt^2 (w x
// J w)| ~ 1e-8 N m: kTolTumble = 1e-6 N m.
TEST(MomentumEstimator, ZeroWhileTumbling) {
  constexpr double kTolTumble = 1e-6;
  const Vehicle veh = vehicle();
  PluginHarness h("momentum", "{}", options());
  h.configure();
  h.activate();
  Eigen::Quaterniond q = rpy(0.1, -0.2, 0.3);
  Vec3 w(1.0, 0.5, 2.0);
  const Mat3 J_inv = veh.J.inverse();
  const auto w_dot = [&](const Vec3& x) { return Vec3(J_inv * (-x.cross(veh.J * x))); };
  double max_tau = 0.0, max_f = 0.0;
  for (int n = 0; n < 2000; ++n) {
    Sample s;
    s.q = q;
    s.w_B = w;
    s.v_W = -kG * h.time() * Vec3::UnitZ();
    write(h, s);
    h.step();
    max_tau = std::max(max_tau, torque(h).norm());
    max_f = std::max(max_f, force(h).norm());
    constexpr int kSub = 20;
    const double hs = kDt / kSub;
    for (int j = 0; j < kSub; ++j) {  // RK4 on (q, w)
      const auto q_dot = [](const Eigen::Quaterniond& qq, const Vec3& ww) {
        const Eigen::Quaterniond d = qq * Eigen::Quaterniond(0, ww.x(), ww.y(), ww.z());
        return Eigen::Vector4d(0.5 * d.w(), 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
      };
      const auto as_q = [](const Eigen::Vector4d& v) { return Eigen::Quaterniond(v[0], v[1], v[2], v[3]); };
      const Eigen::Vector4d q0(q.w(), q.x(), q.y(), q.z());
      const Vec3 k1w = w_dot(w);
      const Eigen::Vector4d k1q = q_dot(q, w);
      const Vec3 k2w = w_dot(w + 0.5 * hs * k1w);
      const Eigen::Vector4d k2q = q_dot(as_q(q0 + 0.5 * hs * k1q), w + 0.5 * hs * k1w);
      const Vec3 k3w = w_dot(w + 0.5 * hs * k2w);
      const Eigen::Vector4d k3q = q_dot(as_q(q0 + 0.5 * hs * k2q), w + 0.5 * hs * k2w);
      const Vec3 k4w = w_dot(w + hs * k3w);
      const Eigen::Vector4d k4q = q_dot(as_q(q0 + hs * k3q), w + hs * k3w);
      w += hs / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
      q = as_q(q0 + hs / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q)).normalized();
    }
  }
  EXPECT_LT(max_tau, kTolTumble);
  EXPECT_LT(max_f, 1e-9);
  EXPECT_GT((w - Vec3(1.0, 0.5, 2.0)).norm(), 0.1) << "the rate really changed";
}

// Frames: the force estimate is reported in B. A body yawed +90 deg,
// hovering, pushed by 2 N along x_W: R^T x_W = -y_B, so after 1.5 s (e^-15
// of the initial error left) the estimate is (0, -2, 0) N in B. A body
// rolled +90 deg in free fall pushed by 3 N along z_W: R^T z_W = y_B, so
// (0, 3, 0) N.
TEST(MomentumEstimator, ForceEstimateIsExpressedInB) {
  constexpr double kTolFrame = 1e-5;
  const Vehicle veh = vehicle();
  const double omega_h = std::sqrt(veh.m * kG / (4.0 * veh.k_f));
  struct Case {
    Eigen::Quaterniond q;
    double omega;
    Vec3 f_ext_W, expected_B;
  };
  for (const Case& c : {Case{rpy(0, 0, std::numbers::pi / 2), omega_h, Vec3(2, 0, 0), Vec3(0, -2, 0)},
                        Case{rpy(std::numbers::pi / 2, 0, 0), 0.0, Vec3(0, 0, 3), Vec3(0, 3, 0)}}) {
    PluginHarness h("momentum", "{}", options());
    h.configure();
    h.activate();
    const Vec3 f_a_W = c.q * Vec3(0, 0, 4.0 * veh.k_f * c.omega * c.omega);
    for (int n = 0; n <= 1500; ++n) {
      Sample s;
      s.q = c.q;
      s.omega = c.omega;
      s.v_W = (f_a_W + c.f_ext_W - veh.m * kG * Vec3::UnitZ()) / veh.m * h.time();
      write(h, s);
      h.step();
    }
    EXPECT_LT((force(h) - c.expected_B).norm(), kTolFrame);
    EXPECT_LT(torque(h).norm(), kTolFrame);
    EXPECT_EQ(h.output<Wrench>("wrench_est").frame, 1.0);
  }
}

// A non-finite input holds the output; the observer carries on as if the
// last good inputs had been held, so a hovering body's estimate stays zero
// after each fault.
TEST(MomentumEstimator, NonFiniteInputHoldsOutput) {
  const Vehicle veh = vehicle();
  const double omega_h = std::sqrt(veh.m * kG / (4.0 * veh.k_f));
  const Vec3 f_ext_W(0.5, 0, 0);
  PluginHarness h("momentum", "{}", options());
  h.configure();
  h.activate();
  const auto sample = [&] {
    Sample s;
    s.omega = omega_h;
    s.v_W = f_ext_W / veh.m * h.time();
    return s;
  };
  for (int n = 0; n < 100; ++n) {
    write(h, sample());
    h.step();
  }
  const Vec3 held = force(h);
  ASSERT_GT(held.x(), 0.1);
  // Each fault in turn: the output does not move.
  const auto faults = {"nan v", "inf w", "zero quaternion", "nan omega", "nan alpha"};
  for (const std::string fault : faults) {
    write(h, sample());
    State& x = h.input<State>("state");
    ActuatorState& a = h.input<ActuatorState>("actuator_state");
    if (fault == "nan v") x.v_WB_W[0] = std::nan("");
    if (fault == "inf w") x.w_WB_B[1] = std::numeric_limits<double>::infinity();
    if (fault == "zero quaternion") x.q_WB[0] = 0.0;  // identity -> all zero
    if (fault == "nan omega") a.omega[2] = std::nan("");
    if (fault == "nan alpha") a.alpha[3] = std::nan("");
    const Wrench before = h.output<Wrench>("wrench_est");
    h.step();
    const Wrench& after = h.output<Wrench>("wrench_est");
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(after.f[i], before.f[i]) << fault;
      EXPECT_EQ(after.tau[i], before.tau[i]) << fault;
    }
  }
  // Afterwards it converges on as before: the five held steps cost nothing
  // but a little lag (the held-input steps integrate the old estimate).
  for (int n = 0; n < 1400; ++n) {
    write(h, sample());
    h.step();
  }
  EXPECT_LT((force(h) - f_ext_W).norm(), 1e-5);
}

// activate() restarts the observer: zero output, p(0) taken again at the
// next step, and from there the Tustin law (1 - a^n) w_ext again although
// the body kept moving.
TEST(MomentumEstimator, ResetAtActivate) {
  constexpr double kTolLaw = 1e-9;
  const Vehicle veh = vehicle();
  PluginHarness h("momentum", "{}", options());
  h.configure();
  h.activate();
  const Vec3 f_ext_W(0.0, -1.5, 1.0);
  const auto sample = [&] {
    Sample s;  // rotors off, free fall plus the push
    s.v_W = (f_ext_W - veh.m * kG * Vec3::UnitZ()) / veh.m * h.time();
    return s;
  };
  for (int n = 0; n < 1000; ++n) {
    write(h, sample());
    h.step();
  }
  ASSERT_LT((force(h) - f_ext_W).norm(), 1e-3);
  h.activate(h.time());
  EXPECT_EQ(force(h).norm(), 0.0);
  const double x = 10.0 * kDt;
  const double a = (1 - x / 2) / (1 + x / 2);
  for (int n = 0; n < 200; ++n) {
    write(h, sample());
    h.step();
    ASSERT_LT((force(h) - (1 - std::pow(a, n)) * f_ext_W).norm(), kTolLaw) << "n " << n;
  }
}

}  // namespace
}  // namespace omniexec
