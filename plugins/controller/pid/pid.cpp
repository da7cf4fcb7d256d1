// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "pid" (controller): a 3-axis PID on position, expressed in W.
//
//   e   = p_ref - p                                   position error [m]
//   i  <- clamp(i + K_i e dt, +-i_max)                integral term [N], per axis
//   f   = s K_p e + i + K_d (v_ref - v) + m a_ref + m g e_z
//   f  <- f * min(1, f_max / |f|)                     force limit (keeps the direction)
//
// K_p, K_i, K_d diagonal (per axis), s = kp_scale (tunable at run time), m
// the feed-forward mass, g the gravity to compensate (0 = none). The
// integrator is clamped in force units, so i_max is the largest force the
// integral can contribute. See README.md for the parameters and the source.

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxKpScale = 100.0;

using Vector3 = Eigen::Vector3d;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;

// A gain per axis; its declaration (3 values, each finite and >= 0) is
// checked by the executive before configure().
Vector3 read_gains(const Params& params, const char* name) {
  const std::span<const double> g = params.get_array(name);
  return Vector3(g[0], g[1], g[2]);
}

class PidController final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "3-axis PID on position in W: f = s Kp e + sat(int Ki e dt) + Kd (v_ref - v) + m a_ref "
        "+ m g e_z, |f| <= f_max");
    spec.param_array("kp", {10.0, 10.0, 10.0}).unit("N/m").nonnegative()
        .doc("proportional gain per axis (x, y, z of W)");
    spec.param_array("ki", {0.0, 0.0, 0.0}).unit("N/(m s)").nonnegative()
        .doc("integral gain per axis");
    spec.param_array("kd", {4.0, 4.0, 4.0}).unit("N s/m").nonnegative()
        .doc("derivative gain per axis, on the velocity error v_ref - v");
    spec.param_double("kp_scale", 1.0).unit("1").range(0.0, kMaxKpScale).tunable()
        .doc("factor s on kp; tunable at run time (timeline `param` event)");
    spec.param_double("integral_limit", 10.0).unit("N").range(0.0, kInf)
        .doc("clamp of the integral term, per axis: |i| <= integral_limit (inf: no clamp)");
    spec.param_double("force_limit", 100.0).unit("N").positive()
        .doc("limit on the norm of the commanded force (direction kept)");
    spec.param_double("mass", 1.0).unit("kg").nonnegative()
        .doc("feed-forward mass m: m a_ref and m g e_z; 0 = no feed-forward");
    spec.param_double("gravity", 0.0).unit("m/s^2").range(0.0, 1000.0)
        .doc("gravity g to compensate along +z of W (m g e_z); 0 = none");
    spec.input<State>("state", "measured p_WB [m] and v_WB_W [m/s]");
    spec.input<Reference>("reference", "p_WB [m], v_WB_W [m/s], a_WB_W [m/s^2] references in W");
    spec.output<Wrench>("wrench_cmd", "commanded force f [N], frame 0 = W; torque zero");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    kp_ = read_gains(params, "kp");
    ki_ = read_gains(params, "ki");
    kd_ = read_gains(params, "kd");
    kp_scale_ = params.get_double("kp_scale");
    integral_limit_ = params.get_double("integral_limit");
    force_limit_ = params.get_double("force_limit");
    mass_ = params.get_double("mass");
    gravity_ = params.get_double("gravity");
    // Each value meets its declaration (checked by the executive); what is
    // left is how two of them go together.
    if (gravity_ > 0.0 && mass_ == 0.0)
      throw ConfigError("gravity = " + omniexec::format_double(gravity_) +
                        " m/s^2 is compensated as mass * gravity, but mass = 0 kg");
    state_ = &ports.input<State>("state");
    reference_ = &ports.input<Reference>("reference");
    out_ = &ports.output<Wrench>("wrench_cmd");
  }

  /// Non-real-time: integrator to zero, output zero.
  void activate(const StepContext&) override {
    integral_.setZero();
    nonfinite_inputs_ = 0;
    write(Vector3::Zero());
  }

  /// Real-time.
  void step(const StepContext& ctx) noexcept override {
    const ConstMap3 p(state_->p_WB);
    const ConstMap3 v(state_->v_WB_W);
    const ConstMap3 p_ref(reference_->p_WB);
    const ConstMap3 v_ref(reference_->v_WB_W);
    const ConstMap3 a_ref(reference_->a_WB_W);
    if (!p.allFinite() || !v.allFinite() || !p_ref.allFinite() || !v_ref.allFinite() ||
        !a_ref.allFinite()) {
      // Failsafe: no command, integrator held.
      ++nonfinite_inputs_;
      write(Vector3::Zero());
      return;
    }
    const Vector3 e = p_ref - p;  // e = p_ref - p
    // i <- clamp(i + Ki e dt, +-i_max)
    integral_ = (integral_ + ki_.cwiseProduct(e) * ctx.dt)
                    .cwiseMax(-integral_limit_)
                    .cwiseMin(integral_limit_);
    // f = s Kp e + i + Kd (v_ref - v) + m a_ref + m g e_z
    Vector3 f = kp_scale_ * kp_.cwiseProduct(e) + integral_ + kd_.cwiseProduct(v_ref - v) +
                mass_ * a_ref;
    f.z() += mass_ * gravity_;
    // |f| <= f_max, direction kept
    const double norm = f.norm();
    if (norm > force_limit_) f *= force_limit_ / norm;
    write(f);
  }

  /// Real-time: kp_scale only (the executive has checked the range).
  bool set_param(std::string_view name, double value) noexcept override {
    if (name == "kp_scale" && std::isfinite(value) && value >= 0.0 && value <= kMaxKpScale) {
      kp_scale_ = value;
      return true;
    }
    return false;
  }

 private:
  void write(const Vector3& f) noexcept {
    for (int i = 0; i < 3; ++i) {
      out_->f[i] = f[i];
      out_->tau[i] = 0.0;
    }
    out_->frame = kWrenchInWorld;
  }

  Vector3 kp_ = Vector3::Zero();
  Vector3 ki_ = Vector3::Zero();
  Vector3 kd_ = Vector3::Zero();
  double kp_scale_ = 1.0;
  double integral_limit_ = 0.0;
  double force_limit_ = 0.0;
  double mass_ = 0.0;
  double gravity_ = 0.0;
  Vector3 integral_ = Vector3::Zero();  // integral term [N], clamped
  long nonfinite_inputs_ = 0;
  const State* state_ = nullptr;
  const Reference* reference_ = nullptr;
  Wrench* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::PidController, "pid", "controller", "1.0.0")
