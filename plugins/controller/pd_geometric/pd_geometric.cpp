// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "pd_geometric" (controller): geometric PD (+ optional I) tracking
// controller on SE(3) after Lee, Leok, McClamroch (CDC 2010), for a fully
// actuated vehicle: the force is commanded directly in B instead of through
// the thrust axis. The baseline for plugin-swap experiments.
//
//   e_p = p_WB - p_ref                  e_v = v_WB_W - v_ref              (W)
//   e_R = 1/2 (R_ref^T R_WB - R_WB^T R_ref)^vee
//   e_w = w_B - w_d_B,  w_d_B = R_WB^T R_ref w_ref                       (B)
//   i_f <- clamp(i_f - m K_i e_p dt, +-i_f,max)                  [N]   (W)
//   i_t <- clamp(i_t - K_iR e_R dt, +-i_t,max)                   [N m] (B)
//   f_W = m (a_ref - K_p e_p - K_d e_v + g e_z) + i_f
//   f_B = R_WB^T f_W                                  (- f_ext_hat_B when use_estimate)
//   tau_B = -K_R e_R - K_w e_w + w_B x (J w_B) - J (w_B x w_d_B) + i_t
//                                                    (- tau_ext_hat_B when use_estimate)
//
// K_* diagonal (per axis of W for position, of B for attitude). The last
// torque term is Lee's feed-forward -J (w^ R^T R_d w_d - R^T R_d w_d_dot) with
// w_d_dot = 0 (the Reference signal carries no angular acceleration).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;

using omniquad::all_finite;
using omniquad::finite3;
using omniquad::rotation_from;
using omniquad::format_double;
using omniquad::vee_of_difference;

using omniquad::read3;

class PdGeometricController final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "geometric PD(+I) on SE(3) (Lee, Leok, McClamroch 2010), fully actuated: f_W = m (a_ref - "
        "Kp e_p - Kd e_v + g e_z), tau_B = -K_R e_R - K_w e_w + w x J w");
    omniquad::declare_vehicle_params(spec, omniquad::kMassProperties);
    spec.param_array("kp", {9.0, 9.0, 9.0}).unit("1/s^2").nonnegative()
        .doc("position gain per axis of W (the force is m kp e_p)");
    spec.param_array("kd", {6.0, 6.0, 6.0}).unit("1/s").nonnegative()
        .doc("velocity gain per axis of W (the force is m kd e_v)");
    spec.param_array("ki", {0.0, 0.0, 0.0}).unit("1/s^3").nonnegative()
        .doc("position integral gain per axis of W (the integral force grows by m ki e_p dt)");
    spec.param_double("integral_limit", 5.0).unit("N").nonnegative()
        .doc("clamp of the position integral force, per axis of W");
    spec.param_array("k_R", {6.0, 7.0, 4.0}).unit("N m/rad").nonnegative()
        .doc("attitude gain per body axis (roll, pitch, yaw)");
    spec.param_array("k_w", {1.5, 1.8, 1.4}).unit("N m s/rad").nonnegative()
        .doc("angular-rate gain per body axis");
    spec.param_array("ki_R", {0.0, 0.0, 0.0}).unit("N m/(rad s)").nonnegative()
        .doc("attitude integral gain per body axis");
    spec.param_double("attitude_integral_limit", 1.0).unit("N m").nonnegative()
        .doc("clamp of the attitude integral torque, per body axis");
    spec.param_bool("use_estimate", false)
        .doc("subtract wrench_est (disturbance feed-forward) from the command; needs the input "
             "connected");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0)
        .doc("gravity g, along -z of W, compensated by m g e_z");
    spec.input<State>("state", "measured p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s]");
    spec.input<Reference>(
        "reference", "p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s, ref. B], a_WB_W [m/s^2]");
    spec.input<Wrench>("wrench_est", "estimated external wrench [N, N m] (frame 1 = B, or 0 = W); "
                       "used only with use_estimate", /*optional=*/true);
    spec.output<Wrench>("wrench_cmd", "commanded actuator wrench: force [N], torque [N m] about "
                        "the body origin, frame 1 = B");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Every value meets its declaration (the executive checked it).
    const omniquad::RigidBody body = omniquad::rigid_body(params);
    mass_ = body.mass;
    inertia_ = body.inertia;
    kp_ = read3(params, "kp");
    kd_ = read3(params, "kd");
    ki_ = read3(params, "ki");
    k_R_ = read3(params, "k_R");
    k_w_ = read3(params, "k_w");
    ki_R_ = read3(params, "ki_R");
    integral_limit_ = params.get_double("integral_limit");
    attitude_integral_limit_ = params.get_double("attitude_integral_limit");
    gravity_ = params.get_double("gravity");
    use_estimate_ = params.get_bool("use_estimate") && ports.connected("wrench_est");

    state_ = &ports.input<State>("state");
    reference_ = &ports.input<Reference>("reference");
    estimate_ = &ports.input<Wrench>("wrench_est");
    out_ = &ports.output<Wrench>("wrench_cmd");
  }

  /// Non-real-time: integrators and output to zero, counters cleared.
  void activate(const StepContext&) override {
    i_f_W_.setZero();
    i_tau_B_.setZero();
    nonfinite_inputs_ = 0;
    write(Vec3::Zero(), Vec3::Zero());
  }

  /// Real-time: taking over from another controller (a timeline swap), the
  /// integrators start from zero; the PD part is a function of the current
  /// state and reference, so the command does not jump beyond the two laws'
  /// difference.
  void hand_over(const StepContext&) noexcept override {
    i_f_W_.setZero();
    i_tau_B_.setZero();
  }

  /// Real-time.
  void step(const StepContext& ctx) noexcept override {
    const State& x = *state_;
    const Reference& r = *reference_;
    Mat3 R_WB;
    Mat3 R_ref;
    if (!omniquad::state_and_reference(x, r, R_WB, R_ref) ||
        !(ctx.dt >= 0.0 && std::isfinite(ctx.dt))) {
      ++nonfinite_inputs_;  // hold the last good output and the integrators
      return;
    }
    Vec3 f_hat_B = Vec3::Zero();
    Vec3 tau_hat_B = Vec3::Zero();
    const Mat3 R_BW = R_WB.transpose();
    if (use_estimate_) {
      if (!omniquad::wrench_in_body(*estimate_, R_BW, f_hat_B, tau_hat_B)) {
        ++nonfinite_inputs_;
        return;
      }
    }
    const Vec3 w_B(x.w_WB_B[0], x.w_WB_B[1], x.w_WB_B[2]);

    const Vec3 e_p = ConstMap3(x.p_WB) - ConstMap3(r.p_WB);      // e_p = p - p_ref (W)
    const Vec3 e_v = ConstMap3(x.v_WB_W) - ConstMap3(r.v_WB_W);  // e_v = v - v_ref (W)
    const Vec3 e_R =
        0.5 * vee_of_difference(R_ref.transpose() * R_WB);  // e_R = 1/2 (R_ref^T R - R^T R_ref)^vee
    const Vec3 w_d_B = R_BW * (R_ref * ConstMap3(r.w_WB_B));  // w_d_B = R^T R_ref w_ref
    const Vec3 e_w = w_B - w_d_B;                             // e_w = w - w_d_B

    // Integrators (clamped, in force and torque units).
    // i_f <- clamp(i_f - m K_i e_p dt, +-i_f,max);  i_t <- clamp(i_t - K_iR e_R dt, +-i_t,max)
    const Vec3 i_f = (i_f_W_ - (mass_ * ctx.dt) * ki_.cwiseProduct(e_p))
                         .cwiseMax(-integral_limit_)
                         .cwiseMin(integral_limit_);
    const Vec3 i_t = (i_tau_B_ - ctx.dt * ki_R_.cwiseProduct(e_R))
                         .cwiseMax(-attitude_integral_limit_)
                         .cwiseMin(attitude_integral_limit_);

    // f_W = m (a_ref - K_p e_p - K_d e_v + g e_z) + i_f
    Vec3 f_W = mass_ * (ConstMap3(r.a_WB_W) - kp_.cwiseProduct(e_p) - kd_.cwiseProduct(e_v)) + i_f;
    f_W.z() += mass_ * gravity_;
    const Vec3 f_B = R_BW * f_W - f_hat_B;  // f_B = R^T f_W (- f_ext_hat_B)
    // tau_B = -K_R e_R - K_w e_w + w x J w - J (w x w_d_B) + i_t (- tau_ext_hat_B)
    const Vec3 tau_B = -k_R_.cwiseProduct(e_R) - k_w_.cwiseProduct(e_w) +
                       w_B.cross(inertia_ * w_B) - inertia_ * w_B.cross(w_d_B) + i_t - tau_hat_B;
    if (!f_B.allFinite() || !tau_B.allFinite()) {
      ++nonfinite_inputs_;
      return;
    }
    i_f_W_ = i_f;
    i_tau_B_ = i_t;
    write(f_B, tau_B);
  }

 private:
  void write(const Vec3& f, const Vec3& tau) noexcept {
    for (int i = 0; i < 3; ++i) {
      out_->f[i] = f[i];
      out_->tau[i] = tau[i];
    }
    out_->frame = kWrenchInBody;
  }

  double mass_ = 0.0;                // m [kg]
  Mat3 inertia_ = Mat3::Identity();  // J [kg m^2], in B
  double gravity_ = 0.0;             // g [m/s^2]
  Vec3 kp_ = Vec3::Zero();           // [1/s^2]
  Vec3 kd_ = Vec3::Zero();           // [1/s]
  Vec3 ki_ = Vec3::Zero();           // [1/s^3]
  Vec3 k_R_ = Vec3::Zero();          // [N m/rad]
  Vec3 k_w_ = Vec3::Zero();          // [N m s/rad]
  Vec3 ki_R_ = Vec3::Zero();         // [N m/(rad s)]
  double integral_limit_ = 0.0;           // [N]
  double attitude_integral_limit_ = 0.0;  // [N m]
  bool use_estimate_ = false;
  Vec3 i_f_W_ = Vec3::Zero();    // position integral force [N], W
  Vec3 i_tau_B_ = Vec3::Zero();  // attitude integral torque [N m], B
  std::int64_t nonfinite_inputs_ = 0;
  const State* state_ = nullptr;
  const Reference* reference_ = nullptr;
  const Wrench* estimate_ = nullptr;
  Wrench* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::PdGeometricController, "pd_geometric", "controller",
                       "1.0.0")
