// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "finger" (operator): a simulated operator holding the simulated haptic
// joystick of Mellet, Berra et al. (the paper), section III, so that the
// haptic loop runs closed and deterministic in simulated time.
//
// Each stick axis j (lx, ly, rx, ry) is the operator's finger (eq. 5) in rigid
// contact with the stick under its admittance (eq. 6):
//   M_fing w' + D_fing w = -tau_stick + tau_muscle            (5)
//   M_adm  w' + D_adm  w =  tau_stick + tau_fb,total          (6) (tau_stick: finger on stick)
// Finger and stick move together, so the contact torque tau_stick cancels in
// the sum:
//   (M_fing + M_adm) w' + (D_fing + D_adm) w = tau_muscle(t) + tau_fb,total
// and after the finger lets go (release_at) only eq. 6 remains:
//   M_adm w' + D_adm w = tau_fb,total.
// tau_fb,total is the `haptic_feedback` input (the host's torque command,
// marked `delayed` in the scenario: computed last tick from the positions
// then, held over this tick as a device holds its setpoint), tau_muscle a
// scripted profile per axis sampled at the middle of the tick; each tick is
// solved exactly (haptic/stick_model.hpp). A mechanical stop at +-stick_stop.
//
// The joystick body's roll and pitch have no actuator and no feedback: they
// are scripted directly as angles with the same profile shapes.
//
// Profiles (tau = t - start; outside [start, start + duration) the value is
// 0 except for hold; duration 0 = to the end of the run):
//   hold            A at all times (start/duration ignored)
//   step            A
//   ramp            A min(tau / period, 1)
//   sine            A sin(2 pi tau / period)
//   back_and_forth  A clamp(sqrt(2) sin(2 pi tau / period), -1, 1)
//                   (forward, held, back through zero, held backward, ...)

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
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

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kAxes = 6;  // lx, ly, rx, ry, roll, pitch
constexpr const char* kAxisNames[kAxes] = {"lx", "ly", "rx", "ry", "roll", "pitch"};

using omniexec::format_double;

enum class Shape : std::uint8_t { kHold, kStep, kRamp, kSine, kBackAndForth };  // the order of profile_*'s one_of

struct Profile {
  Shape shape = Shape::kHold;
  double amplitude = 0.0;  // N m (sticks) or rad (body)
  double period = 1.0;     // s
  double start = 0.0;      // s
  double duration = 0.0;   // s, 0 = open-ended

  /// Real-time: the profile's value at time t.
  double operator()(double t) const noexcept {
    if (shape == Shape::kHold) return amplitude;
    const double tau = t - start;
    if (tau < 0.0 || (duration > 0.0 && tau >= duration)) return 0.0;
    switch (shape) {
      case Shape::kStep:
        return amplitude;
      case Shape::kRamp:
        return amplitude * std::min(tau / period, 1.0);
      case Shape::kSine:
        return amplitude * std::sin(2.0 * std::numbers::pi * tau / period);
      case Shape::kBackAndForth: {
        const double s = std::numbers::sqrt2 * std::sin(2.0 * std::numbers::pi * tau / period);
        return amplitude * std::clamp(s, -1.0, 1.0);
      }
      case Shape::kHold:
        break;
    }
    return amplitude;
  }
};

class Finger final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "simulated operator on the simulated haptic joystick (Mellet, Berra et al. eq. 5-6): "
        "finger + stick admittance per stick axis driven by scripted muscle torques and the "
        "feedback torque; scripted joystick-body roll/pitch");
    spec.param_array("finger_inertia", {1e-4, 1e-4, 1e-4, 1e-4}).unit("kg m^2").range(0.0, 1.0)
        .doc("M_fing of eq. 5 per stick axis (lx, ly, rx, ry), about the stick's pivot");
    spec.param_array("finger_damping", {0.02, 0.02, 0.02, 0.02}).unit("N m s/rad").range(0.0, 10.0)
        .doc("D_fing of eq. 5 per stick axis");
    spec.param_array("stick_inertia", {2e-4, 2e-4, 2e-4, 2e-4}).unit("kg m^2").range(1e-7, 1.0)
        .doc("M_adm of eq. 6 per stick axis: the stick's rendered inertia (> 0)");
    spec.param_array("stick_damping", {0.01, 0.01, 0.01, 0.01}).unit("N m s/rad").range(0.0, 10.0)
        .doc("D_adm of eq. 6 per stick axis: the stick's rendered damping");
    spec.param_double("stick_stop", 0.5).unit("rad").range(1e-3, 1.5)
        .doc("mechanical range of each stick axis: the stick stops at +-stick_stop");
    for (int i = 0; i < kAxes; ++i) {
      spec.param_string(std::string("profile_") + kAxisNames[i], "hold")
          .one_of({"hold", "step", "ramp", "sine", "back_and_forth"})
          .doc(std::string(i < 4 ? "muscle-torque profile of stick axis " : "angle profile of the body's ") +
               kAxisNames[i] + ": hold, step, ramp, sine or back_and_forth");
    }
    spec.param_array("amplitude", {0, 0, 0, 0, 0, 0}).unit("N m (lx, ly, rx, ry), rad (roll, pitch)")
        .range(-10.0, 10.0)
        .doc("profile amplitude A per axis (lx, ly, rx, ry, roll, pitch)");
    spec.param_array("period", {10, 10, 10, 10, 10, 10}).unit("s").range(1e-3, 1e6)
        .doc("profile period (sine, back_and_forth) or ramp time (ramp) per axis");
    spec.param_array("start", {0, 0, 0, 0, 0, 0}).unit("s").range(0.0, 1e9)
        .doc("profile start time per axis");
    spec.param_array("duration", {0, 0, 0, 0, 0, 0}).unit("s").range(0.0, 1e9)
        .doc("profile duration per axis; 0 = until the end of the run");
    spec.param_array("release_at", {kInf, kInf, kInf, kInf}).unit("s").range(0.0, kInf)
        .doc("time the finger lets go of stick axis lx, ly, rx, ry (inf = never): from then on "
             "only eq. 6 moves the stick");
    spec.input<HapticFeedback>("haptic_feedback",
                               "feedback torque per stick axis [N m]; mark it delayed in the scenario",
                               /*optional=*/true);
    spec.output<Sticks>("sticks", "stick angles and rates [rad, rad/s], body roll/pitch [rad], valid = 1");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Each value meets its declaration (sizes, ranges, choices): nothing to
    // check again here.
    const auto mf = params.get_array("finger_inertia");
    const auto df = params.get_array("finger_damping");
    const auto ma = params.get_array("stick_inertia");
    const auto da = params.get_array("stick_damping");
    const auto release = params.get_array("release_at");
    for (int j = 0; j < 4; ++j) {
      finger_inertia_[j] = mf[j];
      finger_damping_[j] = df[j];
      stick_inertia_[j] = ma[j];
      stick_damping_[j] = da[j];
      release_at_[j] = release[j];
    }
    stop_ = params.get_double("stick_stop");
    const auto amp = params.get_array("amplitude");
    const auto per = params.get_array("period");
    const auto st = params.get_array("start");
    const auto dur = params.get_array("duration");
    for (int i = 0; i < kAxes; ++i) {
      Profile& p = profiles_[i];
      p.shape = static_cast<Shape>(params.get_choice(std::string("profile_") + kAxisNames[i]));
      p.amplitude = amp[i];
      p.period = per[i];
      p.start = st[i];
      p.duration = dur[i];
    }
    feedback_ = &ports.input<HapticFeedback>("haptic_feedback");
    out_ = &ports.output<Sticks>("sticks");
  }

  /// Non-real-time: sticks at rest in the centre, body at its profile value.
  void activate(const StepContext& ctx) override {
    for (auto& a : axes_) a = haptic::AxisState{};
    t_ = ctx.t;
    nonfinite_inputs_ = 0;
    write(ctx.t);
  }

  /// Real-time: advance every stick axis from the last step's time to ctx.t
  /// with the feedback torque as it is now (last tick's, when delayed), then
  /// write the sticks for ctx.t.
  void step(const StepContext& ctx) noexcept override {
    const double h = ctx.t - t_;
    if (h > 0.0) {
      const double t_mid = t_ + 0.5 * h;  // muscle torque sampled mid-step
      for (int j = 0; j < 4; ++j) {
        double fb = feedback_->tau[j];
        if (!std::isfinite(fb)) {  // a broken host command pushes nothing
          ++nonfinite_inputs_;
          fb = 0.0;
        }
        const bool contact = t_mid < release_at_[j];
        double J = stick_inertia_[j];
        double D = stick_damping_[j];
        double u = fb;  // tau_fb,total
        if (contact) {
          J += finger_inertia_[j];  // (M_fing + M_adm) w' + (D_fing + D_adm) w
          D += finger_damping_[j];  //   = tau_muscle + tau_fb,total
          u += profiles_[j](t_mid);
        }
        haptic::advance_mass_damper(J, D, u, h, axes_[j]);
        haptic::apply_stop(stop_, axes_[j]);
      }
      t_ = ctx.t;
    }
    write(ctx.t);
  }

 private:
  void write(double t) noexcept {
    Sticks& s = *out_;
    s.left[0] = axes_[0].theta;
    s.left[1] = axes_[1].theta;
    s.right[0] = axes_[2].theta;
    s.right[1] = axes_[3].theta;
    for (int j = 0; j < 4; ++j) s.rate[j] = axes_[j].w;
    s.body[0] = profiles_[4](t);  // body roll [rad]
    s.body[1] = profiles_[5](t);  // body pitch [rad]
    s.valid = 1.0;
  }

  std::array<double, 4> finger_inertia_{};  // M_fing [kg m^2]
  std::array<double, 4> finger_damping_{};  // D_fing [N m s/rad]
  std::array<double, 4> stick_inertia_{};   // M_adm [kg m^2]
  std::array<double, 4> stick_damping_{};   // D_adm [N m s/rad]
  std::array<double, 4> release_at_{};      // s
  double stop_ = 0.5;                       // rad
  std::array<Profile, kAxes> profiles_{};
  std::array<haptic::AxisState, 4> axes_{};
  double t_ = 0.0;  // time of axes_ [s]
  std::int64_t nonfinite_inputs_ = 0;
  const HapticFeedback* feedback_ = nullptr;
  Sticks* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::Finger, "finger", "operator", "1.0.0")
