// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "servo_lag" (monitor): the executive's own online measurement of the
// servo lag, per servo, from the commanded tilt angles (actuator_cmd.alpha)
// and the actual ones (actuator_state.alpha).
//
// Model: dead time d, then a first-order lag tau (the linear part of the
// shared servo model, omniquad/actuators.hpp). With the command u_j held over
// [t_j, t_j + T) and d = m T + e (m whole periods, 0 <= e < T), the exact
// one-period solution from alpha_{n-1} = alpha(t_{n-1}) to alpha_n is
//
//   alpha_n = a alpha_{n-1} + (q - a) u_{n-2-m} + (1 - q) u_{n-1-m},
//   a = exp(-T / tau),  q = exp(-(T - e) / tau),
//
// i.e. with y = alpha_n - u_{n-1-m}, x = alpha_{n-1} - u_{n-1-m},
// z = u_{n-2-m} - u_{n-1-m}:
//
//   y = a x + b z,   b = q - a                                        (1)
//
// linear in (a, b) for each candidate m. For every servo and every
// candidate m = 0..M (M = max_dead_time / T) the task accumulates the six
// sums of (1)'s normal equations (x x, x z, z z, x y, z y, y y); the
// candidate with the smallest mean squared residual gives
//
//   tau = -T / ln a,   e = T + tau ln(a + b),   d = m T + e.          (2)
//
// Real time: the sums are kept per block of update_period and the estimate
// covers the last `window` (a ring of window / update_period blocks, sized
// at configure; each block is summed from zero, so nothing drifts). The
// per-tick work is bounded: (M + 1) candidates per servo accumulate, and
// the evaluation of a completed window is spread over the ticks of the next
// block. Samples during which the rate limit held the setpoint back (a
// shadow of the rate-limited setpoint, per tick) are left out of (1).
// See README.md for the gates (NaN until identified, then held and flagged).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Preallocated memory above this is refused at configure (window too long
// for the candidate count).
constexpr double kMaxMemoryBytes = 256.0 * 1024.0 * 1024.0;
// Relative rounding floor of a residual computed from running sums
// (yy - a xy - b zy, each sum exact to about n eps yy).
constexpr double kResidualFloor = 1e-11;
// A dead time 2 or more periods from the best must misfit by at least this
// share of the tracking error sum y y more than the best: 200 times the
// rounding floor, so that a window whose residuals differ only by rounding,
// or by the rate limit's tiny per-period effects, is not identified.
constexpr double kMinMisfitShare = 2e-9;

using omniexec::format_double;

// The normal-equation sums of (1) for one candidate, over some samples.
struct Sums {
  double xx = 0.0;
  double xz = 0.0;
  double zz = 0.0;
  double xy = 0.0;
  double zy = 0.0;
  double yy = 0.0;
  double n = 0.0;  // samples
  double pad = 0.0;
  void add(const Sums& o) noexcept {
    xx += o.xx;
    xz += o.xz;
    zz += o.zz;
    xy += o.xy;
    zy += o.zy;
    yy += o.yy;
    n += o.n;
  }
};

// Per block and servo: command motion and usable samples.
struct BlockInfo {
  double motion = 0.0;  // sum of |u_n - u_{n-1}| [rad]
};

// The best candidate of the window being evaluated, per servo.
struct Best {
  double score = kInf;  // mean squared residual [rad^2]
  int m = -1;
  double a = 0.0;
  double b = 0.0;
  double residual = 0.0;  // sum of squared residuals [rad^2]
  double yy = 0.0;        // sum of y^2 [rad^2]
};

class ServoLagMonitor final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "Online servo lag monitor: dead time and first-order time constant per servo, "
        "identified from commanded vs actual tilt angles over a sliding window");
    // servo_alpha_min/max: the commands are clipped as the plant clips them;
    // servo_rate_limit: samples the rate limit distorts are left out. The
    // vehicle file's servo_dead_time and servo_time_constant are declared
    // with them (one declaration for every plugin) but not used: they are
    // what this task measures.
    omniquad::declare_vehicle_params(spec, omniquad::kServo);
    spec.param_double("window", 2.0).unit("s").range(0.0, 600.0).greater_than(0.0)
        .doc("length of the sliding window the estimate covers; a whole number of "
             "update_period, > 0");
    spec.param_double("update_period", 0.1).unit("s").range(0.0, 60.0).greater_than(0.0)
        .doc("the estimate is updated once per update_period; a whole number of the task's "
             "periods, > 0");
    spec.param_double("max_dead_time", 0.05).unit("s").range(0.0, 1.0)
        .doc("largest dead time considered: candidates m = 0 .. max_dead_time / T periods");
    spec.param_double("min_motion", 0.02).unit("rad").range(0.0, 100.0)
        .doc("least command motion sum |u_n - u_(n-1)| in the window for an estimate");
    spec.param_double("max_residual", 0.05).unit("1").range(0.0, 1.0).greater_than(0.0)
        .doc("largest residual of the fit, relative to the tracking error sum y^2, for an "
             "estimate");
    spec.param_double("min_contrast", 1.05).unit("1").range(1.0, 1e12)
        .doc("least ratio of the next-best dead time's residual (2 or more periods away) to "
             "the best one's, for an estimate: a window whose commands cannot tell the dead "
             "time from the lag (smooth, exponential-like motion) gives about 1");
    spec.param_int("servos", 0).unit("1").range(0.0, kMaxActuators)
        .doc("servos measured; 0 = min(actuator_cmd.count, actuator_state.count) at each tick");
    spec.input<ActuatorCommand>("actuator_cmd",
                                "commanded tilt angles alpha[i] [rad], held over each period");
    spec.input<ActuatorState>("actuator_state", "actual tilt angles alpha[i] [rad]");
    spec.output<ServoLag>("servo_lag",
                          "dead_time[i] [s], time_constant[i] [s] of servo i (NaN until "
                          "identified, then the last valid estimate), count");
    spec.output<Scalar>("servo_lag_valid",
                        "bit mask: bit i set when servo i's estimate is from the latest "
                        "window (0 = held or none)");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    const omniquad::VehicleParams v = omniquad::read_vehicle_params(params, omniquad::kServo);
    alpha_min_ = v.servo.alpha_min;
    alpha_max_ = v.servo.alpha_max;
    rate_limit_ = v.servo.rate_limit;
    period_ = 1.0 / ctx.rate_hz;  // the executive's task rates are finite and > 0

    const double window = params.get_double("window");
    const double update = params.get_double("update_period");
    const double per_block = update / period_;
    block_ticks_ = static_cast<std::int64_t>(std::llround(per_block));
    if (block_ticks_ < 1 || std::abs(per_block - static_cast<double>(block_ticks_)) > 1e-6 * per_block)
      throw ConfigError("update_period = " + format_double(update) +
                        " s is not a whole number (>= 1) of the task's period " + format_double(period_) +
                        " s");
    const double per_window = window / update;
    blocks_ = static_cast<int>(std::llround(per_window));
    if (blocks_ < 1 || std::abs(per_window - blocks_) > 1e-6 * per_window)
      throw ConfigError("window = " + format_double(window) + " s is not a whole number (>= 1) of "
                        "update_period = " + format_double(update) + " s");

    const double max_dead_time = params.get_double("max_dead_time");
    candidates_ = static_cast<int>(std::floor(max_dead_time / period_ + 1e-9)) + 1;
    min_motion_ = params.get_double("min_motion");
    max_residual_ = params.get_double("max_residual");
    min_contrast_ = params.get_double("min_contrast");
    const std::int64_t servos = params.get_int("servos");  // declared ranges: nothing to check again
    fixed_servos_ = static_cast<int>(servos);
    servo_slots_ = fixed_servos_ > 0 ? fixed_servos_ : kMaxActuators;

    const double bytes = static_cast<double>(blocks_ + 1) * servo_slots_ * candidates_ *
                         static_cast<double>(sizeof(Sums));
    if (bytes > kMaxMemoryBytes)
      throw ConfigError("window = " + format_double(window) + " s in blocks of update_period = " +
                        format_double(update) + " s with " + std::to_string(candidates_) +
                        " dead-time candidates (max_dead_time = " + format_double(max_dead_time) +
                        " s) for " + std::to_string(servo_slots_) + " servos needs " +
                        format_double(bytes / 1048576.0) + " MiB; at most " +
                        format_double(kMaxMemoryBytes / 1048576.0) +
                        " MiB: use a longer update_period, a shorter window or fewer servos");

    // Delay line of each servo: u_n .. u_{n-M-2}, stored twice over
    // (positions p and p + L) so that u_{n-j} = line[p + L - j] without a modulo.
    line_length_ = candidates_ + 2;
    const auto line_doubles = static_cast<std::size_t>(2 * line_length_);
    commands_.assign(static_cast<std::size_t>(servo_slots_) * line_doubles, 0.0);
    limited_.assign(static_cast<std::size_t>(servo_slots_) * line_doubles, 0);
    sums_.assign(static_cast<std::size_t>(blocks_ + 1) * servo_slots_ * candidates_, Sums{});
    info_.assign(static_cast<std::size_t>(blocks_ + 1) * servo_slots_, BlockInfo{});
    scores_.assign(static_cast<std::size_t>(servo_slots_) * candidates_, kInf);
    per_sample_yy_.assign(scores_.size(), kInf);
    // Evaluation of one window: servo_slots_ x candidates_ items, spread
    // over the block_ticks_ ticks of the next block.
    items_per_tick_ = static_cast<int>(
        (static_cast<std::int64_t>(servo_slots_) * candidates_ + block_ticks_ - 1) / block_ticks_);

    cmd_ = &ports.input<ActuatorCommand>("actuator_cmd");
    state_ = &ports.input<ActuatorState>("actuator_state");
    out_ = &ports.output<ServoLag>("servo_lag");
    valid_out_ = &ports.output<Scalar>("servo_lag_valid");
  }

  /// Non-real-time: forget every sample; estimates NaN.
  void activate(const StepContext& ctx) override {
    (void)ctx;
    std::fill(commands_.begin(), commands_.end(), 0.0);
    std::fill(limited_.begin(), limited_.end(), 0);
    std::fill(sums_.begin(), sums_.end(), Sums{});
    std::fill(info_.begin(), info_.end(), BlockInfo{});
    last_command_.fill(0.0);
    setpoint_.fill(0.0);
    last_angle_.fill(kNaN);
    dead_time_.fill(kNaN);
    time_constant_.fill(kNaN);
    fresh_ = 0;
    samples_ = 0;
    head_ = 0;
    fill_block_ = 0;
    block_fill_ = 0;
    blocks_done_ = 0;
    eval_active_ = false;
    eval_item_ = 0;
    eval_servos_ = 0;
    eval_blocks_ = 0;
    eval_fill_block_ = 0;
    nonfinite_ = 0;
    write_outputs(0);
  }

  /// Real-time: take this tick's sample, accumulate, evaluate a few items.
  void step(const StepContext& ctx) noexcept override {
    (void)ctx;
    const int servos = servo_count();
    const std::size_t L = static_cast<std::size_t>(line_length_);
    head_ = (head_ + 1) % L;
    const double step_limit = rate_limit_ * period_;  // R T: largest setpoint move per tick
    Sums* block = &sums_[static_cast<std::size_t>(fill_block_) * servo_slots_ * candidates_];
    BlockInfo* info = &info_[static_cast<std::size_t>(fill_block_) * servo_slots_];

    for (int s = 0; s < servos; ++s) {
      const auto si = static_cast<std::size_t>(s);
      double* line = &commands_[si * 2 * L];
      std::uint8_t* lim = &limited_[si * 2 * L];
      // u_n: clipped as the plant clips it; a non-finite command is no
      // command, the servo holds the last one (as omniquad::ServoModel does).
      double u = cmd_->alpha[s];
      if (std::isfinite(u)) {
        u = std::clamp(u, alpha_min_, alpha_max_);
      } else {
        ++nonfinite_;
        u = last_command_[si];
      }
      if (samples_ == 0) setpoint_[si] = u;  // at rest at the first command
      // Shadow of the rate-limited setpoint, one move of at most R T per tick:
      // the sample is "limited" when the setpoint could not reach u within it.
      const double gap = u - setpoint_[si];
      const bool limited = std::abs(gap) > step_limit * (1.0 + 1e-9);
      setpoint_[si] = limited ? setpoint_[si] + std::copysign(step_limit, gap) : u;
      if (samples_ > 0) info[si].motion += std::abs(u - last_command_[si]);
      last_command_[si] = u;
      line[head_] = u;
      line[head_ + L] = u;
      lim[head_] = limited ? 1 : 0;
      lim[head_ + L] = lim[head_];

      double alpha = state_->alpha[s];
      if (!std::isfinite(alpha)) {
        ++nonfinite_;
        alpha = kNaN;  // this sample and the next are left out
      }
      const double alpha_prev = last_angle_[si];
      last_angle_[si] = alpha;
      if (!std::isfinite(alpha) || !std::isfinite(alpha_prev)) continue;

      // Candidates m with u_{n-2-m} known: n - 2 - m >= 0, n = samples_.
      const std::int64_t known = samples_ - 1;  // m <= n - 2
      const int m_end = static_cast<int>(std::min<std::int64_t>(candidates_, std::max<std::int64_t>(known, 0)));
      Sums* cs = block + si * static_cast<std::size_t>(candidates_);
      const double* u_n = line + head_ + L;  // u_n_j = u_n[-j]
      const std::uint8_t* l_n = lim + head_ + L;
      for (int m = 0; m < m_end; ++m) {
        if (l_n[-1 - m] != 0 || l_n[-2 - m] != 0) continue;  // rate-limited: not (1)
        const double u1 = u_n[-1 - m];  // u_{n-1-m}
        const double u2 = u_n[-2 - m];  // u_{n-2-m}
        // (1): y = a x + b z
        const double x = alpha_prev - u1;
        const double y = alpha - u1;
        const double z = u2 - u1;
        Sums& c = cs[m];
        c.xx += x * x;
        c.xz += x * z;
        c.zz += z * z;
        c.xy += x * y;
        c.zy += z * y;
        c.yy += y * y;
        c.n += 1.0;
      }
    }
    ++samples_;

    // Block complete: it joins the window, the oldest block leaves it.
    if (++block_fill_ == block_ticks_) {
      block_fill_ = 0;
      ++blocks_done_;
      eval_fill_block_ = (fill_block_ + 1) % (blocks_ + 1);  // the block filled next
      eval_blocks_ = static_cast<int>(std::min<std::int64_t>(blocks_done_, blocks_));
      eval_servos_ = servos;
      eval_item_ = 0;
      eval_active_ = true;
      best_.fill(Best{});
      std::fill(scores_.begin(), scores_.end(), kInf);
      std::fill(per_sample_yy_.begin(), per_sample_yy_.end(), kInf);
      fill_block_ = eval_fill_block_;
      std::fill_n(&sums_[static_cast<std::size_t>(fill_block_) * servo_slots_ * candidates_],
                  static_cast<std::size_t>(servo_slots_) * candidates_, Sums{});
      std::fill_n(&info_[static_cast<std::size_t>(fill_block_) * servo_slots_],
                  static_cast<std::size_t>(servo_slots_), BlockInfo{});
    }
    if (eval_active_) evaluate_some();
    write_outputs(servos);
  }

 private:
  int servo_count() const noexcept {
    if (fixed_servos_ > 0) return fixed_servos_;
    const double c = std::min(cmd_->count, state_->count);
    if (!(c > 0.0)) return 0;
    return static_cast<int>(std::min<double>(std::floor(c), kMaxActuators));
  }

  // Evaluate up to items_per_tick_ (servo, candidate) items of the window.
  void evaluate_some() noexcept {
    const int total = eval_servos_ * candidates_;
    for (int k = 0; k < items_per_tick_ && eval_item_ < total; ++k, ++eval_item_) {
      const int s = eval_item_ / candidates_;
      const int m = eval_item_ % candidates_;
      evaluate_item(s, m);
      if (m == candidates_ - 1) publish(s);
    }
    if (eval_item_ >= total) eval_active_ = false;
  }

  // Window blocks: the eval_blocks_ blocks before eval_fill_block_.
  std::size_t window_block(int k) const noexcept {
    const int n = blocks_ + 1;
    return static_cast<std::size_t>((eval_fill_block_ - 1 - k + 2 * n) % n);
  }

  void evaluate_item(int s, int m) noexcept {
    Sums t;
    for (int k = 0; k < eval_blocks_; ++k) {
      t.add(sums_[(window_block(k) * servo_slots_ + static_cast<std::size_t>(s)) * candidates_ +
                  static_cast<std::size_t>(m)]);
    }
    // Need a few samples per unknown, and motion in x.
    if (t.n < 2.0 * line_length_ || !(t.xx > 0.0)) return;
    double a = 0.0;
    double b = 0.0;
    const double det = t.xx * t.zz - t.xz * t.xz;
    if (t.zz > 0.0 && det > 1e-12 * t.xx * t.zz) {
      // [xx xz; xz zz] [a; b] = [xy; zy]
      a = (t.xy * t.zz - t.zy * t.xz) / det;
      b = (t.zy * t.xx - t.xy * t.xz) / det;
    } else {
      a = t.xy / t.xx;  // no usable z: e = 0 (b = 0)
    }
    if (!(a > 0.0 && a < 1.0) || !std::isfinite(b)) return;  // not a stable first-order lag
    // Least-squares residual: yy - theta^T g. It is a difference of sums
    // of squares, exact to about n eps yy: below kResidualFloor yy it is
    // rounding, not fit.
    const double residual = std::max(kResidualFloor * t.yy, t.yy - a * t.xy - b * t.zy);
    const double score = residual / t.n;
    const std::size_t k = static_cast<std::size_t>(s) * candidates_ + static_cast<std::size_t>(m);
    scores_[k] = score;
    per_sample_yy_[k] = t.yy / t.n;
    Best& best = best_[static_cast<std::size_t>(s)];
    if (score < best.score) best = Best{score, m, a, b, residual, t.yy};
  }

  void publish(int s) noexcept {
    const auto si = static_cast<std::size_t>(s);
    const unsigned bit = 1u << s;
    fresh_ &= ~bit;
    double motion = 0.0;
    for (int k = 0; k < eval_blocks_; ++k)
      motion += info_[window_block(k) * servo_slots_ + si].motion;
    const Best& best = best_[si];
    if (motion < min_motion_ || best.m < 0) return;  // nothing to identify: hold
    if (best.yy > 0.0 && best.residual > max_residual_ * best.yy) return;  // poor fit: hold
    // Contrast: the best candidate 2 or more periods away must fit clearly
    // worse, else the window does not tell the dead time from the lag.
    const std::size_t k0 = si * static_cast<std::size_t>(candidates_);
    int far = -1;
    for (int m = 0; m < candidates_; ++m) {
      const std::size_t k = k0 + static_cast<std::size_t>(m);
      if ((m < best.m - 1 || m > best.m + 1) && (far < 0 || scores_[k] < scores_[k0 + far])) far = m;
    }
    if (far >= 0) {
      const std::size_t k = k0 + static_cast<std::size_t>(far);
      const double share = (scores_[k] - best.score) / per_sample_yy_[k0 + static_cast<std::size_t>(best.m)];
      if (scores_[k] < min_contrast_ * best.score || share < kMinMisfitShare) return;  // hold
    }
    // (2): tau = -T / ln a, e = T + tau ln(a + b), a + b in [a, 1] (0 <= e <= T).
    const double tau = -period_ / std::log(best.a);
    const double q = std::clamp(best.a + best.b, best.a, 1.0);
    const double e = std::clamp(period_ + tau * std::log(q), 0.0, period_);
    if (!std::isfinite(tau) || !std::isfinite(e)) return;
    dead_time_[si] = best.m * period_ + e;
    time_constant_[si] = tau;
    fresh_ |= bit;
  }

  void write_outputs(int servos) noexcept {
    for (int i = 0; i < kMaxActuators; ++i) {
      out_->dead_time[i] = i < servos ? dead_time_[static_cast<std::size_t>(i)] : kNaN;
      out_->time_constant[i] = i < servos ? time_constant_[static_cast<std::size_t>(i)] : kNaN;
    }
    out_->count = servos;
    valid_out_->value = static_cast<double>(fresh_);
  }

  // Configuration.
  double alpha_min_ = -kInf;
  double alpha_max_ = kInf;
  double rate_limit_ = kInf;
  double period_ = 1e-3;
  std::int64_t block_ticks_ = 100;
  int blocks_ = 20;
  int candidates_ = 51;
  double min_motion_ = 0.02;
  double max_residual_ = 0.05;
  double min_contrast_ = 1.05;
  int fixed_servos_ = 0;
  int servo_slots_ = kMaxActuators;
  int line_length_ = 53;
  int items_per_tick_ = 1;

  // Preallocated at configure.
  std::vector<double> commands_;       // [servo][2 L] delay lines
  std::vector<std::uint8_t> limited_;  // [servo][2 L] rate-limited flags
  std::vector<Sums> sums_;             // [block][servo][candidate]
  std::vector<BlockInfo> info_;        // [block][servo]
  std::vector<double> scores_;         // [servo][candidate] mean squared residual [rad^2]
  std::vector<double> per_sample_yy_;  // [servo][candidate] y y / n [rad^2]

  // Run state.
  std::array<double, kMaxActuators> last_command_{};
  std::array<double, kMaxActuators> setpoint_{};
  std::array<double, kMaxActuators> last_angle_{};
  std::array<double, kMaxActuators> dead_time_{};
  std::array<double, kMaxActuators> time_constant_{};
  std::array<Best, kMaxActuators> best_{};
  unsigned fresh_ = 0;
  std::int64_t samples_ = 0;
  std::size_t head_ = 0;
  int fill_block_ = 0;
  std::int64_t block_fill_ = 0;
  std::int64_t blocks_done_ = 0;
  bool eval_active_ = false;
  int eval_item_ = 0;
  int eval_servos_ = 0;
  int eval_blocks_ = 0;
  int eval_fill_block_ = 0;
  long nonfinite_ = 0;

  const ActuatorCommand* cmd_ = nullptr;
  const ActuatorState* state_ = nullptr;
  ServoLag* out_ = nullptr;
  Scalar* valid_out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::ServoLagMonitor, "servo_lag", "monitor", "1.0.0")
