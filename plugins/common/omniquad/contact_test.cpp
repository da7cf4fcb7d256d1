// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the shared wall contact law (omniquad/contact.hpp), the one both
// plants use. Expected values are derived here from the law:
//   delta = -(p_tip - p_wall) . n,  delta_dot = -v_tip . n,
//   f_n = max(0, delta^e (k + c delta_dot)),
//   f_t = -mu f_n tanh(|v_t| / v_s) v_t / |v_t|,
//   f_B = R^T (f_n n + f_t),  tau_B = (L e_x) x f_B,
// with p_tip = p + R L e_x, v_tip = v + R (w x L e_x). The parameters are read
// through the scenario loader's validator with the real vehicle file, as a
// plant reads them.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "omniquad/contact.hpp"
#include "params.hpp"  // omniexec_internal: the scenario loader's parameter validator
#include "yaml_reader.hpp"

namespace omniquad {
namespace {

using omniexec::ConfigError;
using omniexec::ParamSet;
using omniexec::PluginSpec;

constexpr const char* kVehicleFile = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
constexpr double kTol = 1e-12;  // N, m: rounding of a handful of operations on O(1) numbers

ParamSet validate(const std::string& overrides) {
  static const PluginSpec spec = [] {
    PluginSpec s;
    declare_contact_params(s);
    return s;
  }();
  static const omniexec::ConfigNode vehicle = omniexec::load_config_file(kVehicleFile, "vehicle file");
  return omniexec::validate_params(spec, "contact_test", omniexec::parse_config_text(overrides, "params", "params"),
                                   &vehicle);
}

ContactParams params(const std::string& overrides = "{}") {
  return read_contact_params(validate(overrides));
}

std::string refusal(const std::string& overrides) {
  try {
    read_contact_params(validate(overrides));
  } catch (const std::exception& e) {  // ConfigError (reader) or ScenarioError (validator)
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

void expect_vec(const Vec3& a, const Vec3& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

// A wall at x = 1.5 m facing -x (the wall_push geometry), stick L = 0.3 m
// from the vehicle file, k = 2000 N/m, c = 20000 N s/m^2, mu = 0.5,
// v_s = 0.01 m/s.
ContactParams wall() {
  return params("{contact_enabled: true, wall_point: [1.5, 0, 0], wall_normal: [-1, 0, 0], "
                "contact_stiffness: 2000, contact_damping: 20000, contact_friction: 0.5, "
                "contact_slip_velocity: 0.01}");
}

// A level body whose tip is `delta` behind the wall plane: p_x = 1.5 - 0.3 + delta.
Vec3 at_penetration(double delta) { return Vec3(1.2 + delta, 0.4, 1.0); }

const Mat3 kLevel = Mat3::Identity();
const Vec3 kZero = Vec3::Zero();

TEST(Contact, ParametersDeclaredWithUnitsAndTheVehicleStickLength) {
  PluginSpec spec;
  declare_contact_params(spec);
  ASSERT_EQ(spec.params().size(), 9u);
  for (const auto& p : spec.params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    EXPECT_TRUE(p.has_default) << p.name;
    EXPECT_EQ(p.vehicle_key.empty(), p.name != "end_effector_length") << p.name;
  }
  const ParamSet set = validate("{}");
  EXPECT_EQ(set.where("end_effector_length").rfind("vehicle ", 0), 0u)
      << set.where("end_effector_length");
  // The declared defaults are the struct's (the vehicle file has L = 0.3).
  const ContactParams c = read_contact_params(set);
  const ContactParams d;
  EXPECT_EQ(c.enabled, d.enabled);
  EXPECT_EQ(c.wall_point_W, d.wall_point_W);
  EXPECT_EQ(c.normal_W, d.normal_W);
  EXPECT_EQ(c.stiffness, d.stiffness);
  EXPECT_EQ(c.damping, d.damping);
  EXPECT_EQ(c.exponent, d.exponent);
  EXPECT_EQ(c.friction, d.friction);
  EXPECT_EQ(c.slip_velocity, d.slip_velocity);
  EXPECT_EQ(c.stick_length, 0.3);
  // The normal is normalised.
  const ContactParams n = params("{wall_normal: [0, 3, -4]}");
  expect_vec(n.normal_W, Vec3(0.0, 0.6, -0.8), kTol);
}

// Out of contact: no force, whatever the velocity; the penetration is minus
// the tip's distance from the wall.
TEST(Contact, NoForceOutOfContact) {
  const ContactParams c = wall();
  // Tip 1 cm in front of the wall, moving into it at 1 m/s.
  const ContactResult r = wall_contact(c, at_penetration(-0.01), kLevel, Vec3(1, 0.5, 0), kZero);
  EXPECT_FALSE(r.in_contact);
  EXPECT_NEAR(r.penetration, -0.01, kTol);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(r.force_W, kZero);
  EXPECT_EQ(r.force_B, kZero);
  EXPECT_EQ(r.torque_B, kZero);
  expect_vec(r.tip_W, Vec3(1.49, 0.4, 1.0), kTol);
  // Exactly on the plane: delta = 0 is not contact.
  EXPECT_FALSE(wall_contact(c, at_penetration(0.0), kLevel, Vec3(1, 0, 0), kZero).in_contact);
  // Disabled: no wall even with the tip 5 cm behind the plane.
  ContactParams off = c;
  off.enabled = false;
  const ContactResult r_off = wall_contact(off, at_penetration(0.05), kLevel, kZero, kZero);
  EXPECT_FALSE(r_off.in_contact);
  EXPECT_EQ(r_off.force_W, kZero);
  EXPECT_EQ(r_off.penetration, 0.0);
  // A non-finite pose is no contact (the plant reports the state itself).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wall_contact(c, Vec3(nan, 0, 0), kLevel, kZero, kZero).in_contact);
}

// Static normal force: f_n = k delta^e along n, no friction at rest; the
// onset is continuous (f_n -> 0 as delta -> 0, also while moving in, unlike
// a Kelvin-Voigt spring-damper, which would jump to c v).
TEST(Contact, NormalForceLawAndItsOnset) {
  const ContactParams c = wall();
  const double delta = 0.002;  // m
  const ContactResult r = wall_contact(c, at_penetration(delta), kLevel, kZero, kZero);
  ASSERT_TRUE(r.in_contact);
  EXPECT_NEAR(r.penetration, delta, kTol);
  EXPECT_NEAR(r.normal_force, 2000.0 * delta, kTol);  // 4 N
  expect_vec(r.force_W, Vec3(-4.0, 0, 0), kTol);
  expect_vec(r.force_B, Vec3(-4.0, 0, 0), kTol);
  expect_vec(r.torque_B, kZero, kTol);  // along the stick: no lever
  // Linear in delta for e = 1: twice the penetration, twice the force.
  EXPECT_NEAR(wall_contact(c, at_penetration(2 * delta), kLevel, kZero, kZero).normal_force,
              2.0 * r.normal_force, kTol);
  // e = 1.5 (Hertz): k delta^1.5.
  ContactParams hertz = c;
  hertz.exponent = 1.5;
  EXPECT_NEAR(wall_contact(hertz, at_penetration(delta), kLevel, kZero, kZero).normal_force,
              2000.0 * std::pow(delta, 1.5), kTol);
  // Onset while moving in at 0.2 m/s: f_n = delta (k + c 0.2) = 6000 delta
  // -> 0 with delta; in front of the wall exactly 0. delta itself carries
  // the rounding of (1.2 + d + 0.3) - 1.5, a few ulp(1.5) = 2.2e-16 m, times
  // 6000 N/m: kTolOnset = 1e-11 N.
  constexpr double kTolOnset = 1e-11;
  const Vec3 v_in(0.2, 0, 0);
  for (double d : {1e-3, 1e-6, 1e-9}) {
    EXPECT_NEAR(wall_contact(c, at_penetration(d), kLevel, v_in, kZero).normal_force,
                d * (2000.0 + 20000.0 * 0.2), kTolOnset);
  }
  EXPECT_EQ(wall_contact(c, at_penetration(-1e-9), kLevel, v_in, kZero).normal_force, 0.0);
  // A wall with another normal and point: n = (0, 1, 0) through y = -1
  // (facing +y), body yawed by -90 deg so its stick points along -y.
  ContactParams side = c;
  side.wall_point_W = Vec3(0, -1.0, 0);
  side.normal_W = Vec3(0, 1, 0);
  const Mat3 R = Eigen::AngleAxisd(-std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix();
  const ContactResult rs = wall_contact(side, Vec3(5.0, -0.7 - delta, 2.0), R, kZero, kZero);
  EXPECT_NEAR(rs.normal_force, 4.0, 1e-9);
  expect_vec(rs.force_W, Vec3(0, 4.0, 0), 1e-9);
  expect_vec(rs.force_B, Vec3(-4.0, 0, 0), 1e-9);  // R^T y_W = -x_B
}

// Damping: c delta delta_dot resists penetration (adds while moving in,
// takes away while moving out) and never pulls: moving out faster than
// k / c = 0.1 m/s the force is zero, not negative.
TEST(Contact, DampingResistsPenetrationAndNeverPulls) {
  const ContactParams c = wall();
  const double delta = 0.002;
  const double k = 2000.0, cd = 20000.0;
  auto f_n = [&](double v_x) {  // delta_dot = -v . n = v_x
    return wall_contact(c, at_penetration(delta), kLevel, Vec3(v_x, 0, 0), kZero).normal_force;
  };
  EXPECT_NEAR(f_n(0.05), delta * (k + cd * 0.05), kTol);   // moving in: 6 N > 4 N
  EXPECT_GT(f_n(0.05), k * delta);
  EXPECT_NEAR(f_n(-0.05), delta * (k - cd * 0.05), kTol);  // moving out: 2 N < 4 N
  EXPECT_LT(f_n(-0.05), k * delta);
  EXPECT_NEAR(f_n(-0.1), 0.0, kTol);                       // exactly k / c
  EXPECT_EQ(f_n(-0.3), 0.0);                               // clamped, not -8 N
  const ContactResult r = wall_contact(c, at_penetration(delta), kLevel, Vec3(-0.3, 1.0, 0), kZero);
  EXPECT_TRUE(r.in_contact);
  EXPECT_EQ(r.force_W, kZero);  // no normal force, so no friction either
}

// Friction opposes the tangential tip velocity (the normal component does
// not turn it), is -mu f_n tanh(|v_t| / v_s) v_t / |v_t|, saturates at
// mu f_n, and is viscous -mu f_n v_t / v_s near zero slip.
TEST(Contact, FrictionOpposesSlipAndSaturates) {
  const ContactParams c = wall();  // mu = 0.5, v_s = 0.01 m/s
  const double delta = 0.002;
  const double f_n = 4.0;          // k delta at delta_dot = 0
  const double mu_fn = 0.5 * f_n;  // 2 N
  // Slip along y and z in the wall plane (3, -4) cm/s: |v_t| = 0.05 m/s.
  const Vec3 v_t(0, 0.03, -0.04);
  const ContactResult r = wall_contact(c, at_penetration(delta), kLevel, v_t, kZero);
  const double mag = mu_fn * std::tanh(0.05 / 0.01);
  expect_vec(r.force_W, Vec3(-f_n, -mag * 0.6, mag * 0.8), kTol);
  EXPECT_NEAR(r.force_W.tail<2>().norm(), mag, kTol);
  // Saturation: far above v_s the friction is mu f_n (tanh(100) = 1).
  const ContactResult fast =
      wall_contact(c, at_penetration(delta), kLevel, Vec3(0, 0, 1.0), kZero);
  EXPECT_NEAR(fast.force_W.z(), -mu_fn, kTol);
  // Never more than mu f_n, at any slip.
  for (double v : {1e-12, 1e-4, 0.005, 0.01, 0.1, 10.0}) {
    const ContactResult s = wall_contact(c, at_penetration(delta), kLevel, Vec3(0, v, 0), kZero);
    EXPECT_LE(std::abs(s.force_W.y()), mu_fn * (1 + kTol)) << v;
    EXPECT_LT(s.force_W.y(), 0.0) << v;  // opposes +y
  }
  // Viscous near zero: -mu f_n v / v_s (tanh x = x to x^3 / 3).
  const double v_small = 1e-6;
  EXPECT_NEAR(
      wall_contact(c, at_penetration(delta), kLevel, Vec3(0, v_small, 0), kZero).force_W.y(),
      -mu_fn * v_small / 0.01, 1e-12 * mu_fn);
  // Zero slip: zero friction, no division by zero.
  const ContactResult still = wall_contact(c, at_penetration(delta), kLevel, kZero, kZero);
  EXPECT_EQ(still.force_W.y(), 0.0);
  EXPECT_EQ(still.force_W.z(), 0.0);
  EXPECT_TRUE(still.force_W.allFinite());
  // Moving into the wall while slipping: the normal velocity raises f_n
  // (damping) but does not turn the friction, which stays along -v_t.
  const ContactResult in =
      wall_contact(c, at_penetration(delta), kLevel, Vec3(0.05, 0, -0.04), kZero);
  const double f_n_in = delta * (2000.0 + 20000.0 * 0.05);
  EXPECT_NEAR(in.normal_force, f_n_in, kTol);
  expect_vec(in.force_W, Vec3(-f_n_in, 0, 0.5 * f_n_in * std::tanh(4.0)), kTol);
}

// A rotated, rotating body: the tip at p + R L e_x, its velocity
// v + R (w x L e_x), and the torque about the body origin
// tau_B = (L e_x) x f_B = R^T ((p_tip - p) x f_W). Body yawed by 20 deg and
// pitched by -10 deg (nose up), spinning about z_B; the wall at x = 1.5.
TEST(Contact, TorqueAboutTheBodyOriginForARotatedBody) {
  const ContactParams c = wall();
  const double L = 0.3;
  const Mat3 R = (Eigen::AngleAxisd(0.35, Vec3::UnitZ()) *
                  Eigen::AngleAxisd(-0.17, Vec3::UnitY()))
                     .toRotationMatrix();
  const Vec3 r_W = R * Vec3(L, 0, 0);
  const double delta = 0.003;
  const Vec3 p(1.5 + delta - r_W.x(), -0.2, 1.1);  // tip delta behind the plane
  const Vec3 v(0.01, 0.02, -0.005);
  const Vec3 w_B(0.1, -0.2, 0.5);
  const ContactResult r = wall_contact(c, p, R, v, w_B);
  ASSERT_TRUE(r.in_contact);
  expect_vec(r.tip_W, p + r_W, kTol);
  EXPECT_NEAR(r.penetration, delta, kTol);
  // Tip velocity by hand: v + (R w_B) x r_W (= R (w_B x r_B)).
  const Vec3 v_tip = v + (R * w_B).cross(r_W);
  expect_vec(r.tip_velocity_W, v_tip, kTol);
  // Force by hand from the law.
  const Vec3 n(-1, 0, 0);
  const double delta_dot = -v_tip.dot(n);
  const double f_n = delta * (2000.0 + 20000.0 * delta_dot);
  const Vec3 vt = v_tip - v_tip.dot(n) * n;
  const Vec3 f_W = f_n * n - 0.5 * f_n * std::tanh(vt.norm() / 0.01) * vt / vt.norm();
  EXPECT_NEAR(r.normal_force, f_n, kTol);
  expect_vec(r.force_W, f_W, kTol);
  expect_vec(r.force_B, R.transpose() * f_W, kTol);
  // The torque about the body origin, in B, two ways.
  expect_vec(r.torque_B, R.transpose() * r_W.cross(f_W), kTol);
  expect_vec(r.torque_B, Vec3(L, 0, 0).cross(R.transpose() * f_W), kTol);
  // It is not trivial: the yawed stick gives a yaw torque of order L f_n sin(20 deg).
  EXPECT_GT(std::abs(r.torque_B.z()), 0.1 * L * f_n);
  // A zero-length stick: the contact point is the body origin, no torque.
  ContactParams nub = c;
  nub.stick_length = 0.0;
  const ContactResult r0 = wall_contact(nub, Vec3(1.5 + delta, 0, 1), R, v, w_B);
  EXPECT_NEAR(r0.normal_force, delta * (2000.0 + 20000.0 * 0.01), kTol);
  EXPECT_EQ(r0.torque_B, kZero);
}

TEST(Contact, Refusals) {
  // Values the declared ranges admit but the law does not.
  expect_contains(refusal("{wall_normal: [0, 0, 0]}"),
                  "wall_normal = [0, 0, 0] has norm 0: not a direction (params:1:");
  expect_contains(refusal("{contact_stiffness: 0}"),
                  "contact_stiffness = 0 N/m^e must be finite and > 0");
  expect_contains(refusal("{contact_slip_velocity: 0}"),
                  "contact_slip_velocity = 0 m/s must be finite and > 0");
  // Out of the declared ranges: refused by the loader's validator.
  expect_contains(refusal("{contact_damping: -1}"),
                  "contact_damping: -1 is outside [0, 1e+12] (parameter 'contact_damping'");
  expect_contains(refusal("{contact_exponent: 0.5}"), "contact_exponent: 0.5 is outside [1, 3]");
  expect_contains(refusal("{contact_friction: -0.1}"), "contact_friction: -0.1 is outside");
  expect_contains(refusal("{end_effector_length: -0.3}"), "end_effector_length: -0.3 is outside");
  expect_contains(refusal("{wall_point: [1, 2]}"), "expected 3 numbers, got 2");
  EXPECT_EQ(refusal("{contact_damping: 0, contact_friction: 0, end_effector_length: 0}"),
            "<no error>");
}

// The reader's own checks, without the validator in front (a plant that
// builds its Params otherwise): negative and non-finite values.
class RawParams final : public omniexec::Params {
 public:
  double stiffness = 2000.0, damping = 0.0, exponent = 1.0, slip = 0.01, length = 0.3;
  std::vector<double> point{1.5, 0, 0};
  double get_double(std::string_view n) const override {
    if (n == "contact_stiffness") return stiffness;
    if (n == "contact_damping") return damping;
    if (n == "contact_exponent") return exponent;
    if (n == "contact_friction") return 0.3;
    if (n == "contact_slip_velocity") return slip;
    if (n == "end_effector_length") return length;
    throw ConfigError("undeclared " + std::string(n));
  }
  std::int64_t get_int(std::string_view) const override { throw ConfigError("int"); }
  bool get_bool(std::string_view) const override { return true; }
  const std::string& get_string(std::string_view) const override { throw ConfigError("string"); }
  std::span<const double> get_array(std::string_view n) const override {
    return n == "wall_point" ? std::span<const double>(point) : std::span<const double>(normal_);
  }
  std::size_t get_choice(std::string_view) const override { throw ConfigError("no choices"); }
  std::string where(std::string_view) const override { return "raw"; }

 private:
  std::vector<double> normal_{-1, 0, 0};
};

std::string raw_refusal(const RawParams& p) {
  try {
    read_contact_params(p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Contact, ReaderRefusesWithoutTheValidator) {
  RawParams p;
  EXPECT_EQ(raw_refusal(p), "<no error>");
  p.damping = -5;
  EXPECT_EQ(raw_refusal(p), "contact_damping = -5 N s/m^(e+1) must be finite and >= 0 (raw)");
  p = RawParams{};
  p.exponent = 4;
  EXPECT_EQ(raw_refusal(p), "contact_exponent = 4 must be in [1, 3] (raw)");
  p = RawParams{};
  p.length = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(raw_refusal(p), "end_effector_length = nan m must be finite and >= 0 (raw)");
  p = RawParams{};
  p.point[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(raw_refusal(p), "wall_point = [1.5, inf, 0] m: element 1 is not finite (raw)");
}

}  // namespace
}  // namespace omniquad

// --- The ground at the landing gear's feet ---------------------------------

namespace omniquad {
namespace {

GroundParams ground(const std::string& overrides = "{}") {
  static const PluginSpec spec = [] {
    PluginSpec s;
    declare_ground_params(s);
    return s;
  }();
  static const omniexec::ConfigNode vehicle = omniexec::load_config_file(kVehicleFile, "vehicle file");
  return read_ground_params(
      omniexec::validate_params(spec, "contact_test", omniexec::parse_config_text(overrides, "params", "params"),
                                &vehicle),
      VehicleParams{});
}

TEST(Ground, FeetFromTheVehicleFileUnderTheArms) {
  const GroundParams g = ground();
  EXPECT_TRUE(g.enabled);
  EXPECT_EQ(g.gear_radius, 0.17);  // landing_gear.radius of scenarios/vehicles/omniquad.yaml
  EXPECT_EQ(g.gear_height, 0.12);
  const VehicleParams v;
  for (int i = 0; i < kRotors; ++i) {
    const double th = v.arm_angle[static_cast<std::size_t>(i)];
    expect_vec(g.feet_B[static_cast<std::size_t>(i)], Vec3(0.17 * std::cos(th), 0.17 * std::sin(th), -0.12), kTol);
  }
}

TEST(Ground, FreeAboveItAndTheClearanceIsTheLowestFoot) {
  const GroundParams g = ground();
  const GroundResult r = ground_contact(g, Vec3(0, 0, 1.0), kLevel, kZero, kZero);
  EXPECT_EQ(r.feet_in_contact, 0);
  EXPECT_EQ(r.normal_force, 0.0);
  expect_vec(r.force_W, kZero, 0.0);
  EXPECT_NEAR(r.clearance, 1.0 - 0.12, kTol);
  // Rolled by 0.3 rad: the lowest foot is r sin(45 deg) sin(0.3) lower.
  const Mat3 roll = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  const GroundResult t = ground_contact(g, Vec3(0, 0, 1.0), roll, kZero, kZero);
  const double lowest = 1.0 - 0.12 * std::cos(0.3) - 0.17 * std::sin(std::numbers::pi / 4) * std::sin(0.3);
  EXPECT_NEAR(t.clearance, lowest, kTol);
  // Disabled: no force anywhere, the clearance is the body's height.
  const GroundParams off = ground("{ground_enabled: false}");
  const GroundResult o = ground_contact(off, Vec3(0, 0, -1.0), kLevel, Vec3(0, 0, -5), kZero);
  EXPECT_EQ(o.feet_in_contact, 0);
  expect_vec(o.force_W, kZero, 0.0);
  EXPECT_EQ(o.clearance, -1.0);
}

TEST(Ground, StandingLevelTheFourFeetCarryTheWeightWithoutTorque) {
  const GroundParams g = ground();
  // 1 mm into the ground, at rest: each foot k delta = 5 N, 20 N in all.
  const GroundResult r = ground_contact(g, Vec3(0.3, -0.2, 0.12 - 1e-3), kLevel, kZero, kZero);
  EXPECT_EQ(r.feet_in_contact, 4);
  EXPECT_NEAR(r.normal_force, 4 * 5000.0 * 1e-3, 1e-9);
  expect_vec(r.force_W, Vec3(0, 0, 20.0), 1e-9);
  expect_vec(r.force_B, Vec3(0, 0, 20.0), 1e-9);
  expect_vec(r.torque_B, kZero, 1e-9);  // symmetric feet
  EXPECT_NEAR(r.clearance, -1e-3, kTol);
}

TEST(Ground, OneFootDownTurnsTheBodyAndFrictionOpposesSliding) {
  const GroundParams g = ground("{ground_friction: 0.5}");
  // Rolled so that only the feet on -y... touch: roll +0.2 rad lowers the feet at y < 0.
  const Mat3 roll = Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix();
  const double low = 0.12 * std::cos(0.2) + 0.17 * std::sin(std::numbers::pi / 4) * std::sin(0.2);
  const GroundResult r = ground_contact(g, Vec3(0, 0, low - 1e-3), roll, kZero, kZero);
  EXPECT_EQ(r.feet_in_contact, 2);  // arms at -45 and -135 deg
  EXPECT_LT(r.torque_B.x(), 0.0);   // pushes the low side up: a roll back towards level
  // Sliding along +x: friction along -x, at most mu f_n.
  const GroundResult s = ground_contact(g, Vec3(0, 0, 0.12 - 1e-3), kLevel, Vec3(1.0, 0, 0), kZero);
  EXPECT_LT(s.force_W.x(), 0.0);
  EXPECT_NEAR(-s.force_W.x(), 0.5 * s.normal_force, 1e-9);  // tanh(100) = 1
  EXPECT_NEAR(s.force_W.y(), 0.0, 1e-12);
  // Landing at 1 m/s: the damping adds to the spring, never pulls when leaving.
  const GroundResult land = ground_contact(g, Vec3(0, 0, 0.12 - 1e-3), kLevel, Vec3(0, 0, -1.0), kZero);
  EXPECT_NEAR(land.normal_force, 4 * 1e-3 * (5000.0 + 1.25e5 * 1.0), 1e-6);
  const GroundResult leave = ground_contact(g, Vec3(0, 0, 0.12 - 1e-3), kLevel, Vec3(0, 0, 1.0), kZero);
  EXPECT_EQ(leave.normal_force, 0.0);
  EXPECT_EQ(leave.feet_in_contact, 4);
}

TEST(Ground, Refusals) {
  for (const char* bad : {"{ground_stiffness: 0}", "{ground_slip_velocity: 0}", "{ground_exponent: 4}",
                          "{gear_radius: -1}", "{ground_friction: -0.1}"}) {
    try {
      ground(bad);
      ADD_FAILURE() << bad << ": accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(1, 8)), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace omniquad
