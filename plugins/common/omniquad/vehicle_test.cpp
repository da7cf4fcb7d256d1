// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the shared omniquad model: the vehicle parameters read from the
// real vehicle file through the scenario loader's validator, their
// refusals, mass properties by hand (parallel-axis theorem), rotor
// positions, the allocation matrices' columns as DESIGN.md writes them, and
//   [F; M] = sum_i [ f_i n_i ; p_i x f_i n_i + s_i k_m f_i n_i ] = A^v F_v + A^l F_l.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>

#include "omniquad/vehicle.hpp"
#include "params.hpp"  // omniexec_internal: the scenario loader's parameter validator
#include "yaml_reader.hpp"

namespace omniquad {
namespace {

using omniexec::ConfigError;
using omniexec::ParamSet;
using omniexec::PluginSpec;

constexpr const char* kVehicleFile = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
constexpr double kPi = std::numbers::pi;

/// Validate `overrides` (a YAML map of parameter values, as a scenario gives
/// them) against the declared vehicle parameters, the vehicle file filling
/// in the rest when `with_file`, exactly as the executive does.
ParamSet validate(const PluginSpec& spec, const std::string& overrides, bool with_file = true) {
  static const omniexec::ConfigNode vehicle = omniexec::load_config_file(kVehicleFile, "vehicle file");
  return omniexec::validate_params(spec, "vehicle_test", omniexec::parse_config_text(overrides, "params", "params"),
                                   with_file ? &vehicle : nullptr);
}

PluginSpec all_params(unsigned groups = kAll) {
  PluginSpec spec;
  declare_vehicle_params(spec, groups);
  return spec;
}

VehicleParams file_vehicle() {
  static const PluginSpec spec = all_params();
  return read_vehicle_params(validate(spec, "{}"), kAll);
}

std::string refusal(const std::string& overrides) {
  static const PluginSpec spec = all_params();
  try {
    read_vehicle_params(validate(spec, overrides), kAll);
  } catch (const ConfigError& e) {  // values that do not go together (the reader)
    return e.what();
  } catch (const omniexec::ScenarioError& e) {  // a value outside its declaration (the validator)
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

/// Uniform in [lo, hi) from the raw 64-bit engine output (53 bits), so the
/// numbers do not depend on the standard library's distribution code.
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

TEST(Vehicle, EveryParameterHasUnitDocAndVehicleKey) {
  const PluginSpec spec = all_params();
  ASSERT_EQ(spec.params().size(), 19u);
  for (const auto& p : spec.params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    EXPECT_FALSE(p.vehicle_key.empty()) << p.name;
    EXPECT_TRUE(p.has_default) << p.name;
    EXPECT_FALSE(p.tunable) << p.name;
  }
  // Groups declare only their own parameters.
  const PluginSpec rotor = all_params(kRotor);
  ASSERT_EQ(rotor.params().size(), 6u);
  for (const auto& p : rotor.params()) EXPECT_EQ(p.name.rfind("rotor_", 0), 0u) << p.name;
  const PluginSpec servo = all_params(kServo);
  ASSERT_EQ(servo.params().size(), 5u);
  const PluginSpec geometry = all_params(kGeometry);
  ASSERT_EQ(geometry.params().size(), 3u);
  const PluginSpec mass = all_params(kMassProperties);
  ASSERT_EQ(mass.params().size(), 5u);
}

// Every declared key exists in the vehicle file (the value comes from the
// file, not from the default), and the values are the file's numbers.
TEST(Vehicle, ReadsEveryKeyFromTheVehicleFile) {
  const PluginSpec spec = all_params();
  const ParamSet set = validate(spec, "{}");
  for (const auto& p : spec.params()) {
    EXPECT_EQ(set.where(p.name).rfind("vehicle ", 0), 0u)
        << p.name << " (key " << p.vehicle_key << ") came from " << set.where(p.name);
  }
  const VehicleParams v = read_vehicle_params(set, kAll);
  EXPECT_EQ(v.body_mass, 1.3);
  EXPECT_EQ(v.body_inertia, Vec3(0.088, 0.102, 0.104));
  EXPECT_EQ(v.arm_length, 0.235);
  EXPECT_EQ(v.arm_group_mass, 0.2);
  EXPECT_EQ(v.arm_group_com, 0.12);
  EXPECT_EQ(v.arm_group_inertia, Vec3(1.8e-4, 1.7e-3, 1.6e-3));
  EXPECT_EQ(v.arm_angle[0], 45.0 * (kPi / 180.0));
  EXPECT_EQ(v.arm_angle[1], -45.0 * (kPi / 180.0));
  EXPECT_EQ(v.arm_angle[2], -135.0 * (kPi / 180.0));
  EXPECT_EQ(v.arm_angle[3], 135.0 * (kPi / 180.0));
  EXPECT_EQ(v.spin[0], 1.0);
  EXPECT_EQ(v.spin[1], -1.0);
  EXPECT_EQ(v.spin[2], 1.0);
  EXPECT_EQ(v.spin[3], -1.0);
  EXPECT_EQ(v.rotor.k_f, 2.585e-6);
  EXPECT_EQ(v.rotor.k_m, 0.05);
  EXPECT_EQ(v.rotor.omega_min, 0.0);
  EXPECT_EQ(v.rotor.omega_max, 2199.17);
  EXPECT_EQ(v.rotor.tau_up, 0.0125);
  EXPECT_EQ(v.rotor.tau_down, 0.025);
  EXPECT_EQ(v.servo.alpha_min, -3.14159);
  EXPECT_EQ(v.servo.alpha_max, 3.14159);
  EXPECT_EQ(v.servo.dead_time, 0.005);
  EXPECT_EQ(v.servo.rate_limit, 6.5);
  EXPECT_EQ(v.servo.time_constant, 0.03);
}

// The declared defaults (and VehicleParams{}) are the vehicle file's numbers.
TEST(Vehicle, DefaultsEqualTheVehicleFile) {
  const PluginSpec spec = all_params();
  const VehicleParams d = read_vehicle_params(validate(spec, "{}", false), kAll);
  const VehicleParams f = file_vehicle();
  const VehicleParams s;  // struct defaults
  for (const VehicleParams* v : {&d, &s}) {
    EXPECT_EQ(v->body_mass, f.body_mass);
    EXPECT_EQ(v->body_inertia, f.body_inertia);
    EXPECT_EQ(v->arm_angle, f.arm_angle);
    EXPECT_EQ(v->arm_length, f.arm_length);
    EXPECT_EQ(v->spin, f.spin);
    EXPECT_EQ(v->arm_group_mass, f.arm_group_mass);
    EXPECT_EQ(v->arm_group_com, f.arm_group_com);
    EXPECT_EQ(v->arm_group_inertia, f.arm_group_inertia);
    EXPECT_EQ(v->rotor.k_f, f.rotor.k_f);
    EXPECT_EQ(v->rotor.k_m, f.rotor.k_m);
    EXPECT_EQ(v->rotor.omega_min, f.rotor.omega_min);
    EXPECT_EQ(v->rotor.omega_max, f.rotor.omega_max);
    EXPECT_EQ(v->rotor.tau_up, f.rotor.tau_up);
    EXPECT_EQ(v->rotor.tau_down, f.rotor.tau_down);
    EXPECT_EQ(v->servo.alpha_min, f.servo.alpha_min);
    EXPECT_EQ(v->servo.alpha_max, f.servo.alpha_max);
    EXPECT_EQ(v->servo.dead_time, f.servo.dead_time);
    EXPECT_EQ(v->servo.rate_limit, f.servo.rate_limit);
    EXPECT_EQ(v->servo.time_constant, f.servo.time_constant);
  }
}

// A scenario value overrides the file; groups not read keep the defaults.
TEST(Vehicle, ScenarioOverridesAndGroups) {
  const PluginSpec spec = all_params(kRotor);
  const VehicleParams v = read_vehicle_params(validate(spec, "{rotor_k_f: 3e-6}"), kRotor);
  EXPECT_EQ(v.rotor.k_f, 3e-6);
  EXPECT_EQ(v.rotor.omega_max, 2199.17);
  EXPECT_EQ(v.body_mass, VehicleParams{}.body_mass);
}

TEST(Vehicle, TotalMassIs2p1Kg) {
  constexpr double kTol = 1e-12;
  // 1.3 kg base + 4 x 0.2 kg arm groups.
  EXPECT_NEAR(file_vehicle().total_mass(), 2.1, kTol);
}

// By hand, arm i at theta = +-45, +-135 deg, arm axes a = (c, s, 0),
// across b = (-s, c, 0), up z; c^2 = s^2 = 1/2, so per arm group
//   R diag(Ia, Ic, Iu) R^T: xx = yy = (Ia + Ic)/2, zz = Iu, xy = +-(Ia - Ic)/2,
//   m (|c|^2 I - c c^T), c = d a: xx = yy = m d^2/2, zz = m d^2, xy = -+m d^2/2,
// and the xy terms cancel over the four arms (c s = +1/2, -1/2, +1/2, -1/2).
// With Ia = 1.8e-4, Ic = 1.7e-3, Iu = 1.6e-3, m = 0.2, d = 0.12 (m d^2 = 2.88e-3):
//   Jxx = 0.088 + 4 (0.94e-3 + 1.44e-3) = 0.09752
//   Jyy = 0.102 + 4 (0.94e-3 + 1.44e-3) = 0.11152
//   Jzz = 0.104 + 4 (1.6e-3 + 2.88e-3)  = 0.12192
// scenarios/vehicles/omniquad_sitl.yaml (the authors' SITL model) passes
// every check of the reader, and gives the SITL figures: 3.0933 kg,
// r = 0.2475 m, 11.9 N per rotor at omega_max; its repaired arm inertia
// keeps the triangle inequality with 8e-5 kg m^2 to spare, the file's
// original one does not.
TEST(Vehicle, TheSitlVehicleFileReadsWithItsFigures) {
  const omniexec::ConfigNode sitl =
      omniexec::load_config_file(OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad_sitl.yaml", "vehicle file");
  const PluginSpec spec = all_params();
  const VehicleParams v = read_vehicle_params(
      omniexec::validate_params(spec, "vehicle_test", omniexec::parse_config_text("{}", "params", "params"), &sitl),
      kAll);
  EXPECT_NEAR(v.total_mass(), 2.2608 + 4 * 0.20812, 1e-12);
  EXPECT_NEAR(v.arm_length, std::hypot(0.175, 0.175), 1e-4);
  EXPECT_NEAR(v.rotor.max_thrust(), 9.84e-6 * 1100.0 * 1100.0, 1e-9);
  EXPECT_DOUBLE_EQ(v.rotor.k_m, 0.09);
  EXPECT_DOUBLE_EQ(v.servo.alpha_max, 2.0);
  EXPECT_NEAR(v.arm_group_inertia[0] + v.arm_group_inertia[2] - v.arm_group_inertia[1], 8e-5, 1e-12);
  // The file's own arm inertia is refused, naming the moments.
  const std::string why = [&] {
    try {
      read_vehicle_params(omniexec::validate_params(spec, "vehicle_test",
                                                    omniexec::parse_config_text(
                                                        "{arm_group_inertia: [1.829e-4, 1.829e-3, 1.461e-3]}",
                                                        "params", "params"),
                                                    &sitl),
                          kAll);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  }();
  expect_contains(why, "triangle");
}

TEST(Vehicle, TotalInertiaByParallelAxis) {
  constexpr double kTol = 1e-15;
  const Mat3 j = file_vehicle().total_inertia();
  EXPECT_NEAR(j(0, 0), 0.09752, kTol);
  EXPECT_NEAR(j(1, 1), 0.11152, kTol);
  EXPECT_NEAR(j(2, 2), 0.12192, kTol);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (r != c) {
        EXPECT_NEAR(j(r, c), 0.0, kTol) << r << "," << c;
      }
    }
  }
}

// p_i = r (cos th_i, sin th_i, 0): |x| = |y| = 0.235 / sqrt(2) = 0.16617 m.
TEST(Vehicle, RotorPositions) {
  constexpr double kTol = 1e-15;
  constexpr double kPrintedTol = 5e-5;  // DESIGN prints 0.1662 m (4 digits)
  const VehicleParams v = file_vehicle();
  const double q = 0.235 / std::sqrt(2.0);
  const double sx[4] = {1, 1, -1, -1};
  const double sy[4] = {1, -1, -1, 1};
  for (int i = 0; i < kRotors; ++i) {
    const Vec3 p = v.rotor_position(i);
    EXPECT_NEAR(p.x(), sx[i] * q, kTol) << i;
    EXPECT_NEAR(p.y(), sy[i] * q, kTol) << i;
    EXPECT_EQ(p.z(), 0.0) << i;
    EXPECT_NEAR(std::abs(p.x()), 0.1662, kPrintedTol);
    EXPECT_NEAR(std::abs(p.y()), 0.1662, kPrintedTol);
    // t_i = a_i x z = (sin th_i, -cos th_i, 0); the arm group's centre at d a_i.
    const Vec3 t(std::sin(v.arm_angle[i]), -std::cos(v.arm_angle[i]), 0.0);
    EXPECT_NEAR((v.tangent(i) - t).norm(), 0.0, kTol);
    EXPECT_NEAR((v.arm_group_position(i) - 0.12 * v.arm_axis(i)).norm(), 0.0, kTol);
  }
}

// Columns exactly as DESIGN.md "Control allocation" writes them:
//   vertical i: [ 0,         0,          1, r sin th_i,        -r cos th_i,        s_i k_m ]
//   lateral  i: [ sin th_i, -cos th_i,   0, s_i k_m sin th_i,  -s_i k_m cos th_i,  -r      ]
TEST(Vehicle, AllocationMatricesAsDesign) {
  constexpr double kTol = 1e-15;
  const VehicleParams v = file_vehicle();
  const Mat64 av = vertical_matrix(v);
  const Mat64 al = lateral_matrix(v);
  const double r = 0.235;
  const double km = 0.05;
  for (int i = 0; i < kRotors; ++i) {
    const double th = v.arm_angle[i];
    const double s = v.spin[i];
    Vec6 ev;
    ev << 0, 0, 1, r * std::sin(th), -r * std::cos(th), s * km;
    Vec6 el;
    el << std::sin(th), -std::cos(th), 0, s * km * std::sin(th), -s * km * std::cos(th), -r;
    EXPECT_LT((av.col(i) - ev).cwiseAbs().maxCoeff(), kTol) << "vertical column " << i;
    EXPECT_LT((al.col(i) - el).cwiseAbs().maxCoeff(), kTol) << "lateral column " << i;
  }
  // The rank issue DESIGN describes: in this planar X layout with
  // alternating spin, A^l's roll row is -k_m times its Fy row and its pitch
  // row -k_m times its Fx row.
  EXPECT_LT((al.row(3) + km * al.row(1)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((al.row(4) + km * al.row(0)).cwiseAbs().maxCoeff(), kTol);
}

// wrench_from_actuators (cross products of forces at the rotors) equals
// A^v F_v + A^l F_l with F_v,i = k_f omega_i^2 cos alpha_i and
// F_l,i = k_f omega_i^2 sin alpha_i, for random actuator states (seeded).
TEST(Vehicle, WrenchFromActuatorsEqualsMatrices) {
  constexpr double kTol = 1e-12;  // N and N m; terms up to 12.5 N, 20 rounding steps
  const VehicleParams v = file_vehicle();
  const Mat64 av = vertical_matrix(v);
  const Mat64 al = lateral_matrix(v);
  std::mt19937_64 rng(20260315);
  for (int trial = 0; trial < 1000; ++trial) {
    double omega[kRotors];
    double alpha[kRotors];
    Vec4 fv;
    Vec4 fl;
    for (int i = 0; i < kRotors; ++i) {
      omega[i] = uniform(rng, 0.0, v.rotor.omega_max);
      alpha[i] = uniform(rng, -kPi, kPi);
      const double f = v.rotor.k_f * omega[i] * omega[i];
      fv[i] = f * std::cos(alpha[i]);
      fl[i] = f * std::sin(alpha[i]);
    }
    const Vec6 w = wrench_from_actuators(v, omega, alpha);
    const Vec6 expected = av * fv + al * fl;
    ASSERT_LT((w - expected).cwiseAbs().maxCoeff(), kTol) << "trial " << trial;
  }
}

// Four vertical rotors at omega_max: 4 k_f omega_max^2 = 50.0075 N on z,
// DESIGN's 50 N within 0.1 %; the drag torques cancel (alternating spin).
TEST(Vehicle, FourVerticalRotorsAtFullSpeedGive50N) {
  constexpr double kTol = 1e-12;
  const VehicleParams v = file_vehicle();
  const double omega[kRotors] = {v.rotor.omega_max, v.rotor.omega_max, v.rotor.omega_max,
                                 v.rotor.omega_max};
  const double alpha[kRotors] = {0, 0, 0, 0};
  const Vec6 w = wrench_from_actuators(v, omega, alpha);
  EXPECT_NEAR(w[2], 50.0, 50.0 * 1e-3);
  EXPECT_NEAR(w[2], 4.0 * v.rotor.max_thrust(), kTol);
  for (int k : {0, 1, 3, 4, 5}) EXPECT_NEAR(w[k], 0.0, kTol) << k;
}

// Sign conventions of docs/vehicle.md, on rotor 0 (arm at +45 deg, s_0 = +1)
// alone at thrust f: vertical -> drag torque +k_m f about +z (the rotor
// turns clockwise seen from above, the body is pushed counter-clockwise),
// moment about x = +r sin 45 f; tilted by alpha = +90 deg -> force along
// t_0 = (sin 45, -cos 45, 0) and yaw moment -r f.
TEST(Vehicle, SignConventions) {
  constexpr double kTol = 1e-12;
  const VehicleParams v = file_vehicle();
  const double w0 = 1500.0;
  const double f = v.rotor.k_f * w0 * w0;
  const double q = std::sqrt(0.5);
  const double omega[kRotors] = {w0, 0, 0, 0};
  double alpha[kRotors] = {0, 0, 0, 0};
  Vec6 w = wrench_from_actuators(v, omega, alpha);
  Vec6 e;
  e << 0, 0, f, 0.235 * q * f, -0.235 * q * f, 0.05 * f;
  EXPECT_LT((w - e).cwiseAbs().maxCoeff(), kTol);
  alpha[0] = kPi / 2;
  w = wrench_from_actuators(v, omega, alpha);
  e << q * f, -q * f, 0, 0.05 * q * f, -0.05 * q * f, -0.235 * f;
  EXPECT_LT((w - e).cwiseAbs().maxCoeff(), kTol);
  // thrust_direction is n_i and unit length.
  for (int i = 0; i < kRotors; ++i) {
    const Vec3 n = v.thrust_direction(i, 0.7);
    EXPECT_NEAR((n - (std::cos(0.7) * Vec3::UnitZ() + std::sin(0.7) * v.tangent(i))).norm(), 0.0,
                kTol);
  }
  // A reversed rotor pushes the other way.
  EXPECT_EQ(v.rotor.thrust(-w0), -f);
}

TEST(Vehicle, Refusals) {
  EXPECT_EQ(refusal("{}"), "<no error>");
  // Declared constraints: refused by the validator, at the value's place.
  std::string e = refusal("{body_mass: 0}");
  expect_contains(e, "params:1:13: params.body_mass: 0 is outside (0, 1000] (parameter 'body_mass' of plugin "
                     "vehicle_test, unit kg)");
  e = refusal("{arm_group_mass: 0}");
  expect_contains(e, "params.arm_group_mass: 0 is outside (0, 100]");
  e = refusal("{body_inertia: [0.01, 0.02, 0.5]}");
  expect_contains(e, "body_inertia = [0.01, 0.02, 0.5] kg m^2 breaks the triangle inequality");
  expect_contains(e, "body_inertia[0] + body_inertia[1] = 0.03 < body_inertia[2] = 0.5");
  // The arm inertia DESIGN.md first gave: 1.8e-4 + 1.5e-3 < 1.7e-3.
  e = refusal("{arm_group_inertia: [1.8e-4, 1.7e-3, 1.5e-3]}");
  expect_contains(e, "arm_group_inertia = [0.00018, 0.0017, 0.0015] kg m^2 breaks the triangle");
  expect_contains(e, "arm_group_inertia[2] + arm_group_inertia[0]");
  e = refusal("{arm_group_inertia: [0, 1e-3, 1e-3]}");
  expect_contains(e, "params.arm_group_inertia[0]: 0 is outside (0, 100]");
  e = refusal("{arm_spin: [1, -1, 0.5, -1]}");
  expect_contains(e, "arm_spin[2] = 0.5 must be +1 or -1 (arm_spin = [1, -1, 0.5, -1])");
  e = refusal("{arm_length: 0}");
  expect_contains(e, "params.arm_length: 0 is outside (0, 10]");
  e = refusal("{rotor_k_f: 0}");
  expect_contains(e, "params.rotor_k_f: 0 is outside (0, 1]");
  e = refusal("{rotor_omega_min: 3000}");
  expect_contains(e, "rotor_omega_min = 3000 rad/s must be < rotor_omega_max = 2199.17 rad/s");
  e = refusal("{rotor_omega_min: 100, rotor_omega_max: 100}");
  expect_contains(e, "rotor_omega_min = 100 rad/s must be < rotor_omega_max = 100 rad/s");
  e = refusal("{rotor_tau_up: 0}");
  expect_contains(e, "params.rotor_tau_up: 0 is outside (0, 10]");
  e = refusal("{rotor_tau_down: 0}");
  expect_contains(e, "params.rotor_tau_down: 0 is outside (0, 10]");
  e = refusal("{servo_alpha_min: 1, servo_alpha_max: 0.5}");
  expect_contains(e, "servo_alpha_min = 1 rad must be < servo_alpha_max = 0.5 rad");
  e = refusal("{servo_rate_limit: 0}");
  expect_contains(e, "params.servo_rate_limit: 0 is outside (0, 1000]");
  e = refusal("{servo_time_constant: 0}");
  expect_contains(e, "params.servo_time_constant: 0 is outside (0, 10]");
  // Values that do not go together: refused by the reader, naming where.
  e = refusal("{rotor_omega_min: 100, rotor_omega_max: 100}");
  expect_contains(e, "(params:");
  // Zero dead time, zero drag and a zero arm-group offset are allowed.
  EXPECT_EQ(refusal("{servo_dead_time: 0, rotor_k_m: 0, arm_group_com: 0}"), "<no error>");
  // Out of the declared range: refused by the validator before reading.
  const PluginSpec spec = all_params();
  EXPECT_THROW(validate(spec, "{body_mass: -1}"), omniexec::ScenarioError);
  EXPECT_THROW(validate(spec, "{arm_spin: [1, -1, 2, -1]}"), omniexec::ScenarioError);
}

}  // namespace
}  // namespace omniquad
