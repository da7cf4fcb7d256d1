// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "omni_prio" (allocator): saturation-aware, prioritised allocation of
// the tilt-rotor quadrotor, beside omni_static for plugin-swap comparison.
// The math is omniquad::PrioritizedAllocation
// (plugins/common/omniquad/prioritized_allocation.hpp, with its own test):
// a box-constrained weighted least squares around the actuators as they
// are (rotor speed limits, servo angle limits and the tilt each servo can
// reach within the tilt horizon), attitude moments first. This plugin
// declares the parameters and ports, reads the actual tilts, holds the last
// good command on an unusable input, and publishes the unallocated wrench
// and the per-actuator saturation state.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "omniexec/plugin.hpp"
#include "omniquad/prioritized_allocation.hpp"

namespace omniexec::plugins {
namespace {

using omniquad::kRotors;
using omniquad::Vec6;

constexpr unsigned kVehicleGroups = omniquad::kGeometry | omniquad::kRotor | omniquad::kServo;
using Mode = omniquad::StaticAllocation::Mode;  // in the order of `preferred`'s one_of

class OmniPrioAllocator final : public Task {
 public:
  static void describe(PluginSpec& spec) {
    spec.description(
        "saturation-aware prioritised allocation of the tilt-rotor quadrotor: wrench in B -> rotor "
        "speeds and tilts within rotor, servo angle and servo rate limits, attitude moments first; "
        "the unallocated wrench and each actuator's limit as signals");
    spec.param_array("weights", {1.0, 1.0, 30.0, 1000.0, 1000.0, 1000.0}).unit("1/N, 1/(N m)").range(0.0, 1e6)
        .doc("priority weight of each wrench row Fx, Fy, Fz, Mx, My, Mz (> 0): the larger, the more it is kept "
             "when the request cannot be met");
    spec.param_double("reg_thrust", 0.01).unit("1/N").range(0.0, 1e3).greater_than(0.0)
        .doc("regularisation of a thrust step towards the static allocation's");
    spec.param_double("reg_tilt", 0.01).unit("1/rad").range(0.0, 1e3).greater_than(0.0)
        .doc("regularisation of a tilt step towards the static allocation's");
    spec.param_double("tilt_horizon", -1.0).unit("s").range(-1.0, 10.0)
        .doc("a tilt can move at most servo_rate_limit * tilt_horizon from where it is; -1 = the servo's "
             "dead time + time constant + one period (its response time), 0 = one period");
    spec.param_int("max_iterations", 32).range(1, 1000).doc("active-set iterations per step");
    spec.param_string("preferred", "damped").one_of({"damped", "damped_lsq", "pinv"})  // = enum Mode
        .doc("the static allocation (omni_static's modes) preferred within the limits");
    omniquad::declare_moment_shares(spec);  // of the preferred static allocation
    omniquad::declare_vehicle_params(spec, kVehicleGroups);
    spec.input<Wrench>("wrench_cmd", "commanded force [N] and torque about the body origin [N m], frame 1 = B");
    omniquad::declare_disarm_input(spec);
    spec.input<ActuatorState>("actuator_state",
                              "actual tilts [rad] (the plant's actuator_state); unconnected: the last command's",
                              true);
    spec.output<ActuatorCommand>("actuator_cmd", "rotor speeds omega [rad/s] and tilt angles alpha [rad], count = 4, "
                                                 "saturated, unreachable_count");
    spec.output<Wrench>("unallocated", "requested minus achievable wrench of the command, frame 1 = B [N, N m]");
    spec.output<AllocationStatus>("allocation_status", "each actuator's limit, saturated, iterations");
  }

  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    omniquad::PrioritizedAllocation::Options o;
    const auto w = params.get_array("weights");
    if (w.size() != 6) throw ConfigError("weights has " + std::to_string(w.size()) + " values, expected 6 (Fx Fy Fz Mx My Mz)");
    for (int r = 0; r < 6; ++r) o.weights[r] = w[static_cast<std::size_t>(r)];
    o.reg_thrust = params.get_double("reg_thrust");
    o.reg_tilt = params.get_double("reg_tilt");
    o.max_iterations = static_cast<int>(params.get_int("max_iterations"));
    o.preferred = static_cast<Mode>(params.get_choice("preferred"));
    allocation_.configure(omniquad::read_vehicle_params(params, kVehicleGroups), o);  // refuses a weight <= 0
    k_ = omniquad::read_moment_shares(params);
    const double h = params.get_double("tilt_horizon");
    const auto& servo = allocation_.vehicle().servo;
    const double period = 1.0 / ctx.rate_hz;
    horizon_ = h < 0 ? servo.dead_time + servo.time_constant + period : (h == 0 ? period : h);
    in_ = &ports.input<Wrench>("wrench_cmd");
    disarm_ = omniquad::bind_disarm_input(ports);
    actual_ = ports.connected("actuator_state") ? &ports.input<ActuatorState>("actuator_state") : nullptr;
    out_ = &ports.output<ActuatorCommand>("actuator_cmd");
    unallocated_ = &ports.output<Wrench>("unallocated");
    status_ = &ports.output<AllocationStatus>("allocation_status");
  }

  void activate(const StepContext&) override {
    saturated_count_ = 0;
    unreachable_count_ = 0;
    last_good_ = ActuatorCommand{};
    last_good_.count = kRotors;
    allocation_.preferred().rest_command(last_good_.omega, last_good_.alpha);
    for (int i = 0; i < kRotors; ++i) thrust_[i] = allocation_.vehicle().rotor.thrust(last_good_.omega[i]);
    *out_ = last_good_;
    *unallocated_ = Wrench{};
    unallocated_->frame = kWrenchInBody;
    *status_ = AllocationStatus{};
    status_->count = kRotors;
  }

  void step(const StepContext&) noexcept override {
    const Wrench& cmd = *in_;
    Vec6 w;
    w << cmd.f[0], cmd.f[1], cmd.f[2], cmd.tau[0], cmd.tau[1], cmd.tau[2];
    double alpha_now[kRotors];
    bool actual_ok = actual_ != nullptr && actual_->count >= kRotors;
    for (int i = 0; i < kRotors; ++i) {
      alpha_now[i] = actual_ok ? actual_->alpha[i] : last_good_.alpha[i];
      actual_ok = actual_ok && std::isfinite(alpha_now[i]);
    }
    if (!actual_ok) {
      for (int i = 0; i < kRotors; ++i) alpha_now[i] = last_good_.alpha[i];
    }
    if (omniquad::disarmed(disarm_)) {  // rotors stopped: nothing of the request is made
      allocation_.preferred().rest_command(last_good_.omega, last_good_.alpha);
      last_good_.saturated = 0.0;
      for (int i = 0; i < kRotors; ++i) thrust_[i] = allocation_.vehicle().rotor.thrust(last_good_.omega[i]);
      *out_ = last_good_;
      const bool usable = w.allFinite() && cmd.frame == kWrenchInBody;
      for (int r = 0; r < 3; ++r) {
        unallocated_->f[r] = usable ? w[r] : 0.0;
        unallocated_->tau[r] = usable ? w[3 + r] : 0.0;
      }
      unallocated_->frame = kWrenchInBody;
      *status_ = AllocationStatus{};
      status_->count = kRotors;
      status_->saturated_count = static_cast<double>(saturated_count_);
      return;
    }
    if (!w.allFinite() || cmd.frame != kWrenchInBody) {
      ++unreachable_count_;
      *out_ = last_good_;
      out_->saturated = 1.0;
      out_->unreachable_count = static_cast<double>(unreachable_count_);
      return;
    }
    allocation_.solve(w, k_, alpha_now, thrust_, horizon_, result_);
    if (result_.saturated) {
      ++saturated_count_;
      ++unreachable_count_;
    }
    last_good_.count = kRotors;
    for (int i = 0; i < kRotors; ++i) {
      last_good_.omega[i] = result_.omega[i];
      last_good_.alpha[i] = result_.alpha[i];
      thrust_[i] = result_.thrust[i];
      status_->rotor_limit[i] = result_.rotor_limit[i];
      status_->tilt_limit[i] = result_.tilt_limit[i];
    }
    last_good_.saturated = result_.saturated ? 1.0 : 0.0;
    last_good_.unreachable_count = static_cast<double>(unreachable_count_);
    *out_ = last_good_;
    for (int r = 0; r < 3; ++r) {
      unallocated_->f[r] = result_.unallocated[r];
      unallocated_->tau[r] = result_.unallocated[3 + r];
    }
    unallocated_->frame = kWrenchInBody;
    status_->count = kRotors;
    status_->saturated = last_good_.saturated;
    status_->saturated_count = static_cast<double>(saturated_count_);
    status_->iterations = result_.iterations;
  }

  bool set_param(std::string_view name, double value) noexcept override {
    return omniquad::set_moment_share(k_, name, value);
  }

 private:
  omniquad::PrioritizedAllocation allocation_;
  omniquad::PrioritizedAllocation::Result result_;
  Eigen::Vector3d k_ = Eigen::Vector3d::Zero();
  double horizon_ = 0.0;
  double thrust_[kRotors] = {};
  ActuatorCommand last_good_{};
  long saturated_count_ = 0;
  long unreachable_count_ = 0;
  const Wrench* in_ = nullptr;
  const Scalar* disarm_ = nullptr;
  const ActuatorState* actual_ = nullptr;
  ActuatorCommand* out_ = nullptr;
  Wrench* unallocated_ = nullptr;
  AllocationStatus* status_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::OmniPrioAllocator, "omni_prio", "allocator", "1.0.0")
