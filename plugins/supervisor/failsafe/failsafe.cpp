// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "failsafe" (supervisor): the flight modes of the OmniQuad and what
// switches them (README.md has the state machine, the triggers and every
// parameter). It sits in the stack twice:
//
//   reference (pilot, timeline) -> failsafe -> reference_cmd -> controller
//   controller -> wrench_request -> failsafe -> wrench_cmd, disarm -> allocator
//
// (the controller reads reference_cmd delayed by one tick: the loop
// failsafe -> controller -> failsafe needs one delay, and a reference can
// better afford it than the wrench).
//
// Modes: free (pass through), contact (the reference is held back from the
// surface so the estimated contact force stays at force_limit), hold (the
// pose at entry, zero velocity), land (descend at land_speed, then disarm
// on touchdown), disarm (rotors stopped). After a fault (another task's
// non-finite output, handed over by the executive) or a diverged estimate
// the controller's command is no longer trusted: hold and land fly with the
// fallback controller below, blended in from the last good command (the
// Simplex architecture: a simple verified controller takes over from the
// complex one).
//
// Fallback controller, in W then B (diagonal gains per unit mass / inertia):
//   f_W   = m (g e_z - k_p (p - p_ref) - k_d (v - v_ref))
//   tau_B = J (-k_R e_R - k_w w_B) + w_B x J w_B,  e_R = 1/2 (R_ref^T R - R^T R_ref)^vee
//   wrench_cmd = [R^T f_W ; tau_B]  (frame B)

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>

#include "omniexec/plugin.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;

enum class Mode : int { kFree = 0, kContact = 1, kHold = 2, kLand = 3, kDisarm = 4 };
enum class Reason : int {
  kStart = 0, kFault = 1, kSaturation = 2, kUnallocated = 3, kLink = 4, kContact = 5, kEstimator = 6,
  kTouchdown = 7, kRecovered = 8, kHoldTimeout = 9, kReleased = 10,
};
const char* mode_name(Mode m) noexcept {
  static const char* const names[] = {"free", "contact", "hold", "land", "disarm"};
  return names[static_cast<int>(m)];
}
const char* reason_name(Reason r) noexcept {
  static const char* const names[] = {"start", "fault", "saturation", "unallocated", "link_lost", "contact",
                                      "estimator_diverged", "touchdown", "recovered", "hold_timeout", "released"};
  return names[static_cast<int>(r)];
}
/// The causes a vehicle may recover from (the pilot's link, the actuators'
/// saturation); after a fault or a diverged estimate it lands.
bool recoverable(Reason r) noexcept { return r == Reason::kLink || r == Reason::kSaturation || r == Reason::kUnallocated; }

class Failsafe final : public Task {
 public:
  static void describe(PluginSpec& spec) {
    spec.description(
        "supervisor: modes free / contact / hold / land / disarm; triggers: a contained non-finite output, "
        "persistent saturation or unallocated wrench, joystick failsafe, contact from the estimated wrench, "
        "estimator divergence; fallback controller after a fault");
    spec.param_double("saturation_time", 0.3).unit("s").positive()
        .doc("the allocator saturated (allocation_status.saturated) this long without a break: hold");
    spec.param_double("unallocated_force", 5.0).unit("N").positive()
        .doc("|unallocated.f| above this for saturation_time: hold");
    spec.param_double("unallocated_torque", 0.5).unit("N m").positive()
        .doc("|unallocated.tau| above this for saturation_time: hold");
    spec.param_double("link_timeout", 0.05).unit("s").nonnegative()
        .doc("sticks.valid = 0 this long (after they were valid once): hold");
    spec.param_double("hold_time", 3.0).unit("s").nonnegative()
        .doc("in hold with its cause still there this long: land");
    spec.param_double("recover_time", 1.0).unit("s").nonnegative()
        .doc("a recoverable cause (link, saturation) gone this long: back to free flight");
    spec.param_double("fault_hold_time", 1.0).unit("s").nonnegative()
        .doc("after a fault or a diverged estimate: hold (fallback controller) this long, then land");
    spec.param_double("blend_time", 0.2).unit("s").nonnegative()
        .doc("after a fault: from the last good command to the fallback controller's over this time");
    spec.param_double("contact_force", 2.0).unit("N").positive()
        .doc("|estimated external force| above this for contact_time: contact");
    spec.param_double("contact_time", 0.05).unit("s").nonnegative().doc("see contact_force");
    spec.param_double("release_force", 1.0).unit("N").positive()
        .doc("in contact, |estimated force| below this for release_time (and nothing held back): free");
    spec.param_double("release_time", 0.3).unit("s").nonnegative().doc("see release_force");
    spec.param_double("force_limit", 4.0).unit("N").positive().tunable()
        .doc("in contact, the reference is held back from the surface so that the push stays at this force");
    spec.param_double("approach_speed", 0.1).unit("m/s").positive()
        .doc("in contact, the reference flown goes deeper into the surface at most this fast");
    spec.param_double("limit_rate", 0.05).unit("m/(N s)").positive()
        .doc("how fast the reference is held back (or given back): per N above (below) force_limit");
    spec.param_double("haptic_wall", 50.0).unit("N/m").nonnegative()
        .doc("haptic_wrench: the estimated force plus haptic_wall x the held-back distance, against the push");
    spec.param_double("diverge_force", 40.0).unit("N").positive()
        .doc("|estimated force| above this (or a non-finite estimate): the estimator diverged");
    spec.param_double("diverge_torque", 5.0).unit("N m").positive().doc("|estimated torque| above this: diverged");
    spec.param_double("land_speed", 0.3).unit("m/s").positive().doc("descent speed in land");
    spec.param_double("ground_height", 0.0).unit("m").finite().doc("height of the ground (W z)");
    spec.param_double("touchdown_height", 0.3).unit("m").positive()
        .doc("touchdown: body origin below ground_height + this, |v| below touchdown_speed for touchdown_time");
    spec.param_double("touchdown_speed", 0.1).unit("m/s").positive().doc("see touchdown_height");
    spec.param_double("touchdown_time", 0.5).unit("s").nonnegative().doc("see touchdown_height");
    spec.param_array("fallback_position_gains", {4.0, 4.0})
        .unit("1/s^2, 1/s").nonnegative().doc("fallback controller k_p, k_d (per unit mass)");
    spec.param_array("fallback_attitude_gains", {40.0, 12.0})
        .unit("1/s^2, 1/s").nonnegative().doc("fallback controller k_R, k_w (per unit inertia)");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0).doc("g, along -z of W");
    omniquad::declare_vehicle_params(spec, omniquad::kMassProperties);

    spec.input<State>("state", "measured p_WB [m], q_WB, v_WB_W [m/s], w_WB_B [rad/s]");
    spec.input<Reference>("reference", "the pilot's or the timeline's reference");
    spec.input<Wrench>("wrench_request", "the controller's command (its wrench_cmd, remapped) [N, N m]");
    spec.input<Sticks>("sticks", "the joystick: valid = 0 is its failsafe (link lost); unconnected: no link check",
                       true);
    spec.input<Wrench>("wrench_est", "estimated external wrench (frame 0 W or 1 B) [N, N m]; unconnected: no "
                                     "contact or divergence check", true);
    spec.input<AllocationStatus>("allocation_status", "the allocator's saturation; unconnected: no check", true);
    spec.input<Wrench>("unallocated", "requested minus achievable wrench [N, N m]; unconnected: no check", true);
    spec.output<Reference>("reference_cmd", "the reference the controller flies (read it delayed)");
    spec.output<Wrench>("wrench_cmd", "the command to the allocator, frame 1 = B [N, N m]");
    spec.output<Scalar>("disarm", "0 flying, 1 disarmed: rotors stopped (the allocator's disarm input)");
    spec.output<Wrench>("haptic_wrench", "the force to render on the joystick, frame 0 = W [N, N m]: the estimate, "
                                         "plus the force limit's wall in contact");
    spec.output<SupervisorStatus>("supervisor_status", "mode, reason, transitions, faults, contact force, ...");
  }

  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    saturation_time_ = params.get_double("saturation_time");
    unallocated_force_ = params.get_double("unallocated_force");
    unallocated_torque_ = params.get_double("unallocated_torque");
    link_timeout_ = params.get_double("link_timeout");
    hold_time_ = params.get_double("hold_time");
    recover_time_ = params.get_double("recover_time");
    fault_hold_time_ = params.get_double("fault_hold_time");
    blend_time_ = params.get_double("blend_time");
    contact_force_ = params.get_double("contact_force");
    contact_time_ = params.get_double("contact_time");
    release_force_ = params.get_double("release_force");
    release_time_ = params.get_double("release_time");
    force_limit_ = params.get_double("force_limit");
    limit_rate_ = params.get_double("limit_rate");
    approach_speed_ = params.get_double("approach_speed");
    haptic_wall_ = params.get_double("haptic_wall");
    diverge_force_ = params.get_double("diverge_force");
    diverge_torque_ = params.get_double("diverge_torque");
    land_speed_ = params.get_double("land_speed");
    ground_ = params.get_double("ground_height");
    touchdown_height_ = params.get_double("touchdown_height");
    touchdown_speed_ = params.get_double("touchdown_speed");
    touchdown_time_ = params.get_double("touchdown_time");
    const auto pg = params.get_array("fallback_position_gains");
    const auto ag = params.get_array("fallback_attitude_gains");
    if (pg.size() != 2 || ag.size() != 2) throw ConfigError("fallback gains: two values each (k, k_d)");
    kp_ = pg[0];
    kd_ = pg[1];
    kr_ = ag[0];
    kw_ = ag[1];
    gravity_ = params.get_double("gravity");
    if (release_force_ >= contact_force_) {
      throw ConfigError("release_force " + format_double(release_force_) + " N must be below contact_force " +
                        format_double(contact_force_) + " N (" + params.where("release_force") + ")");
    }
    const omniquad::RigidBody body = omniquad::rigid_body(params);
    mass_ = body.mass;
    inertia_ = body.inertia;
    state_ = &ports.input<State>("state");
    reference_ = &ports.input<Reference>("reference");
    request_ = &ports.input<Wrench>("wrench_request");
    sticks_ = ports.connected("sticks") ? &ports.input<Sticks>("sticks") : nullptr;
    estimate_ = ports.connected("wrench_est") ? &ports.input<Wrench>("wrench_est") : nullptr;
    status_in_ = ports.connected("allocation_status") ? &ports.input<AllocationStatus>("allocation_status") : nullptr;
    unallocated_ = ports.connected("unallocated") ? &ports.input<Wrench>("unallocated") : nullptr;
    reference_out_ = &ports.output<Reference>("reference_cmd");
    wrench_out_ = &ports.output<Wrench>("wrench_cmd");
    disarm_out_ = &ports.output<Scalar>("disarm");
    haptic_out_ = &ports.output<Wrench>("haptic_wrench");
    status_ = &ports.output<SupervisorStatus>("supervisor_status");
    events_ = ctx.events;
  }

  void activate(const StepContext& ctx) override {
    // Durations in steps of this task: a condition "for T" holds at the step
    // where it has been seen on round(T / dt) consecutive steps (at least 1).
    auto steps = [&](double seconds) {
      const double n = std::round(seconds / ctx.dt);
      return n < 1.0 ? std::int64_t{1} : static_cast<std::int64_t>(n);
    };
    dt_ = ctx.dt;
    n_saturation_ = steps(saturation_time_);
    n_link_ = steps(link_timeout_);
    n_hold_ = steps(hold_time_);
    n_recover_ = steps(recover_time_);
    n_fault_hold_ = steps(fault_hold_time_);
    n_blend_ = blend_time_ > 0.0 ? steps(blend_time_) : 0;
    n_contact_ = steps(contact_time_);
    n_release_ = steps(release_time_);
    n_touchdown_ = steps(touchdown_time_);
    mode_ = Mode::kFree;
    cause_ = Reason::kStart;
    last_reason_ = Reason::kStart;
    step_ = 0;
    entered_step_ = 0;
    transitions_ = 0;
    faults_ = 0;
    fault_pending_ = false;
    link_seen_ = false;
    untrusted_ = false;
    link_bad_ = sat_bad_ = unalloc_bad_ = contact_on_ = release_on_ = touchdown_on_ = 0;
    cause_clear_ = 0;
    offset_ = 0.0;
    normal_ = Vec3::UnitX();
    push_ = 0.0;
    last_good_ = *request_;
    // The controller reads reference_cmd delayed: before the first tick it
    // must already be the reference (the executive copies it after activate).
    *reference_out_ = *reference_;
    *wrench_out_ = *request_;
    disarm_out_->value = 0.0;
    *haptic_out_ = Wrench{};
    write_status();
  }

  void fault(const Fault& f) noexcept override {
    if (!fault_pending_) fault_value_ = f.value;
    fault_pending_ = true;
    ++faults_;
  }

  void step(const StepContext& ctx) noexcept override {
    const double dt = ctx.dt;
    const State& x = *state_;
    Mat3 R_WB;
    const bool state_ok = omniquad::finite3(x.p_WB) && omniquad::finite3(x.v_WB_W) &&
                          omniquad::finite3(x.w_WB_B) && omniquad::rotation_from(x.q_WB, R_WB);
    if (!state_ok) R_WB = Mat3::Identity();

    // ---- what the inputs say
    Vec3 f_est_W = Vec3::Zero();
    bool diverged = false;
    double est_force = 0.0;
    if (estimate_ != nullptr) {
      Vec3 f;
      Vec3 tau;
      bool in_body = false;
      if (!omniquad::wrench_as_given(*estimate_, f, tau, in_body)) {
        diverged = true;
      } else {
        f_est_W = in_body ? Vec3(R_WB * f) : f;
        est_force = f.norm();
        diverged = est_force > diverge_force_ || tau.norm() > diverge_torque_;
      }
    }
    ++step_;
    auto count = [](std::int64_t& steps, bool on) { steps = on ? steps + 1 : 0; };
    // A link never established is not a lost one: the check starts at the
    // first valid sample (a joystick process may come up after the executive).
    if (sticks_ != nullptr && sticks_->valid >= 0.5) link_seen_ = true;
    count(link_bad_, link_seen_ && !(sticks_->valid >= 0.5));
    count(sat_bad_, status_in_ != nullptr && status_in_->saturated >= 0.5);
    count(unalloc_bad_, unallocated_ != nullptr && (!omniquad::finite3(unallocated_->f) ||
                                                     !omniquad::finite3(unallocated_->tau) ||
                                                     ConstMap3(unallocated_->f).norm() > unallocated_force_ ||
                                                     ConstMap3(unallocated_->tau).norm() > unallocated_torque_));
    count(contact_on_, !diverged && est_force > contact_force_);
    count(release_on_, !diverged && est_force < release_force_);
    const bool low_and_still = state_ok && x.p_WB[2] < ground_ + touchdown_height_ &&
                               ConstMap3(x.v_WB_W).norm() < touchdown_speed_;
    count(touchdown_on_, mode_ == Mode::kLand && low_and_still);
    const bool cause_present = (cause_ == Reason::kLink && link_bad_ > 0) ||
                               ((cause_ == Reason::kSaturation || cause_ == Reason::kUnallocated) &&
                                (sat_bad_ > 0 || unalloc_bad_ > 0));
    count(cause_clear_, !cause_present);
    const std::int64_t in_mode = step_ - entered_step_;  // steps since the last transition

    // ---- transitions, most serious first
    const bool fault_now = fault_pending_;
    fault_pending_ = false;
    if (mode_ != Mode::kDisarm) {
      if (fault_now && !untrusted_) {
        untrusted_ = true;
        blend_from_ = last_good_;
        enter(Mode::kHold, Reason::kFault, fault_value_, x);
      } else if (diverged && !untrusted_) {
        untrusted_ = true;
        blend_from_ = last_good_;
        enter(Mode::kHold, Reason::kEstimator, est_force, x);
      } else if (mode_ == Mode::kFree || mode_ == Mode::kContact) {
        if (sticks_ != nullptr && link_bad_ >= n_link_) {
          enter(Mode::kHold, Reason::kLink, static_cast<double>(link_bad_) * dt, x);
        } else if (status_in_ != nullptr && sat_bad_ >= n_saturation_) {
          enter(Mode::kHold, Reason::kSaturation, status_in_->saturated_count, x);
        } else if (unallocated_ != nullptr && unalloc_bad_ >= n_saturation_) {
          enter(Mode::kHold, Reason::kUnallocated, ConstMap3(unallocated_->f).norm(), x);
        } else if (mode_ == Mode::kFree && estimate_ != nullptr && contact_on_ >= n_contact_) {
          enter(Mode::kContact, Reason::kContact, est_force, x);
        } else if (mode_ == Mode::kContact && release_on_ >= n_release_ && offset_ <= 0.0) {
          enter(Mode::kFree, Reason::kReleased, est_force, x);
        }
      } else if (mode_ == Mode::kHold) {
        if (recoverable(cause_) && cause_clear_ >= n_recover_) {
          enter(Mode::kFree, Reason::kRecovered, static_cast<double>(cause_clear_) * dt, x);
        } else if (in_mode >= (recoverable(cause_) ? n_hold_ : n_fault_hold_)) {
          enter(Mode::kLand, Reason::kHoldTimeout, static_cast<double>(in_mode) * dt, x);
        }
      } else if (mode_ == Mode::kLand) {
        if (recoverable(cause_) && cause_clear_ >= n_recover_) {
          enter(Mode::kFree, Reason::kRecovered, static_cast<double>(cause_clear_) * dt, x);
        } else if (touchdown_on_ >= n_touchdown_) {
          enter(Mode::kDisarm, Reason::kTouchdown, x.p_WB[2], x);
        }
      }
    }

    // ---- outputs of the mode
    const Reference& r = *reference_;
    Reference& out = *reference_out_;
    Wrench& w = *wrench_out_;
    const double t_mode = static_cast<double>(step_ - entered_step_) * dt;
    switch (mode_) {
      case Mode::kFree:
        out = r;
        offset_ = 0.0;
        break;
      case Mode::kContact: {
        // The surface pushes on the vehicle with f_est: it pushes into the
        // surface along n = -f_est / |f_est|. Hold the reference back along
        // n so the push settles at force_limit (and give it back below).
        if (est_force > release_force_) normal_ = -f_est_W / est_force;
        push_ = est_force;
        offset_ += limit_rate_ * (push_ - force_limit_) * dt;
        // And the flown reference goes deeper at most at approach_speed: a
        // pilot's jump into the surface is not a jump of the push.
        const double pilot_depth = ConstMap3(r.p_WB).dot(normal_);
        if (!just_entered_) {
          const double least = pilot_depth - (flown_depth_ + approach_speed_ * dt);
          if (offset_ < least) offset_ = least;
        }
        if (offset_ < 0.0 || !std::isfinite(offset_)) offset_ = 0.0;
        if (offset_ > 2.0) offset_ = 2.0;
        out = r;
        for (int i = 0; i < 3; ++i) out.p_WB[i] = r.p_WB[i] - offset_ * normal_[i];
        flown_depth_ = pilot_depth - offset_;
        // Moving further in than the held-back reference does not push.
        const double v_in = ConstMap3(r.v_WB_W).dot(normal_);
        if (offset_ > 0.0 && v_in > 0.0) {
          for (int i = 0; i < 3; ++i) out.v_WB_W[i] = r.v_WB_W[i] - v_in * normal_[i];
        }
        break;
      }
      case Mode::kHold:
        out = hold_;
        break;
      case Mode::kLand: {
        out = hold_;
        const double floor = ground_ - touchdown_height_;  // below the ground: it settles on its gear
        const double z = hold_.p_WB[2] - land_speed_ * t_mode;
        out.p_WB[2] = z > floor ? z : floor;
        out.v_WB_W[2] = z > floor ? -land_speed_ : 0.0;
        break;
      }
      case Mode::kDisarm:
        out = hold_;
        if (state_ok) {
          for (int i = 0; i < 3; ++i) out.p_WB[i] = x.p_WB[i];
        }
        break;
    }
    if (mode_ == Mode::kDisarm) {
      w = Wrench{};
      w.frame = kWrenchInBody;
      disarm_out_->value = 1.0;
    } else if (untrusted_ && (mode_ == Mode::kHold || mode_ == Mode::kLand)) {
      fallback(x, R_WB, state_ok, out, w);
      const double s = n_blend_ > 0 ? std::min(1.0, static_cast<double>(step_ - untrusted_step_) /
                                                       static_cast<double>(n_blend_))
                                    : 1.0;
      if (s < 1.0 && blend_from_.frame == kWrenchInBody) {
        for (int i = 0; i < 3; ++i) {
          w.f[i] = (1.0 - s) * blend_from_.f[i] + s * w.f[i];
          w.tau[i] = (1.0 - s) * blend_from_.tau[i] + s * w.tau[i];
        }
      }
      disarm_out_->value = 0.0;
    } else {
      w = *request_;
      disarm_out_->value = 0.0;
    }
    if (omniquad::finite3(request_->f) && omniquad::finite3(request_->tau)) last_good_ = *request_;

    just_entered_ = false;
    // Haptic: the estimate, and against the push the wall of the held-back
    // distance (the pilot feels the limit instead of pushing through it).
    Wrench& h = *haptic_out_;
    h = Wrench{};
    h.frame = kWrenchInWorld;
    for (int i = 0; i < 3; ++i) h.f[i] = f_est_W[i] - haptic_wall_ * offset_ * normal_[i];
    write_status();
  }

  bool set_param(std::string_view name, double value) noexcept override {
    if (name == "force_limit") {
      force_limit_ = value;
      return true;
    }
    return false;
  }

 private:
  void enter(Mode to, Reason why, double value, const State& x) noexcept {
    const Mode from = mode_;
    if (to == Mode::kHold || (to == Mode::kLand && from != Mode::kHold)) {
      // Hold (and a land straight from free flight) start from the pose the
      // vehicle is at, level, keeping the heading asked for.
      hold_ = Reference{};
      for (int i = 0; i < 3; ++i) hold_.p_WB[i] = std::isfinite(x.p_WB[i]) ? x.p_WB[i] : 0.0;
      const Reference& r = *reference_;
      const double yaw = std::atan2(2.0 * (r.q_WB[0] * r.q_WB[3] + r.q_WB[1] * r.q_WB[2]),
                                    1.0 - 2.0 * (r.q_WB[2] * r.q_WB[2] + r.q_WB[3] * r.q_WB[3]));
      const double y = std::isfinite(yaw) ? yaw : 0.0;
      hold_.q_WB[0] = std::cos(0.5 * y);
      hold_.q_WB[3] = std::sin(0.5 * y);
    } else if (to == Mode::kLand) {
      // From hold: descend from where the vehicle is now.
      for (int i = 0; i < 3; ++i) hold_.p_WB[i] = std::isfinite(x.p_WB[i]) ? x.p_WB[i] : hold_.p_WB[i];
    }
    if (why == Reason::kFault || why == Reason::kEstimator) untrusted_step_ = step_;
    mode_ = to;
    if (why != Reason::kRecovered && why != Reason::kHoldTimeout && why != Reason::kTouchdown) cause_ = why;
    if (to == Mode::kFree) cause_ = why;
    entered_step_ = step_;
    cause_clear_ = 0;
    touchdown_on_ = 0;
    if (to != Mode::kContact) offset_ = 0.0;
    just_entered_ = to == Mode::kContact;
    ++transitions_;
    last_reason_ = why;
    Event e;
    e.kind = "mode";
    e.from = mode_name(from);
    e.to = mode_name(to);
    e.reason = reason_name(why);
    e.value = value;
    e.code = static_cast<std::int32_t>(to);
    if (events_ != nullptr) events_->emit(e);
  }

  void fallback(const State& x, const Mat3& R_WB, bool state_ok, const Reference& r, Wrench& w) const noexcept {
    w = Wrench{};
    w.frame = kWrenchInBody;
    Mat3 R_ref;
    if (!state_ok || !omniquad::rotation_from(r.q_WB, R_ref)) {  // hover thrust, level: the best guess
      w.f[2] = mass_ * gravity_;
      return;
    }
    const Vec3 e_p = ConstMap3(x.p_WB) - ConstMap3(r.p_WB);
    const Vec3 e_v = ConstMap3(x.v_WB_W) - ConstMap3(r.v_WB_W);
    const Vec3 f_W = mass_ * (gravity_ * Vec3::UnitZ() - kp_ * e_p - kd_ * e_v);
    const Vec3 f_B = R_WB.transpose() * f_W;
    const Vec3 w_B = ConstMap3(x.w_WB_B);
    const Vec3 e_R = 0.5 * omniquad::vee_of_difference(R_ref.transpose() * R_WB);
    const Vec3 tau = inertia_ * (-kr_ * e_R - kw_ * w_B) + w_B.cross(inertia_ * w_B);
    for (int i = 0; i < 3; ++i) {
      w.f[i] = f_B[i];
      w.tau[i] = tau[i];
    }
  }

  void write_status() noexcept {
    SupervisorStatus& s = *status_;
    s.mode = static_cast<double>(mode_);
    s.reason = static_cast<double>(last_reason_);
    s.transitions = static_cast<double>(transitions_);
    s.faults = static_cast<double>(faults_);
    s.time_in_mode = static_cast<double>(step_ - entered_step_) * dt_;
    s.contact_force = mode_ == Mode::kContact ? push_ : 0.0;
    s.push_offset = offset_;
    s.armed = mode_ == Mode::kDisarm ? 0.0 : 1.0;
  }

  // parameters
  double saturation_time_ = 0, unallocated_force_ = 0, unallocated_torque_ = 0, link_timeout_ = 0;
  double hold_time_ = 0, recover_time_ = 0, fault_hold_time_ = 0, blend_time_ = 0;
  double contact_force_ = 0, contact_time_ = 0, release_force_ = 0, release_time_ = 0;
  double force_limit_ = 0, limit_rate_ = 0, approach_speed_ = 0, haptic_wall_ = 0, diverge_force_ = 0, diverge_torque_ = 0;
  double land_speed_ = 0, ground_ = 0, touchdown_height_ = 0, touchdown_speed_ = 0, touchdown_time_ = 0;
  double kp_ = 0, kd_ = 0, kr_ = 0, kw_ = 0, gravity_ = 0, mass_ = 0;
  Mat3 inertia_ = Mat3::Identity();
  // state
  Mode mode_ = Mode::kFree;
  Reason cause_ = Reason::kStart;        // what put it in the present hold / land
  Reason last_reason_ = Reason::kStart;  // the last transition's
  double dt_ = 0.001;
  std::int64_t step_ = 0, entered_step_ = 0, untrusted_step_ = 0;  // steps of this task since activate()
  std::int64_t n_saturation_ = 1, n_link_ = 1, n_hold_ = 1, n_recover_ = 1, n_fault_hold_ = 1, n_blend_ = 0;
  std::int64_t n_contact_ = 1, n_release_ = 1, n_touchdown_ = 1;
  double fault_value_ = 0;
  std::int64_t transitions_ = 0, faults_ = 0;
  bool fault_pending_ = false;
  bool link_seen_ = false;  // the sticks were valid once
  bool untrusted_ = false;  // after a fault or a diverged estimate: the fallback controller flies hold and land
  // consecutive steps each condition has held
  std::int64_t link_bad_ = 0, sat_bad_ = 0, unalloc_bad_ = 0, contact_on_ = 0, release_on_ = 0, touchdown_on_ = 0;
  std::int64_t cause_clear_ = 0;
  double offset_ = 0, push_ = 0;
  double flown_depth_ = 0;     // contact: the flown reference along the normal, last step
  bool just_entered_ = false;  // the step contact was entered: no flown depth yet
  Vec3 normal_ = Vec3::UnitX();
  Reference hold_{};
  Wrench last_good_{}, blend_from_{};
  // ports
  const State* state_ = nullptr;
  const Reference* reference_ = nullptr;
  const Wrench* request_ = nullptr;
  const Sticks* sticks_ = nullptr;
  const Wrench* estimate_ = nullptr;
  const AllocationStatus* status_in_ = nullptr;
  const Wrench* unallocated_ = nullptr;
  Reference* reference_out_ = nullptr;
  Wrench* wrench_out_ = nullptr;
  Scalar* disarm_out_ = nullptr;
  Wrench* haptic_out_ = nullptr;
  SupervisorStatus* status_ = nullptr;
  EventSink* events_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::Failsafe, "failsafe", "supervisor", "1.0.0")
