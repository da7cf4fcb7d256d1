// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "impedance" (controller): the impedance controller of Mellet, Berra et
// al. (the paper), section II, for the fully actuated tilt-rotor vehicle.
//
// Errors, body frame (paper eq. 3):
//   e_p = R_WB^T (p_WB - p_ref)         e_R = 1/2 (R_ref^T R_WB - R_WB^T R_ref)^vee
//   e_v = R_WB^T (v_WB - v_ref)         e_w = w_B - R_WB^T R_ref w_ref
// stacked e_pose = [e_p; e_R], e_vel = [e_v; e_w].
//
// Target behaviour (paper eq. 2): M_v a + D_v e_vel + K_v e_pose = tau_ext,
// a = nu_dot - a_ref the acceleration error, realised through the vehicle
// dynamics M nu_dot + C nu + g = tau_a + tau_ext (paper eq. 1) by
//
//   tau_a = M a_ref + C nu + g - M M_v^-1 (D_v e_vel + K_v e_pose)
//           + (M M_v^-1 - I) tau_ext_hat
//
// with, in B (README "Body-frame formulation" derives each term):
//   M      = blkdiag(m I, J)
//   M a_ref + C nu = [ m R_WB^T a_ref_W ;  J (-w_B x w_d_B) + w_B x (J w_B) ],
//                    w_d_B = R_WB^T R_ref w_ref (the reference rate in B)
//   g      = [ m g R_WB^T e_z ; 0 ]
// M_v, D_v, K_v diagonal (6 each). tau_ext_hat is the `wrench_est` input (in B);
// it drops out when M_v = M. Output: tau_a in B (`wrench_cmd`, frame 1).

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
// M_v may be as small as M / kMaxInertiaRatio on each axis: the feedback gain
// M M_v^-1 is at most kMaxInertiaRatio.
constexpr double kMaxInertiaRatio = 100.0;
// Entries of M M_v^-1 within this distance of the identity are snapped to it,
// so that M_v = M (given as 0 = "the vehicle's own") drops the estimate
// exactly even though J carries rounding-level products of inertia.
constexpr double kSnap = 1e-12;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;

using omniquad::all_finite;
using omniquad::finite3;
using omniquad::rotation_from;
using omniquad::format_double;
using omniquad::vee_of_difference;

Vec6 read6(const Params& params, const char* name) {
  const std::span<const double> v = params.get_array(name);  // 6 values >= 0, declared
  return Eigen::Map<const Vec6>(v.data());
}

class ImpedanceController final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "impedance controller (Mellet, Berra et al. eq. 2-3): M_v a + D_v e_vel + K_v e_pose = "
        "tau_ext; commands the actuator wrench in B");
    omniquad::declare_vehicle_params(spec, omniquad::kMassProperties);
    spec.param_array("virtual_inertia", {0.0, 0.0, 0.0, 0.0, 0.0, 0.0})
        .unit("kg (x, y, z), kg m^2 (roll, pitch, yaw)")
        .nonnegative()
        .doc("diagonal of the virtual inertia M_v, body axes; 0 = the vehicle's own (m, or J_ii): "
             "M_v = M on that axis. Each nonzero entry must be >= 1/100 of the vehicle's");
    spec.param_array("damping", {12.6, 12.6, 12.6, 1.5, 1.8, 1.4})
        .unit("N s/m (x, y, z), N m s/rad (roll, pitch, yaw)")
        .nonnegative()
        .doc("diagonal of the virtual damping D_v, body axes");
    spec.param_array("stiffness", {18.9, 18.9, 18.9, 6.0, 7.0, 4.0})
        .unit("N/m (x, y, z), N m/rad (roll, pitch, yaw)")
        .nonnegative()
        .doc("diagonal of the virtual stiffness K_v, body axes");
    spec.param_bool("use_estimate", true)
        .doc("use wrench_est in (M M_v^-1 - I) tau_ext_hat; only matters when M_v != M and the "
             "input is connected");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0)
        .doc("gravity g, along -z of W, compensated by m g R_WB^T e_z");
    spec.input<State>("state", "measured p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s]");
    spec.input<Reference>(
        "reference", "p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s, ref. B], a_WB_W [m/s^2]");
    spec.input<Wrench>("wrench_est", "estimated external wrench tau_ext_hat [N, N m] (frame 1 = B, "
                       "or 0 = W)", /*optional=*/true);
    spec.output<Wrench>("wrench_cmd", "actuator wrench tau_a: force [N], torque [N m] about the "
                        "body origin, frame 1 = B");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Every value meets its declaration (the executive checked it).
    const omniquad::RigidBody body = omniquad::rigid_body(params);
    mass_ = body.mass;
    inertia_ = body.inertia;
    gravity_ = params.get_double("gravity");
    damping_ = read6(params, "damping");
    stiffness_ = read6(params, "stiffness");

    // M_v; 0 = the vehicle's own value on that axis.
    Vec6 mv = read6(params, "virtual_inertia");
    const Vec6 own = (Vec6() << mass_, mass_, mass_, inertia_.diagonal()).finished();
    static const char* const kAxis[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
      if (mv[i] == 0.0) {
        mv[i] = own[i];
      } else if (mv[i] < own[i] / kMaxInertiaRatio) {
        throw ConfigError("virtual_inertia[" + std::to_string(i) + "] (" + kAxis[i] + ") = " +
                          format_double(mv[i]) + " is below 1/100 of the vehicle's " + format_double(own[i]) +
                          ": the gain M M_v^-1 would exceed 100");
      }
    }
    // G = M M_v^-1 (block diagonal), E = G - I.
    gain_lin_ = Vec3::Constant(mass_).cwiseQuotient(mv.head<3>());
    gain_rot_ = inertia_ * mv.tail<3>().cwiseInverse().asDiagonal();
    for (int i = 0; i < 3; ++i) {
      if (std::abs(gain_lin_[i] - 1.0) <= kSnap) gain_lin_[i] = 1.0;
      for (int j = 0; j < 3; ++j) {
        const double id = i == j ? 1.0 : 0.0;
        if (std::abs(gain_rot_(i, j) - id) <= kSnap) gain_rot_(i, j) = id;
      }
    }
    est_lin_ = gain_lin_ - Vec3::Ones();
    est_rot_ = gain_rot_ - Mat3::Identity();
    const bool estimate_matters = !est_lin_.isZero(0.0) || !est_rot_.isZero(0.0);
    use_estimate_ = params.get_bool("use_estimate") && estimate_matters &&
                    ports.connected("wrench_est");

    state_ = &ports.input<State>("state");
    reference_ = &ports.input<Reference>("reference");
    estimate_ = &ports.input<Wrench>("wrench_est");
    out_ = &ports.output<Wrench>("wrench_cmd");
  }

  /// Non-real-time: the output starts at zero (frame B), counters cleared.
  void activate(const StepContext&) override {
    nonfinite_inputs_ = 0;
    write(Vec3::Zero(), Vec3::Zero());
  }

  /// Real-time.
  void step(const StepContext&) noexcept override {
    const State& x = *state_;
    const Reference& r = *reference_;
    Mat3 R_WB;
    Mat3 R_ref;
    if (!omniquad::state_and_reference(x, r, R_WB, R_ref)) {
      ++nonfinite_inputs_;  // hold the last good output
      return;
    }
    const Mat3 R_BW = R_WB.transpose();
    const Vec3 w_B(x.w_WB_B[0], x.w_WB_B[1], x.w_WB_B[2]);

    Vec6 e_pose;
    Vec6 e_vel;
    e_pose.head<3>() = R_BW * (ConstMap3(x.p_WB) - ConstMap3(r.p_WB));  // e_p = R^T (p - p_ref)
    e_pose.tail<3>() =
        0.5 * vee_of_difference(R_ref.transpose() * R_WB);  // e_R = 1/2 (R_ref^T R - R^T R_ref)^vee
    e_vel.head<3>() = R_BW * (ConstMap3(x.v_WB_W) - ConstMap3(r.v_WB_W));  // e_v = R^T (v - v_ref)
    const Vec3 w_d_B = R_BW * (R_ref * ConstMap3(r.w_WB_B));  // w_d_B = R^T R_ref w_ref
    e_vel.tail<3>() = w_B - w_d_B;                            // e_w = w_B - R^T R_ref w_ref

    // h = D_v e_vel + K_v e_pose
    const Vec6 h = damping_.cwiseProduct(e_vel) + stiffness_.cwiseProduct(e_pose);

    // Translational part, in B:
    // f_a = m R^T a_ref_W + m g R^T e_z - (m / m_v) h_lin + (m / m_v - 1) f_ext_hat
    Vec3 f = mass_ * (R_BW * ConstMap3(r.a_WB_W)) + (mass_ * gravity_) * R_BW.col(2) -
             gain_lin_.cwiseProduct(h.head<3>());
    // Rotational part, in B:
    // tau_a = J (-w x w_d) + w x J w - J J_v^-1 h_rot + (J J_v^-1 - I) tau_ext_hat
    Vec3 tau = inertia_ * (-w_B.cross(w_d_B)) + w_B.cross(inertia_ * w_B) - gain_rot_ * h.tail<3>();

    if (use_estimate_) {
      Vec3 f_hat;
      Vec3 tau_hat;
      if (!omniquad::wrench_in_body(*estimate_, R_BW, f_hat, tau_hat)) {
        ++nonfinite_inputs_;
        return;
      }
      f += est_lin_.cwiseProduct(f_hat);  // + (M M_v^-1 - I) tau_ext_hat
      tau += est_rot_ * tau_hat;
    }
    if (!f.allFinite() || !tau.allFinite()) {
      ++nonfinite_inputs_;
      return;
    }
    write(f, tau);
  }

 private:
  void write(const Vec3& f, const Vec3& tau) noexcept {
    for (int i = 0; i < 3; ++i) {
      out_->f[i] = f[i];
      out_->tau[i] = tau[i];
    }
    out_->frame = kWrenchInBody;
  }

  double mass_ = 0.0;                 // m [kg]
  Mat3 inertia_ = Mat3::Identity();   // J [kg m^2], in B, about the body origin
  double gravity_ = 0.0;              // g [m/s^2]
  Vec6 damping_ = Vec6::Zero();       // diag D_v
  Vec6 stiffness_ = Vec6::Zero();     // diag K_v
  Vec3 gain_lin_ = Vec3::Ones();      // m / m_v per axis
  Mat3 gain_rot_ = Mat3::Identity();  // J J_v^-1
  Vec3 est_lin_ = Vec3::Zero();       // m / m_v - 1
  Mat3 est_rot_ = Mat3::Zero();       // J J_v^-1 - I
  bool use_estimate_ = false;
  std::int64_t nonfinite_inputs_ = 0;  // steps whose inputs were refused
  const State* state_ = nullptr;
  const Reference* reference_ = nullptr;
  const Wrench* estimate_ = nullptr;
  Wrench* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::ImpedanceController, "impedance", "controller", "1.0.0")
