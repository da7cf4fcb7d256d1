// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Exact per-period solutions of the rotor and servo models (actuators.hpp).

#include "omniquad/actuators.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniquad/plugin_util.hpp"

namespace omniquad {
namespace {

[[noreturn]] void refuse(const std::string& what) { throw omniexec::ConfigError(what); }

void require_positive(double v, const char* name, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    refuse(std::string(name) + " = " + format_double(v) + " " + unit + " must be finite and > 0");
}

// Clamp that maps NaN to lo (callers filter non-finite commands first).
double clip(double v, double lo, double hi) noexcept {
  return v > lo ? (v < hi ? v : hi) : lo;
}

}  // namespace

// ---------------------------------------------------------------- RotorModel

void RotorModel::configure(const RotorParams& p) {
  if (!std::isfinite(p.omega_min) || p.omega_min < 0.0)
    refuse("rotor.omega_min = " + format_double(p.omega_min) + " rad/s must be finite and >= 0");
  if (!std::isfinite(p.omega_max) || p.omega_max < p.omega_min)
    refuse("rotor.omega_max = " + format_double(p.omega_max) + " rad/s must be finite and >= " +
           "rotor.omega_min = " + format_double(p.omega_min) + " rad/s");
  require_positive(p.tau_up, "rotor.tau_up", "s");
  require_positive(p.tau_down, "rotor.tau_down", "s");
  params_ = p;
  reset(0.0, p.omega_min);
}

void RotorModel::reset(double t0, double omega0) noexcept {
  t_k_ = t0;
  omega_k_ = clip(omega0, params_.omega_min, params_.omega_max);
  command_ = omega_k_;
  tau_ = params_.tau_up;
  inv_tau_ = 1.0 / tau_;
}

bool RotorModel::begin_tick(double t_k, double omega_cmd) noexcept {
  const bool finite = std::isfinite(omega_cmd);
  if (finite) command_ = clip(omega_cmd, params_.omega_min, params_.omega_max);
  t_k_ = t_k;
  // tau = tau_up when c > omega else tau_down: the approach to c never
  // crosses it, so the choice holds for the whole period.
  tau_ = command_ > omega_k_ ? params_.tau_up : params_.tau_down;
  inv_tau_ = 1.0 / tau_;
  return finite;
}

double RotorModel::speed(double t) const noexcept {
  const double s = std::max(t - t_k_, 0.0);
  // omega(s) = c + (omega_k - c) exp(-s / tau), written with expm1 for accuracy at small s.
  return omega_k_ + (omega_k_ - command_) * std::expm1(-s * inv_tau_);
}

double RotorModel::acceleration(double t) const noexcept {
  const double s = std::max(t - t_k_, 0.0);
  // omega'(s) = (c - omega(s)) / tau = (c - omega_k) exp(-s / tau) / tau
  return (command_ - omega_k_) * inv_tau_ * std::exp(-s * inv_tau_);
}

void RotorModel::advance(double t_next) noexcept {
  omega_k_ = speed(t_next);
  t_k_ = t_next;
}

// ---------------------------------------------------------------- ServoModel

void ServoModel::configure(const ServoParams& p, double base_period) {
  if (!std::isfinite(p.alpha_min) || !std::isfinite(p.alpha_max) || p.alpha_min > p.alpha_max)
    refuse("servo.alpha_min = " + format_double(p.alpha_min) + " rad, servo.alpha_max = " +
           format_double(p.alpha_max) + " rad: need finite alpha_min <= alpha_max");
  if (!std::isfinite(p.dead_time) || p.dead_time < 0.0)
    refuse("servo.dead_time = " + format_double(p.dead_time) + " s must be finite and >= 0");
  if (!(p.rate_limit > 0.0))  // +inf is allowed: no rate limit
    refuse("servo.rate_limit = " + format_double(p.rate_limit) + " rad/s must be > 0 (inf: no limit)");
  require_positive(p.time_constant, "servo.time_constant", "s");
  require_positive(base_period, "servo base period", "s");

  // d = m T + e, 0 <= e < T. A dead time within 1e-9 T of a whole number of
  // periods counts as that number (d / T is rarely exact in binary).
  const double n = p.dead_time / base_period;
  const double m = std::floor(n + 1e-9);
  if (m + 2.0 > static_cast<double>(kMaxDelaySamples)) {
    refuse("servo.dead_time = " + format_double(p.dead_time) + " s needs a delay line of " +
           format_double(m + 2.0) + " samples at the base period " + format_double(base_period) +
           " s; at most " + std::to_string(kMaxDelaySamples) + " are allowed (dead_time < " +
           format_double((kMaxDelaySamples - 1) * base_period) + " s)");
  }
  params_ = p;
  period_ = base_period;
  delay_samples_ = static_cast<int>(m);
  delay_offset_ = std::max(0.0, p.dead_time - m * base_period);
  if (delay_offset_ < 1e-9 * base_period) delay_offset_ = 0.0;
  inv_tau_ = 1.0 / p.time_constant;
  ring_.assign(static_cast<std::size_t>(delay_samples_) + 2, 0.0);
  reset(0.0, 0.0);
}

void ServoModel::reset(double t0, double alpha0) noexcept {
  const double a = clip(alpha0, params_.alpha_min, params_.alpha_max);
  std::fill(ring_.begin(), ring_.end(), a);
  head_ = 0;
  command_ = a;
  t_k_ = t0;
  r_k_ = a;
  alpha_k_ = a;
  pieces_[0] = Piece{0.0, a, 0.0, a, 0.0};
  piece_count_ = 1;
}

double ServoModel::delayed(int j) const noexcept {
  const std::size_t n = ring_.size();
  return ring_[(head_ + n - static_cast<std::size_t>(j)) % n];
}

void ServoModel::add_segment(double s_a, double s_b, double u, double& r, double& alpha) noexcept {
  // On [s_a, s_b) the delayed command is the constant u: r ramps towards it
  // at +-R (r' = R sign(u - r)) and holds once there.
  const double diff = u - r;
  if (diff != 0.0) {
    if (std::isinf(params_.rate_limit)) {
      r = u;  // no rate limit: the setpoint jumps
    } else {
      const double b = diff > 0.0 ? params_.rate_limit : -params_.rate_limit;
      const double t_hit = std::abs(diff) / params_.rate_limit;
      // Ramp r(s) = r + b s: c = alpha0 - a + b tau_s.
      Piece& ramp = pieces_[static_cast<std::size_t>(piece_count_++)];
      ramp = Piece{s_a, r, b, alpha, alpha - r + b * params_.time_constant};
      double dot = 0.0, ddot = 0.0, rr = 0.0;
      if (s_a + t_hit < s_b) {
        eval_piece(ramp, s_a + t_hit, alpha, dot, ddot, rr);
        r = u;  // reached: exactly the target from here on
        s_a += t_hit;
      } else {
        eval_piece(ramp, s_b, alpha, dot, ddot, rr);
        r = rr;
        return;
      }
    }
  }
  // Hold r = u: c = alpha0 - u.
  Piece& hold = pieces_[static_cast<std::size_t>(piece_count_++)];
  hold = Piece{s_a, r, 0.0, alpha, alpha - r};
  double dot = 0.0, ddot = 0.0, rr = 0.0;
  eval_piece(hold, s_b, alpha, dot, ddot, rr);
}

bool ServoModel::begin_tick(double t_k, double alpha_cmd) noexcept {
  const bool finite = std::isfinite(alpha_cmd);
  if (finite) command_ = clip(alpha_cmd, params_.alpha_min, params_.alpha_max);
  head_ = (head_ + 1) % ring_.size();
  ring_[head_] = command_;  // the command of tick k
  t_k_ = t_k;
  piece_count_ = 0;
  double r = r_k_;
  double alpha = alpha_k_;
  // u_d(t) = u(t - d): the command of tick k-m-1 on [t_k, t_k + e), of tick
  // k-m on [t_k + e, t_k + T].
  if (delay_offset_ > 0.0) {
    add_segment(0.0, delay_offset_, delayed(delay_samples_ + 1), r, alpha);
    add_segment(delay_offset_, period_, delayed(delay_samples_), r, alpha);
  } else {
    add_segment(0.0, period_, delayed(delay_samples_), r, alpha);
  }
  return finite;
}

void ServoModel::eval_piece(const Piece& p, double s, double& alpha, double& alpha_dot,
                            double& alpha_ddot, double& setpoint) const noexcept {
  const double ds = s - p.s0;
  const double em1 = std::expm1(-ds * inv_tau_);  // exp(-ds / tau_s) - 1
  // alpha(s) = a + b s - b tau_s + (alpha0 - a + b tau_s) exp(-s / tau_s)
  //          = alpha0 + c (exp(-s / tau_s) - 1) + b s
  alpha = p.alpha0 + p.c * em1 + p.b * ds;
  // alpha' = (r - alpha) / tau_s = b - c exp(-s / tau_s) / tau_s
  alpha_dot = p.b - p.c * inv_tau_ * (1.0 + em1);
  alpha_ddot = p.c * inv_tau_ * inv_tau_ * (1.0 + em1);
  setpoint = p.a + p.b * ds;
}

void ServoModel::evaluate(double t, double& alpha, double& alpha_dot, double& alpha_ddot,
                          double& setpoint) const noexcept {
  const double s = std::max(t - t_k_, 0.0);
  int i = piece_count_ - 1;
  while (i > 0 && pieces_[static_cast<std::size_t>(i)].s0 > s) --i;
  eval_piece(pieces_[static_cast<std::size_t>(i)], s, alpha, alpha_dot, alpha_ddot, setpoint);
}

double ServoModel::angle(double t) const noexcept {
  const double s = std::max(t - t_k_, 0.0);
  int i = piece_count_ - 1;
  while (i > 0 && pieces_[static_cast<std::size_t>(i)].s0 > s) --i;
  const Piece& p = pieces_[static_cast<std::size_t>(i)];
  const double ds = s - p.s0;
  return p.alpha0 + p.c * std::expm1(-ds * inv_tau_) + p.b * ds;
}

void ServoModel::advance(double t_next) noexcept {
  double dot = 0.0, ddot = 0.0;
  evaluate(t_next, alpha_k_, dot, ddot, r_k_);
  t_k_ = t_next;
  // Until the next begin_tick, hold what we have (evaluate stays defined).
  pieces_[0] = Piece{0.0, r_k_, 0.0, alpha_k_, alpha_k_ - r_k_};
  piece_count_ = 1;
}

// ------------------------------------------------------------ ActuatorModels

void ActuatorModels::configure(const RotorParams& rotor, const ServoParams& servo,
                               double base_period) {
  for (auto& r : rotors_) r.configure(rotor);
  for (auto& s : servos_) s.configure(servo, base_period);
}

void ActuatorModels::reset(double t0, const double* omega0, const double* alpha0) noexcept {
  for (int i = 0; i < kRotors; ++i) {
    rotors_[static_cast<std::size_t>(i)].reset(t0, omega0[i]);
    servos_[static_cast<std::size_t>(i)].reset(t0, alpha0[i]);
  }
}

int ActuatorModels::begin_tick(double t_k, const double* omega_cmd,
                               const double* alpha_cmd) noexcept {
  int nonfinite = 0;
  for (int i = 0; i < kRotors; ++i) {
    if (!rotors_[static_cast<std::size_t>(i)].begin_tick(t_k, omega_cmd[i])) ++nonfinite;
    if (!servos_[static_cast<std::size_t>(i)].begin_tick(t_k, alpha_cmd[i])) ++nonfinite;
  }
  return nonfinite;
}

void ActuatorModels::evaluate(double t, ActuatorValues& out) const noexcept {
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRotors); ++i) {
    out.omega[i] = rotors_[i].speed(t);
    out.omega_dot[i] = rotors_[i].acceleration(t);
    servos_[i].evaluate(t, out.alpha[i], out.alpha_dot[i], out.alpha_ddot[i], out.setpoint[i]);
  }
}

void ActuatorModels::evaluate(double t, double* omega, double* alpha) const noexcept {
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRotors); ++i) {
    omega[i] = rotors_[i].speed(t);
    alpha[i] = servos_[i].angle(t);
  }
}

void ActuatorModels::advance(double t_next) noexcept {
  for (auto& r : rotors_) r.advance(t_next);
  for (auto& s : servos_) s.advance(t_next);
}

}  // namespace omniquad
