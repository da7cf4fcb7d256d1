// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "cvode" plant through the real loader (PluginHarness) with the
// real vehicle file: free fall, torque-free rotation, hover, actuator lag
// through the plant's outputs, external wrench, noise, refusals, failures.
// Expected values are derived here from the equations (README.md):
//   m v' = R_WB f_a_B + f_ext_W - m g e_z,  J w' = tau_a_B + tau_ext_B - w x J w.
// Vehicle file numbers used below (scenarios/vehicles/omniquad.yaml):
//   m = 1.3 + 4 * 0.2 = 2.1 kg, k_f = 2.585e-6 N s^2/rad^2,
//   J_zz = 0.104 + 4 (1.6e-3 + 0.2 * 0.12^2) = 0.12192 kg m^2 (base + arm
//   groups about their own up axis + parallel axis; the X layout's
//   off-diagonal terms cancel), tau_up 0.0125 s, tau_down 0.025 s,
//   servo dead time 5 ms, rate limit 6.5 rad/s, time constant 30 ms.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

using omniexec::HarnessOptions;
using omniexec::PluginHarness;

constexpr double kMass = 2.1;     // kg
constexpr double kKf = 2.585e-6;  // N s^2/rad^2
constexpr double kJzz = 0.104 + 4.0 * (1.6e-3 + 0.2 * 0.12 * 0.12);  // kg m^2
constexpr double kG = 9.81;       // m/s^2
constexpr double kDt = 1e-3;      // s, base period

HarnessOptions vehicle_options() {
  HarnessOptions o;
  o.vehicle_file = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
  return o;
}

HarnessOptions with_state(const State& s) {
  HarnessOptions o = vehicle_options();
  o.initial_state = s;
  o.has_initial_state = true;
  return o;
}

State level_at(double x, double y, double z) {
  State s;
  s.p_WB[0] = x;
  s.p_WB[1] = y;
  s.p_WB[2] = z;
  s.q_WB[0] = 1.0;
  return s;
}

std::string config_error(const std::string& params_yaml, HarnessOptions o = vehicle_options()) {
  try {
    PluginHarness h("cvode", params_yaml, o);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

void set_command(PluginHarness& h, double omega, double alpha) {
  ActuatorCommand& c = h.input<ActuatorCommand>("actuator_cmd");
  for (int i = 0; i < 4; ++i) {
    c.omega[i] = omega;
    c.alpha[i] = alpha;
  }
  c.count = 4;
}

TEST(CvodePlant, DescriptorAndPorts) {
  PluginHarness h("cvode", "{}", vehicle_options());
  EXPECT_STREQ(h.descriptor().name, "cvode");
  EXPECT_STREQ(h.descriptor().category, "plant");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Plant);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "actuator_cmd");
  EXPECT_EQ(in[0].type, SignalType::ActuatorCommand);
  EXPECT_FALSE(in[0].optional);
  EXPECT_EQ(in[1].name, "external_wrench");
  EXPECT_EQ(in[1].type, SignalType::Wrench);
  EXPECT_TRUE(in[1].optional);
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out[0].name, "state");
  EXPECT_EQ(out[0].type, SignalType::State);
  EXPECT_EQ(out[1].name, "state_true");
  EXPECT_EQ(out[1].type, SignalType::State);
  EXPECT_EQ(out[2].name, "actuator_state");
  EXPECT_EQ(out[2].type, SignalType::ActuatorState);
  EXPECT_EQ(out[3].name, "truth_wrench");
  EXPECT_EQ(out[3].type, SignalType::Wrench);
  EXPECT_EQ(out[4].name, "contact");
  EXPECT_EQ(out[4].type, SignalType::Wrench);
  EXPECT_EQ(out[5].name, "contact_normal_force");
  EXPECT_EQ(out[5].type, SignalType::Scalar);
  EXPECT_EQ(out[6].name, "contact_penetration");
  EXPECT_EQ(out[6].type, SignalType::Scalar);
  EXPECT_EQ(out[7].name, "ground_normal_force");
  EXPECT_EQ(out[7].type, SignalType::Scalar);
  EXPECT_EQ(out[8].name, "ground_clearance");
  EXPECT_EQ(out[8].type, SignalType::Scalar);
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

// Free fall with the rotors at zero: p = p0 + v0 t - g t^2 / 2 e_z,
// v = v0 - g t e_z, attitude unchanged. The error is CVODE's, at the level
// of rtol |p| (rtol 1e-10, |p| up to 30 m): measured 5.4e-9 over 2 s;
// kTol = 2e-8 m, m/s.
TEST(CvodePlant, FreeFall) {
  constexpr double kTol = 2e-8;
  State s0 = level_at(1.0, -2.0, 30.0);
  s0.v_WB_W[0] = 0.5;
  s0.v_WB_W[2] = 1.0;
  PluginHarness h("cvode", "{start_at_hover: false, rtol: 1e-10, atol: 1e-12}", with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const State& s = h.output<State>("state");
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  double max_err = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
    const double t = k * kDt;
    max_err = std::max({max_err, std::abs(s.p_WB[0] - (1.0 + 0.5 * t)),
                        std::abs(s.p_WB[1] - (-2.0)),
                        std::abs(s.p_WB[2] - (30.0 + t - 0.5 * kG * t * t)),
                        std::abs(s.v_WB_W[2] - (1.0 - kG * t)), std::abs(s.v_WB_W[0] - 0.5)});
  }
  EXPECT_LT(max_err, kTol);
  EXPECT_EQ(s.q_WB[0], 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.w_WB_B[i], 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.omega[i], 0.0);
  EXPECT_EQ(a.count, 4.0);
}

// A torque-free body (no gravity, rotors off) spinning about an axis near,
// but not on, its intermediate principal axis (y) keeps its angular momentum
// in W, L_W = R_WB J w_B, and its kinetic energy E = w^T J w / 2 exactly,
// while w_WB_B itself wanders. The integration error bounds the drift over
// 5 s, relative: measured L 1.9e-13, E 5e-15 at rtol 1e-10 / atol 1e-12
// (kTol = 1e-11) and L 2.4e-11, E 1.1e-13 at the defaults 1e-6 / 1e-8
// (kTolDefault = 1e-9). J is derived here from the vehicle file (diagonal,
// see spin()).
struct SpinDrift {
  double momentum = 0.0;
  double energy = 0.0;
  double max_qnorm_err = 0.0;
  double max_dw = 0.0;  // largest change of w_WB_B [rad/s]
};

SpinDrift spin(const std::string& tolerances) {
  // J = diag(Jxx, Jyy, Jzz): base + 4 arm groups. Arm i at theta_i (45 deg
  // steps), arm inertia (a, c, u) = (1.8e-4, 1.7e-3, 1.6e-3) in arm axes:
  // Jxx = 0.088 + sum (a cos^2 + c sin^2) + m d^2 sin^2 = 0.088 + 2 (a + c) + 2 m d^2
  const double a = 1.8e-4, c = 1.7e-3, u = 1.6e-3, m = 0.2, d = 0.12;
  const std::array<double, 3> j{0.088 + 2.0 * (a + c) + 2.0 * m * d * d,
                                0.102 + 2.0 * (a + c) + 2.0 * m * d * d,
                                0.104 + 4.0 * (u + m * d * d)};
  State s0 = level_at(0.0, 0.0, 0.0);
  s0.w_WB_B[0] = 1.0;
  s0.w_WB_B[1] = 10.0;
  s0.w_WB_B[2] = 1.0;
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false, " + tolerances + "}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const State& s = h.output<State>("state");
  auto momentum_W = [&](std::array<double, 3>& out) {
    const double w = s.q_WB[0], x = s.q_WB[1], y = s.q_WB[2], z = s.q_WB[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; ++i) {
      out[i] = 0.0;
      for (int k = 0; k < 3; ++k) out[i] += r[i][k] * j[k] * s.w_WB_B[k];
    }
  };
  auto energy = [&]() {
    double e = 0.0;
    for (int k = 0; k < 3; ++k) e += 0.5 * j[k] * s.w_WB_B[k] * s.w_WB_B[k];
    return e;
  };
  std::array<double, 3> l0;
  momentum_W(l0);
  const double l0n = std::sqrt(l0[0] * l0[0] + l0[1] * l0[1] + l0[2] * l0[2]);
  const double e0 = energy();
  SpinDrift d_out;
  for (int k = 1; k <= 5000; ++k) {
    EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
    std::array<double, 3> l;
    momentum_W(l);
    const double dl = std::sqrt((l[0] - l0[0]) * (l[0] - l0[0]) + (l[1] - l0[1]) * (l[1] - l0[1]) +
                                (l[2] - l0[2]) * (l[2] - l0[2]));
    d_out.momentum = std::max(d_out.momentum, dl / l0n);
    d_out.energy = std::max(d_out.energy, std::abs(energy() - e0) / e0);
    const double qn = std::sqrt(s.q_WB[0] * s.q_WB[0] + s.q_WB[1] * s.q_WB[1] +
                                s.q_WB[2] * s.q_WB[2] + s.q_WB[3] * s.q_WB[3]);
    d_out.max_qnorm_err = std::max(d_out.max_qnorm_err, std::abs(qn - 1.0));
    d_out.max_dw = std::max(d_out.max_dw, std::hypot(s.w_WB_B[0] - s0.w_WB_B[0],
                                                     s.w_WB_B[1] - s0.w_WB_B[1],
                                                     s.w_WB_B[2] - s0.w_WB_B[2]));
  }
  return d_out;
}

TEST(CvodePlant, TorqueFreeSpinConservesMomentumAndEnergy) {
  constexpr double kTol = 1e-11;
  constexpr double kTolQuat = 1e-15;  // the output quaternion is normalised at every tick
  const SpinDrift d = spin("rtol: 1e-10, atol: 1e-12");
  EXPECT_LT(d.momentum, kTol);
  EXPECT_LT(d.energy, kTol);
  EXPECT_LT(d.max_qnorm_err, 4 * kTolQuat);
  // The body does not just spin: w_WB_B wanders by more than 1 rad/s (the
  // w x J w term is at work), while L_W and E stay.
  EXPECT_GT(d.max_dw, 1.0);
}

TEST(CvodePlant, TorqueFreeSpinAtDefaultTolerances) {
  constexpr double kTolDefault = 1e-9;
  const SpinDrift d = spin("method: adams");
  EXPECT_LT(d.momentum, kTolDefault);
  EXPECT_LT(d.energy, kTolDefault);
}

// Hover: four equal speeds omega_h = sqrt(m g / (4 k_f)) with zero tilt give
// 4 k_f omega_h^2 = m g along z; the alternating spins cancel the drag
// torques and the X layout the moments. Starting at hover (start_at_hover
// default), the body stays put: rounding only, kTol = 1e-9 (m, m/s, rad,
// rad/s) over 5 s. Also with BDF.
void hover(const std::string& params) {
  constexpr double kTol = 1e-9;
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  PluginHarness h("cvode", params, with_state(level_at(0.0, 0.0, 1.0)));
  h.configure();
  set_command(h, omega_h, 0.0);
  h.activate(0.0);
  const State& s = h.output<State>("state");
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.omega[i], omega_h, 1e-9);
  double max_dev = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
    for (int i = 0; i < 3; ++i) {
      max_dev = std::max({max_dev, std::abs(s.p_WB[i] - (i == 2 ? 1.0 : 0.0)),
                          std::abs(s.v_WB_W[i]), std::abs(s.w_WB_B[i]),
                          std::abs(s.q_WB[1 + i])});
    }
  }
  EXPECT_LT(max_dev, kTol);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.omega[i], omega_h, 1e-9);
  // The hover fraction the vehicle file gives: 64 % of omega_max (DESIGN).
  EXPECT_NEAR(omega_h / 2199.17, 0.642, 1e-3);
}

TEST(CvodePlant, HoverStaysPut) { hover("{}"); }
TEST(CvodePlant, HoverStaysPutBdf) { hover("{method: bdf}"); }

// Rotor lag through the plant: no gravity, from rest, all rotors commanded
// to W = 1000 rad/s at zero tilt. actuator_state.omega = W (1 - e^(-t/tau_up))
// (rounding only: 1e-9 rad/s), and the climb is the integral of the thrust,
//   v_z = (4 k_f W^2 / m) (t - 2 tau (1 - e^(-t/tau)) + tau/2 (1 - e^(-2t/tau))),
// which checks that the plant evaluates the actuators inside the tick (using
// end-of-tick speeds would be off by about a' T / 2 = 3e-3 m/s early on):
// kTolV = 1e-9 m/s at rtol 1e-10.
TEST(CvodePlant, RotorLagThroughOutputs) {
  constexpr double kTolW = 1e-9;
  constexpr double kTolV = 1e-9;
  constexpr double kW = 1000.0;
  constexpr double kTau = 0.0125;
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false, rtol: 1e-10, atol: 1e-12}",
                  with_state(level_at(0, 0, 0)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  set_command(h, kW, 0.0);
  const State& s = h.output<State>("state");
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  double err_w = 0.0, err_v = 0.0;
  for (int k = 1; k <= 200; ++k) {
    ASSERT_TRUE(h.step());
    const double t = k * kDt;
    const double e = std::exp(-t / kTau);
    for (int i = 0; i < 4; ++i) err_w = std::max(err_w, std::abs(a.omega[i] - kW * (1.0 - e)));
    const double vz = 4.0 * kKf * kW * kW / kMass *
                      (t - 2.0 * kTau * (1.0 - e) + 0.5 * kTau * (1.0 - e * e));
    err_v = std::max(err_v, std::abs(s.v_WB_W[2] - vz));
  }
  EXPECT_LT(err_w, kTolW);
  EXPECT_LT(err_v, kTolV);
  // And down, from hover to zero: omega = omega_h e^(-t / tau_down).
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  PluginHarness down("cvode", "{}", with_state(level_at(0, 0, 10)));
  down.configure();
  set_command(down, 0.0, 0.0);
  down.activate(0.0);
  const ActuatorState& ad = down.output<ActuatorState>("actuator_state");
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(down.step());
    EXPECT_NEAR(ad.omega[2], omega_h * std::exp(-k * kDt / 0.025), kTolW);
  }
}

// Servo lag through the plant: rotors off (no thrust, the body stays at
// rest), a 0.5 rad tilt step: nothing for the dead time d = 5 ms, then the
// ramp at R = 6.5 rad/s through the 30 ms lag (closed form as in
// actuators_test), then 0.5 rad. kTol = 1e-12 rad.
TEST(CvodePlant, ServoLagThroughOutputs) {
  constexpr double kTol = 1e-12;
  constexpr double kH = 0.5, kD = 0.005, kR = 6.5, kTau = 0.03;
  auto expected = [&](double t) {
    if (t <= kD) return 0.0;
    const double t_r = kH / kR, s = t - kD;
    auto ramp = [&](double x) { return kR * (x - kTau * (1.0 - std::exp(-x / kTau))); };
    return s < t_r ? ramp(s) : kH + (ramp(t_r) - kH) * std::exp(-(s - t_r) / kTau);
  };
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false}", with_state(level_at(0, 0, 0)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  set_command(h, 0.0, kH);
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  const State& s = h.output<State>("state");
  for (int k = 1; k <= 600; ++k) {
    ASSERT_TRUE(h.step());
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(a.alpha[i], expected(k * kDt), kTol) << k;
  }
  EXPECT_NEAR(a.alpha[0], kH, 1e-6);
  EXPECT_EQ(s.p_WB[0], 0.0);
}

// External wrench pulses on a body at rest without gravity or thrust, yawed
// by 90 deg (R_WB = Rz(pi/2): x_B = y_W, y_B = -x_W):
//  1. force (3, 0, -1.5) N in W for 100 ms: a = f / m; after the pulse
//     v = f 0.1 / m; truth_wrench in B = R^T f = (0, -3, -1.5) during it.
//  2. force (2, 0, 0) N in B for 100 ms: a = R f_B / m = (0, 2, 0) / m.
//  3. torque 0.05 N m about z (W or B: z_B = z_W) for 100 ms:
//     w_z = 0.05 * 0.1 / J_zz (a principal axis: w x J w = 0).
// kTol = 1e-9 (m/s, rad/s) at rtol 1e-10.
TEST(CvodePlant, ExternalWrenchPulse) {
  constexpr double kTol = 1e-9;
  State s0 = level_at(0, 0, 0);
  s0.q_WB[0] = std::cos(std::numbers::pi / 4);
  s0.q_WB[3] = std::sin(std::numbers::pi / 4);
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false, rtol: 1e-10, atol: 1e-12}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  Wrench& ext = h.input<Wrench>("external_wrench");
  const Wrench& truth = h.output<Wrench>("truth_wrench");
  const State& s = h.output<State>("state");
  EXPECT_EQ(truth.frame, 1.0);

  ext.frame = 0;
  ext.f[0] = 3.0;
  ext.f[2] = -1.5;
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(h.step());
    const double t = k * kDt;
    EXPECT_NEAR(s.v_WB_W[0], 3.0 / kMass * t, kTol);
    EXPECT_NEAR(s.v_WB_W[2], -1.5 / kMass * t, kTol);
    EXPECT_NEAR(s.p_WB[0], 0.5 * 3.0 / kMass * t * t, kTol);
  }
  EXPECT_NEAR(truth.f[0], 0.0, 1e-12);
  EXPECT_NEAR(truth.f[1], -3.0, 1e-12);
  EXPECT_NEAR(truth.f[2], -1.5, 1e-12);
  ext.f[0] = ext.f[2] = 0.0;
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(h.step());
  EXPECT_NEAR(s.v_WB_W[0], 3.0 * 0.1 / kMass, kTol);
  EXPECT_NEAR(s.p_WB[0], 3.0 / kMass * (0.5 * 0.01 + 0.1 * 0.05), kTol);
  EXPECT_NEAR(truth.f[1], 0.0, 1e-12);

  ext.frame = 1;
  ext.f[0] = 2.0;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(h.step());
  EXPECT_NEAR(s.v_WB_W[1], 2.0 * 0.1 / kMass, kTol);
  EXPECT_NEAR(s.v_WB_W[0], 3.0 * 0.1 / kMass, kTol);
  EXPECT_NEAR(truth.f[0], 2.0, 1e-12);
  ext.f[0] = 0.0;
  ext.tau[2] = 0.05;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(h.step());
  EXPECT_NEAR(s.w_WB_B[2], 0.05 * 0.1 / kJzz, kTol);
  EXPECT_NEAR(s.w_WB_B[0], 0.0, kTol);
  EXPECT_NEAR(truth.tau[2], 0.05, 1e-12);
  ext.tau[2] = 0.0;
  ASSERT_TRUE(h.step());
  EXPECT_NEAR(s.w_WB_B[2], 0.05 * 0.1 / kJzz, kTol);
  EXPECT_EQ(truth.tau[2], 0.0);
}

// Linear drag: with D_t = 0.42 N s/m on every axis and no other force, the
// velocity decays as v0 e^(-D t / m) and truth_wrench reports -D v in B.
// kTol = 1e-8 m/s at rtol 1e-10 (exponential, not a polynomial).
TEST(CvodePlant, LinearDrag) {
  constexpr double kTol = 1e-8;
  constexpr double kD = 0.42;
  State s0 = level_at(0, 0, 0);
  s0.v_WB_W[0] = 2.0;
  PluginHarness h("cvode",
                  "{gravity: 0, ground_enabled: false, start_at_hover: false, drag_translational: [0.42, 0.42, 0.42], "
                  "rtol: 1e-10, atol: 1e-12}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(h.step());
  const double v = 2.0 * std::exp(-kD * 1.0 / kMass);
  EXPECT_NEAR(h.output<State>("state").v_WB_W[0], v, kTol);
  EXPECT_NEAR(h.output<Wrench>("truth_wrench").f[0], -kD * v, kTol);
}

// Noise: deterministic for a seed, different for another, never in
// state_true; its sample deviation over 3 x 3000 draws is within 5 % of the
// parameter (the sample deviation's own spread is 1/sqrt(2 N) = 0.7 %;
// deterministic for the seed, so this never flakes).
std::vector<State> noisy_run(std::uint64_t seed, std::vector<State>* truth = nullptr) {
  HarnessOptions o = with_state(level_at(0, 0, 1));
  o.seed = seed;
  PluginHarness h("cvode",
                  "{noise_position: 0.01, noise_attitude: 0.02, noise_velocity: 0.03, "
                  "noise_angular_rate: 0.04}",
                  o);
  h.configure();
  set_command(h, std::sqrt(kMass * kG / (4.0 * kKf)), 0.0);
  h.activate(0.0);
  std::vector<State> out;
  for (int k = 0; k < 3000; ++k) {
    EXPECT_TRUE(h.step());
    out.push_back(h.output<State>("state"));
    if (truth != nullptr) truth->push_back(h.output<State>("state_true"));
  }
  return out;
}

TEST(CvodePlant, NoiseIsDeterministicPerSeed) {
  constexpr double kTolSigma = 0.05;
  std::vector<State> truth_a, truth_c;
  const std::vector<State> a = noisy_run(7, &truth_a);
  const std::vector<State> b = noisy_run(7);
  const std::vector<State> c = noisy_run(8, &truth_c);
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a[k].p_WB[i], b[k].p_WB[i]);
      ASSERT_EQ(a[k].w_WB_B[i], b[k].w_WB_B[i]);
      ASSERT_EQ(truth_a[k].p_WB[i], truth_c[k].p_WB[i]);  // noise never feeds back
      if (a[k].p_WB[i] != c[k].p_WB[i]) ++differ;
    }
    for (int i = 0; i < 4; ++i) ASSERT_EQ(a[k].q_WB[i], b[k].q_WB[i]);
  }
  EXPECT_EQ(differ, 3 * static_cast<int>(a.size()));
  // Sample deviations against the parameters.
  double sp = 0, sv = 0, sw = 0, sa = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      sp += std::pow(a[k].p_WB[i] - truth_a[k].p_WB[i], 2);
      sv += std::pow(a[k].v_WB_W[i] - truth_a[k].v_WB_W[i], 2);
      sw += std::pow(a[k].w_WB_B[i] - truth_a[k].w_WB_B[i], 2);
    }
    // Small rotation between measured and true attitude: the vector part of
    // q_true^-1 q_meas is dtheta / 2 to first order; its squared norm sums
    // three axes.
    const double* q = truth_a[k].q_WB;
    const double* m = a[k].q_WB;
    const double ex = q[0] * m[1] - q[1] * m[0] - q[2] * m[3] + q[3] * m[2];
    const double ey = q[0] * m[2] + q[1] * m[3] - q[2] * m[0] - q[3] * m[1];
    const double ez = q[0] * m[3] - q[1] * m[2] + q[2] * m[1] - q[3] * m[0];
    sa += 4.0 * (ex * ex + ey * ey + ez * ez);
  }
  const double n = 3.0 * a.size();
  EXPECT_NEAR(std::sqrt(sp / n), 0.01, kTolSigma * 0.01);
  EXPECT_NEAR(std::sqrt(sv / n), 0.03, kTolSigma * 0.03);
  EXPECT_NEAR(std::sqrt(sw / n), 0.04, kTolSigma * 0.04);
  EXPECT_NEAR(std::sqrt(sa / n), 0.02, kTolSigma * 0.02);
}

// Without noise parameters, state equals state_true.
TEST(CvodePlant, NoNoiseByDefault) {
  PluginHarness h("cvode", "{}", with_state(level_at(0, 0, 1)));
  h.configure();
  set_command(h, 1300.0, 0.1);
  h.activate(0.0);
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(h.step());
  const State& a = h.output<State>("state");
  const State& b = h.output<State>("state_true");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.p_WB[i], b.p_WB[i]);
    EXPECT_EQ(a.v_WB_W[i], b.v_WB_W[i]);
    EXPECT_EQ(a.w_WB_B[i], b.w_WB_B[i]);
  }
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.q_WB[i], b.q_WB[i]);
}

// A command that changes at every tick (what a controller does), open loop
// for 2 s (the body drifts 3.4 m and tilts: errors in attitude grow into
// position), against a tight reference (rtol 1e-12, restart every tick).
// Measured (max over the run):
//   default tolerances, no restart (the default)   4.8e-5 m, 3.0e-5 rad/s
//   default tolerances, restart_each_tick          2.9e-5 m, 2.1e-5 rad/s
//   rtol 1e-10, no restart                         9.3e-8 m, 5.7e-8 rad/s
//   rtol 1e-10, restart_each_tick                  6.8e-9 m, 4.7e-9 rad/s
// At the default tolerances both are at the tolerance level (restarting
// costs 2.5 x the time per tick for no real gain); at tight tolerances the
// history that straddles the tick's command change (a kink of the actuator
// outputs) limits the no-restart run. kTolP = 1e-4 m and kTolW = 1e-4 rad/s
// at the defaults, kTolTight = 1e-6 (m, rad/s) at rtol 1e-10.
struct Trace {
  std::vector<State> states;
};

Trace changing_command_run(const std::string& params) {
  PluginHarness h("cvode", params, with_state(level_at(0, 0, 1)));
  h.configure();
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  ActuatorCommand& c = h.input<ActuatorCommand>("actuator_cmd");
  set_command(h, omega_h, 0.0);
  h.activate(0.0);
  Trace tr;
  for (int k = 0; k < 2000; ++k) {
    for (int i = 0; i < 4; ++i) {
      c.omega[i] = omega_h * (1.0 + 0.05 * std::sin(0.013 * k + i)) + (k % 40 < 20 ? 20.0 : -20.0);
      c.alpha[i] = 0.2 * std::sin(0.007 * k + 2 * i) + (k % 100 < 50 ? 0.05 : -0.05);
    }
    EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
    tr.states.push_back(h.output<State>("state"));
  }
  return tr;
}

struct Errors {
  double p = 0.0;
  double w = 0.0;
};

Errors compare(const Trace& a, const Trace& ref) {
  Errors e;
  for (std::size_t k = 0; k < ref.states.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      e.p = std::max(e.p, std::abs(a.states[k].p_WB[i] - ref.states[k].p_WB[i]));
      e.w = std::max(e.w, std::abs(a.states[k].w_WB_B[i] - ref.states[k].w_WB_B[i]));
    }
  }
  return e;
}

TEST(CvodePlant, CommandChangingEveryTick) {
  constexpr double kTolP = 1e-4;
  constexpr double kTolW = 1e-4;
  constexpr double kTolTight = 1e-6;
  const Trace ref = changing_command_run("{rtol: 1e-12, atol: 1e-14, restart_each_tick: true}");
  const Errors plain = compare(changing_command_run("{}"), ref);
  const Errors restarted = compare(changing_command_run("{restart_each_tick: true}"), ref);
  const Errors tight = compare(changing_command_run("{rtol: 1e-10, atol: 1e-12}"), ref);
  EXPECT_LT(plain.p, kTolP);
  EXPECT_LT(plain.w, kTolW);
  EXPECT_LT(restarted.p, kTolP);
  EXPECT_LT(restarted.w, kTolW);
  EXPECT_LT(tight.p, kTolTight);
  EXPECT_LT(tight.w, kTolTight);
  // The motion is not trivial: the body moved by more than 1000 x kTolP.
  const State& last = ref.states.back();
  EXPECT_GT(std::abs(last.p_WB[0]) + std::abs(last.p_WB[1]) + std::abs(last.p_WB[2] - 1.0),
            1000 * kTolP);
}

// ---------------------------------------------------------------- wall contact
// The shared law (omniquad/contact.hpp), inside the right-hand side. A wall
// at x = 1.5 m facing -x; no gravity, rotors off, so only the external
// wrench input and the contact act. The level body's tip (L = 0.3 m, vehicle
// file) is at p_x + 0.3.
constexpr const char* kWall =
    "gravity: 0, ground_enabled: false, start_at_hover: false, contact_enabled: true, wall_point: [1.5, 0, 0], "
    "wall_normal: [-1, 0, 0]";

// A body pushed against the wall by a constant force F along +x_W settles
// where the spring balances it: delta = (F / k)^(1/e). Defaults k = 2000
// N/m, c = 50000 N s/m^2, e = 1: 5 N -> 2.5 mm; k = 20000 N/m (c scaled
// with it): 3 N -> 0.15 mm; e = 1.5 with k = 2e5: (5 / 2e5)^(2/3) = 8.55e-4 m. It starts 1 cm from the wall and hits it at
// sqrt(2 (F/m) 0.01) = 0.22 m/s; the Hunt-Crossley damping c delta (125 N s/m
// at 2.5 mm, about critical for 2.1 kg on 2000 N/m) settles it well within
// the 3 s. Then the contact output is -F along x in W, no torque (the force
// is along the stick), and truth_wrench (external + contact, in B) is zero.
// The rest point is a fixed point of the ODE, so every tolerance reaches it:
// measured |delta - F/k| = 3.5e-15 m at rtol 1e-10 and at the defaults,
// 3.2e-16 m for k = 20000; kTol = 1e-12 m (1e-9 N, 1e-12 m/s for the rest).
double settle_against_wall(const std::string& params, double force) {
  PluginHarness h("cvode", "{" + std::string(kWall) + ", " + params + "}",
                  with_state(level_at(1.19, 0.3, 2.0)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const Scalar& delta = h.output<Scalar>("contact_penetration");
  EXPECT_NEAR(delta.value, -0.01, 1e-15);  // 1 cm in front of the wall
  EXPECT_EQ(h.output<Scalar>("contact_normal_force").value, 0.0);
  Wrench& ext = h.input<Wrench>("external_wrench");
  ext.frame = 0;
  ext.f[0] = force;
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
    touched = touched || delta.value > 0.0;
  }
  EXPECT_TRUE(touched);
  const Wrench& c = h.output<Wrench>("contact");
  const Wrench& truth = h.output<Wrench>("truth_wrench");
  const State& s = h.output<State>("state");
  EXPECT_EQ(c.frame, 0.0);
  EXPECT_NEAR(c.f[0], -force, 1e-9);
  EXPECT_NEAR(h.output<Scalar>("contact_normal_force").value, force, 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(truth.f[i], 0.0, 1e-9) << i;
    EXPECT_NEAR(c.tau[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(s.w_WB_B[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(s.v_WB_W[i], 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(s.p_WB[1], 0.3, 1e-12);  // no sideways motion
  return delta.value;
}

TEST(CvodePlant, WallPushSettlesAtForceOverStiffness) {
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(settle_against_wall("rtol: 1e-10, atol: 1e-12", 5.0), 5.0 / 2000.0, kTol);
  EXPECT_NEAR(settle_against_wall("", 5.0), 5.0 / 2000.0, kTol);
  EXPECT_NEAR(settle_against_wall("contact_stiffness: 20000, contact_damping: 500000", 3.0),
              3.0 / 20000.0, kTol);
  EXPECT_NEAR(settle_against_wall("contact_exponent: 1.5, contact_stiffness: 2e5, "
                                  "contact_damping: 1e7, rtol: 1e-10, atol: 1e-12",
                                  5.0),
              std::pow(5.0 / 2e5, 1.0 / 1.5), kTol);
}

// Sliding friction: pressed with F_n = 5 N along +x, pushed along +y_W with
// F_t. The stick length is set to 0 here (the tip is the body origin), so
// the friction has no lever and the motion is pure translation; the lever is
// tested in ContactTorqueTurnsTheBody and in contact_test.
//  - F_t = 3 N > mu F_n = 1.5 N (mu = 0.3): it slides; once v_y >> v_s =
//    0.01 m/s (tanh(10) = 1 - 4e-9) m a_y = F_t - mu F_n: a_y = 1.5 / 2.1
//    m/s^2, and the contact's tangential force is -mu F_n.
//  - F_t = 1 N < mu F_n: the regularised law creeps at the velocity where
//    mu F_n tanh(v / v_s) = F_t: v = v_s atanh(2/3) = 8.05e-3 m/s.
// kTol = 1e-9 (m/s^2, N, m, m/s) at rtol 1e-10 (measured: 4e-14 m/s^2,
// 2e-15 N, 2e-15 m, 1e-17 m/s).
TEST(CvodePlant, SlidingFriction) {
  constexpr double kTol = 1e-9;
  const double mu_fn = 0.3 * 5.0;
  auto run = [&](double f_t, double seconds, double* v_at_1s = nullptr) {
    PluginHarness h("cvode",
                    "{" + std::string(kWall) +
                        ", end_effector_length: 0, rtol: 1e-10, atol: 1e-12}",
                    with_state(level_at(1.5 + 5.0 / 2000.0, 0.0, 2.0)));  // at rest, pressed
    h.configure();
    set_command(h, 0.0, 0.0);
    h.activate(0.0);
    Wrench& ext = h.input<Wrench>("external_wrench");
    ext.frame = 0;
    ext.f[0] = 5.0;
    ext.f[1] = f_t;
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int k = 1; k <= n; ++k) {
      EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
      if (k == 1000 && v_at_1s != nullptr) *v_at_1s = h.output<State>("state").v_WB_W[1];
    }
    struct Out {
      double v_y, f_t, f_n, delta;
    };
    return Out{h.output<State>("state").v_WB_W[1], h.output<Wrench>("contact").f[1],
               h.output<Scalar>("contact_normal_force").value,
               h.output<Scalar>("contact_penetration").value};
  };
  double v1 = 0.0;
  const auto slide = run(3.0, 2.0, &v1);
  EXPECT_GT(v1, 0.5);  // far above v_s
  EXPECT_NEAR((slide.v_y - v1) / 1.0, (3.0 - mu_fn) / kMass, kTol);
  EXPECT_NEAR(slide.f_t, -mu_fn, kTol);
  EXPECT_NEAR(slide.f_n, 5.0, kTol);  // sliding along the wall does not change the push
  EXPECT_NEAR(slide.delta, 5.0 / 2000.0, kTol);
  const auto creep = run(1.0, 2.0);
  EXPECT_NEAR(creep.v_y, 0.01 * std::atanh(1.0 / mu_fn), kTol);
  EXPECT_NEAR(creep.f_t, -1.0, kTol);
}

// The contact torque reaches the body: level but yawed by 0.2 rad, the tip
// 2 mm into the wall, at rest. The force k delta = 4 N along -x_W acts at
// r_W = L (cos 0.2, sin 0.2, 0): tau_z = -r_y f_x = 4 L sin 0.2 = 0.2384 N m
// (`contact` gives it in W, truth_wrench in B: z is shared), so after the
// first 1 ms w_z = tau_z 1e-3 / J_zz. Without contact damping and friction
// (the recoil at up to 1.9 mm/s would take c delta v = 0.19 N off the
// normal force, and the tip's sideways slip w_z L = 0.6 mm/s, in the
// viscous range of the tanh law, would brake the yaw by 4 %); the body
// recoils by about 1 um in that time, which changes the force by 0.05 %
// (measured: w_z and v_x both 1.7e-4 below): kTolRel = 1e-3.
TEST(CvodePlant, ContactTorqueTurnsTheBody) {
  constexpr double kTolRel = 1e-3;
  const double yaw = 0.2, L = 0.3, delta = 0.002;
  State s0 = level_at(1.5 + delta - L * std::cos(yaw), 0.0, 2.0);
  s0.q_WB[0] = std::cos(yaw / 2);
  s0.q_WB[3] = std::sin(yaw / 2);
  PluginHarness h("cvode", "{" + std::string(kWall) + ", contact_damping: 0, contact_friction: 0}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const Wrench& c = h.output<Wrench>("contact");
  const Wrench& truth = h.output<Wrench>("truth_wrench");
  const double f = 2000.0 * delta;
  const double tau_z = f * L * std::sin(yaw);
  // At activation (the initial state): the law itself.
  EXPECT_NEAR(h.output<Scalar>("contact_penetration").value, delta, 1e-15);
  EXPECT_NEAR(c.f[0], -f, 1e-12);
  EXPECT_NEAR(c.tau[2], tau_z, 1e-12);
  EXPECT_NEAR(truth.tau[2], tau_z, 1e-12);
  // truth_wrench.f is the contact force in B: R^T (-f, 0, 0).
  EXPECT_NEAR(truth.f[0], -f * std::cos(yaw), 1e-12);
  EXPECT_NEAR(truth.f[1], f * std::sin(yaw), 1e-12);
  ASSERT_TRUE(h.step());
  EXPECT_NEAR(h.output<State>("state").w_WB_B[2], tau_z * kDt / kJzz,
              kTolRel * tau_z * kDt / kJzz);
  EXPECT_NEAR(h.output<State>("state").v_WB_W[0], -f * kDt / kMass, kTolRel * f * kDt / kMass);
}

// CVODE copes with the contact at its default tolerances: an oblique impact
// (0.3 m/s into the wall, 0.2 m/s along it, yawed by 0.3 rad, so friction
// and the lever act too; default k, c, mu), open loop for 1 s, against the
// same run at rtol 1e-12 with a restart at every tick. The force rises at
// k v = 600 N/s with a kink at the touch (a kink, not a jump: Hunt-Crossley),
// which CVODE meets by shortening its steps, without a restart.
// Measured (max over the run): default tolerances 1.5e-8 m, 1.8e-4 N
// (the peak force is 32 N); kTolP = 1e-6 m, kTolF = 1e-3 N.
TEST(CvodePlant, ImpactAtDefaultTolerances) {
  constexpr double kTolP = 1e-6;
  constexpr double kTolF = 1e-3;
  auto run = [](const std::string& tolerances) {
    State s0 = level_at(1.5 - 0.3 * std::cos(0.3) - 0.01, 0.0, 2.0);
    s0.q_WB[0] = std::cos(0.15);
    s0.q_WB[3] = std::sin(0.15);
    s0.v_WB_W[0] = 0.3;
    s0.v_WB_W[1] = 0.2;
    PluginHarness h("cvode", "{" + std::string(kWall) + ", " + tolerances + "}", with_state(s0));
    h.configure();
    set_command(h, 0.0, 0.0);
    h.activate(0.0);
    std::vector<std::array<double, 4>> out;  // p_WB, f_n
    double peak = 0.0;
    for (int k = 0; k < 1000; ++k) {
      EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
      const State& s = h.output<State>("state");
      const double f_n = h.output<Scalar>("contact_normal_force").value;
      out.push_back({s.p_WB[0], s.p_WB[1], s.p_WB[2], f_n});
      peak = std::max(peak, f_n);
    }
    EXPECT_GT(peak, 1.0);  // it did hit the wall
    return out;
  };
  const auto ref = run("rtol: 1e-12, atol: 1e-14, restart_each_tick: true");
  const auto def = run("method: adams");
  double err_p = 0.0, err_f = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    for (int i = 0; i < 3; ++i) err_p = std::max(err_p, std::abs(def[k][i] - ref[k][i]));
    err_f = std::max(err_f, std::abs(def[k][3] - ref[k][3]));
  }
  EXPECT_LT(err_p, kTolP);
  EXPECT_LT(err_f, kTolF);
}

// Contact disabled (the default): no wall, whatever the geometry, and the
// contact outputs are zero.
TEST(CvodePlant, NoContactByDefault) {
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false}",
                  with_state(level_at(5.0, 0.0, 0.0)));  // the tip far behind the default plane x = 2
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(h.step());
  EXPECT_EQ(h.output<State>("state").v_WB_W[0], 0.0);
  EXPECT_EQ(h.output<Scalar>("contact_normal_force").value, 0.0);
  EXPECT_EQ(h.output<Scalar>("contact_penetration").value, 0.0);
  EXPECT_EQ(h.output<Wrench>("contact").f[0], 0.0);
  EXPECT_EQ(h.output<Wrench>("truth_wrench").f[0], 0.0);
}

// A non-finite command entry keeps that actuator's previous command; the
// plant keeps running.
TEST(CvodePlant, NonFiniteCommandIsHeld) {
  PluginHarness h("cvode", "{}", with_state(level_at(0, 0, 1)));
  h.configure();
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  set_command(h, omega_h, 0.0);
  h.activate(0.0);
  ASSERT_TRUE(h.step());
  ActuatorCommand& c = h.input<ActuatorCommand>("actuator_cmd");
  c.omega[1] = std::nan("");
  c.alpha[2] = INFINITY;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  EXPECT_NEAR(a.omega[1], omega_h, 1e-9);
  EXPECT_NEAR(a.alpha[2], 0.0, 1e-12);
  EXPECT_NEAR(h.output<State>("state").p_WB[2], 1.0, 1e-9);
  // A non-finite external wrench is no wrench.
  Wrench& ext = h.input<Wrench>("external_wrench");
  ext.f[0] = std::nan("");
  ext.f[1] = 100.0;
  ASSERT_TRUE(h.step());
  EXPECT_EQ(h.output<Wrench>("truth_wrench").f[1], 0.0);
  EXPECT_NEAR(h.output<State>("state").v_WB_W[1], 0.0, 1e-12);
}

// A finite but enormous torque makes w' overflow: advance() returns false
// and failure_reason() names the state.
TEST(CvodePlant, NonFiniteStateFails) {
  PluginHarness h("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false}", with_state(level_at(0, 0, 0)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  Wrench& ext = h.input<Wrench>("external_wrench");
  ext.frame = 1;
  ext.tau[0] = 1e308;  // J_xx ~ 0.094: w' = 1.06e309 = inf
  EXPECT_FALSE(h.step());
  const std::string why = h.plant()->failure_reason();
  expect_contains(why, "cvode plant at t = ");
  expect_contains(why, "non-finite derivative of state w_WB_B.x");
}

// activate() restarts from the initial state and the noise from its seed.
TEST(CvodePlant, ActivateRestarts) {
  PluginHarness h("cvode", "{start_at_hover: false, noise_position: 0.1}",
                  with_state(level_at(0, 0, 5)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const double first = h.output<State>("state").p_WB[0];
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(h.step());
  EXPECT_LT(h.output<State>("state_true").p_WB[2], 5.0 - 0.4);
  h.activate(0.0);
  EXPECT_EQ(h.output<State>("state_true").p_WB[2], 5.0);
  EXPECT_EQ(h.output<State>("state").p_WB[0], first);
  EXPECT_EQ(h.output<ActuatorState>("actuator_state").omega[0], 0.0);
}

TEST(CvodePlant, RefusesBadParameters) {
  expect_contains(config_error("{method: rk4}"), "params.method: 'rk4' is not one of adams, bdf (parameter 'method' of plugin cvode)");
  std::string e = config_error("{rtol: 0}");
  expect_contains(e, "rtol");
  e = config_error("{noise_position: -1}");
  expect_contains(e, "noise_position");
  expect_contains(e, "-1");
  e = config_error("{drag_translational: [1, 2]}");
  expect_contains(e, "drag_translational");
  // Hover at 1411.6 rad/s is above a 1000 rad/s limit.
  e = config_error("{rotor_omega_max: 1000}");
  expect_contains(e, "hover speed sqrt(m g / (4 k_f)) = 1411.");
  expect_contains(e, "exceeds rotor_omega_max = 1000 rad/s");
  EXPECT_EQ(config_error("{rotor_omega_max: 1000, start_at_hover: false}"), "<no error>");
  // A dead time needing more than 4096 samples: 0.5 s at a 10 kHz base rate.
  HarnessOptions fast = vehicle_options();
  fast.base_rate_hz = 10000.0;
  e = config_error("{servo_dead_time: 0.5}", fast);
  expect_contains(e, "servo.dead_time = 0.5 s needs a delay line of 5002 samples");
  EXPECT_EQ(config_error("{servo_dead_time: 0.4}", fast), "<no error>");
  // Vehicle parameters are validated by the shared reader.
  e = config_error("{rotor_tau_up: 0}");
  expect_contains(e, "rotor_tau_up");
  // The contact parameters are validated by the shared reader.
  e = config_error("{wall_normal: [0, 0, 0]}");
  expect_contains(e, "wall_normal = [0, 0, 0] has norm 0: not a direction");
  e = config_error("{contact_stiffness: 0}");
  expect_contains(e, "contact_stiffness = 0 N/m^e must be finite and > 0");
  // An initial quaternion of norm 0.
  State bad = level_at(0, 0, 0);
  bad.q_WB[0] = 0.0;
  expect_contains(config_error("{}", with_state(bad)), "initial_state.q_WB = [0, 0, 0, 0] has norm 0");
  State nan_state = level_at(0, 0, 0);
  nan_state.v_WB_W[1] = std::nan("");
  expect_contains(config_error("{}", with_state(nan_state)), "initial_state.v_WB_W.y = nan");
  EXPECT_EQ(config_error("{}"), "<no error>");
}

}  // namespace
}  // namespace omniexec
