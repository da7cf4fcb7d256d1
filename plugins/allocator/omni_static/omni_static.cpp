// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "omni_static" (allocator): the plugin glue of the static control
// allocation of the omnidirectional tilt-rotor quadrotor (the paper, section
// II-C, eq. 4; Kamel et al. 2018). The math, its equations and its rank
// notes are the library omniquad::StaticAllocation
// (plugins/common/omniquad/allocation.hpp, with its own test); this plugin
// declares the parameters and ports, checks the input, holds the last good
// command when an input is unusable, and counts.
//
// All matrices are computed in configure(); k is applied in step(), so
// set_param() on k costs nothing.

#include <Eigen/Core>

#include <string_view>

#include "omniexec/plugin.hpp"
#include "omniquad/allocation.hpp"

namespace omniexec::plugins {
namespace {

using omniquad::kRotors;
using omniquad::Vec4;
using omniquad::Vec6;

constexpr unsigned kVehicleGroups = omniquad::kGeometry | omniquad::kRotor | omniquad::kServo;

using Mode = omniquad::StaticAllocation::Mode;  // in the order of the `mode` parameter's one_of

class OmniStaticAllocator final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "static allocation of the tilt-rotor quadrotor (paper eq. 4): wrench in B -> rotor "
        "speeds and tilt angles; modes damped (default), damped_lsq, pinv");
    spec.param_string("mode", "damped").one_of({"damped", "damped_lsq", "pinv"})  // = enum Mode
        .doc("damped: eq. 4 moment sharing with exact forces; damped_lsq: eq. 4 as the plain "
             "least-squares formula; pinv: joint 6x8 pseudo-inverse, k-free");
    omniquad::declare_moment_shares(spec);
    omniquad::declare_vehicle_params(spec, kVehicleGroups);
    spec.input<Wrench>("wrench_cmd",
                       "commanded force [N] and torque about the body origin [N m], frame 1 = B");
    omniquad::declare_disarm_input(spec);
    spec.output<ActuatorCommand>(
        "actuator_cmd", "rotor speeds omega [rad/s] and tilt angles alpha [rad], count = 4, "
                        "saturated, unreachable_count");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Each value meets its declaration (mode one of three, each k in [0, 1]).
    k_ = omniquad::read_moment_shares(params);
    allocation_.configure(omniquad::read_vehicle_params(params, kVehicleGroups),
                          static_cast<Mode>(params.get_choice("mode")));
    in_ = &ports.input<Wrench>("wrench_cmd");
    disarm_ = omniquad::bind_disarm_input(ports);
    out_ = &ports.output<ActuatorCommand>("actuator_cmd");
  }

  /// Non-real-time: counters to zero; the command before any good input is
  /// rotors at omega_min (0 by default) and tilts at zero: no thrust, not hover.
  void activate(const StepContext&) override {
    unreachable_count_ = 0;
    rejected_inputs_ = 0;
    last_good_ = ActuatorCommand{};
    last_good_.count = kRotors;
    allocation_.rest_command(last_good_.omega, last_good_.alpha);
    *out_ = last_good_;
  }

  /// Real-time.
  void step(const StepContext&) noexcept override {
    if (omniquad::disarmed(disarm_)) {  // rotors stopped, whatever is asked
      allocation_.rest_command(last_good_.omega, last_good_.alpha);
      last_good_.saturated = 0.0;
      *out_ = last_good_;
      return;
    }
    const Wrench& cmd = *in_;
    Vec6 w;
    w << cmd.f[0], cmd.f[1], cmd.f[2], cmd.tau[0], cmd.tau[1], cmd.tau[2];
    if (!w.allFinite() || cmd.frame != kWrenchInBody) {
      // Not a usable command (non-finite, or not expressed in B): hold the
      // last good command and count it.
      ++rejected_inputs_;
      ++unreachable_count_;
      *out_ = last_good_;
      out_->saturated = 1.0;
      out_->unreachable_count = static_cast<double>(unreachable_count_);
      return;
    }
    Vec4 f_v;
    Vec4 f_l;
    allocation_.split(w, k_, f_v, f_l);
    const bool saturated = allocation_.to_actuators(f_v, f_l, last_good_.alpha, last_good_.omega, last_good_.alpha);
    if (saturated) ++unreachable_count_;
    last_good_.count = kRotors;
    last_good_.saturated = saturated ? 1.0 : 0.0;
    last_good_.unreachable_count = static_cast<double>(unreachable_count_);
    *out_ = last_good_;
  }

  /// Real-time: k_roll, k_pitch, k_yaw in [0, 1]. Only the gains change;
  /// the precomputed matrices do not depend on them.
  bool set_param(std::string_view name, double value) noexcept override {
    return omniquad::set_moment_share(k_, name, value);
  }

 private:
  omniquad::StaticAllocation allocation_;
  Eigen::Vector3d k_ = Eigen::Vector3d::Zero();  // k_roll, k_pitch, k_yaw
  ActuatorCommand last_good_{};
  long unreachable_count_ = 0;
  long rejected_inputs_ = 0;
  const Wrench* in_ = nullptr;
  const Scalar* disarm_ = nullptr;
  ActuatorCommand* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::OmniStaticAllocator, "omni_static", "allocator", "1.0.0")
