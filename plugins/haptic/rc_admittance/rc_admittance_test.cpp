// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "rc_admittance" haptic task through the real loader
// (PluginHarness), and of the shared stick model it is built on: Q(R) and its
// zero case, the mode-2 mapping element by element (and modes 1, 3, 4 and
// custom matrices), the dead band, rate control against the closed-form arc,
// the recentering and external-feedback torques (sign: a push on a wall
// resists the deflection that pushes), the device's torque limit, the
// failsafe in simulated time, and, closed with the "finger" plugin, the stick
// returning to centre when the operator lets go.
//
//   c_k = db(min(theta_k / theta_full, 1) Q(R_k)),  [v_1; w_2] = P [c_L; c_R; c_C]
//   v_ref = v_max/2 v_1,  w_ref = w_max/2 w_2
//   tau = clamp(-K_rec/2 (R - R^T)^vee + db_tau(P^T (K_ext o w_ext)), +-tau_limit)

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "haptic/stick_model.hpp"
#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

using omniexec::PluginHarness;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Products and sums of a few numbers of order 1, and trigonometric
// functions of them: rounding only.
constexpr double kTol = 1e-12;
constexpr double kFull = 0.45;      // stick_full_throw default [rad]
constexpr double kBodyFull = 0.5;   // body_full_throw default [rad]
constexpr double kDead = 0.02;      // deadband default
constexpr double kLimit = 0.441;    // torque_limit default [N m]

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("rc_admittance", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

// The dead-banded normalised command of a single-axis deflection theta:
// (theta / full - d) / (1 - d), the plugin's db() applied to theta / full.
double command(double theta, double full = kFull) {
  const double x = std::min(std::abs(theta) / full, 1.0);
  return x <= kDead ? 0.0 : std::copysign((x - kDead) / (1.0 - kDead), theta);
}

// Six outputs [v_B; w_B] of one step, with R_ref the identity (so v_WB_W = v_B).
std::vector<double> outputs(PluginHarness& h) {
  const Reference& r = h.output<Reference>("reference");
  return {r.v_WB_W[0], r.v_WB_W[1], r.v_WB_W[2], r.w_WB_B[0], r.w_WB_B[1], r.w_WB_B[2]};
}

Sticks& live_sticks(PluginHarness& h) {
  Sticks& s = h.input<Sticks>("sticks");
  s = Sticks{};
  s.valid = 1.0;
  return s;
}

// ---------------------------------------------------------------- Q(R)

Mat3 axis_angle(double angle, const Vec3& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

TEST(StickModel, QIsTheUnitRotationAxis) {
  const Vec3 axes[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(1, -2, 0.5).normalized()};
  for (const Vec3& u : axes) {
    for (double theta : {1e-6, 0.01, 0.3, 1.5, 3.0}) {
      const Mat3 R = axis_angle(theta, u);
      Vec3 q;
      ASSERT_TRUE(haptic::unit_direction(R, q)) << theta;
      // Q(R) = 2 sin(theta) u / |2 sin(theta) u| = u for theta in (0, pi).
      EXPECT_NEAR((q - u).norm(), 0.0, 1e-9) << theta;
      EXPECT_NEAR(q.norm(), 1.0, kTol);  // a unit vector whatever the angle
      // Q(R^T) = -Q(R): the inverse rotation turns about -u.
      Vec3 q_inv;
      ASSERT_TRUE(haptic::unit_direction(R.transpose(), q_inv));
      EXPECT_NEAR((q_inv + q).norm(), 0.0, 1e-9);
      // theta is recovered separately, so the magnitude is not lost.
      EXPECT_NEAR(haptic::rotation_angle(R), theta, 1e-9);
    }
  }
}

TEST(StickModel, QZeroCaseIsGuarded) {
  Vec3 q(7, 7, 7);
  EXPECT_FALSE(haptic::unit_direction(Mat3::Identity(), q));
  EXPECT_EQ(q, Vec3::Zero());
  // Below the threshold: |(R - R^T)^vee| = 2 sin(1e-13) < 1e-12.
  q = Vec3(7, 7, 7);
  EXPECT_FALSE(haptic::unit_direction(axis_angle(1e-13, Vec3::UnitY()), q));
  EXPECT_EQ(q, Vec3::Zero());
  // A non-finite matrix gives zero, not NaN.
  Mat3 bad = Mat3::Identity();
  bad(0, 1) = std::nan("");
  q = Vec3(7, 7, 7);
  EXPECT_FALSE(haptic::unit_direction(bad, q));
  EXPECT_EQ(q, Vec3::Zero());
  // The deflection command of a centred stick is zero.
  EXPECT_EQ(haptic::deflection_command(Mat3::Identity(), kFull), Vec3::Zero());
}

TEST(StickModel, DeflectionCommandCarriesTheMagnitude) {
  // s Q(R) = rotation vector / full throw, clipped to length 1.
  const Vec3 u = Vec3(0.6, -0.8, 0.0);
  EXPECT_NEAR((haptic::deflection_command(axis_angle(0.09, u), kFull) - (0.09 / kFull) * u).norm(), 0.0,
              kTol);
  EXPECT_NEAR((haptic::deflection_command(axis_angle(0.3, u), kFull) - (0.3 / kFull) * u).norm(), 0.0,
              kTol);
  EXPECT_NEAR((haptic::deflection_command(axis_angle(0.9, u), kFull) - u).norm(), 0.0, kTol);
  // The gimbal: R_x(a) has Q = e_x, R_y(b) Q = e_y; (R - R^T)^vee = 2 sin(a) e_x.
  EXPECT_NEAR((haptic::vee_of_difference(haptic::stick_rotation(0.2, 0.0)) -
               Vec3(2 * std::sin(0.2), 0, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((haptic::deflection_command(haptic::stick_rotation(0.0, -0.2), kFull) -
               Vec3(0, -0.2 / kFull, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((haptic::deflection_command(haptic::body_rotation(0.1, 0.0), kBodyFull) -
               Vec3(0.1 / kBodyFull, 0, 0)).norm(), 0.0, kTol);
}

// ---------------------------------------------------------------- plugin

TEST(RcAdmittance, DescriptorAndPorts) {
  PluginHarness h("rc_admittance");
  EXPECT_STREQ(h.descriptor().name, "rc_admittance");
  EXPECT_STREQ(h.descriptor().category, "haptic");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].name, "sticks");
  EXPECT_EQ(in[0].type, SignalType::Sticks);
  EXPECT_FALSE(in[0].optional);
  EXPECT_EQ(in[1].name, "wrench_est");
  EXPECT_TRUE(in[1].optional);
  EXPECT_EQ(in[2].name, "state");
  EXPECT_TRUE(in[2].optional);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].name, "reference");
  EXPECT_EQ(out[0].type, SignalType::Reference);
  EXPECT_EQ(out[1].name, "haptic_feedback");
  EXPECT_EQ(out[1].type, SignalType::HapticFeedback);
  EXPECT_EQ(out[2].name, "failsafe");
  EXPECT_EQ(out[2].type, SignalType::Scalar);
  for (const auto& p : h.spec().params()) EXPECT_FALSE(p.doc.empty()) << p.name;
}

TEST(RcAdmittance, RefusesBadParameters) {
  std::string e = config_error("{mode: mode5}");
  expect_contains(e, "params.mode: 'mode5' is not one of custom, mode1, mode2, mode3, mode4");
  e = config_error("{mode: mode2, p1r: [1, 0, 0, 0, 1, 0, 0, 0, 1]}");
  expect_contains(e, "p1r is given");
  expect_contains(e, "mode = mode2 fixes the matrices; set mode: custom");
  e = config_error("{p2c: [1, 0, 0]}");
  expect_contains(e, "expected 9 numbers, got 3");
  e = config_error("{initial_pose: somewhere}");
  expect_contains(e, "params.initial_pose: 'somewhere' is not one of state, param");
  e = config_error("{deadband: 0.7}");
  expect_contains(e, "0.7 is outside [0, 0.5]");
  e = config_error("{stick_full_throw: 0}");
  expect_contains(e, "stick_full_throw");
  e = config_error("{torque_limit: -1}");
  expect_contains(e, "-1 is outside [0, 10]");
  e = config_error("{k_ext: [1, 2, 3]}");
  expect_contains(e, "expected 6 numbers, got 3");
  EXPECT_EQ(config_error("{mode: custom, p1r: [1, 0, 0, 0, 1, 0, 0, 0, 1]}"), "<no error>");
  EXPECT_EQ(config_error("{mode: mode4}"), "<no error>");
}

// One input axis deflected at a time, each of the six outputs checked: the
// columns of P for the paper's mode 2 as its words give them (README):
//   left  vertical (about y)  -> +z velocity     (P_1L)_{3,2} = +1
//   left  horizontal (about x) -> yaw rate, right = -z   (P_2L)_{3,1} = -1
//   right vertical (about y)  -> +x velocity     (P_1R)_{1,2} = +1
//   right horizontal (about x) -> y velocity, right = -y (P_1R)_{2,1} = -1
//   body roll  -> roll rate   (P_2C)_{1,1} = +1
//   body pitch -> pitch rate  (P_2C)_{2,2} = +1
// With v_max = w_max = 2 the outputs are v_1, w_2 themselves.
struct Case {
  const char* input;  // lx, ly, rx, ry, roll, pitch
  double expected[6]; // per unit command: vx, vy, vz, wx, wy, wz
};

void set_input(Sticks& s, const std::string& input, double theta) {
  if (input == "lx") s.left[0] = theta;
  if (input == "ly") s.left[1] = theta;
  if (input == "rx") s.right[0] = theta;
  if (input == "ry") s.right[1] = theta;
  if (input == "roll") s.body[0] = theta;
  if (input == "pitch") s.body[1] = theta;
}

void check_mapping(const std::string& params, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    for (double theta : {0.2, -0.13}) {
      PluginHarness h("rc_admittance", params);
      h.configure();
      h.activate();
      Sticks& s = live_sticks(h);
      set_input(s, c.input, theta);
      h.step();
      const bool body = std::string(c.input) == "roll" || std::string(c.input) == "pitch";
      const double u = command(theta, body ? kBodyFull : kFull);
      const std::vector<double> out = outputs(h);
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(out[i], c.expected[i] * u, kTol)
            << params << ": input " << c.input << " theta " << theta << ", output " << i;
      }
    }
  }
}

TEST(RcAdmittance, Mode2MappingElementByElement) {
  check_mapping("{mode: mode2, v_max: 2, w_max: 2}",
                {{"lx", {0, 0, 0, 0, 0, -1}},
                 {"ly", {0, 0, 1, 0, 0, 0}},
                 {"rx", {0, -1, 0, 0, 0, 0}},
                 {"ry", {1, 0, 0, 0, 0, 0}},
                 {"roll", {0, 0, 0, 1, 0, 0}},
                 {"pitch", {0, 0, 0, 0, 1, 0}}});
}

TEST(RcAdmittance, OtherStandardModes) {
  // Mode 1: left = elevator (x) / rudder (yaw); right = throttle (z) / aileron (y).
  check_mapping("{mode: mode1, v_max: 2, w_max: 2}",
                {{"lx", {0, 0, 0, 0, 0, -1}}, {"ly", {1, 0, 0, 0, 0, 0}},
                 {"rx", {0, -1, 0, 0, 0, 0}}, {"ry", {0, 0, 1, 0, 0, 0}},
                 {"roll", {0, 0, 0, 1, 0, 0}}, {"pitch", {0, 0, 0, 0, 1, 0}}});
  // Mode 3: left = elevator (x) / aileron (y); right = throttle (z) / rudder (yaw).
  check_mapping("{mode: mode3, v_max: 2, w_max: 2}",
                {{"lx", {0, -1, 0, 0, 0, 0}}, {"ly", {1, 0, 0, 0, 0, 0}},
                 {"rx", {0, 0, 0, 0, 0, -1}}, {"ry", {0, 0, 1, 0, 0, 0}}});
  // Mode 4: left = throttle (z) / aileron (y); right = elevator (x) / rudder (yaw).
  check_mapping("{mode: mode4, v_max: 2, w_max: 2}",
                {{"lx", {0, -1, 0, 0, 0, 0}}, {"ly", {0, 0, 1, 0, 0, 0}},
                 {"rx", {0, 0, 0, 0, 0, -1}}, {"ry", {1, 0, 0, 0, 0, 0}}});
}

TEST(RcAdmittance, CustomMatricesReproduceMode2AndTheReadme) {
  // The mode-2 matrices as README.md writes them, row-major.
  const std::string mode2_custom =
      "{mode: custom, v_max: 2, w_max: 2,"
      " p1l: [0, 0, 0,  0, 0, 0,  0, 1, 0],"
      " p2l: [0, 0, 0,  0, 0, 0, -1, 0, 0],"
      " p1r: [0, 1, 0, -1, 0, 0,  0, 0, 0],"
      " p2r: [0, 0, 0,  0, 0, 0,  0, 0, 0],"
      " p1c: [0, 0, 0,  0, 0, 0,  0, 0, 0],"
      " p2c: [1, 0, 0,  0, 1, 0,  0, 0, 0]}";
  check_mapping(mode2_custom,
                {{"lx", {0, 0, 0, 0, 0, -1}}, {"ly", {0, 0, 1, 0, 0, 0}},
                 {"rx", {0, -1, 0, 0, 0, 0}}, {"ry", {1, 0, 0, 0, 0, 0}},
                 {"roll", {0, 0, 0, 1, 0, 0}}, {"pitch", {0, 0, 0, 0, 1, 0}}});
  // A custom matrix with an arbitrary entry: (P_2R)_{1,2} = 0.5, right vertical -> roll rate.
  check_mapping("{mode: custom, v_max: 2, w_max: 2, p2r: [0, 0.5, 0, 0, 0, 0, 0, 0, 0]}",
                {{"ry", {0, 0, 0, 0.5, 0, 0}}, {"lx", {0, 0, 0, 0, 0, 0}}});
}

TEST(RcAdmittance, DeadBandAndFullThrow) {
  PluginHarness h("rc_admittance", "{v_max: 2}");
  h.configure();
  h.activate();
  Sticks& s = live_sticks(h);
  // Inside the dead band (theta / full <= d): no command.
  s.right[1] = 0.9 * kDead * kFull;
  h.step();
  EXPECT_EQ(h.output<Reference>("reference").v_WB_W[0], 0.0);
  // Just outside: (x - d) / (1 - d), continuous at the edge.
  s.right[1] = 2.0 * kDead * kFull;
  h.step();
  EXPECT_NEAR(h.output<Reference>("reference").v_WB_W[0], kDead / (1.0 - kDead), kTol);
  // Beyond full throw: clipped to 1, v = v_max/2 = 1 m/s.
  s.right[1] = 1.3 * kFull;
  h.step();
  EXPECT_NEAR(h.output<Reference>("reference").v_WB_W[0], 1.0, kTol);
}

// Rate control with a constant forward speed v (right stick) and yaw rate w
// (left stick): the reference flies the arc p(t) = p0 + (v / w) (sin wt,
// 1 - cos wt, 0) rotated by the initial yaw, R_ref = R0 R_z(w t), exactly
// (eq. 9 integrated on SO(3) with the inputs held per tick).
TEST(RcAdmittance, RateControlIntegratesTheArcExactly) {
  PluginHarness h("rc_admittance", "{v_max: 1, w_max: 1}");
  State& x = h.input<State>("state");
  const double yaw0 = 0.4;
  x.p_WB[0] = 1.0;
  x.p_WB[1] = -2.0;
  x.p_WB[2] = 1.5;
  x.q_WB[0] = std::cos(yaw0 / 2);
  x.q_WB[3] = std::sin(yaw0 / 2);
  h.configure();
  h.activate();  // p_ref, R_ref from the state
  Sticks& s = live_sticks(h);
  s.right[1] = 0.3;   // forward
  s.left[0] = -0.2;   // left stick to the left: yaw left (+z)
  const double v = 0.5 * command(0.3);
  const double w = 0.5 * command(0.2);
  const int n = 2000;  // 2 s at 1 kHz
  for (int k = 0; k < n; ++k) h.step();
  h.step();  // outputs p_ref(t_n) (integrated over n steps) with the velocity at t_n
  const double t = n * 1e-3;
  const Reference& r = h.output<Reference>("reference");
  const double a = yaw0;
  const double dx = v / w * std::sin(w * t), dy = v / w * (1.0 - std::cos(w * t));
  constexpr double kIntTol = 1e-9;  // 2000 exact steps: rounding accumulates
  EXPECT_NEAR(r.p_WB[0], 1.0 + std::cos(a) * dx - std::sin(a) * dy, kIntTol);
  EXPECT_NEAR(r.p_WB[1], -2.0 + std::sin(a) * dx + std::cos(a) * dy, kIntTol);
  EXPECT_NEAR(r.p_WB[2], 1.5, kTol);
  const double yaw = a + w * t;
  EXPECT_NEAR(std::abs(r.q_WB[0]), std::cos(yaw / 2), kIntTol);
  EXPECT_NEAR(r.q_WB[3] * (r.q_WB[0] < 0 ? -1 : 1), std::sin(yaw / 2), kIntTol);
  // v_WB_W = R_ref v_B: along the reference's heading.
  EXPECT_NEAR(r.v_WB_W[0], v * std::cos(yaw), kIntTol);
  EXPECT_NEAR(r.v_WB_W[1], v * std::sin(yaw), kIntTol);
  EXPECT_NEAR(r.w_WB_B[2], w, kTol);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.a_WB_W[i], 0.0);
}

TEST(RcAdmittance, InitialPoseFromParameters) {
  PluginHarness h("rc_admittance",
                  "{initial_pose: param, initial_p_WB: [1, 2, 3], initial_rpy: [0, 0, 1.2]}");
  h.input<State>("state").p_WB[0] = 99.0;  // ignored
  h.configure();
  h.activate();
  live_sticks(h);
  h.step();
  const Reference& r = h.output<Reference>("reference");
  EXPECT_NEAR(r.p_WB[0], 1.0, kTol);
  EXPECT_NEAR(r.p_WB[1], 2.0, kTol);
  EXPECT_NEAR(r.p_WB[2], 3.0, kTol);
  EXPECT_NEAR(r.q_WB[0], std::cos(0.6), kTol);
  EXPECT_NEAR(r.q_WB[3], std::sin(0.6), kTol);
}

// Recentering (eq. 10): tau_rec = -K_rec/2 (R - R^T)^vee; a single-axis
// deflection a gives -K_rec/2 * 2 sin(a) = -K_rec sin(a) on that axis.
TEST(RcAdmittance, RecenteringTorque) {
  PluginHarness h("rc_admittance", "{k_rec: 0.6}");
  h.configure();
  h.activate();
  Sticks& s = live_sticks(h);
  s.left[0] = 0.1;
  s.left[1] = -0.25;
  s.right[0] = -0.3;
  h.step();
  const HapticFeedback& fb = h.output<HapticFeedback>("haptic_feedback");
  // Left stick R_x(0.1) R_y(-0.25): vee = (sin a (1 + cos b), sin b (1 + cos a), sin a sin b).
  const double a = 0.1, b = -0.25;
  EXPECT_NEAR(fb.tau[0], -0.3 * std::sin(a) * (1 + std::cos(b)), kTol);
  EXPECT_NEAR(fb.tau[1], -0.3 * std::sin(b) * (1 + std::cos(a)), kTol);
  EXPECT_NEAR(fb.tau[2], -0.6 * std::sin(-0.3), kTol);
  EXPECT_NEAR(fb.tau[3], 0.0, kTol);
}

// Eq. 11: tau_fb,ext = P^T (K_ext o w_ext_B) per stick. Pushing on a wall:
// the stick deflection commands a motion into the wall, the wall pushes the
// robot back (estimated wrench opposite the motion), and the torque on the
// stick that commands it resists the deflection. K_rec = 0 isolates it.
TEST(RcAdmittance, FeedbackResistsThePushOnAWall) {
  struct Push {
    const char* input;
    double theta;        // deflection (commands a motion along +axis or -axis)
    double wrench[6];    // the wall's reaction on the robot, in B
    int axis;            // stick axis that must feel it (lx, ly, rx, ry)
    double gain;         // k_ext component
  };
  const Push pushes[] = {
      // right stick forward -> +x_B into a wall ahead; the wall pushes -x_B
      {"ry", 0.3, {-10, 0, 0, 0, 0, 0}, 3, 0.02},
      // right stick to the right -> -y_B; the wall on the right pushes +y_B
      {"rx", 0.3, {0, 8, 0, 0, 0, 0}, 2, 0.02},
      // left stick up -> +z_B; the ceiling pushes -z_B
      {"ly", 0.3, {0, 0, -5, 0, 0, 0}, 1, 0.02},
      // left stick right -> yaw right (-z); the obstacle's torque is +z
      {"lx", 0.3, {0, 0, 0, 0, 0, 1.5}, 0, 0.1},
  };
  for (const Push& p : pushes) {
    PluginHarness h("rc_admittance", "{k_rec: 0, ext_deadband: 0}");
    h.configure();
    h.activate();
    Sticks& s = live_sticks(h);
    set_input(s, p.input, p.theta);
    Wrench& w = h.input<Wrench>("wrench_est");
    for (int i = 0; i < 3; ++i) {
      w.f[i] = p.wrench[i];
      w.tau[i] = p.wrench[3 + i];
    }
    w.frame = 1.0;
    h.step();
    const HapticFeedback& fb = h.output<HapticFeedback>("haptic_feedback");
    double push = 0.0;  // |k w| along the commanded axis
    for (double c : p.wrench) push += std::abs(c);
    for (int j = 0; j < 4; ++j) {
      if (j == p.axis) {
        // Opposite sign to the deflection: it resists; magnitude k |w|.
        EXPECT_LT(fb.tau[j] * p.theta, 0.0) << p.input;
        EXPECT_NEAR(fb.tau[j], -std::copysign(p.gain * push, p.theta), kTol) << p.input;
      } else {
        EXPECT_EQ(fb.tau[j], 0.0) << p.input << " axis " << j;
      }
    }
  }
}

TEST(RcAdmittance, WorldFrameWrenchIsExpressedInTheBody) {
  // Body yawed by +90 deg, so x_B = y_W: the wall ahead pushes along -y_W,
  // f_W = (0, -10, 0), which is f_B = R^T f_W = (-10, 0, 0).
  PluginHarness h("rc_admittance", "{k_rec: 0, ext_deadband: 0}");
  State& x = h.input<State>("state");
  x.q_WB[0] = std::cos(std::numbers::pi / 4);
  x.q_WB[3] = std::sin(std::numbers::pi / 4);
  h.configure();
  h.activate();
  Sticks& s = live_sticks(h);
  s.right[1] = 0.3;
  Wrench& w = h.input<Wrench>("wrench_est");
  w.f[1] = -10.0;
  w.frame = 0.0;
  h.step();
  EXPECT_NEAR(h.output<HapticFeedback>("haptic_feedback").tau[3], -0.2, kTol);
}

TEST(RcAdmittance, TorqueLimitAndDeadBand) {
  PluginHarness h("rc_admittance", "{k_rec: 0.5, ext_deadband: 0.01}");
  h.configure();
  h.activate();
  Sticks& s = live_sticks(h);
  Wrench& w = h.input<Wrench>("wrench_est");
  w.frame = 1.0;
  const HapticFeedback& fb = h.output<HapticFeedback>("haptic_feedback");
  // A huge push: clipped to the device's 0.441 N m.
  s.right[1] = 0.3;
  w.f[0] = -500.0;
  h.step();
  EXPECT_EQ(fb.tau[3], -kLimit);
  w.f[0] = 500.0;
  h.step();
  EXPECT_EQ(fb.tau[3], kLimit);
  // A small estimate (k |f| = 0.02 * 0.4 = 0.008 N m < 0.01): nothing but recentering.
  w.f[0] = -0.4;
  h.step();
  EXPECT_NEAR(fb.tau[3], -0.5 * std::sin(0.3), kTol);
  // Above the dead band by 0.004 N m (k |f| = 0.014): only the excess passes.
  w.f[0] = -0.7;
  h.step();
  EXPECT_NEAR(fb.tau[3], -0.5 * std::sin(0.3) - 0.004, kTol);
  // Recentering alone is limited too (k_rec 2, stick at 0.4 rad: 0.78 N m).
  h.set_param("k_rec", 2.0);
  w.f[0] = 0.0;
  s.right[1] = 0.4;
  h.step();
  EXPECT_EQ(fb.tau[3], -kLimit);
}

// The failsafe in simulated time: sticks.valid drops to 0 at 0.5 s for 0.2 s.
// Meanwhile the reference velocity is zero and the reference position holds
// where it was; the output `failsafe` says so; the sticks get no torque. When
// valid returns the reference moves on from the held position.
TEST(RcAdmittance, FailsafeHoldsAndRecovers) {
  PluginHarness h("rc_admittance", "{v_max: 1}");
  h.configure();
  h.activate();
  Sticks& s = live_sticks(h);
  s.right[1] = 0.3;
  const double v = 0.5 * command(0.3);
  const Reference& r = h.output<Reference>("reference");
  const double& failsafe = h.output<Scalar>("failsafe").value;
  double held_x = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    s.valid = (k >= 500 && k < 700) ? 0.0 : 1.0;
    h.step();
    if (k < 500) {
      EXPECT_EQ(failsafe, 0.0);
      EXPECT_NEAR(r.p_WB[0], v * t, 1e-12) << t;
      EXPECT_NEAR(r.v_WB_W[0], v, kTol);
      held_x = r.p_WB[0] + v * 1e-3;  // p_ref(0.5 s), reached after this step
    } else if (k < 700) {
      EXPECT_EQ(failsafe, 1.0) << t;
      EXPECT_EQ(r.v_WB_W[0], 0.0) << t;
      EXPECT_EQ(r.w_WB_B[2], 0.0);
      EXPECT_NEAR(r.p_WB[0], held_x, 1e-12) << t;
      for (double tau : h.output<HapticFeedback>("haptic_feedback").tau) EXPECT_EQ(tau, 0.0);
    } else {
      EXPECT_EQ(failsafe, 0.0) << t;
      EXPECT_NEAR(r.v_WB_W[0], v, kTol);
      EXPECT_NEAR(r.p_WB[0], held_x + v * (t - 0.7), 1e-12) << t;
    }
  }
}

TEST(RcAdmittance, NonFiniteSticksAndStaleSourceTripTheFailsafe) {
  {
    PluginHarness h("rc_admittance");
    h.configure();
    h.activate();
    Sticks& s = live_sticks(h);
    s.right[1] = 0.3;
    h.step();
    EXPECT_EQ(h.output<Scalar>("failsafe").value, 0.0);
    s.left[0] = std::nan("");
    h.step();
    EXPECT_EQ(h.output<Scalar>("failsafe").value, 1.0);
    EXPECT_EQ(h.output<Reference>("reference").v_WB_W[0], 0.0);
    s.left[0] = 0.0;
    h.step();
    EXPECT_EQ(h.output<Scalar>("failsafe").value, 0.0);
  }
  {
    // stale_timeout 0.05 s at 1 kHz: after 50 ticks of bit-identical sticks.
    PluginHarness h("rc_admittance", "{stale_timeout: 0.05}");
    h.configure();
    h.activate();
    Sticks& s = live_sticks(h);
    s.right[1] = 0.3;
    int first_stale = -1;
    for (int k = 0; k < 100; ++k) {
      h.step();
      if (first_stale < 0 && h.output<Scalar>("failsafe").value == 1.0) first_stale = k;
    }
    // Tick 0 is the first sample; ticks 1..50 are unchanged: 50 x 1 ms.
    EXPECT_EQ(first_stale, 50);
    s.right[1] = 0.3001;  // a fresh frame
    h.step();
    EXPECT_EQ(h.output<Scalar>("failsafe").value, 0.0);
  }
}

#ifdef OMNIEXEC_HAVE_FINGER
// The closed haptic loop, finger -> sticks -> rc_admittance -> torques ->
// finger (one tick late, as the scenario's `delayed:` does): the operator
// holds the right stick forward with 0.15 N m, which settles where the
// recentering spring balances it, K_rec sin(theta) = 0.15 N m; then lets go
// at 1 s and the stick returns to the centre under eq. 6 and K_rec alone.
TEST(RcAdmittance, RecenteringReturnsTheStickWhenTheOperatorLetsGo) {
  PluginHarness finger("finger",
                       "{profile_ry: step, amplitude: [0, 0, 0, 0.15, 0, 0], release_at: [inf, inf, inf, 1.0]}");
  PluginHarness host("rc_admittance", "{k_rec: 0.5}");
  finger.configure();
  host.configure();
  finger.activate();
  host.activate();
  const Sticks& s = finger.output<Sticks>("sticks");
  HapticFeedback last{};
  double theta_held = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    finger.input<HapticFeedback>("haptic_feedback") = last;  // previous tick's torques
    finger.step();
    host.input<Sticks>("sticks") = s;
    host.step();
    last = host.output<HapticFeedback>("haptic_feedback");
    if (k == 999) theta_held = s.right[1];
  }
  // Held: 0.5 sin(theta) = 0.15 (settled: the loop's slowest pole is about -20 1/s).
  EXPECT_NEAR(theta_held, std::asin(0.3), 1e-6);
  // Let go: back at the centre (|theta| < 1e-6 rad) 2 s later, and at rest.
  EXPECT_NEAR(s.right[1], 0.0, 1e-6);
  EXPECT_NEAR(s.rate[3], 0.0, 1e-5);
  EXPECT_EQ(host.output<Reference>("reference").v_WB_W[0], 0.0);  // inside the dead band
}
#endif

}  // namespace
}  // namespace omniexec
