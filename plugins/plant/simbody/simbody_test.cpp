// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "simbody" plant through the real loader (PluginHarness) with
// the real vehicle file, and of its multibody model (VehicleModel) directly:
// interchangeability with the cvode plant (ports, parameters, actuator
// outputs, noise), free fall, hover at the allocator's speeds, torque-free
// spin, the servo's reaction torque on the base, momentum exchange with
// tilting arms, external wrench, wall contact, refusals.
// Expected values are derived here from the equations (README.md).
// Vehicle file numbers used below (scenarios/vehicles/omniquad.yaml):
//   base 1.3 kg, diag(0.088, 0.102, 0.104) kg m^2; arm groups 0.2 kg each at
//   0.12 m, inertia (1.8e-4, 1.7e-3, 1.6e-3) kg m^2 in arm axes (along,
//   across, up); m = 2.1 kg; k_f = 2.585e-6 N s^2/rad^2; arms at 45, -45,
//   -135, 135 deg; servo dead time 5 ms, rate limit 6.5 rad/s, lag 30 ms.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "simbody_vehicle.hpp"

namespace omniexec {
namespace {

using omniexec::HarnessOptions;
using omniexec::PluginHarness;

constexpr double kMass = 2.1;     // kg
constexpr double kKf = 2.585e-6;  // N s^2/rad^2
constexpr double kG = 9.81;       // m/s^2
constexpr double kDt = 1e-3;      // s, base period
constexpr double kArmAlong = 1.8e-4;  // kg m^2, arm group about its tilt axis

// Total inertia with all tilts zero, diagonal (the X layout's products of
// inertia cancel): J_xx = 0.088 + sum_i (a cos^2 th_i + c sin^2 th_i + m d^2 sin^2 th_i)
// = 0.088 + 2 (a + c) + 2 m d^2 (cos^2 = sin^2 = 1/2 at 45 deg), likewise
// J_yy; J_zz = 0.104 + 4 (u + m d^2).
constexpr double kArmA = 1.8e-4, kArmC = 1.7e-3, kArmU = 1.6e-3, kArmM = 0.2, kArmD = 0.12;
constexpr std::array<double, 3> kJ{0.088 + 2.0 * (kArmA + kArmC) + 2.0 * kArmM * kArmD * kArmD,
                                   0.102 + 2.0 * (kArmA + kArmC) + 2.0 * kArmM * kArmD * kArmD,
                                   0.104 + 4.0 * (kArmU + kArmM * kArmD * kArmD)};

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

std::string config_error(const std::string& plugin, const std::string& params_yaml,
                         HarnessOptions o = vehicle_options()) {
  try {
    PluginHarness h(plugin, params_yaml, o);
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

// R_WB of a unit quaternion (w, x, y, z).
std::array<std::array<double, 3>, 3> rotation(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

// ---------------------------------------------------------------- interface

// The plant is interchangeable with the cvode plant: the same ports, in the
// same order and of the same types, and every cvode parameter except the
// CVODE solver's own.
TEST(SimbodyPlant, SamePortsAndParametersAsCvode) {
  PluginHarness s("simbody", "{}", vehicle_options());
  PluginHarness c("cvode", "{}", vehicle_options());
  EXPECT_STREQ(s.descriptor().name, "simbody");
  EXPECT_STREQ(s.descriptor().category, "plant");
  EXPECT_EQ(s.descriptor().kind, PluginKind::Plant);
  const auto same_ports = [](const std::vector<PortSpec>& a, const std::vector<PortSpec>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].name, b[i].name);
      EXPECT_EQ(a[i].type, b[i].type) << a[i].name;
      EXPECT_EQ(a[i].optional, b[i].optional) << a[i].name;
    }
  };
  same_ports(s.spec().inputs(), c.spec().inputs());
  same_ports(s.spec().outputs(), c.spec().outputs());
  const std::vector<std::string> cvode_only{"method", "rtol", "atol", "restart_each_tick",
                                            "restart_on_wrench_change"};
  for (const auto& pc : c.spec().params()) {
    if (std::find(cvode_only.begin(), cvode_only.end(), pc.name) != cvode_only.end()) continue;
    const auto it = std::find_if(s.spec().params().begin(), s.spec().params().end(),
                                 [&](const ParamSpec& p) { return p.name == pc.name; });
    ASSERT_NE(it, s.spec().params().end()) << "simbody lacks parameter " << pc.name;
    EXPECT_EQ(it->type, pc.type) << pc.name;
    EXPECT_EQ(it->unit, pc.unit) << pc.name;
    EXPECT_EQ(it->vehicle_key, pc.vehicle_key) << pc.name;
    EXPECT_EQ(it->default_numbers, pc.default_numbers) << pc.name;
  }
  for (const auto& p : s.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

// ---------------------------------------------------------------- free fall

// Rotors off, gravity only: every body falls alike and nothing turns.
// Semi-explicit Euler with a constant acceleration -g is exact in v and
// first order in p: v_N = v0 - g N h, p_N = p0 + v0 N h - g h^2 N (N + 1) / 2
// (p_{k+1} = p_k + h v_{k+1}), i.e. the continuous p0 + v0 t - g t^2 / 2
// minus g h t / 2 (9.8 mm at 2 s). RungeKutta3 is exact for this quadratic.
// Rounding only (measured 2.3e-13): kTol = 1e-9 m, m/s over 2 s from 30 m.
void free_fall(const std::string& integrator, bool semi_explicit) {
  constexpr double kTol = 1e-9;
  State s0 = level_at(1.0, -2.0, 30.0);
  s0.v_WB_W[0] = 0.5;
  s0.v_WB_W[2] = 1.0;
  PluginHarness h("simbody", "{start_at_hover: false, integrator: " + integrator + "}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const State& s = h.output<State>("state");
  double max_err = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
    const double t = k * kDt;
    const double z = semi_explicit ? 30.0 + t - kG * kDt * kDt * k * (k + 1) / 2.0
                                   : 30.0 + t - 0.5 * kG * t * t;
    max_err = std::max({max_err, std::abs(s.p_WB[0] - (1.0 + 0.5 * t)),
                        std::abs(s.p_WB[1] - (-2.0)), std::abs(s.p_WB[2] - z),
                        std::abs(s.v_WB_W[2] - (1.0 - kG * t)), std::abs(s.v_WB_W[0] - 0.5)});
  }
  EXPECT_LT(max_err, kTol) << integrator;
  // Nothing turns: gravity acts at every body's CoM (rounding of the arm
  // groups' positions leaves rates of 1e-16 rad/s).
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(s.w_WB_B[i]), 1e-12);
  EXPECT_NEAR(s.q_WB[0], 1.0, 1e-15);
}

TEST(SimbodyPlant, FreeFallSemiExplicitEuler) { free_fall("semi_explicit_euler", true); }
TEST(SimbodyPlant, FreeFallRungeKutta3) { free_fall("runge_kutta_3", false); }

// ---------------------------------------------------------------- hover

// Hover at the allocator's speeds: omni_static allocates the wrench
// [0, 0, m g, 0, 0, 0] (what the controller asks at rest) to four equal
// speeds, omega_h = sqrt(m g / (4 k_f)) = 1411.51 rad/s, and zero tilts; with
// them the body stays put: measured 5.1e-13 (m, m/s, rad, rad/s: rounding)
// over 5 s for semi-explicit Euler and RungeKutta3; kTol = 1e-9.
void hover(const std::string& params) {
  constexpr double kTol = 1e-9;
  PluginHarness alloc("omni_static", "{}", vehicle_options());
  alloc.configure();
  Wrench& w = alloc.input<Wrench>("wrench_cmd");
  w.f[2] = kMass * kG;
  w.frame = 1.0;
  alloc.activate(0.0);
  ASSERT_TRUE(alloc.step());
  const ActuatorCommand& cmd = alloc.output<ActuatorCommand>("actuator_cmd");
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(cmd.omega[i], omega_h, 1e-9 * omega_h);
    EXPECT_NEAR(cmd.alpha[i], 0.0, 1e-12);
  }

  PluginHarness h("simbody", params, with_state(level_at(0.0, 0.0, 1.0)));
  h.configure();
  h.input<ActuatorCommand>("actuator_cmd") = cmd;
  h.activate(0.0);
  const State& s = h.output<State>("state");
  double max_dev = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
    for (int i = 0; i < 3; ++i) {
      max_dev = std::max({max_dev, std::abs(s.p_WB[i] - (i == 2 ? 1.0 : 0.0)),
                          std::abs(s.v_WB_W[i]), std::abs(s.w_WB_B[i]),
                          std::abs(s.q_WB[1 + i])});
    }
  }
  EXPECT_LT(max_dev, kTol) << params;
}

TEST(SimbodyPlant, HoverAtAllocatorSpeedsStaysPut) { hover("{}"); }
TEST(SimbodyPlant, HoverAtAllocatorSpeedsStaysPutRungeKutta3) {
  hover("{integrator: runge_kutta_3}");
}

// ---------------------------------------------------------------- spin

// Torque-free spin with the arms locked at zero tilt (tilt command 0, no
// gravity, rotors off): the five bodies move as one rigid body with the
// total inertia J, so L_W = R_WB J w_WB_B and E = w^T J w / 2 stay, while
// w_WB_B wanders (spin near the intermediate axis y). Relative drift over
// 5 s, measured: semi-explicit Euler at 1 ms 3.9e-4 (L) and 2.4e-4 (E)
// (first order, not a momentum-conserving method); RungeKutta3 3.4e-9 and
// 1.1e-9; RungeKuttaMerson 6.0e-13 and 7.3e-15. Tolerances about twice that
// (the last one several times: it is rounding).
struct SpinDrift {
  double momentum = 0.0;
  double energy = 0.0;
  double max_dw = 0.0;
  double max_tilt = 0.0;
};

SpinDrift spin(const std::string& integrator) {
  State s0 = level_at(0.0, 0.0, 0.0);
  s0.w_WB_B[0] = 1.0;
  s0.w_WB_B[1] = 10.0;
  s0.w_WB_B[2] = 1.0;
  PluginHarness h("simbody",
                  "{gravity: 0, ground_enabled: false, start_at_hover: false, integrator: " + integrator + "}",
                  with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  const State& s = h.output<State>("state");
  const ActuatorState& a = h.output<ActuatorState>("actuator_state");
  auto momentum_W = [&]() {
    const auto r = rotation(s.q_WB);
    std::array<double, 3> l{};
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) l[i] += r[i][k] * kJ[k] * s.w_WB_B[k];
    }
    return l;
  };
  auto energy = [&]() {
    double e = 0.0;
    for (int k = 0; k < 3; ++k) e += 0.5 * kJ[k] * s.w_WB_B[k] * s.w_WB_B[k];
    return e;
  };
  const auto l0 = momentum_W();
  const double l0n = std::hypot(l0[0], l0[1], l0[2]);
  const double e0 = energy();
  SpinDrift d;
  for (int k = 1; k <= 5000; ++k) {
    EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
    const auto l = momentum_W();
    d.momentum = std::max(d.momentum, std::hypot(l[0] - l0[0], l[1] - l0[1], l[2] - l0[2]) / l0n);
    d.energy = std::max(d.energy, std::abs(energy() - e0) / e0);
    d.max_dw = std::max(d.max_dw, std::hypot(s.w_WB_B[0] - s0.w_WB_B[0],
                                             s.w_WB_B[1] - s0.w_WB_B[1],
                                             s.w_WB_B[2] - s0.w_WB_B[2]));
    for (int i = 0; i < 4; ++i) d.max_tilt = std::max(d.max_tilt, std::abs(a.alpha[i]));
  }
  return d;
}

TEST(SimbodyPlant, TorqueFreeSpinConservesAngularMomentum) {
  const SpinDrift see = spin("semi_explicit_euler");
  EXPECT_LT(see.momentum, 8e-4);
  EXPECT_LT(see.energy, 5e-4);
  const SpinDrift rk3 = spin("runge_kutta_3");
  EXPECT_LT(rk3.momentum, 7e-9);
  EXPECT_LT(rk3.energy, 2e-9);
  const SpinDrift rkm = spin("runge_kutta_merson");
  EXPECT_LT(rkm.momentum, 1.2e-12);
  EXPECT_LT(rkm.energy, 5e-14);
  // The body does not just spin: w_WB_B wanders by more than 1 rad/s (the
  // w x J w term is at work); the arms stay locked.
  EXPECT_GT(rkm.max_dw, 1.0);
  EXPECT_EQ(rkm.max_tilt, 0.0);
}

// ---------------------------------------------------------------- servo reaction

// A tilt step of arm 0 alone (+0.5 rad about a_0 = (cos 45, sin 45, 0)),
// rotors off, no gravity, body at rest. No external torque acts, so the
// total angular momentum about the CoM (the base's origin: every arm
// group's CoM is on its tilt axis) stays zero:
//   J w_B + J_a,along alpha_0' a_0 = 0   =>   the base turns the other way,
//   theta_B = -J_a,along (alpha_0 - 0) J^-1 a_0 = (-6.5258e-4, -5.7066e-4, 0) rad
// (J the total inertia, nearly unchanged by the tilt: the arm's across and up
// moments differ by 1e-4 against J's 0.1, and the tilting arm's own inertia
// about its axis stays J_a,along). Measured against that: 1.0e-5 and 2.1e-5
// relative (both integrators), kTolRel = 1e-4; a yaw of 1.1e-8 rad
// (the products of inertia of the tilted arm), kTolYaw = 1e-7. Once the
// servo rests so does the base: |w| 5.3e-10 rad/s (semi-explicit Euler) and
// 4.9e-12 (RungeKutta3) after 1 s, kTolRate = 5e-9. The cvode plant (one
// rigid body) does not turn at all: the servo's reaction torque is what the
// multibody model adds.
void tilt_reaction(const std::string& integrator) {
  constexpr double kTolRel = 1e-4;
  constexpr double kTolYaw = 1e-7;
  constexpr double kTolRate = 5e-9;
  constexpr double kStep = 0.5;  // rad
  const double c45 = std::cos(std::numbers::pi / 4);
  const std::array<double, 3> expected{-kArmAlong * kStep * c45 / kJ[0],
                                       -kArmAlong * kStep * c45 / kJ[1], 0.0};
  for (const std::string plant : {"simbody", "cvode"}) {
    PluginHarness h(plant,
                    plant == "simbody"
                        ? "{gravity: 0, ground_enabled: false, start_at_hover: false, integrator: " + integrator + "}"
                        : std::string("{gravity: 0, ground_enabled: false, start_at_hover: false}"),
                    with_state(level_at(0, 0, 0)));
    h.configure();
    set_command(h, 0.0, 0.0);
    h.activate(0.0);
    h.input<ActuatorCommand>("actuator_cmd").alpha[0] = kStep;
    const State& s = h.output<State>("state");
    const ActuatorState& a = h.output<ActuatorState>("actuator_state");
    double w_min = 0.0;  // most negative w along a_0 while the arm turns
    for (int k = 1; k <= 1000; ++k) {
      ASSERT_TRUE(h.step()) << h.plant()->failure_reason();
      w_min = std::min(w_min, c45 * (s.w_WB_B[0] + s.w_WB_B[1]));
    }
    EXPECT_NEAR(a.alpha[0], kStep, 1e-6);
    // Small rotation: theta = 2 vec(q_WB).
    const std::array<double, 3> theta{2 * s.q_WB[1], 2 * s.q_WB[2], 2 * s.q_WB[3]};
    if (plant == "cvode") {
      for (int i = 0; i < 3; ++i) EXPECT_EQ(theta[i], 0.0);
      continue;
    }
    EXPECT_LT(w_min, -1e-3) << "the base turns against the arm while the servo moves";
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(theta[i], expected[static_cast<std::size_t>(i)],
                  kTolRel * std::abs(expected[static_cast<std::size_t>(i)]))
          << integrator << " axis " << i;
    EXPECT_LT(std::abs(theta[2]), kTolYaw);
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(s.w_WB_B[i]), kTolRate);
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(s.v_WB_W[i]), 1e-12);
  }
}

TEST(SimbodyPlant, TiltStepTurnsTheBaseAgainstTheArm) { tilt_reaction("semi_explicit_euler"); }
TEST(SimbodyPlant, TiltStepTurnsTheBaseAgainstTheArmRungeKutta3) {
  tilt_reaction("runge_kutta_3");
}

// ---------------------------------------------------------------- actuators

// The actuator models are the shared ones (omniquad/actuators.hpp): the
// same command sequence through both plants gives the same actuator_state
// at every tick (rotor steps up and down, tilt steps that hit the rate
// limit, a reversal, a non-finite entry that is held). Both evaluate the
// same code at the same times; kTol = 1e-12 (rad/s, rad) allows for the
// plants' own time values differing by an ulp (measured: equal).
TEST(SimbodyPlant, ActuatorLagEqualsCvodePlant) {
  constexpr double kTol = 1e-12;
  PluginHarness s("simbody", "{gravity: 0, ground_enabled: false, start_at_hover: false}", with_state(level_at(0, 0, 0)));
  PluginHarness c("cvode", "{gravity: 0, ground_enabled: false, start_at_hover: false}", with_state(level_at(0, 0, 0)));
  s.configure();
  c.configure();
  set_command(s, 0.0, 0.0);
  set_command(c, 0.0, 0.0);
  s.activate(0.0);
  c.activate(0.0);
  const ActuatorState& as = s.output<ActuatorState>("actuator_state");
  const ActuatorState& ac = c.output<ActuatorState>("actuator_state");
  double max_diff = 0.0;
  double max_alpha = 0.0;
  for (int k = 0; k < 1500; ++k) {
    ActuatorCommand cmd;
    for (int i = 0; i < 4; ++i) {
      cmd.omega[i] = k < 300 ? 900.0 + 100.0 * i : (k < 900 ? 400.0 : 1200.0);
      cmd.alpha[i] = k < 200 ? 0.0 : (k < 700 ? 0.6 * (i % 2 ? -1 : 1) : -0.3 + 0.1 * i);
    }
    if (k == 800) cmd.alpha[2] = std::numeric_limits<double>::quiet_NaN();
    cmd.count = 4;
    s.input<ActuatorCommand>("actuator_cmd") = cmd;
    c.input<ActuatorCommand>("actuator_cmd") = cmd;
    ASSERT_TRUE(s.step()) << s.plant()->failure_reason();
    ASSERT_TRUE(c.step()) << c.plant()->failure_reason();
    for (int i = 0; i < 4; ++i) {
      max_diff = std::max({max_diff, std::abs(as.omega[i] - ac.omega[i]),
                           std::abs(as.alpha[i] - ac.alpha[i])});
      max_alpha = std::max(max_alpha, std::abs(as.alpha[i]));
    }
    EXPECT_EQ(as.count, 4.0);
  }
  EXPECT_LT(max_diff, kTol);
  EXPECT_GT(max_alpha, 0.5);  // the tilts did move
}

// ---------------------------------------------------------------- loads

// External force pulses in W and in B on a body at rest, yawed by 90 deg,
// without gravity or thrust: semi-explicit Euler is exact in v for a
// constant force, v = f t / m (the force in B is turned into W by R_WB:
// x_B = y_W); truth_wrench reports the input in B. kTol = 1e-12 m/s.
TEST(SimbodyPlant, ExternalWrenchPulse) {
  constexpr double kTol = 1e-12;
  State s0 = level_at(0, 0, 0);
  s0.q_WB[0] = std::cos(std::numbers::pi / 4);
  s0.q_WB[3] = std::sin(std::numbers::pi / 4);
  PluginHarness h("simbody", "{gravity: 0, ground_enabled: false, start_at_hover: false}", with_state(s0));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  Wrench& ext = h.input<Wrench>("external_wrench");
  const Wrench& truth = h.output<Wrench>("truth_wrench");
  const State& s = h.output<State>("state");
  ext.frame = 0;
  ext.f[0] = 3.0;
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(h.step());
    EXPECT_NEAR(s.v_WB_W[0], 3.0 / kMass * k * kDt, kTol);
  }
  EXPECT_NEAR(truth.f[1], -3.0, kTol);  // x_W = -y_B
  EXPECT_EQ(truth.frame, 1.0);
  ext.f[0] = 0.0;
  ext.frame = 1;
  ext.f[0] = 2.0;  // along x_B = y_W
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(h.step());
  EXPECT_NEAR(s.v_WB_W[1], 2.0 * 0.1 / kMass, kTol);
  EXPECT_NEAR(s.v_WB_W[0], 3.0 * 0.1 / kMass, kTol);
  EXPECT_NEAR(truth.f[0], 2.0, kTol);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(s.w_WB_B[i]), 1e-15);
}

// Wall contact, the shared law applied at the stick tip: the body yawed by
// 30 deg, its tip 5 mm into the wall x_W <= 0.5 (normal -x), at rest, no
// gravity or thrust. At activation the law gives f_n = k delta = 2000 N/m *
// 5 mm = 10 N along -x. The force pushes the body out and turns it: the tip
// is at L (cos 30, sin 30, 0) from the origin, so tau_z = L sin(30 deg) f_n
// > 0. Over 20 ms (the tip leaves the wall; the Hunt-Crossley damping
// c delta delta' makes the force fall from 10 N to 0.3 N) both plants must
// agree on the outcome: measured against CVODE, semi-explicit Euler is
// 1.1 % off in v_x and w_z (it holds each tick's initial force over the
// tick while the force falls by 17 % in the first one), RungeKutta3
// 0.003 %; kTolRel 2 % and 0.01 %.
void wall_contact(const std::string& integrator, double tol_rel) {
  const double yaw = std::numbers::pi / 6;
  const double L = 0.3;  // end_effector.length
  State s0 = level_at(0.5 + 0.005 - L * std::cos(yaw), 0, 1);
  s0.q_WB[0] = std::cos(yaw / 2);
  s0.q_WB[3] = std::sin(yaw / 2);
  const std::string contact =
      "gravity: 0, ground_enabled: false, start_at_hover: false, contact_enabled: true, wall_point: [0.5, 0, 0], "
      "wall_normal: [-1, 0, 0], contact_friction: 0";
  PluginHarness s("simbody", "{" + contact + ", integrator: " + integrator + "}", with_state(s0));
  PluginHarness c("cvode", "{" + contact + ", rtol: 1e-10, atol: 1e-12}", with_state(s0));
  for (PluginHarness* h : {&s, &c}) {
    h->configure();
    set_command(*h, 0.0, 0.0);
    h->activate(0.0);
  }
  EXPECT_NEAR(s.output<Scalar>("contact_penetration").value, 0.005, 1e-12);
  EXPECT_NEAR(s.output<Scalar>("contact_normal_force").value, 10.0, 1e-9);
  EXPECT_NEAR(s.output<Wrench>("contact").f[0], -10.0, 1e-9);
  EXPECT_NEAR(s.output<Wrench>("contact").tau[2], L * std::sin(yaw) * 10.0, 1e-9);
  EXPECT_EQ(s.output<Wrench>("contact").frame, 0.0);
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(s.step()) << s.plant()->failure_reason();
    ASSERT_TRUE(c.step()) << c.plant()->failure_reason();
  }
  const State& ss = s.output<State>("state");
  const State& sc = c.output<State>("state");
  EXPECT_LT(ss.v_WB_W[0], -0.02);  // pushed back out of the wall
  EXPECT_GT(ss.w_WB_B[2], 0.05);   // and turned
  EXPECT_NEAR(ss.v_WB_W[0], sc.v_WB_W[0], tol_rel * std::abs(sc.v_WB_W[0])) << integrator;
  EXPECT_NEAR(ss.w_WB_B[2], sc.w_WB_B[2], tol_rel * std::abs(sc.w_WB_B[2])) << integrator;
}

TEST(SimbodyPlant, WallContactAtTheStickTip) { wall_contact("semi_explicit_euler", 0.02); }
TEST(SimbodyPlant, WallContactAtTheStickTipRungeKutta3) { wall_contact("runge_kutta_3", 1e-4); }

// ---------------------------------------------------------------- noise

// Sensor noise from the shared generator: deterministic for a seed,
// different for another, never in state_true, with the configured
// deviations (sample deviation over 3 x 3000 draws within 5 % of the
// parameter: its own spread is 1/sqrt(2 N) = 0.7 %; deterministic for the
// seed, so it never flakes). That the two plants draw the same numbers in
// the executive is checked by tests/cross_validation_test.cpp (the harness
// names each instance after its plugin, and the stream seed depends on it).
std::vector<State> noisy_run(std::uint64_t seed, std::vector<State>* truth = nullptr) {
  HarnessOptions o = with_state(level_at(0, 0, 1));
  o.seed = seed;
  PluginHarness h("simbody",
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

TEST(SimbodyPlant, NoiseIsDeterministicPerSeed) {
  constexpr double kTolSigma = 0.05;
  std::vector<State> truth_a, truth_c;
  const std::vector<State> a = noisy_run(7, &truth_a);
  const std::vector<State> b = noisy_run(7);
  const std::vector<State> c = noisy_run(8, &truth_c);
  int differ = 0;
  double sp = 0, sv = 0, sw = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a[k].p_WB[i], b[k].p_WB[i]);
      ASSERT_EQ(truth_a[k].p_WB[i], truth_c[k].p_WB[i]);  // noise never feeds back
      if (a[k].p_WB[i] != c[k].p_WB[i]) ++differ;
      sp += std::pow(a[k].p_WB[i] - truth_a[k].p_WB[i], 2);
      sv += std::pow(a[k].v_WB_W[i] - truth_a[k].v_WB_W[i], 2);
      sw += std::pow(a[k].w_WB_B[i] - truth_a[k].w_WB_B[i], 2);
    }
  }
  EXPECT_EQ(differ, 3 * static_cast<int>(a.size()));
  const double n = 3.0 * a.size();
  EXPECT_NEAR(std::sqrt(sp / n), 0.01, kTolSigma * 0.01);
  EXPECT_NEAR(std::sqrt(sv / n), 0.03, kTolSigma * 0.03);
  EXPECT_NEAR(std::sqrt(sw / n), 0.04, kTolSigma * 0.04);
}

// ---------------------------------------------------------------- run-time

// A non-finite command entry keeps that actuator's previous command (the
// shared models' rule) and the run goes on; re-activation restarts the
// same trajectory bit for bit.
TEST(SimbodyPlant, NonFiniteCommandHeldAndReactivationRepeats) {
  PluginHarness h("simbody", "{}", with_state(level_at(0, 0, 1)));
  h.configure();
  const double omega_h = std::sqrt(kMass * kG / (4.0 * kKf));
  auto run = [&]() {
    set_command(h, omega_h, 0.0);
    h.activate(0.0);
    std::vector<double> trace;
    for (int k = 0; k < 400; ++k) {
      ActuatorCommand& c = h.input<ActuatorCommand>("actuator_cmd");
      c.omega[1] = k == 50 ? std::numeric_limits<double>::infinity() : omega_h * 1.01;
      c.alpha[3] = k == 60 ? std::numeric_limits<double>::quiet_NaN() : 0.2;
      EXPECT_TRUE(h.step()) << h.plant()->failure_reason();
      const State& s = h.output<State>("state");
      for (double v : s.p_WB) trace.push_back(v);
      for (double v : s.q_WB) trace.push_back(v);
    }
    return trace;
  };
  const std::vector<double> a = run();
  const std::vector<double> b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  for (double v : a) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NEAR(h.output<ActuatorState>("actuator_state").alpha[3], 0.2, 1e-3);
}

// A state that becomes non-finite (a huge external torque: the rate
// overflows within a few ticks) ends the advance with false and names the
// failure.
TEST(SimbodyPlant, NonFiniteStateFails) {
  PluginHarness h("simbody", "{start_at_hover: false}", with_state(level_at(0, 0, 1)));
  h.configure();
  set_command(h, 0.0, 0.0);
  h.activate(0.0);
  h.input<Wrench>("external_wrench").tau[0] = 1e308;
  h.input<Wrench>("external_wrench").frame = 0;
  bool failed = false;
  for (int k = 0; k < 10 && !failed; ++k) failed = !h.step();
  ASSERT_TRUE(failed);
  expect_contains(h.plant()->failure_reason(), "simbody plant at t = ");
}

// ---------------------------------------------------------------- refusals

TEST(SimbodyPlant, Refusals) {
  expect_contains(config_error("simbody", "{integrator: rk4}"),
                  "params.integrator: 'rk4' is not one of semi_explicit_euler, runge_kutta_2, "
                  "runge_kutta_3, runge_kutta_merson (parameter 'integrator' of plugin simbody)");
  expect_contains(config_error("simbody", "{steps_per_tick: 0}"), "steps_per_tick");
  expect_contains(config_error("simbody", "{rotor_omega_max: 1000}"),
                  "start_at_hover: the hover speed sqrt(m g / (4 k_f)) = 1411.5");
  expect_contains(config_error("simbody", "{arm_group_inertia: [1.8e-4, 1.7e-3, 1.5e-3]}"),
                  "arm_group_inertia");
  expect_contains(config_error("simbody", "{method: adams}"), "method");  // a cvode parameter
  expect_contains(config_error("simbody", "{contact_stiffness: -1}"), "contact_stiffness");
  HarnessOptions fast = vehicle_options();
  fast.base_rate_hz = 10000.0;
  expect_contains(config_error("simbody", "{servo_dead_time: 0.5}", fast),
                  "servo.dead_time = 0.5 s needs a delay line of 5002 samples");
  State bad = level_at(0, 0, 0);
  bad.q_WB[0] = 0.0;
  expect_contains(config_error("simbody", "{}", with_state(bad)),
                  "initial_state.q_WB = [0, 0, 0, 0] has norm 0: not a rotation");
  State nan = level_at(0, 0, 0);
  nan.v_WB_W[1] = std::numeric_limits<double>::quiet_NaN();
  expect_contains(config_error("simbody", "{}", with_state(nan)),
                  "initial_state.v_WB_W[1] = nan is not finite");
}

// ---------------------------------------------------------------- the model

// The multibody model on its own, with a tilt drive of its own: all four
// arm groups swing (alpha_i = A_i sin(w t), different amplitudes), rotors
// off, no gravity, base at rest. The total angular momentum about the CoM
// (Simbody's, of all five bodies) must stay what it was, whatever the arms
// do: the servo torques are internal. Each period the base receives exactly
// the arm groups' change of momentum (the prescribed acceleration is the
// mean over the period); what is left is the integrator's error in the
// base's own rotation and the reset of the tilt angle at each period's start
// (the inertia moves by the integrator's tilt error). Measured over 2 s:
// 1.8e-9 N m s for semi-explicit Euler, 3.3e-12 for RungeKutta3, that is
// 1.6e-6 and 2.9e-9 of the arms' momentum scale J_a A w = 1.1e-3 N m s;
// tolerances about twice that. (Prescribing alpha''(t) pointwise instead,
// the first version, lost 0.6 % of it per half swing with semi-explicit Euler.)
struct SwingDrive final : simbody_plant::Drive {
  void rotors(double, double* thrust, double* drag) const noexcept override {
    for (int i = 0; i < 4; ++i) thrust[i] = drag[i] = 0.0;
  }
  void tilt(int i, double t, double& alpha, double& alpha_dot) const noexcept override {
    const double amp = 0.2 + 0.1 * i;
    alpha = amp * std::sin(kW * t);
    alpha_dot = amp * kW * std::cos(kW * t);
  }
  void base_loads(double, const simbody_plant::BodyKinematics&,
                  simbody_plant::BaseLoads& out) const noexcept override {
    std::memset(&out, 0, sizeof(out));
  }
  static constexpr double kW = 2.0 * std::numbers::pi * 2.0;  // rad/s
};

double swing_momentum_drift(simbody_plant::IntegratorKind kind, double* L0_norm) {
  SwingDrive drive;
  simbody_plant::VehicleModelConfig config;
  config.gravity = 0.0;
  simbody_plant::SolverConfig solver;
  solver.integrator = kind;
  simbody_plant::VehicleModel model(config, solver, drive);
  simbody_plant::BodyState x0{};
  x0.q_WB[0] = 1.0;
  model.reset(0.0, x0);
  double L0[3], P0[3];
  model.central_momentum(L0, P0);
  *L0_norm = std::hypot(L0[0], L0[1], L0[2]);
  const double zero[4] = {0, 0, 0, 0};
  double drift = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    model.begin_period(k * kDt, zero, zero);
    EXPECT_TRUE(model.advance_to(k * kDt)) << model.last_error();
    double L[3], P[3];
    model.central_momentum(L, P);
    drift = std::max(drift, std::hypot(L[0] - L0[0], L[1] - L0[1], L[2] - L0[2]));
    EXPECT_LT(std::hypot(P[0], P[1], P[2]), 1e-12);  // the CoM does not move either
  }
  double alpha[4], alpha_dot[4];
  model.tilt_joints(alpha, alpha_dot);
  double a_exp = 0, ad_exp = 0;
  drive.tilt(3, 2000 * kDt, a_exp, ad_exp);
  EXPECT_NEAR(alpha_dot[3], ad_exp, 1e-9);  // the rate ends each period exact
  double omega_cmd[4], alpha_cmd[4], udot[4];
  model.period_variable(omega_cmd, alpha_cmd, udot);
  EXPECT_NE(udot[3], 0.0);  // the State holds the period's tilt acceleration
  return drift;
}

TEST(SimbodyVehicleModel, SwingingArmsKeepTheTotalAngularMomentum) {
  // Scale: the arms' own momentum J_a A w = 1.8e-4 * 0.5 * 12.6 = 1.1e-3 N m s.
  const double scale = kArmAlong * 0.5 * SwingDrive::kW;
  double l0 = 0;
  const double see = swing_momentum_drift(simbody_plant::IntegratorKind::kSemiExplicitEuler, &l0);
  EXPECT_LT(see, 3.5e-6 * scale);
  const double rk3 = swing_momentum_drift(simbody_plant::IntegratorKind::kRungeKutta3, &l0);
  EXPECT_LT(rk3, 6e-9 * scale);
  EXPECT_GT(l0, 0.1 * scale);  // the arms start swinging: there is momentum to keep
}

// Building refuses bad numbers with the value in the message.
TEST(SimbodyVehicleModel, Refusals) {
  SwingDrive drive;
  simbody_plant::VehicleModelConfig config;
  config.base_mass = -1.0;
  try {
    simbody_plant::VehicleModel model(config, simbody_plant::SolverConfig{}, drive);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    expect_contains(e.what(), "body_mass = -1 kg must be finite and > 0");
  }
}

}  // namespace
}  // namespace omniexec
