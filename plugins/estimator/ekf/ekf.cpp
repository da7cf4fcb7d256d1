// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "ekf" (estimator): an error-state Kalman filter on SO(3) (Sola,
// "Quaternion kinematics for the error-state Kalman filter", 2017) fusing
// the IMU at every step with motion-capture poses that arrive late
// (README.md has the equations, parameters and the delay handling).
//
// Nominal state x = (p, v, q, b_g, b_a); error state dx = (dp, dv, dtheta,
// db_g, db_a) in R^15, dtheta in B (q_true = q (x) Exp(dtheta)).
// Delayed poses: the filter keeps, per tick of the last `history` seconds,
// its state, covariance and IMU sample; a pose measured at tick m that
// arrives at tick k is fused into the state of tick m, then ticks m+1..k
// are propagated again from their stored IMU samples, so the result equals
// fusing the pose on time (tested).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <vector>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniexec::plugins {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat15 = Eigen::Matrix<double, 15, 15>;
using Mat15x6 = Eigen::Matrix<double, 15, 6>;
using Vec15 = Eigen::Matrix<double, 15, 1>;

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
Quat exp_q(const Vec3& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return Quat(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  const Vec3 u = theta / a;
  return Quat(Eigen::AngleAxisd(a, u));
}
Vec3 log_q(Quat q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) * v / s;
}

struct Nominal {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 bg = Vec3::Zero(), ba = Vec3::Zero();
};

struct Slot {
  Nominal x;
  Mat15 P = Mat15::Zero();
  Vec3 gyro = Vec3::Zero(), accel = Vec3::Zero();
  std::int64_t tick = -1;
};

class Ekf final : public Task {
 public:
  static void describe(PluginSpec& spec) {
    spec.description("error-state Kalman filter on SO(3): IMU every step, motion-capture poses fused at the time "
                     "they were measured (state history and re-propagation)");
    spec.param_double("gyro_noise_density", 1.8665e-4).unit("rad/s/sqrt(Hz)").positive()
        .vehicle("imu.gyro_noise_density").doc("gyro white noise density of the filter's model");
    spec.param_double("gyro_random_walk", 3.8785e-5).unit("rad/s^2/sqrt(Hz)").positive()
        .vehicle("imu.gyro_random_walk").doc("gyro bias random walk of the model");
    spec.param_double("accel_noise_density", 1.86e-3).unit("m/s^2/sqrt(Hz)").positive()
        .vehicle("imu.accel_noise_density").doc("accelerometer white noise density of the model");
    spec.param_double("accel_random_walk", 6.0e-3).unit("m/s^3/sqrt(Hz)").positive()
        .vehicle("imu.accel_random_walk").doc("accelerometer bias random walk of the model");
    spec.param_double("pose_position_noise", 5e-4).unit("m").positive().doc("motion capture position sigma");
    spec.param_double("pose_attitude_noise", 2e-3).unit("rad").positive().doc("motion capture attitude sigma");
    spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 100.0).doc("g, along -z of W");
    spec.param_double("history", 0.2).unit("s").positive().doc("how late a pose may arrive and still be fused");
    spec.param_double("gate", 100.0).unit("1").positive()
        .doc("a pose whose normalised innovation squared (6 dof) exceeds this is refused");
    spec.param_array("initial_std", {0.05, 0.1, 0.1, 0.01, 0.2})
        .unit("m, m/s, rad, rad/s, m/s^2").positive()
        .doc("initial standard deviations of position, velocity, attitude, gyro bias, accelerometer bias");
    spec.param_array("initial_attitude_error", {0.0, 0.0, 0.0}).unit("rad").range(-3.0, 3.0)
        .doc("rotation vector (in B) added to the start attitude: to test convergence");
    spec.input<Imu>("imu", "gyro [rad/s] and specific force [m/s^2] in B, every step");
    spec.input<PoseMeasurement>("mocap", "poses with the time they were measured");
    spec.output<State>("state", "estimated p_WB [m], q_WB, v_WB_W [m/s]; w_WB_B = gyro - gyro bias [rad/s]");
    spec.output<EstimatorStatus>("estimator_status", "standard deviations, biases, NIS, fused and refused poses");
  }

  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    dt_ = 1.0 / ctx.rate_hz;
    if (std::abs(ctx.rate_hz - ctx.base_rate_hz) > 1e-9 * ctx.base_rate_hz) {
      throw ConfigError("ekf runs at the base rate (every IMU sample): rate " + format_double(ctx.rate_hz) +
                        " Hz, base rate " + format_double(ctx.base_rate_hz) + " Hz");
    }
    const double ng = params.get_double("gyro_noise_density"), nbg = params.get_double("gyro_random_walk");
    const double na = params.get_double("accel_noise_density"), nba = params.get_double("accel_random_walk");
    q_v_ = na * na * dt_;
    q_theta_ = ng * ng * dt_;
    q_bg_ = nbg * nbg * dt_;
    q_ba_ = nba * nba * dt_;
    const double sp = params.get_double("pose_position_noise"), sr = params.get_double("pose_attitude_noise");
    r_p_ = sp * sp;
    r_theta_ = sr * sr;
    gravity_ = params.get_double("gravity");
    gate_ = params.get_double("gate");
    const auto h = static_cast<std::size_t>(std::ceil(params.get_double("history") / dt_)) + 2;
    if (h > 100000) throw ConfigError("history " + format_double(params.get_double("history")) + " s is too long");
    history_.assign(h, Slot{});
    const auto s0 = params.get_array("initial_std");
    if (s0.size() != 5) throw ConfigError("initial_std: 5 values");
    for (int i = 0; i < 5; ++i) std0_[i] = s0[static_cast<std::size_t>(i)];
    const auto e0 = params.get_array("initial_attitude_error");
    attitude_error0_ = Vec3(e0[0], e0[1], e0[2]);
    start_ = ctx.initial_state != nullptr ? *ctx.initial_state : State{};
    if (ctx.initial_state == nullptr) start_.q_WB[0] = 1.0;
    imu_ = &ports.input<Imu>("imu");
    mocap_ = &ports.input<PoseMeasurement>("mocap");
    out_ = &ports.output<State>("state");
    status_ = &ports.output<EstimatorStatus>("estimator_status");
  }

  void activate(const StepContext& ctx) override {
    Nominal x;
    x.p = Vec3(start_.p_WB[0], start_.p_WB[1], start_.p_WB[2]);
    x.v = Vec3(start_.v_WB_W[0], start_.v_WB_W[1], start_.v_WB_W[2]);
    x.q = (Quat(start_.q_WB[0], start_.q_WB[1], start_.q_WB[2], start_.q_WB[3]).normalized() *
           exp_q(attitude_error0_)).normalized();
    Mat15 P = Mat15::Zero();
    for (int b = 0; b < 5; ++b) P.block<3, 3>(3 * b, 3 * b) = std0_[b] * std0_[b] * Mat3::Identity();
    for (auto& s : history_) s.tick = -1;
    first_tick_ = tick_of(ctx.t);
    Slot& s = slot(first_tick_);
    s.x = x;
    s.P = P;
    s.tick = first_tick_;
    now_ = first_tick_;
    started_ = false;
    last_seq_ = 0;
    fused_ = rejected_ = 0;
    nis_ = 0;
    write(s, Vec3::Zero());
  }

  void step(const StepContext& ctx) noexcept override {
    const std::int64_t k = tick_of(ctx.t);
    const Vec3 gyro(imu_->gyro[0], imu_->gyro[1], imu_->gyro[2]);
    const Vec3 accel(imu_->accel[0], imu_->accel[1], imu_->accel[2]);
    const bool imu_ok = gyro.allFinite() && accel.allFinite() && imu_->seq > 0;
    if (started_ && k > now_) {
      const Slot& prev = slot(now_);
      Slot& cur = slot(k);
      cur.x = prev.x;
      cur.P = prev.P;
      cur.gyro = imu_ok ? gyro : prev.gyro;
      cur.accel = imu_ok ? accel : prev.accel;
      cur.tick = k;
      propagate(cur.x, cur.P, cur.gyro, cur.accel);
      now_ = k;
    } else {  // the first step: the start state, stamped with this tick's IMU sample
      Slot& cur = slot(k);
      cur.gyro = imu_ok ? gyro : Vec3::Zero();
      cur.accel = imu_ok ? accel : Vec3(0, 0, gravity_);
      started_ = true;
    }
    if (mocap_->valid >= 0.5 && mocap_->seq > last_seq_) {
      last_seq_ = mocap_->seq;
      fuse_delayed();
    }
    const Slot& s = slot(now_);
    write(s, s.gyro - s.x.bg);
  }

 private:
  std::int64_t tick_of(double t) const noexcept { return static_cast<std::int64_t>(std::llround(t / dt_)); }
  Slot& slot(std::int64_t tick) noexcept {
    return history_[static_cast<std::size_t>(tick % static_cast<std::int64_t>(history_.size()))];
  }

  void propagate(Nominal& x, Mat15& P, const Vec3& gyro_m, const Vec3& accel_m) const noexcept {
    const Vec3 w = gyro_m - x.bg;
    const Vec3 a = accel_m - x.ba;
    const Mat3 R = x.q.toRotationMatrix();
    const Vec3 acc = R * a - gravity_ * Vec3::UnitZ();
    x.p += x.v * dt_ + 0.5 * acc * dt_ * dt_;
    x.v += acc * dt_;
    const Quat dq = exp_q(w * dt_);
    x.q = (x.q * dq).normalized();
    Mat15 F = Mat15::Identity();
    F.block<3, 3>(0, 3) = Mat3::Identity() * dt_;
    F.block<3, 3>(3, 6) = -R * skew(a) * dt_;
    F.block<3, 3>(3, 12) = -R * dt_;
    F.block<3, 3>(6, 6) = dq.toRotationMatrix().transpose();
    F.block<3, 3>(6, 9) = -Mat3::Identity() * dt_;
    P = (F * P * F.transpose()).eval();
    for (int i = 0; i < 3; ++i) {
      P(3 + i, 3 + i) += q_v_;
      P(6 + i, 6 + i) += q_theta_;
      P(9 + i, 9 + i) += q_bg_;
      P(12 + i, 12 + i) += q_ba_;
    }
  }

  /// The pose just delivered, into the state of the tick it was measured,
  /// then the ticks after it propagated again.
  void fuse_delayed() noexcept {
    const std::int64_t m = tick_of(mocap_->stamp);
    const Vec3 y_p(mocap_->p_WB[0], mocap_->p_WB[1], mocap_->p_WB[2]);
    const Quat y_q(mocap_->q_WB[0], mocap_->q_WB[1], mocap_->q_WB[2], mocap_->q_WB[3]);
    if (m > now_ || m < first_tick_ || now_ - m >= static_cast<std::int64_t>(history_.size()) - 1 ||
        slot(m).tick != m || !y_p.allFinite() || !y_q.coeffs().allFinite() || y_q.norm() < 0.5) {
      ++rejected_;
      return;
    }
    Slot& s = slot(m);
    if (!fuse(s.x, s.P, y_p, y_q.normalized())) {
      ++rejected_;
      return;
    }
    ++fused_;
    for (std::int64_t j = m + 1; j <= now_; ++j) {
      const Slot& prev = slot(j - 1);
      Slot& cur = slot(j);
      cur.x = prev.x;
      cur.P = prev.P;
      propagate(cur.x, cur.P, cur.gyro, cur.accel);
    }
  }

  bool fuse(Nominal& x, Mat15& P, const Vec3& y_p, const Quat& y_q) noexcept {
    Vec6 z;
    z.head<3>() = y_p - x.p;
    z.tail<3>() = log_q(x.q.conjugate() * y_q);
    // H selects dp (0..2) and dtheta (6..8).
    Mat15x6 PHt;
    PHt.leftCols<3>() = P.middleCols<3>(0);
    PHt.rightCols<3>() = P.middleCols<3>(6);
    Mat6 S;
    S.topRows<3>() = PHt.middleRows<3>(0);
    S.bottomRows<3>() = PHt.middleRows<3>(6);
    S = (0.5 * (S + S.transpose())).eval();
    for (int i = 0; i < 3; ++i) {
      S(i, i) += r_p_;
      S(3 + i, 3 + i) += r_theta_;
    }
    const Eigen::LLT<Mat6> llt(S);
    if (llt.info() != Eigen::Success) return false;
    const double nis = z.dot(llt.solve(z));
    if (!(nis <= gate_)) return false;
    nis_ = nis;
    const Mat15x6 K = llt.solve(PHt.transpose()).transpose();
    const Vec15 dx = K * z;
    // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T.
    Mat15 IKH = Mat15::Identity();
    IKH.middleCols<3>(0) -= K.leftCols<3>();
    IKH.middleCols<3>(6) -= K.rightCols<3>();
    Mat15 P1 = IKH * P * IKH.transpose();
    P1.noalias() += r_p_ * K.leftCols<3>() * K.leftCols<3>().transpose();
    P1.noalias() += r_theta_ * K.rightCols<3>() * K.rightCols<3>().transpose();
    // Inject, then reset the attitude error's covariance to the new nominal.
    x.p += dx.segment<3>(0);
    x.v += dx.segment<3>(3);
    const Vec3 dtheta = dx.segment<3>(6);
    x.q = (x.q * exp_q(dtheta)).normalized();
    x.bg += dx.segment<3>(9);
    x.ba += dx.segment<3>(12);
    Mat15 G = Mat15::Identity();
    G.block<3, 3>(6, 6) = Mat3::Identity() - skew(0.5 * dtheta);
    P = G * P1 * G.transpose();
    P = (0.5 * (P + P.transpose())).eval();
    return true;
  }

  void write(const Slot& s, const Vec3& w) noexcept {
    State& o = *out_;
    for (int i = 0; i < 3; ++i) {
      o.p_WB[i] = s.x.p[i];
      o.v_WB_W[i] = s.x.v[i];
      o.w_WB_B[i] = w[i];
    }
    o.q_WB[0] = s.x.q.w();
    o.q_WB[1] = s.x.q.x();
    o.q_WB[2] = s.x.q.y();
    o.q_WB[3] = s.x.q.z();
    EstimatorStatus& st = *status_;
    for (int i = 0; i < 3; ++i) {
      st.p_std[i] = std::sqrt(std::max(0.0, s.P(i, i)));
      st.v_std[i] = std::sqrt(std::max(0.0, s.P(3 + i, 3 + i)));
      st.att_std[i] = std::sqrt(std::max(0.0, s.P(6 + i, 6 + i)));
      st.gyro_bias[i] = s.x.bg[i];
      st.accel_bias[i] = s.x.ba[i];
    }
    st.nis = nis_;
    st.fused = static_cast<double>(fused_);
    st.rejected = static_cast<double>(rejected_);
  }

  double dt_ = 0.001, gravity_ = 9.81, gate_ = 100;
  double q_v_ = 0, q_theta_ = 0, q_bg_ = 0, q_ba_ = 0, r_p_ = 0, r_theta_ = 0;
  double std0_[5] = {};
  Vec3 attitude_error0_ = Vec3::Zero();
  State start_{};
  std::vector<Slot> history_;  // per tick, a ring over the last `history` seconds
  std::int64_t first_tick_ = 0, now_ = 0;
  bool started_ = false;
  double last_seq_ = 0;
  std::int64_t fused_ = 0, rejected_ = 0;
  double nis_ = 0;
  const Imu* imu_ = nullptr;
  const PoseMeasurement* mocap_ = nullptr;
  State* out_ = nullptr;
  EstimatorStatus* status_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::Ekf, "ekf", "estimator", "1.0.0")
