// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Plant "msd": a 3-D point mass B on a linear spring-damper to an anchor
// point, integrated by CVODE (Adams) through omniexec::OdeIntegrator.
//
//   m p'' = -k (p - p0) - c p' + f_cmd + f_ext - m g e_z        (expressed in W)
//
// p = p_WB, p' = v_WB_W. The body does not rotate (q_WB = identity,
// w_WB_B = 0), so B and W share their axes and a wrench given in either
// frame is the same force; torques are ignored (a point mass).
// See README.md for the parameters and the source of the model.

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/ode.hpp"
#include "omniexec/plugin.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Vector3 = Eigen::Vector3d;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;
using Map3 = Eigen::Map<Eigen::Vector3d>;

using omniexec::format_double;

// A force from a wrench signal; a non-finite component counts as no force
// (PX4/ros2_control: NaN is "no command"). Returns false for a non-finite input.
bool force_of(const Wrench* w, Vector3& f) noexcept {
  if (w == nullptr) {
    f.setZero();
    return true;
  }
  f = ConstMap3(w->f);
  if (!f.allFinite()) {
    f.setZero();
    return false;
  }
  return true;
}

class MsdPlant final : public Plant {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "3-D point mass on a linear spring-damper to an anchor point: "
        "m p'' = -k (p - p0) - c p' + f_cmd + f_ext - m g e_z, CVODE Adams");
    spec.param_double("mass", 1.0).unit("kg").positive().doc("point mass m");
    spec.param_double("stiffness", 10.0).unit("N/m").nonnegative()
        .doc("spring constant k (same on all three axes), >= 0");
    spec.param_double("damping", 1.0).unit("N s/m").nonnegative()
        .doc("viscous damping c (same on all three axes), >= 0");
    spec.param_array("anchor", {0.0, 0.0, 0.0}).unit("m").finite()
        .doc("anchor point p0 of the spring, in W (rest position without forces)");
    spec.param_double("gravity", 0.0).unit("m/s^2").range(0.0, 1000.0)
        .doc("gravitational acceleration g along -z of W; 0 = none");
    spec.param_double("rtol", 1e-6).unit("1").range(1e-14, 1e-2)
        .doc("CVODE relative tolerance");
    spec.param_double("atol", 1e-8).unit("m, m/s").range(1e-15, 1.0)
        .doc("CVODE absolute tolerance on position and velocity");
    spec.param_bool("restart_on_input_change", true)
        .doc("restart CVODE (OdeIntegrator::reset) when the applied force changed since the "
             "last period: accurate to the tolerances; false keeps CVODE's history across "
             "the jump (faster, errors ~100x the tolerance)");
    spec.input<Wrench>("wrench_cmd", "commanded force f_cmd [N], frame W (B = W: no rotation); "
                                     "torque ignored");
    spec.input<Wrench>("external_wrench",
                       "external force f_ext [N], frame W, e.g. from scenario events; torque "
                       "ignored", true);
    spec.output<State>("state", "p_WB [m], v_WB_W [m/s]; q_WB identity, w_WB_B zero");
    spec.output<Wrench>("truth_wrench",
                        "external force f_ext actually applied over the last period [N], frame W");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    const double mass = params.get_double("mass");
    const double stiffness = params.get_double("stiffness");
    const double damping = params.get_double("damping");
    const double gravity = params.get_double("gravity");
    const std::span<const double> anchor = params.get_array("anchor");
    // Each value meets its declaration (the executive checked it).
    dynamics_.inv_mass = 1.0 / mass;
    dynamics_.stiffness = stiffness;
    dynamics_.damping = damping;
    dynamics_.gravity = gravity;
    dynamics_.anchor = Vector3(anchor[0], anchor[1], anchor[2]);
    restart_on_input_change_ = params.get_bool("restart_on_input_change");

    OdeOptions options;
    options.method = OdeOptions::Method::kAdams;
    options.rtol = params.get_double("rtol");
    options.atol = params.get_double("atol");
    integrator_.configure(dynamics_, 6, options);  // throws ConfigError for bad tolerances

    cmd_ = &ports.input<Wrench>("wrench_cmd");
    ext_ = ports.connected("external_wrench") ? &ports.input<Wrench>("external_wrench") : nullptr;
    state_out_ = &ports.output<State>("state");
    truth_out_ = &ports.output<Wrench>("truth_wrench");

    x0_.fill(0.0);  // origin at rest unless the scenario gives an initial state
    if (ctx.initial_state != nullptr) {
      for (int i = 0; i < 3; ++i) {
        x0_[i] = ctx.initial_state->p_WB[i];
        x0_[3 + i] = ctx.initial_state->v_WB_W[i];
      }
      for (std::size_t i = 0; i < x0_.size(); ++i) {
        if (!std::isfinite(x0_[i]))
          throw ConfigError("initial state component " + std::to_string(i) + " = " +
                            format_double(x0_[i]) + " is not finite");
      }
    }
  }

  /// Non-real-time: back to the initial state at ctx.t, outputs written.
  void activate(const StepContext& ctx) override {
    if (!integrator_.reset(ctx.t, x0_)) {
      throw ConfigError(std::string("msd: cannot start the integrator: ") +
                        integrator_.last_error());
    }
    nonfinite_inputs_ = 0;
    failure_[0] = '\0';
    read_inputs();
    applied_ = dynamics_.force;
    write_outputs();
  }

  /// Real-time: integrate [ctx.t, ctx.t + ctx.dt] with the force held, then
  /// write the outputs for the new time.
  bool advance(const StepContext& ctx) noexcept override {
    read_inputs();
    // A changed force is a discontinuity of the right-hand side: restart the
    // multistep method there rather than carry its history across the jump.
    if (restart_on_input_change_ && dynamics_.force != applied_) {
      std::array<double, 6> x;
      const auto now = integrator_.state();
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = now[i];
      if (!integrator_.reset(integrator_.time(), x)) return fail(integrator_.last_error());
    }
    applied_ = dynamics_.force;
    if (!integrator_.advance_to(ctx.t + ctx.dt)) return fail(integrator_.last_error());
    const auto x = integrator_.state();
    for (std::size_t i = 0; i < 6; ++i) {
      if (!std::isfinite(x[i])) return fail("non-finite state");
    }
    write_outputs();
    return true;
  }

  std::string failure_reason() const override {
    return failure_[0] != '\0' ? std::string(failure_) : std::string("msd plant failed");
  }

 private:
  // x = (p_WB, v_WB_W); x' = (v, (-k (p - p0) - c v + f) / m - g e_z).
  struct Dynamics final : OdeSystem {
    double inv_mass = 1.0;
    double stiffness = 0.0;
    double damping = 0.0;
    double gravity = 0.0;
    Vector3 anchor = Vector3::Zero();
    Vector3 force = Vector3::Zero();  // f_cmd + f_ext, held over the period

    int rhs(double, const double* x, double* xdot) noexcept override {
      const ConstMap3 p(x);
      const ConstMap3 v(x + 3);
      Map3 p_dot(xdot);
      Map3 v_dot(xdot + 3);
      p_dot = v;
      // m v' = -k (p - p0) - c v + f - m g e_z
      v_dot = inv_mass * (-stiffness * (p - anchor) - damping * v + force);
      v_dot.z() -= gravity;
      return 0;
    }
  };

  void read_inputs() noexcept {
    Vector3 f_cmd;
    Vector3 f_ext;
    if (!force_of(cmd_, f_cmd)) ++nonfinite_inputs_;
    if (!force_of(ext_, f_ext)) ++nonfinite_inputs_;
    f_ext_ = f_ext;
    dynamics_.force = f_cmd + f_ext;
  }

  void write_outputs() noexcept {
    const auto x = integrator_.state();
    State& s = *state_out_;
    for (int i = 0; i < 3; ++i) {
      s.p_WB[i] = x[i];
      s.v_WB_W[i] = x[3 + i];
      s.w_WB_B[i] = 0.0;
    }
    s.q_WB[0] = 1.0;
    s.q_WB[1] = s.q_WB[2] = s.q_WB[3] = 0.0;
    Wrench& w = *truth_out_;
    for (int i = 0; i < 3; ++i) {
      w.f[i] = f_ext_[i];
      w.tau[i] = 0.0;
    }
    w.frame = kWrenchInWorld;
  }

  bool fail(const char* why) noexcept {
    std::snprintf(failure_, sizeof(failure_), "msd at t = %.9g: %s", integrator_.time(), why);
    return false;
  }

  Dynamics dynamics_;
  OdeIntegrator integrator_;
  bool restart_on_input_change_ = true;
  std::array<double, 6> x0_{};
  Vector3 applied_ = Vector3::Zero();  // force used over the last period
  Vector3 f_ext_ = Vector3::Zero();
  long nonfinite_inputs_ = 0;
  char failure_[512] = "";
  const Wrench* cmd_ = nullptr;
  const Wrench* ext_ = nullptr;
  State* state_out_ = nullptr;
  Wrench* truth_out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_PLANT(omniexec::plugins::MsdPlant, "msd", "1.0.0")
