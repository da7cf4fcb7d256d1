// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "momentum" (estimator): momentum-based external wrench estimator
// (generalised-momentum observer; DESIGN "Control", after De Luca et al. and
// the aerial-robotics form of Tomic and Haddadin), linear part in W, angular
// part in B:
//
//   p     = [ m v_WB_W ; J w_B ]
//   rhs   = [ R_WB f_a_B - m g e_z ; tau_a_B - w_B x (J w_B) ]
//   w_hat = K_I ( p(t) - p(0) - integral_0^t ( rhs + w_hat ) ds )
//
// so that d/dt w_hat = K_I (w_ext - w_hat): a first-order lag of gain K_I
// (per axis, 1/s) on the true external wrench. (f_a_B, tau_a_B) is the wrench
// the ACTUAL rotor speeds and tilt angles produce,
// omniquad::wrench_from_actuators(actuator_state.omega, actuator_state.alpha).
//
// Discretisation at the task's own period dt (trapezoid rule, solved for
// w_hat_k in closed form since it appears on both sides):
//   w_k = K_I (p_k - p_0 - I_{k-1} - dt/2 (rhs_{k-1} + w_{k-1} + rhs_k)) / (1 + K_I dt / 2)
//   I_k = I_{k-1} + dt/2 (rhs_{k-1} + w_{k-1} + rhs_k + w_k)
// t = 0 is the first step after activate(). The output is expressed in B:
//   wrench_est = [ R_WB^T w_hat_lin ; w_hat_ang ],  frame 1.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniquad/actuators.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// K_I dt must stay below this (the discrete observer's pole stays positive
// and the lag close to the continuous one).
constexpr double kMaxGainTimesPeriod = 1.0;
constexpr unsigned kGroups =
    omniquad::kMassProperties | omniquad::kGeometry | omniquad::kRotor | omniquad::kServo;
// Where the rotor speeds and tilts come from (param `actuators`).
enum class Source { kMeasured = 0, kCommandedTilts = 1, kCommanded = 2 };

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

using omniquad::all_finite;
using omniquad::finite3;
using omniquad::rotation_from;
using omniquad::format_double;
using omniquad::vee_of_difference;

class MomentumEstimator final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "momentum-based external wrench estimator: d/dt w_hat = K_I (w_ext - w_hat), from the "
        "measured state and the actual rotor speeds and tilt angles; output in B");
    omniquad::declare_vehicle_params(spec, kGroups);
    spec.param_array("k_i", {10.0, 10.0, 10.0, 10.0, 10.0, 10.0})
        .unit("1/s")
        .nonnegative()
        .doc("observer gain K_I per axis: force x, y, z (of W), torque roll, pitch, yaw (of B); "
             "0 switches an axis off; K_I dt <= 1");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0)
        .doc("gravity g, along -z of W");
    spec.input<State>("state", "measured q_WB, v_WB_W [m/s], w_WB_B [rad/s]");
    spec.param_string("actuators", "measured").one_of({"measured", "commanded_tilts", "commanded"})
        .doc("measured: rotor speeds and tilts from actuator_state; commanded_tilts: rotor speeds measured, "
             "tilts from the commands (actuator_cmd_prev) through the model's servo model (no servo "
             "feedback); commanded: both from the commands through the model's rotor and servo models");
    spec.input<ActuatorCommand>("actuator_cmd_prev",
                                "the allocator's command of the last period: remap it to actuator_cmd and "
                                "read it delayed ({actuator_cmd_prev: actuator_cmd}, delayed: "
                                "[actuator_cmd_prev]); needed unless actuators is measured",
                                true);
    spec.input<ActuatorState>("actuator_state",
                              "actual rotor speeds omega [rad/s] and tilt angles alpha [rad]");
    spec.output<Wrench>("wrench_est", "estimated external wrench: force [N], torque [N m] about "
                        "the body origin, frame 1 = B");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    vehicle_ = omniquad::read_vehicle_params(params, kGroups);
    mass_ = vehicle_.total_mass();
    inertia_ = vehicle_.total_inertia();
    // Each value meets its declaration; what is left is the gain with the
    // task's period.
    gravity_ = params.get_double("gravity");
    const std::span<const double> k = params.get_array("k_i");
    const double period = 1.0 / ctx.rate_hz;
    for (int i = 0; i < 6; ++i) {
      if (k[i] * period > kMaxGainTimesPeriod)
        throw ConfigError("k_i[" + std::to_string(i) + "] = " + format_double(k[i]) +
                          " 1/s with the task period " + format_double(period) + " s gives K_I dt = " +
                          format_double(k[i] * period) + " > 1: lower k_i or raise the task rate");
      gain_[i] = k[i];
    }
    state_ = &ports.input<State>("state");
    actuators_ = &ports.input<ActuatorState>("actuator_state");
    source_ = static_cast<Source>(params.get_choice("actuators"));
    if (source_ != Source::kMeasured) {
      if (!ports.connected("actuator_cmd_prev")) {
        throw ConfigError("actuators: " + params.get_string("actuators") +
                          " needs the actuator_cmd_prev input: remap: {actuator_cmd_prev: actuator_cmd}, delayed: "
                          "[actuator_cmd_prev]");
      }
      command_ = &ports.input<ActuatorCommand>("actuator_cmd_prev");
      models_.configure(vehicle_.rotor, vehicle_.servo, period);
    }
    out_ = &ports.output<Wrench>("wrench_est");
  }

  /// Non-real-time: the observer restarts; p(0) is taken at the next step.
  void activate(const StepContext&) override {
    started_ = false;
    p0_.setZero();
    integral_.setZero();
    rhs_prev_.setZero();
    w_hat_.setZero();
    cached_dt_ = -1.0;
    nonfinite_inputs_ = 0;
    models_started_ = false;
    write(Vec3::Zero(), Vec3::Zero());
  }

  /// Real-time.
  void step(const StepContext& ctx) noexcept override {
    const State& x = *state_;
    const double dt = ctx.dt;
    const ActuatorState& a = actuators_now(ctx);
    Mat3 R_WB;
    if (!all_finite(x.v_WB_W, 3) || !all_finite(x.w_WB_B, 3) || !rotation_from(x.q_WB, R_WB) ||
        !all_finite(a.omega, omniquad::kRotors) || !all_finite(a.alpha, omniquad::kRotors) ||
        !(dt > 0.0 && std::isfinite(dt))) {
      // Hold the output; integrate as if the last good inputs were held.
      ++nonfinite_inputs_;
      if (started_ && dt > 0.0 && std::isfinite(dt)) integral_ += dt * (rhs_prev_ + w_hat_);
      return;
    }
    const Vec3 v_W(x.v_WB_W[0], x.v_WB_W[1], x.v_WB_W[2]);
    const Vec3 w_B(x.w_WB_B[0], x.w_WB_B[1], x.w_WB_B[2]);
    const Vec6 wa = omniquad::wrench_from_actuators(vehicle_, a.omega, a.alpha);  // [f_a_B; tau_a_B]
    const Vec3 Jw = inertia_ * w_B;

    Vec6 p;  // p = [m v_WB_W ; J w_B]
    p.head<3>() = mass_ * v_W;
    p.tail<3>() = Jw;
    Vec6 rhs;  // rhs = [R f_a_B - m g e_z ; tau_a_B - w x J w]
    rhs.head<3>() = R_WB * wa.head<3>();
    rhs[2] -= mass_ * gravity_;
    rhs.tail<3>() = wa.tail<3>() - w_B.cross(Jw);
    if (!p.allFinite() || !rhs.allFinite()) {
      ++nonfinite_inputs_;
      if (started_) integral_ += dt * (rhs_prev_ + w_hat_);
      return;
    }

    if (!started_) {  // t = 0: p(0), empty integral, w_hat = 0
      p0_ = p;
      integral_.setZero();
      w_hat_.setZero();
      rhs_prev_ = rhs;
      started_ = true;
      write(Vec3::Zero(), Vec3::Zero());
      return;
    }
    if (dt != cached_dt_) {  // 1 / (1 + K_I dt / 2), per axis
      cached_dt_ = dt;
      denominator_inv_ = (Vec6::Ones() + (0.5 * dt) * gain_).cwiseInverse();
    }
    // w_k = K_I (p_k - p_0 - I_{k-1} - dt/2 (rhs_{k-1} + w_{k-1} + rhs_k)) / (1 + K_I dt/2)
    const Vec6 known = rhs_prev_ + w_hat_ + rhs;
    const Vec6 w_new =
        gain_.cwiseProduct(p - p0_ - integral_ - (0.5 * dt) * known).cwiseProduct(denominator_inv_);
    // I_k = I_{k-1} + dt/2 (rhs_{k-1} + w_{k-1} + rhs_k + w_k)
    integral_ += (0.5 * dt) * (known + w_new);
    w_hat_ = w_new;
    rhs_prev_ = rhs;
    // Output in B: force R_WB^T w_hat_lin, torque w_hat_ang.
    write(R_WB.transpose() * w_hat_.head<3>(), w_hat_.tail<3>());
  }

 private:
  void write(const Vec3& f_B, const Vec3& tau_B) noexcept {
    for (int i = 0; i < 3; ++i) {
      out_->f[i] = f_B[i];
      out_->tau[i] = tau_B[i];
    }
    out_->frame = kWrenchInBody;
  }

  /// The rotor speeds and tilts of this step: measured, or (part) predicted
  /// by running the model's actuator models on last period's command.
  const ActuatorState& actuators_now(const StepContext& ctx) noexcept {
    if (source_ == Source::kMeasured) return *actuators_;
    if (!models_started_) {  // at rest at the measured speeds (0 before any) and the commanded tilts
      double omega0[omniquad::kRotors];
      double alpha0[omniquad::kRotors];
      for (int i = 0; i < omniquad::kRotors; ++i) {
        omega0[i] = std::isfinite(actuators_->omega[i]) ? actuators_->omega[i] : 0.0;
        alpha0[i] = std::isfinite(command_->alpha[i]) ? command_->alpha[i] : 0.0;
      }
      models_.reset(ctx.t, omega0, alpha0);
      models_started_ = true;
    } else {
      models_.begin_tick(ctx.t - ctx.dt, command_->omega, command_->alpha);
      models_.advance(ctx.t);
    }
    double omega[omniquad::kRotors];
    double alpha[omniquad::kRotors];
    models_.evaluate(ctx.t, omega, alpha);
    predicted_ = *actuators_;
    predicted_.count = omniquad::kRotors;
    for (int i = 0; i < omniquad::kRotors; ++i) {
      predicted_.alpha[i] = alpha[i];
      if (source_ == Source::kCommanded) predicted_.omega[i] = omega[i];
    }
    return predicted_;
  }

  omniquad::VehicleParams vehicle_;
  Source source_ = Source::kMeasured;
  omniquad::ActuatorModels models_;
  bool models_started_ = false;
  ActuatorState predicted_{};
  const ActuatorCommand* command_ = nullptr;
  double mass_ = 0.0;                // m [kg]
  Mat3 inertia_ = Mat3::Identity();  // J [kg m^2], in B
  double gravity_ = 0.0;             // g [m/s^2]
  Vec6 gain_ = Vec6::Zero();         // K_I [1/s]
  // Observer state: linear rows in W [N s, N], angular rows in B [N m s, N m].
  bool started_ = false;
  Vec6 p0_ = Vec6::Zero();        // p(0)
  Vec6 integral_ = Vec6::Zero();  // I = integral_0^t (rhs + w_hat) ds
  Vec6 rhs_prev_ = Vec6::Zero();  // rhs at the previous step
  Vec6 w_hat_ = Vec6::Zero();     // estimate, W / B
  double cached_dt_ = -1.0;
  Vec6 denominator_inv_ = Vec6::Ones();
  std::int64_t nonfinite_inputs_ = 0;
  const State* state_ = nullptr;
  const ActuatorState* actuators_ = nullptr;
  Wrench* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::MomentumEstimator, "momentum", "estimator", "1.0.0")
