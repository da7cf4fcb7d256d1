// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "omni_sensors" (sensor): what the OmniQuad's flight stack measures,
// made from the plant's truth (README.md has the models, every parameter
// and its source). Runs at the base rate; every draw from its own seeded
// streams (omniquad::NoiseGenerator), so runs are byte-identical.
//
//   IMU, every step (Gazebo/RotorS IMU model, the authors' SITL figures):
//     gyro  = w_B + b_g + n_g,           n_g ~ N(0, (N_g^2 / dt) I)
//     accel = R^T (a_W - g_W) + b_a + n_a,  a_W = (v_k - v_{k-1}) / dt
//     b_{k+1} = phi b_k + sigma_d w,  phi = exp(-dt / tau),
//       sigma_d = sqrt(-N_b^2 tau / 2 (exp(-2 dt / tau) - 1)),  w ~ N(0, I)
//     b_0 = turn-on bias ~ N(0, sigma_on^2 I)
//   motion capture, every 1 / mocap_rate: p + N(0, sigma_p^2 I) and
//     q (x) exp(delta / 2), delta ~ N(0, sigma_R^2 I) (body frame),
//     delivered mocap_latency later (rounded to ticks) with its stamp;
//   actuator telemetry, every 1 / telemetry_rate: rotor speeds with noise,
//     quantised to omega_quantum (ESC eRPM telemetry); servo angles with
//     noise (servo feedback), or, without feedback, the last value kept 0.
//
// No allocation, lock or I/O in step().

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>

#include "omniexec/plugin.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/sensor_noise.hpp"

namespace omniexec::plugins {
namespace {

using Vec3 = Eigen::Vector3d;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;

constexpr int kMaxPending = 64;  // mocap samples in flight (latency / period + 1 at most)

/// A Gauss-Markov bias with white noise on top (one sensor triad).
struct Triad {
  double white = 0;     // per-sample standard deviation N / sqrt(dt)
  double phi = 1;       // bias decay per step
  double sigma_d = 0;   // bias drive per step
  Vec3 bias = Vec3::Zero();
  void configure(double density, double random_walk, double tau, double dt) {
    white = density / std::sqrt(dt);
    if (std::isfinite(tau) && tau > 0) {
      phi = std::exp(-dt / tau);
      sigma_d = std::sqrt(-random_walk * random_walk * tau / 2.0 * (std::exp(-2.0 * dt / tau) - 1.0));
    } else {  // no correlation time: a pure random walk
      phi = 1;
      sigma_d = random_walk * std::sqrt(dt);
    }
  }
  Vec3 sample(const Vec3& truth, omniquad::NoiseGenerator& g) noexcept {
    const Vec3 out = truth + bias + white * Vec3(g.normal(), g.normal(), g.normal());
    bias = phi * bias + sigma_d * Vec3(g.normal(), g.normal(), g.normal());
    return out;
  }
};

class OmniSensors final : public Task {
 public:
  static void describe(PluginSpec& spec) {
    spec.description("sensors of the OmniQuad: IMU (white noise, bias random walk, turn-on bias), motion capture "
                     "(rate, latency, noise), rotor speed and servo angle telemetry (rate, quantisation, noise)");
    spec.param_double("gyro_noise_density", 1.8665e-4).unit("rad/s/sqrt(Hz)").nonnegative()
        .vehicle("imu.gyro_noise_density").doc("gyro white noise density N_g");
    spec.param_double("gyro_random_walk", 3.8785e-5).unit("rad/s^2/sqrt(Hz)").nonnegative()
        .vehicle("imu.gyro_random_walk").doc("gyro bias random walk N_b");
    spec.param_double("gyro_bias_correlation_time", 1000.0).unit("s").positive()
        .vehicle("imu.gyro_bias_correlation_time").doc("gyro bias correlation time tau");
    spec.param_double("gyro_turn_on_bias_sigma", 0.0087).unit("rad/s").nonnegative()
        .vehicle("imu.gyro_turn_on_bias_sigma").doc("standard deviation of the gyro bias at start");
    spec.param_double("accel_noise_density", 1.86e-3).unit("m/s^2/sqrt(Hz)").nonnegative()
        .vehicle("imu.accel_noise_density").doc("accelerometer white noise density");
    spec.param_double("accel_random_walk", 6.0e-3).unit("m/s^3/sqrt(Hz)").nonnegative()
        .vehicle("imu.accel_random_walk").doc("accelerometer bias random walk");
    spec.param_double("accel_bias_correlation_time", 300.0).unit("s").positive()
        .vehicle("imu.accel_bias_correlation_time").doc("accelerometer bias correlation time");
    spec.param_double("accel_turn_on_bias_sigma", 0.196).unit("m/s^2").nonnegative()
        .vehicle("imu.accel_turn_on_bias_sigma").doc("standard deviation of the accelerometer bias at start");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0).doc("g, along -z of W");
    spec.param_double("mocap_rate", 100.0).unit("Hz").positive().doc("motion capture pose rate (divides the base rate)");
    spec.param_double("mocap_latency", 0.005).unit("s").range(0.0, 0.5).doc("from measurement to delivery");
    spec.param_double("mocap_position_noise", 5e-4).unit("m").nonnegative().doc("standard deviation per axis");
    spec.param_double("mocap_attitude_noise", 2e-3).unit("rad").nonnegative()
        .doc("standard deviation of the rotation error per body axis");
    spec.param_double("telemetry_rate", 200.0).unit("Hz").positive()
        .doc("rotor speed (and servo angle) telemetry rate (divides the base rate)");
    spec.param_double("omega_noise", 2.0).unit("rad/s").nonnegative().doc("rotor speed noise (standard deviation)");
    spec.param_double("omega_quantum", 1.5).unit("rad/s").nonnegative()
        .doc("rotor speed resolution (ESC eRPM telemetry); 0: none");
    spec.param_bool("servo_feedback", true).doc("servo angles measured (else alpha reads 0: use the commands)");
    spec.param_double("alpha_noise", 5e-3).unit("rad").nonnegative().doc("servo angle noise (standard deviation)");
    spec.input<State>("state_true", "the plant's true state");
    spec.input<ActuatorState>("actuator_state", "the plant's true actuator state");
    spec.output<Imu>("imu", "gyro [rad/s] and specific force [m/s^2] in B, every step");
    spec.output<PoseMeasurement>("mocap", "pose after the motion capture's latency, with its stamp");
    spec.output<ActuatorState>("actuator_meas", "rotor speeds [rad/s] and servo angles [rad] as telemetry reports them");
  }

  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    dt_ = 1.0 / ctx.rate_hz;
    gyro_.configure(params.get_double("gyro_noise_density"), params.get_double("gyro_random_walk"),
                    params.get_double("gyro_bias_correlation_time"), dt_);
    accel_.configure(params.get_double("accel_noise_density"), params.get_double("accel_random_walk"),
                     params.get_double("accel_bias_correlation_time"), dt_);
    gyro_on_ = params.get_double("gyro_turn_on_bias_sigma");
    accel_on_ = params.get_double("accel_turn_on_bias_sigma");
    gravity_ = params.get_double("gravity");
    mocap_every_ = divisor(ctx.rate_hz, params.get_double("mocap_rate"), "mocap_rate", params);
    latency_ticks_ = static_cast<std::int64_t>(std::llround(params.get_double("mocap_latency") * ctx.rate_hz));
    if (latency_ticks_ / mocap_every_ + 1 >= kMaxPending) {
      throw ConfigError("mocap_latency " + format_double(params.get_double("mocap_latency")) + " s holds more than " +
                        std::to_string(kMaxPending - 1) + " poses in flight at mocap_rate (" +
                        params.where("mocap_latency") + ")");
    }
    sigma_p_ = params.get_double("mocap_position_noise");
    sigma_r_ = params.get_double("mocap_attitude_noise");
    telemetry_every_ = divisor(ctx.rate_hz, params.get_double("telemetry_rate"), "telemetry_rate", params);
    omega_noise_ = params.get_double("omega_noise");
    omega_quantum_ = params.get_double("omega_quantum");
    servo_feedback_ = params.get_bool("servo_feedback");
    alpha_noise_ = params.get_double("alpha_noise");
    truth_ = &ports.input<State>("state_true");
    actual_ = &ports.input<ActuatorState>("actuator_state");
    imu_ = &ports.output<Imu>("imu");
    mocap_ = &ports.output<PoseMeasurement>("mocap");
    meas_ = &ports.output<ActuatorState>("actuator_meas");
    seed_imu_ = ctx.stream_seed("imu");
    seed_mocap_ = ctx.stream_seed("mocap");
    seed_telemetry_ = ctx.stream_seed("telemetry");
  }

  void activate(const StepContext&) override {
    imu_rng_.reseed(seed_imu_);
    mocap_rng_.reseed(seed_mocap_);
    telemetry_rng_.reseed(seed_telemetry_);
    gyro_.bias = gyro_on_ * Vec3(imu_rng_.normal(), imu_rng_.normal(), imu_rng_.normal());
    accel_.bias = accel_on_ * Vec3(imu_rng_.normal(), imu_rng_.normal(), imu_rng_.normal());
    have_v_ = false;
    head_ = tail_ = 0;
    *imu_ = Imu{};
    *mocap_ = PoseMeasurement{};
    *meas_ = ActuatorState{};
  }

  void step(const StepContext& ctx) noexcept override {
    const State& x = *truth_;
    Eigen::Matrix3d R;
    if (!omniquad::finite3(x.v_WB_W) || !omniquad::finite3(x.w_WB_B) || !omniquad::rotation_from(x.q_WB, R)) {
      return;  // no truth to measure: the outputs hold
    }
    // IMU: the mean acceleration over the last period (what a delta-velocity
    // IMU integrates), gravity removed, in B.
    const Vec3 v = ConstMap3(x.v_WB_W);
    const Vec3 a = have_v_ ? Vec3((v - v_prev_) / dt_) : Vec3::Zero();
    v_prev_ = v;
    have_v_ = true;
    const Vec3 f_B = R.transpose() * (a + gravity_ * Vec3::UnitZ());
    const Vec3 g = gyro_.sample(ConstMap3(x.w_WB_B), imu_rng_);
    const Vec3 f = accel_.sample(f_B, imu_rng_);
    for (int i = 0; i < 3; ++i) {
      imu_->gyro[i] = g[i];
      imu_->accel[i] = f[i];
    }
    imu_->stamp = ctx.t;
    imu_->seq += 1;

    // Motion capture: measure now, deliver latency_ticks_ later.
    if (ctx.tick % mocap_every_ == 0) {
      Pending& p = pending_[head_ % kMaxPending];
      for (int i = 0; i < 3; ++i) p.p[i] = x.p_WB[i] + sigma_p_ * mocap_rng_.normal();
      const Vec3 d(sigma_r_ * mocap_rng_.normal(), sigma_r_ * mocap_rng_.normal(), sigma_r_ * mocap_rng_.normal());
      const double angle = d.norm();
      const Eigen::Quaterniond dq =
          angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, d / angle)) : Eigen::Quaterniond::Identity();
      const Eigen::Quaterniond q = (Eigen::Quaterniond(R) * dq).normalized();
      p.q[0] = q.w();
      p.q[1] = q.x();
      p.q[2] = q.y();
      p.q[3] = q.z();
      p.stamp = ctx.t;
      p.due = ctx.tick + latency_ticks_;
      ++head_;
    }
    while (tail_ < head_ && pending_[tail_ % kMaxPending].due <= ctx.tick) {
      const Pending& p = pending_[tail_ % kMaxPending];
      for (int i = 0; i < 3; ++i) mocap_->p_WB[i] = p.p[i];
      for (int i = 0; i < 4; ++i) mocap_->q_WB[i] = p.q[i];
      mocap_->stamp = p.stamp;
      mocap_->seq += 1;
      mocap_->valid = 1.0;
      ++tail_;
    }

    // Telemetry.
    if (ctx.tick % telemetry_every_ == 0) {
      const ActuatorState& s = *actual_;
      const int n = s.count > kMaxActuators ? kMaxActuators : (s.count < 0 ? 0 : static_cast<int>(s.count));
      meas_->count = n;
      for (int i = 0; i < n; ++i) {
        double w = s.omega[i] + omega_noise_ * telemetry_rng_.normal();
        if (omega_quantum_ > 0) w = omega_quantum_ * std::round(w / omega_quantum_);
        meas_->omega[i] = w < 0 ? 0.0 : w;
        meas_->alpha[i] = servo_feedback_ ? s.alpha[i] + alpha_noise_ * telemetry_rng_.normal() : 0.0;
      }
    }
  }

 private:
  struct Pending {
    double p[3];
    double q[4];
    double stamp;
    std::int64_t due;
  };
  static std::int64_t divisor(double base, double rate, const char* name, const Params& params) {
    const double n = base / rate;
    const auto k = static_cast<std::int64_t>(std::llround(n));
    if (k < 1 || std::abs(n - static_cast<double>(k)) > 1e-9 * n) {
      throw ConfigError(std::string(name) + " " + format_double(rate) + " Hz does not divide the base rate " +
                        format_double(base) + " Hz (" + params.where(name) + ")");
    }
    return k;
  }

  double dt_ = 0.001, gravity_ = 9.81, gyro_on_ = 0, accel_on_ = 0;
  Triad gyro_, accel_;
  std::int64_t mocap_every_ = 10, latency_ticks_ = 5, telemetry_every_ = 5;
  double sigma_p_ = 0, sigma_r_ = 0, omega_noise_ = 0, omega_quantum_ = 0, alpha_noise_ = 0;
  bool servo_feedback_ = true;
  std::uint64_t seed_imu_ = 0, seed_mocap_ = 0, seed_telemetry_ = 0;
  omniquad::NoiseGenerator imu_rng_, mocap_rng_, telemetry_rng_;
  Vec3 v_prev_ = Vec3::Zero();
  bool have_v_ = false;
  Pending pending_[kMaxPending] = {};
  std::int64_t head_ = 0, tail_ = 0;  // pending_[tail_ .. head_) in flight
  const State* truth_ = nullptr;
  const ActuatorState* actual_ = nullptr;
  Imu* imu_ = nullptr;
  PoseMeasurement* mocap_ = nullptr;
  ActuatorState* meas_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::OmniSensors, "omni_sensors", "sensor", "1.0.0")
