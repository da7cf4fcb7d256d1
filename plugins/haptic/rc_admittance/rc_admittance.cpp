// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "rc_admittance" (haptic): the haptic RC joystick's host side in
// Mellet, Berra et al. (the paper), section III: reference generation from
// the sticks and the joystick body, and the force-feedback torques for the
// stick servos. See README.md for the frames, the matrices and the
// decisions; docs/haptics.md for how the loop is wired.
//
// Deflection commands (eq. 7-8, with the magnitude carried separately):
//   c_k = db( min(theta_k / theta_full,k, 1) Q(R_k) ),  k = L, R, C
//   Q(R) = (R - R^T)^vee / |(R - R^T)^vee|   (zero when |.| <= 1e-12)
//   db(x) = sign(x) max(|x| - d, 0) / (1 - d)   per component (dead band d)
//   v_1 = P_1L c_L + P_1R c_R + P_1C c_C,     w_2 = P_2L c_L + P_2R c_R + P_2C c_C
// Rate control (eq. 9), in the reference body frame:
//   v_ref_B = v_max/2 v_1,   w_ref_B = w_max/2 w_2
//   R_ref' = R_ref [w_ref_B]x,   p_ref' = R_ref v_ref_B   (integrated exactly per tick)
// Feedback (eq. 10-11), per stick axis (lx, ly, rx, ry):
//   tau_rec,k    = -K_rec/2 ((R_k - R_k^T)^vee)_{x,y}
//   tau_fb,ext,k = db_tau( ( P_k^T (K_ext o w_ext_B) )_{x,y} ),   P_k = [P_1k; P_2k]
//   tau_fb,total = clamp(tau_rec + tau_fb,ext, +-tau_limit)
// The stick admittance itself (eq. 6) runs on the device (README, "Where
// eq. 6 runs"); this task sees the positions it produces.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <string_view>

#include "haptic/stick_model.hpp"
#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

using haptic::Mat3;
using haptic::Vec3;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat69 = Eigen::Matrix<double, 6, 9>;

using omniexec::format_double;

// The six selection matrices, in the layout [v_1; w_2] = P [c_L; c_R; c_C]:
// rows 0-2 are P_1* (linear velocity x, y, z), rows 3-5 P_2* (roll, pitch,
// yaw rate); columns 0-2 act on c_L, 3-5 on c_R, 6-8 on c_C. Entry (row,
// column) of P_1R is P(row, 3 + column), of P_2C P(3 + row, 6 + column).
constexpr int kL = 0, kR = 3, kC = 6;                        // column blocks c_L, c_R, c_C
constexpr int kVx = 0, kVy = 1, kVz = 2, kWx = 3, kWy = 4, kWz = 5;  // rows
constexpr int kAboutX = 0, kAboutY = 1;  // c_k components: x (horizontal), y (vertical)

// Stick conventions (stick_model.hpp): about y positive = stick pushed up
// (forward), about x positive = stick pushed right. Robot (FLU): up -> +x or
// +z; right -> -y (right) or -yaw rate (yaw right, clockwise seen from above).
// The body: roll (about x_C) -> roll rate, pitch (about y_C) -> pitch rate, +1.
void set_body_tilt(Mat69& p) {
  p(kWx, kC + kAboutX) = 1.0;  // (P_2C)_{1,1}: body roll  -> roll rate
  p(kWy, kC + kAboutY) = 1.0;  // (P_2C)_{2,2}: body pitch -> pitch rate
}

Mat69 mode_matrix(int mode) {
  Mat69 p = Mat69::Zero();
  switch (mode) {
    case 1:  // left: elevator (x) / rudder (yaw); right: throttle (z) / aileron (y)
      p(kVx, kL + kAboutY) = 1.0;
      p(kWz, kL + kAboutX) = -1.0;
      p(kVz, kR + kAboutY) = 1.0;
      p(kVy, kR + kAboutX) = -1.0;
      break;
    case 2:  // the paper's words: left: throttle (z) / yaw; right: x / y
      p(kVz, kL + kAboutY) = 1.0;   // (P_1L)_{3,2}: left vertical   -> z velocity
      p(kWz, kL + kAboutX) = -1.0;  // (P_2L)_{3,1}: left horizontal -> yaw rate
      p(kVx, kR + kAboutY) = 1.0;   // (P_1R)_{1,2}: right vertical  -> x velocity
      p(kVy, kR + kAboutX) = -1.0;  // (P_1R)_{2,1}: right horizontal -> y velocity
      break;
    case 3:  // left: elevator (x) / aileron (y); right: throttle (z) / rudder (yaw)
      p(kVx, kL + kAboutY) = 1.0;
      p(kVy, kL + kAboutX) = -1.0;
      p(kVz, kR + kAboutY) = 1.0;
      p(kWz, kR + kAboutX) = -1.0;
      break;
    case 4:  // left: throttle (z) / aileron (y); right: elevator (x) / rudder (yaw)
      p(kVz, kL + kAboutY) = 1.0;
      p(kVy, kL + kAboutX) = -1.0;
      p(kVx, kR + kAboutY) = 1.0;
      p(kWz, kR + kAboutX) = -1.0;
      break;
    default:
      break;
  }
  set_body_tilt(p);
  return p;
}

// Per-component dead band on a normalised command in [-1, 1], rescaled so
// that full throw stays 1: db(x) = sign(x) max(|x| - d, 0) / (1 - d).
inline double dead_band_unit(double x, double d) noexcept {
  const double m = std::abs(x) - d;
  if (!(m > 0.0)) return 0.0;
  return std::copysign(m / (1.0 - d), x);
}

// Dead band on a torque [N m], not rescaled: sign(x) max(|x| - d, 0).
inline double dead_band(double x, double d) noexcept {
  const double m = std::abs(x) - d;
  if (!(m > 0.0)) return 0.0;
  return std::copysign(m, x);
}

inline double clamp_abs(double x, double limit) noexcept {
  return x > limit ? limit : (x < -limit ? -limit : x);
}

inline bool finite_n(const double* v, int n) noexcept {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// Unit quaternion (w, x, y, z) -> Eigen quaternion; false when not finite or
// far from unit length.
inline bool quaternion_from(const double (&q)[4], Eigen::Quaterniond& out) noexcept {
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(n2 >= 0.25 && n2 <= 4.0)) return false;
  const double s = 1.0 / std::sqrt(n2);
  out = Eigen::Quaterniond(q[0] * s, q[1] * s, q[2] * s, q[3] * s);
  return true;
}

inline Mat3 skew(const Vec3& a) noexcept {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

// Integral over [0, h] of Exp(s [w]x) ds, divided by h (the SO(3) left
// Jacobian of phi = w h): I + (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2.
inline Mat3 left_jacobian(const Vec3& phi) noexcept {
  const double t = phi.norm();
  const Mat3 k = skew(phi);
  if (t < 1e-6) return Mat3::Identity() + 0.5 * k + (1.0 / 6.0) * k * k;
  const double t2 = t * t;
  return Mat3::Identity() + ((1.0 - std::cos(t)) / t2) * k + ((t - std::sin(t)) / (t2 * t)) * k * k;
}

class RcAdmittance final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "haptic RC joystick, host side (Mellet, Berra et al. eq. 7-11): sticks and body tilt -> "
        "rate-control reference; recentering + external-wrench feedback torques; failsafe hold");
    spec.param_string("mode", "mode2").one_of({"custom", "mode1", "mode2", "mode3", "mode4"})
        .doc("stick mapping: mode1, mode2 (the paper's words), mode3, mode4 (standard RC modes; "
             "body roll/pitch -> roll/pitch rate in all four), or custom (the p1l..p2c arrays)");
    for (const char* name : {"p1l", "p1r", "p1c", "p2l", "p2r", "p2c"}) {
      spec.param_array(name, std::vector<double>(9, 0.0)).unit("1").finite()
          .doc("mode custom: selection matrix P_" + std::string(name).substr(1) +
               " (3x3, row-major: rows = commanded axis x, y, z of v_1 (p1*) or w_2 (p2*), "
               "columns = deflection about x, y, z of the stick/body)");
    }
    spec.param_double("v_max", 1.0).unit("m/s").range(0.0, 20.0).tunable()
        .doc("v_max of eq. 9: v_ref = v_max/2 v_1 (full throw on one axis gives v_max/2)");
    spec.param_double("w_max", 1.0).unit("rad/s").range(0.0, 20.0).tunable()
        .doc("w_max of eq. 9: w_ref = w_max/2 w_2");
    spec.param_double("stick_full_throw", 0.45).unit("rad").range(0.0, kHalfPi).greater_than(0.0)
        .doc("stick deflection that counts as full throw (s = 1); beyond it s stays 1");
    spec.param_double("body_full_throw", 0.5).unit("rad").range(0.0, kHalfPi).greater_than(0.0)
        .doc("joystick body tilt that counts as full throw");
    spec.param_double("deadband", 0.02).unit("1").range(0.0, 0.5)
        .doc("dead band d on each component of the normalised deflection (fraction of full throw)");
    spec.param_double("k_rec", 0.5).unit("N m/rad").range(0.0, 100.0).tunable()
        .doc("recentering gain K_rec of eq. 10: tau_rec = -K_rec/2 (R - R^T)^vee (about K_rec theta)");
    spec.param_array("k_ext", {0.02, 0.02, 0.02, 0.1, 0.1, 0.1})
        .unit("N m/N (fx, fy, fz), N m/(N m) (tx, ty, tz)").range(0.0, 100.0)
        .doc("K_ext of eq. 11, per component of the estimated external wrench in B");
    spec.param_double("ext_deadband", 0.005).unit("N m").range(0.0, 1.0)
        .doc("dead band on each stick axis's external-feedback torque (keeps estimate noise off the fingers)");
    spec.param_double("torque_limit", 0.441).unit("N m").range(0.0, 10.0)
        .doc("servo torque limit of the device: each axis's total torque is clipped to +-limit");
    spec.param_double("stale_timeout", 0.0).unit("s").range(0.0, 60.0)
        .doc("failsafe when the sticks signal stays bit-identical this long (a frozen remote "
             "source); 0 = off (a simulated operator may hold perfectly still)");
    spec.param_string("initial_pose", "state").one_of({"state", "param"})
        .doc("where p_ref/R_ref start: state (the measured pose at activation) or param "
             "(initial_p_WB, initial_rpy)");
    spec.param_array("initial_p_WB", {0.0, 0.0, 0.0}).unit("m").range(-1e6, 1e6)
        .doc("initial_pose param: start of p_ref, in W");
    spec.param_array("initial_rpy", {0.0, 0.0, 0.0}).unit("rad").range(-10.0, 10.0)
        .doc("initial_pose param: start of R_ref, ZYX roll, pitch, yaw");
    spec.input<Sticks>("sticks", "stick angles [rad] (L, R), body roll/pitch [rad] (C), valid");
    spec.input<Wrench>("wrench_est", "estimated external wrench (frame 1 = B, or 0 = W) [N, N m]",
                       /*optional=*/true);
    spec.input<State>("state", "measured pose: the start of p_ref/R_ref; R_WB for a W-frame wrench",
                      /*optional=*/true);
    spec.output<Reference>("reference", "p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s, ref. B]; "
                           "a_WB_W = 0");
    spec.output<HapticFeedback>("haptic_feedback", "feedback torque per stick axis [N m]");
    spec.output<Scalar>("failsafe", "1 while holding (sticks invalid, non-finite or stale), else 0");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Each value meets its declaration (choices, sizes, ranges, finite
    // matrices); what is left is how the mode and the matrices go together.
    static const char* const kMatrices[6] = {"p1l", "p1r", "p1c", "p2l", "p2r", "p2c"};
    const std::size_t mode = params.get_choice("mode");  // 0 = custom, n = mode n
    if (mode == 0) {
      p_.setZero();
      for (int m = 0; m < 6; ++m) {
        const std::span<const double> a = params.get_array(kMatrices[m]);
        const int row0 = m < 3 ? 0 : 3;
        const int col0 = 3 * (m % 3);
        for (int i = 0; i < 9; ++i) p_(row0 + i / 3, col0 + i % 3) = a[i];
      }
    } else {
      for (const char* m : kMatrices) {
        if (params.where(m) != "default") {
          throw ConfigError(std::string(m) + " is given (" + params.where(m) + ") but mode = " +
                            params.get_string("mode") + " fixes the matrices; set mode: custom to use your own");
        }
      }
      p_ = mode_matrix(static_cast<int>(mode));
    }
    v_max_ = params.get_double("v_max");
    w_max_ = params.get_double("w_max");
    stick_full_ = params.get_double("stick_full_throw");
    body_full_ = params.get_double("body_full_throw");
    deadband_ = params.get_double("deadband");
    k_rec_ = params.get_double("k_rec");
    ext_deadband_ = params.get_double("ext_deadband");
    torque_limit_ = params.get_double("torque_limit");
    stale_timeout_ = params.get_double("stale_timeout");
    const std::span<const double> k = params.get_array("k_ext");
    for (int i = 0; i < 6; ++i) k_ext_[i] = k[i];
    init_from_state_ = params.get_choice("initial_pose") == 0;
    if (init_from_state_ && !ports.connected("state")) {
      throw ConfigError("initial_pose = state but the 'state' input is not connected "
                        "(connect it, or use initial_pose: param)");
    }
    const std::span<const double> p0 = params.get_array("initial_p_WB");
    const std::span<const double> rpy = params.get_array("initial_rpy");
    initial_p_ = Vec3(p0[0], p0[1], p0[2]);
    initial_q_ = Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
                 Eigen::AngleAxisd(rpy[0], Vec3::UnitX());
    has_wrench_ = ports.connected("wrench_est");
    has_state_ = ports.connected("state");
    sticks_ = &ports.input<Sticks>("sticks");
    wrench_ = &ports.input<Wrench>("wrench_est");
    state_ = &ports.input<State>("state");
    reference_ = &ports.output<Reference>("reference");
    feedback_ = &ports.output<HapticFeedback>("haptic_feedback");
    failsafe_ = &ports.output<Scalar>("failsafe");
  }

  /// Non-real-time: p_ref/R_ref from the measured pose (or the parameters),
  /// counters cleared, a holding reference and zero torques written.
  void activate(const StepContext&) override {
    nonfinite_inputs_ = 0;
    failsafe_entries_ = 0;
    unchanged_time_ = 0.0;
    have_last_ = false;
    holding_ = false;
    p_ref_ = initial_p_;
    q_ref_ = initial_q_;
    initialised_ = !init_from_state_ || latch_state();
    write_reference(Vec3::Zero(), Vec3::Zero());
    write_torques(Eigen::Vector4d::Zero());
    failsafe_->value = initialised_ ? 0.0 : 1.0;
  }

  /// Real-time.
  void step(const StepContext& ctx) noexcept override {
    if (!initialised_) {
      initialised_ = latch_state();
      if (!initialised_) {  // no usable pose yet: hold what we have
        failsafe_->value = 1.0;
        write_reference(Vec3::Zero(), Vec3::Zero());
        write_torques(Eigen::Vector4d::Zero());
        return;
      }
    }
    const Sticks& s = *sticks_;
    bool fail = !(s.valid >= 0.5);  // valid is 0 or 1; NaN fails too
    if (!finite_n(s.left, 2) || !finite_n(s.right, 2) || !finite_n(s.body, 2) || !finite_n(s.rate, 4)) {
      ++nonfinite_inputs_;
      fail = true;
    }
    // A frozen source: every stick value bit-identical to the last tick's.
    if (stale_timeout_ > 0.0) {
      if (have_last_ && std::memcmp(&last_sticks_, &s, sizeof(Sticks)) == 0) {
        unchanged_time_ += ctx.dt;
      } else {
        unchanged_time_ = 0.0;
      }
      std::memcpy(&last_sticks_, &s, sizeof(Sticks));
      have_last_ = true;
      if (unchanged_time_ >= stale_timeout_ - 1e-12) fail = true;
    }
    if (fail) {
      // Failsafe: zero-velocity reference at the held p_ref/R_ref, sticks limp.
      if (!holding_) ++failsafe_entries_;
      holding_ = true;
      failsafe_->value = 1.0;
      write_reference(Vec3::Zero(), Vec3::Zero());
      write_torques(Eigen::Vector4d::Zero());
      return;
    }
    holding_ = false;
    failsafe_->value = 0.0;

    // Stick and body orientations in C.
    const Mat3 R_L = haptic::stick_rotation(s.left[0], s.left[1]);
    const Mat3 R_R = haptic::stick_rotation(s.right[0], s.right[1]);
    const Mat3 R_C = haptic::body_rotation(s.body[0], s.body[1]);

    // c_k = db(min(theta_k / theta_full, 1) Q(R_k))       (eq. 7-8, magnitude carried apart)
    Vec9 c;
    c.segment<3>(kL) = haptic::deflection_command(R_L, stick_full_);
    c.segment<3>(kR) = haptic::deflection_command(R_R, stick_full_);
    c.segment<3>(kC) = haptic::deflection_command(R_C, body_full_);
    for (int i = 0; i < 9; ++i) c[i] = dead_band_unit(c[i], deadband_);

    // [v_1; w_2] = P [c_L; c_R; c_C]                        (eq. 7-8)
    const Vec6 u = p_ * c;
    const Vec3 v_B = (0.5 * v_max_) * u.head<3>();  // v_ref = v_max/2 v_1   (eq. 9)
    const Vec3 w_B = (0.5 * w_max_) * u.tail<3>();  // w_ref = w_max/2 w_2   (eq. 9)
    write_reference(v_B, w_B);

    // Feedback torques (eq. 10-11).
    Eigen::Vector4d tau;
    // tau_rec = -K_rec/2 [(R_L - R_L^T)^vee; (R_R - R_R^T)^vee]   (x, y components)
    const Vec3 rec_L = -0.5 * k_rec_ * haptic::vee_of_difference(R_L);
    const Vec3 rec_R = -0.5 * k_rec_ * haptic::vee_of_difference(R_R);
    tau << rec_L.x(), rec_L.y(), rec_R.x(), rec_R.y();
    Vec6 w_ext;
    if (external_wrench_B(w_ext)) {
      // tau_fb,ext,k = (P_k^T (K_ext o w_ext_B))_{x,y}: each stick axis feels the wrench
      // component along the direction it commands (power-conjugate map: it resists the push).
      const Vec6 kw = k_ext_.cwiseProduct(w_ext);
      const Vec3 ext_L = p_.middleCols<3>(kL).transpose() * kw;
      const Vec3 ext_R = p_.middleCols<3>(kR).transpose() * kw;
      tau[0] += dead_band(ext_L.x(), ext_deadband_);
      tau[1] += dead_band(ext_L.y(), ext_deadband_);
      tau[2] += dead_band(ext_R.x(), ext_deadband_);
      tau[3] += dead_band(ext_R.y(), ext_deadband_);
    }
    for (int i = 0; i < 4; ++i) tau[i] = clamp_abs(tau[i], torque_limit_);  // device limit
    write_torques(tau);

    // Integrate p_ref, R_ref over this tick with v_B, w_B held (exact):
    //   R_ref(t + h) = R_ref Exp(w_B h),   p_ref(t + h) = p_ref + R_ref J_l(w_B h) v_B h
    const double h = ctx.dt;
    const Vec3 phi = w_B * h;
    p_ref_ += q_ref_.toRotationMatrix() * (left_jacobian(phi) * v_B) * h;
    const double angle = phi.norm();
    if (angle > 0.0) q_ref_ = q_ref_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
    q_ref_.normalize();
  }

  /// Real-time: v_max, w_max and k_rec (the executive has checked the range).
  bool set_param(std::string_view name, double value) noexcept override {
    if (!std::isfinite(value) || value < 0.0) return false;
    if (name == "v_max") v_max_ = value;
    else if (name == "w_max") w_max_ = value;
    else if (name == "k_rec") k_rec_ = value;
    else return false;
    return true;
  }

 private:
  // p_ref, R_ref from the measured pose; false when it is not usable.
  bool latch_state() noexcept {
    const State& x = *state_;
    Eigen::Quaterniond q;
    if (!finite_n(x.p_WB, 3) || !quaternion_from(x.q_WB, q)) return false;
    p_ref_ = Vec3(x.p_WB[0], x.p_WB[1], x.p_WB[2]);
    q_ref_ = q;
    return true;
  }

  // The estimated external wrench in B, K_ext not applied; false when absent
  // or unusable (then no external feedback this tick).
  bool external_wrench_B(Vec6& w) noexcept {
    if (!has_wrench_) return false;
    const Wrench& e = *wrench_;
    if (!finite_n(e.f, 3) || !finite_n(e.tau, 3) || !valid_wrench_frame(e.frame)) {
      ++nonfinite_inputs_;
      return false;
    }
    Vec3 f(e.f[0], e.f[1], e.f[2]);
    Vec3 t(e.tau[0], e.tau[1], e.tau[2]);
    if (e.frame == kWrenchInWorld) {  // in W: express in B with the measured attitude
      Eigen::Quaterniond q;
      if (!has_state_ || !quaternion_from(state_->q_WB, q)) {
        ++nonfinite_inputs_;
        return false;
      }
      const Mat3 R_BW = q.toRotationMatrix().transpose();
      f = R_BW * f;
      t = R_BW * t;
    }
    w << f, t;
    return true;
  }

  void write_reference(const Vec3& v_B, const Vec3& w_B) noexcept {
    Reference& r = *reference_;
    const Vec3 v_W = q_ref_ * v_B;  // v_ref_W = R_ref v_ref_B
    for (int i = 0; i < 3; ++i) {
      r.p_WB[i] = p_ref_[i];
      r.v_WB_W[i] = v_W[i];
      r.w_WB_B[i] = w_B[i];
      r.a_WB_W[i] = 0.0;
    }
    r.q_WB[0] = q_ref_.w();
    r.q_WB[1] = q_ref_.x();
    r.q_WB[2] = q_ref_.y();
    r.q_WB[3] = q_ref_.z();
  }

  void write_torques(const Eigen::Vector4d& tau) noexcept {
    for (int i = 0; i < 4; ++i) feedback_->tau[i] = tau[i];
  }

  Mat69 p_ = Mat69::Zero();   // [P_1L P_1R P_1C; P_2L P_2R P_2C]
  double v_max_ = 0.0;        // m/s
  double w_max_ = 0.0;        // rad/s
  double stick_full_ = 0.45;  // rad
  double body_full_ = 0.5;    // rad
  double deadband_ = 0.0;     // fraction of full throw
  double k_rec_ = 0.0;        // N m/rad
  Vec6 k_ext_ = Vec6::Zero(); // N m/N, N m/(N m)
  double ext_deadband_ = 0.0; // N m
  double torque_limit_ = 0.0; // N m
  double stale_timeout_ = 0.0;  // s, 0 = off
  bool init_from_state_ = true;
  Vec3 initial_p_ = Vec3::Zero();
  Eigen::Quaterniond initial_q_ = Eigen::Quaterniond::Identity();
  bool has_wrench_ = false;
  bool has_state_ = false;

  // Run state.
  Vec3 p_ref_ = Vec3::Zero();                                // m, in W
  Eigen::Quaterniond q_ref_ = Eigen::Quaterniond::Identity();  // R_ref
  bool initialised_ = false;
  bool holding_ = false;
  Sticks last_sticks_{};
  bool have_last_ = false;
  double unchanged_time_ = 0.0;          // s the sticks have been bit-identical
  std::int64_t nonfinite_inputs_ = 0;    // ticks with a refused input
  std::int64_t failsafe_entries_ = 0;    // times the failsafe engaged

  const Sticks* sticks_ = nullptr;
  const Wrench* wrench_ = nullptr;
  const State* state_ = nullptr;
  Reference* reference_ = nullptr;
  HapticFeedback* feedback_ = nullptr;
  Scalar* failsafe_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::RcAdmittance, "rc_admittance", "haptic", "1.0.0")
