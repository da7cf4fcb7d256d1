// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "omni_static" allocator through the real loader
// (PluginHarness) with the real vehicle file: the commanded wrench is
// reproduced by the actuators it allocates, what each damping constant of
// eq. 4 really does (the rank issue), saturation and its counting,
// non-finite input, refusals, hover.
//
//   w = A^v F_v + A^l F_l,  F_v,i = k_f omega_i^2 cos alpha_i,  F_l,i = k_f omega_i^2 sin alpha_i.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec {
namespace {

using omniquad::kRotors;
using omniquad::Vec4;
using omniquad::Vec6;
using omniexec::HarnessOptions;
using omniexec::PluginHarness;

// Wrench reproduction: wrenches of ~25 N through a few 4x4 products, sqrt,
// atan2, cos and sin: rounding is ~1e-14; kTol leaves four orders of room.
constexpr double kTol = 1e-9;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;  // m/s^2, the hover wrench's gravity
// The vehicle file's numbers (vehicle_test checks VehicleParams{} equals the file).
const omniquad::VehicleParams kVehicle{};
constexpr double kR = 0.235;   // m, arm length
constexpr double kKm = 0.05;   // m, drag constant

HarnessOptions with_vehicle() {
  HarnessOptions o;
  o.vehicle_file = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
  return o;
}

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("omni_static", params_yaml, with_vehicle());
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

Vec6 wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Vec6 w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

/// Write w (frame B) into the allocator's input, step once, return the command.
const ActuatorCommand& allocate(PluginHarness& h, const Vec6& w) {
  Wrench& in = h.input<Wrench>("wrench_cmd");
  for (int k = 0; k < 3; ++k) {
    in.f[k] = w[k];
    in.tau[k] = w[3 + k];
  }
  in.frame = 1.0;
  EXPECT_TRUE(h.step());
  return h.output<ActuatorCommand>("actuator_cmd");
}

/// The wrench the commanded actuators make (omniquad::wrench_from_actuators).
Vec6 produced(const ActuatorCommand& c) {
  return omniquad::wrench_from_actuators(kVehicle, c.omega, c.alpha);
}

/// The vertical and lateral force of each rotor from the command.
void split(const ActuatorCommand& c, Vec4& f_v, Vec4& f_l) {
  for (int i = 0; i < kRotors; ++i) {
    const double f = kVehicle.rotor.k_f * c.omega[i] * c.omega[i];
    f_v[i] = f * std::cos(c.alpha[i]);
    f_l[i] = f * std::sin(c.alpha[i]);
  }
}

/// Wrench contributions A^l F_l and A^v F_v of a command.
Vec6 lateral_part(const ActuatorCommand& c) {
  Vec4 f_v;
  Vec4 f_l;
  split(c, f_v, f_l);
  return omniquad::lateral_matrix(kVehicle) * f_l;
}
Vec6 vertical_part(const ActuatorCommand& c) {
  Vec4 f_v;
  Vec4 f_l;
  split(c, f_v, f_l);
  return omniquad::vertical_matrix(kVehicle) * f_v;
}

double max_abs(const Vec6& v) { return v.cwiseAbs().maxCoeff(); }

/// Uniform in [lo, hi) from the raw engine output (53 bits): independent
/// of the standard library's distribution code.
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

TEST(OmniStatic, DescriptorAndPorts) {
  PluginHarness h("omni_static", "{}", with_vehicle());
  EXPECT_STREQ(h.descriptor().name, "omni_static");
  EXPECT_STREQ(h.descriptor().category, "allocator");
  EXPECT_STREQ(h.descriptor().version, "1.0.0");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "wrench_cmd");
  EXPECT_EQ(in[0].type, SignalType::Wrench);
  EXPECT_FALSE(in[0].optional);
  EXPECT_EQ(in[1].name, "disarm");
  EXPECT_EQ(in[1].type, SignalType::Scalar);
  EXPECT_TRUE(in[1].optional);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "actuator_cmd");
  EXPECT_EQ(out[0].type, SignalType::ActuatorCommand);
  int tunable = 0;
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    const bool k = p.name == "k_roll" || p.name == "k_pitch" || p.name == "k_yaw";
    EXPECT_EQ(p.tunable, k) << p.name;
    tunable += p.tunable ? 1 : 0;
  }
  EXPECT_EQ(tunable, 3);
  h.configure();
  h.activate();
  const ActuatorCommand& c = h.output<ActuatorCommand>("actuator_cmd");
  EXPECT_EQ(c.count, 4.0);
}

// For random wrenches in a box the vehicle can make in every mode
// (|Fx|, |Fy| <= 3 N, Fz in [14, 26] N, |Mx|, |My| <= 0.5 N m, |Mz| <= 0.4 N m:
// the largest rotor thrust needed is about 10.3 N of 12.5 N even with
// k_yaw = 0, yaw from drag only), the commanded actuators reproduce the
// wrench: wrench_from_actuators(omega, alpha) = w within kTol.
TEST(OmniStatic, ReproducesFeasibleWrenches) {
  const char* configs[] = {
      "{mode: damped}",
      "{mode: damped, k_roll: 1, k_pitch: 1, k_yaw: 0}",
      "{mode: damped, k_roll: 0.3, k_pitch: 0.7, k_yaw: 0.5}",
      "{mode: pinv}",
  };
  for (const char* config : configs) {
    PluginHarness h("omni_static", config, with_vehicle());
    h.configure();
    h.activate();
    std::mt19937_64 rng(7);
    double worst = 0.0;
    for (int trial = 0; trial < 500; ++trial) {
      const Vec6 w = wrench(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, 14, 26),
                            uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5),
                            uniform(rng, -0.4, 0.4));
      const ActuatorCommand& c = allocate(h, w);
      ASSERT_EQ(c.saturated, 0.0) << config << " trial " << trial;
      worst = std::max(worst, max_abs(produced(c) - w));
    }
    EXPECT_LT(worst, kTol) << config;
    EXPECT_EQ(h.output<ActuatorCommand>("actuator_cmd").unreachable_count, 0.0);
  }
}

// Eq. 4 for yaw: the lateral forces make k_yaw Mz, the vertical forces'
// drag differential the rest, (1 - k_yaw) Mz. Changed at run time through
// set_param (the matrices stay; only the gain changes).
TEST(OmniStatic, KYawMovesYawBetweenLateralAndVertical) {
  PluginHarness h("omni_static", "{mode: damped}", with_vehicle());
  h.configure();
  h.activate();
  const Vec6 w = wrench(1.0, -0.5, 21.0, 0.2, -0.3, 0.6);
  for (double k_yaw : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    ASSERT_TRUE(h.set_param("k_yaw", k_yaw));
    const ActuatorCommand& c = allocate(h, w);
    ASSERT_EQ(c.saturated, 0.0);
    EXPECT_LT(max_abs(produced(c) - w), kTol) << k_yaw;
    EXPECT_NEAR(lateral_part(c)[5], k_yaw * w[5], kTol) << k_yaw;
    EXPECT_NEAR(vertical_part(c)[5], (1.0 - k_yaw) * w[5], kTol) << k_yaw;
  }
}

// The rank issue, mode damped: A^l's roll row is -k_m times its Fy row and
// its pitch row -k_m times its Fx row, so with the lateral force held
// exact the lateral forces' roll and pitch moments are fixed,
// -k_m Fy and -k_m Fx (the vertical forces make the rest). k_roll and
// k_pitch therefore change nothing at all.
TEST(OmniStatic, KRollAndKPitchCannotActInDampedMode) {
  const Vec6 w = wrench(2.0, -1.5, 20.0, 0.4, -0.3, 0.2);
  PluginHarness h("omni_static", "{mode: damped, k_roll: 0, k_pitch: 0}", with_vehicle());
  h.configure();
  h.activate();
  const ActuatorCommand base = allocate(h, w);
  EXPECT_NEAR(lateral_part(base)[3], -kKm * w[1], kTol);
  EXPECT_NEAR(lateral_part(base)[4], -kKm * w[0], kTol);
  EXPECT_NEAR(vertical_part(base)[3], w[3] + kKm * w[1], kTol);
  EXPECT_NEAR(vertical_part(base)[4], w[4] + kKm * w[0], kTol);
  for (auto [k_roll, k_pitch] : {std::pair{1.0, 1.0}, std::pair{0.5, 0.2}, std::pair{1.0, 0.0}}) {
    ASSERT_TRUE(h.set_param("k_roll", k_roll));
    ASSERT_TRUE(h.set_param("k_pitch", k_pitch));
    const ActuatorCommand& c = allocate(h, w);
    for (int i = 0; i < kRotors; ++i) {
      EXPECT_NEAR(c.omega[i], base.omega[i], 1e-9) << k_roll << " " << k_pitch;
      EXPECT_NEAR(c.alpha[i], base.alpha[i], 1e-12) << k_roll << " " << k_pitch;
    }
  }
}

// Mode damped_lsq, eq. 4 as the plain formula
//   F_l = pinv(A^l rows Fx Fy Mx My Mz) [Fx; Fy; k_roll Mx; k_pitch My; k_yaw Mz].
// The Fx, Fy and Mz rows of A^l are orthogonal, and the roll row is -k_m
// times the Fy row, so the least squares splits: the lateral Fy it makes
// minimises (u - Fy)^2 + (-k_m u - k_roll Mx)^2, i.e.
//   Fy_made = (Fy - k_m k_roll Mx) / (1 + k_m^2),  Fx_made = (Fx - k_m k_pitch My) / (1 + k_m^2),
// and the lateral roll moment is -k_m Fy_made. So k_roll = 1 moves only
// k_m^2 / (1 + k_m^2) = 0.25 % of the roll moment to the lateral forces while
// changing the lateral force by k_m Mx / (1 + k_m^2) ~ 5 % of Mx (N per N m);
// even k = 0 loses k_m^2 / (1 + k_m^2) of the lateral force. The vertical
// forces still make Fz and the three moments exactly.
TEST(OmniStatic, DampedLsqTradesLateralForceForRollAndPitch) {
  const Vec6 w = wrench(2.0, -1.5, 20.0, 0.4, -0.3, 0.2);
  const double d = 1.0 + kKm * kKm;
  PluginHarness h("omni_static", "{mode: damped_lsq}", with_vehicle());
  h.configure();
  h.activate();
  for (auto [k_roll, k_pitch] : {std::pair{0.0, 0.0}, std::pair{1.0, 0.0}, std::pair{0.0, 1.0},
                                  std::pair{0.6, 0.3}}) {
    ASSERT_TRUE(h.set_param("k_roll", k_roll));
    ASSERT_TRUE(h.set_param("k_pitch", k_pitch));
    const ActuatorCommand& c = allocate(h, w);
    ASSERT_EQ(c.saturated, 0.0);
    const Vec6 made = produced(c);
    const double fy = (w[1] - kKm * k_roll * w[3]) / d;
    const double fx = (w[0] - kKm * k_pitch * w[4]) / d;
    EXPECT_NEAR(made[0], fx, kTol) << k_roll << " " << k_pitch;
    EXPECT_NEAR(made[1], fy, kTol) << k_roll << " " << k_pitch;
    for (int k = 2; k < 6; ++k) EXPECT_NEAR(made[k], w[k], kTol) << k;
    EXPECT_NEAR(lateral_part(c)[3], -kKm * fy, kTol);
    EXPECT_NEAR(lateral_part(c)[4], -kKm * fx, kTol);
    EXPECT_NEAR(lateral_part(c)[5], 1.0 * w[5], kTol);  // k_yaw = 1 (default) still exact
  }
}

// Mode pinv: the Mz row of [A^v A^l] is orthogonal to the others, so the
// minimum-norm solution splits yaw in the ratio of the squared lever arms:
// lateral share r^2 / (r^2 + k_m^2) = 0.055225 / 0.057725 = 0.9567. In fact
// pinv is exactly damped with k_yaw = r^2 / (r^2 + k_m^2): both make the
// same Fx, Fy, lateral Mz with a minimum-norm F_l, and F_v follows.
TEST(OmniStatic, PinvIsDampedWithTheLeverArmYawShare) {
  const double share = kR * kR / (kR * kR + kKm * kKm);
  EXPECT_NEAR(share, 0.9567, 1e-4);
  PluginHarness pinv("omni_static", "{mode: pinv}", with_vehicle());
  PluginHarness damped("omni_static", "{mode: damped, k_yaw: " + std::to_string(share) + "}",
                       with_vehicle());
  for (PluginHarness* h : {&pinv, &damped}) {
    h->configure();
    h->activate();
  }
  ASSERT_TRUE(damped.set_param("k_yaw", share));  // exact, not the printed value
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec6 w = wrench(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, 14, 26),
                          uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5),
                          uniform(rng, -0.4, 0.4));
    const ActuatorCommand a = allocate(pinv, w);
    const ActuatorCommand& b = allocate(damped, w);
    EXPECT_NEAR(lateral_part(a)[5], share * w[5], kTol);
    for (int i = 0; i < kRotors; ++i) {
      EXPECT_NEAR(a.omega[i], b.omega[i], 1e-8) << trial;
      EXPECT_NEAR(a.alpha[i], b.alpha[i], 1e-11) << trial;
    }
  }
}

// Rotor speed saturation: 60 N on z is beyond 4 k_f omega_max^2 = 50 N.
// The command is clipped (all four at omega_max), flagged, counted; the
// count is cumulative and activate() clears it.
TEST(OmniStatic, SaturationIsFlaggedAndCounted) {
  PluginHarness h("omni_static", "{}", with_vehicle());
  h.configure();
  h.activate();
  const ActuatorCommand& c = allocate(h, wrench(0, 0, 60, 0, 0, 0));
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 1.0);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], kVehicle.rotor.omega_max);
    EXPECT_EQ(c.alpha[i], 0.0);
  }
  allocate(h, wrench(0, 0, 2.1 * kG, 0, 0, 0));
  EXPECT_EQ(c.saturated, 0.0);
  EXPECT_EQ(c.unreachable_count, 1.0);
  // Yaw beyond the paper's 10.3 N m envelope.
  allocate(h, wrench(0, 0, 2.1 * kG, 0, 0, 15.0));
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 2.0);
  // Exactly on the limit (four vertical rotors at full speed): not clipped.
  allocate(h, wrench(0, 0, 4 * kVehicle.rotor.max_thrust(), 0, 0, 0));
  EXPECT_EQ(c.saturated, 0.0);
  EXPECT_EQ(c.unreachable_count, 2.0);
  h.activate();
  EXPECT_EQ(c.unreachable_count, 0.0);
  EXPECT_EQ(c.saturated, 0.0);
}

// Tilt saturation with a servo range of [-0.5, 0.5] rad: 10 N along x with
// hover thrust needs F_l,i = 10 / (4 sin 45) = 3.54 N against F_v,i = 5.15 N,
// |alpha| = atan(3.54 / 5.15) = 0.60 rad: clipped to 0.5 and flagged.
TEST(OmniStatic, TiltSaturation) {
  PluginHarness h("omni_static", "{servo_alpha_min: -0.5, servo_alpha_max: 0.5}", with_vehicle());
  h.configure();
  h.activate();
  const ActuatorCommand& c = allocate(h, wrench(10, 0, 2.1 * kG, 0, 0, 0));
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 1.0);
  for (int i = 0; i < kRotors; ++i) EXPECT_EQ(std::abs(c.alpha[i]), 0.5) << i;
  // 2 N fits: |alpha| = atan(0.707 / 5.15) = 0.136 rad.
  allocate(h, wrench(2, 0, 2.1 * kG, 0, 0, 0));
  EXPECT_EQ(c.saturated, 0.0);
  EXPECT_LT(max_abs(produced(c) - wrench(2, 0, 2.1 * kG, 0, 0, 0)), kTol);
}

// A tilt outside the servo range but inside it after +-2 pi is wrapped, not
// clipped: with the range [0, 6.28] rad the negative tilts of a lateral
// force become alpha + 2 pi, and the wrench is still made.
TEST(OmniStatic, TiltIsWrappedIntoTheServoRange) {
  PluginHarness h("omni_static", "{servo_alpha_min: 0, servo_alpha_max: 6.28}", with_vehicle());
  h.configure();
  h.activate();
  const Vec6 w = wrench(3, 1, 2.1 * kG, 0, 0, 0.3);
  const ActuatorCommand& c = allocate(h, w);
  EXPECT_EQ(c.saturated, 0.0);
  int wrapped = 0;
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_GE(c.alpha[i], 0.0);
    EXPECT_LE(c.alpha[i], 6.28);
    wrapped += c.alpha[i] > kPi ? 1 : 0;
  }
  EXPECT_GT(wrapped, 0);
  EXPECT_LT(max_abs(produced(c) - w), kTol);
}

// A non-finite command (or one not expressed in B) is not used: the last
// good command is held (rotors at omega_min = 0 and tilts zero before any),
// flagged saturated and counted in unreachable_count.
TEST(OmniStatic, NonFiniteInputHoldsTheLastGoodCommand) {
  PluginHarness h("omni_static", "{}", with_vehicle());
  h.configure();
  h.activate();
  const ActuatorCommand& c = allocate(h, wrench(std::nan(""), 0, 20, 0, 0, 0));
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 1.0);
  EXPECT_EQ(c.count, 4.0);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], 0.0);
    EXPECT_EQ(c.alpha[i], 0.0);
  }
  const Vec6 good = wrench(1, -1, 21, 0.1, 0.1, 0.1);
  const ActuatorCommand held = allocate(h, good);
  EXPECT_EQ(held.saturated, 0.0);
  EXPECT_EQ(held.unreachable_count, 1.0);
  allocate(h, wrench(1, -1, 21, 0.1, std::numeric_limits<double>::infinity(), 0.1));
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 2.0);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], held.omega[i]);
    EXPECT_EQ(c.alpha[i], held.alpha[i]);
  }
  // A wrench in W (frame 0) cannot be allocated without the attitude: refused.
  Wrench& in = h.input<Wrench>("wrench_cmd");
  in.frame = 0.0;
  in.tau[1] = 0.1;
  ASSERT_TRUE(h.step());
  EXPECT_EQ(c.saturated, 1.0);
  EXPECT_EQ(c.unreachable_count, 3.0);
  EXPECT_EQ(c.omega[0], held.omega[0]);
  // And it recovers with the next good command.
  allocate(h, good);
  EXPECT_EQ(c.saturated, 0.0);
  EXPECT_LT(max_abs(produced(c) - good), kTol);
}

TEST(OmniStatic, RefusesBadParameters) {
  EXPECT_EQ(config_error("{}"), "<no error>");
  std::string e = config_error("{k_roll: 1.5}");
  expect_contains(e, "1.5 is outside [0, 1] (parameter 'k_roll' of plugin omni_static");
  e = config_error("{k_yaw: -0.1}");
  expect_contains(e, "-0.1 is outside [0, 1] (parameter 'k_yaw' of plugin omni_static");
  e = config_error("{mode: lsq}");
  expect_contains(e, "'lsq' is not one of damped, damped_lsq, pinv (parameter 'mode' of plugin omni_static)");
  // Vehicles the allocator cannot serve: no drag (k_m = 0) or equal spins
  // leave the vertical forces without yaw.
  e = config_error("{rotor_k_m: 0}");
  expect_contains(e, "A^v (rows Fz, Mx, My, Mz) has rank 3 < 4");
  e = config_error("{arm_spin: [1, 1, 1, 1]}");
  expect_contains(e, "has rank 3 < 4");
  e = config_error("{mode: pinv, arm_angles_deg: [0, 0, 180, 180]}");
  expect_contains(e, "rank");
  // Vehicle parameters are checked by the shared reader.
  e = config_error("{rotor_omega_min: 3000}");
  expect_contains(e, "rotor_omega_min = 3000 rad/s must be < rotor_omega_max = 2199.17 rad/s");
}

TEST(OmniStatic, SetParamRefusals) {
  PluginHarness h("omni_static", "{k_yaw: 0.5}", with_vehicle());
  h.configure();
  h.activate();
  // The executive checks name, tunability and range first (as a timeline
  // `param` event does) ...
  auto refusal = [&](const char* name, double value) -> std::string {
    try {
      h.set_param(name, value);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "<no error>";
  };
  expect_contains(refusal("k_yaw", 1.5),
                  "1.5 is outside [0, 1] (parameter 'k_yaw' of plugin omni_static)");
  expect_contains(refusal("mode", 0.0), "parameter 'mode' of plugin omni_static is not tunable");
  expect_contains(refusal("rotor_k_f", 3e-6),
                  "parameter 'rotor_k_f' of plugin omni_static is not tunable");
  // ... and the plugin refuses on its own too.
  Task& task = *h.task();
  EXPECT_FALSE(task.set_param("k_yaw", 1.5));
  EXPECT_FALSE(task.set_param("k_yaw", -0.1));
  EXPECT_FALSE(task.set_param("k_yaw", std::nan("")));
  EXPECT_FALSE(task.set_param("k_roll", std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(task.set_param("mode", 0.0));
  EXPECT_FALSE(task.set_param("rotor_k_f", 3e-6));
  // The refused values changed nothing: k_yaw is still 0.5.
  const Vec6 w = wrench(0, 0, 21, 0, 0, 0.4);
  const ActuatorCommand& c = allocate(h, w);
  EXPECT_NEAR(lateral_part(c)[5], 0.5 * w[5], kTol);
  EXPECT_TRUE(h.set_param("k_yaw", 0.0));
  EXPECT_TRUE(h.set_param("k_yaw", 1.0));
}

// Hover wrench (0, 0, m g, 0, 0, 0), m = 2.1 kg: four equal speeds
// omega_h = sqrt(m g / (4 k_f)) = 1411.5 rad/s and zero tilts, in every
// mode. omega_h / omega_max = sqrt(20.601 N / 50.0075 N) = 0.642 (README).
TEST(OmniStatic, HoverGivesFourEqualSpeedsAndZeroTilt) {
  const double omega_h = std::sqrt(2.1 * kG / (4.0 * kVehicle.rotor.k_f));
  EXPECT_NEAR(omega_h / kVehicle.rotor.omega_max, 0.642, 5e-4);
  for (const char* config : {"{mode: damped}", "{mode: damped, k_yaw: 0}", "{mode: damped_lsq}",
                             "{mode: pinv}"}) {
    PluginHarness h("omni_static", config, with_vehicle());
    h.configure();
    h.activate();
    const ActuatorCommand& c = allocate(h, wrench(0, 0, 2.1 * kG, 0, 0, 0));
    EXPECT_EQ(c.saturated, 0.0) << config;
    for (int i = 0; i < kRotors; ++i) {
      EXPECT_NEAR(c.omega[i], omega_h, 1e-9 * omega_h) << config << " rotor " << i;
      EXPECT_NEAR(c.alpha[i], 0.0, 1e-12) << config << " rotor " << i;
    }
    ::testing::Test::RecordProperty("hover_fraction", std::to_string(c.omega[0] / 2199.17));
  }
}

// disarm >= 0.5: rotors at omega_min (0), tilts at zero, whatever is
// asked; back to 0: the command again.
TEST(OmniStatic, TheDisarmInputStopsTheRotors) {
  PluginHarness h("omni_static", "{}", with_vehicle());
  h.configure();
  h.activate();
  const Vec6 w = wrench(2, 0, 2.1 * kG, 0, 0, 0.2);
  const ActuatorCommand flying = allocate(h, w);
  EXPECT_GT(flying.omega[0], 1000.0);
  h.input<Scalar>("disarm").value = 1.0;
  const ActuatorCommand& c = allocate(h, w);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], kVehicle.rotor.omega_min) << i;
    EXPECT_EQ(c.alpha[i], 0.0) << i;
  }
  EXPECT_EQ(c.saturated, 0.0);
  h.input<Scalar>("disarm").value = 0.0;
  EXPECT_EQ(allocate(h, w).omega[0], flying.omega[0]);
}

}  // namespace
}  // namespace omniexec
