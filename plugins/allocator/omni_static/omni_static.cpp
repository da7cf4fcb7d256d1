// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "omni_static" (allocator): static control allocation of the
// omnidirectional tilt-rotor quadrotor (the paper, section II-C, eq. 4;
// Kamel et al. 2018). The commanded body wrench w = [F; M] (frame B) is
// linear in the vertical and lateral rotor forces
//
//   w = A^v F_v + A^l F_l,   F_v,i = f_i cos alpha_i,  F_l,i = f_i sin alpha_i,
//
// (vehicle.hpp: A^v, A^l, 6x4 each, rows Fx Fy Fz Mx My Mz). Modes:
//
//   damped (default), eq. 4 read as moment sharing, force rows exact:
//     F_l = argmin | A^l_M F_l - K M |  subject to  A^l_xy F_l = [Fx; Fy]   (min. norm)
//         = P_f [Fx; Fy] + P_m K M,   K = diag(k_roll, k_pitch, k_yaw)
//     F_v = inv(A^v_zM) ([Fz; M] - A^l_M F_l)
//   damped_lsq, eq. 4 as the plain least-squares formula (DESIGN.md):
//     F_l = pinv(A^l_xyM) [Fx; Fy; K M],  F_v as above
//   pinv, the k-free reference:
//     [F_v; F_l] = pinv([A^v A^l]) w
//
// (A^l_xy: rows Fx Fy of A^l; A^l_M: rows Mx My Mz; A^l_xyM: the five rows
// Fx Fy Mx My Mz; A^v_zM: rows Fz Mx My Mz of A^v.) Then per rotor
//
//   f_i = sqrt(F_v,i^2 + F_l,i^2),  omega_i = sqrt(f_i / k_f),  alpha_i = atan2(F_l,i, F_v,i)
//
// alpha_i wrapped by 2 pi into the servo range when that reaches it, omega_i
// and alpha_i clipped to their limits otherwise (saturated = 1).
//
// Rank (README.md): in this planar X layout A^l's roll row is -k_m times
// its Fy row and its pitch row -k_m times its Fx row, so the lateral
// forces' roll and pitch moments are fixed by the lateral force: k_roll and
// k_pitch change nothing in `damped`, and in `damped_lsq` they trade
// lateral force for (little) moment. Only k_yaw acts freely.
//
// All matrices are computed in configure(); k is applied in step(), so
// set_param() on k costs nothing.

#include <Eigen/Core>
#include <Eigen/SVD>

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

using omniquad::kRotors;
using omniquad::Mat64;
using omniquad::Vec4;
using omniquad::Vec6;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Singular values below kRankTol * (largest) count as zero in the
// pseudo-inverses (the rank-deficient rows of A^l give ~1e-17).
constexpr double kRankTol = 1e-10;
// A value within this (relative for omega, absolute in rad for alpha) of
// its limit is set to the limit without counting as saturated: rounding
// of a command that sits exactly on the limit.
constexpr double kClipTol = 1e-12;
// A rotor whose thrust is below this fraction of its maximum has no
// defined thrust direction: it keeps its previous tilt (no needless servo
// swing from the sign of a rounding residue).
constexpr double kZeroThrust = 1e-12;
constexpr unsigned kVehicleGroups = omniquad::kGeometry | omniquad::kRotor | omniquad::kServo;

using omniexec::format_double;

enum class Mode { kDamped, kDampedLsq, kPinv };  // the order of the `mode` parameter's one_of

/// Moore-Penrose pseudo-inverse by SVD; singular values below
/// kRankTol * sigma_max are dropped. Non-real-time (dynamic sizes).
Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& a, int* rank = nullptr) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double tol = kRankTol * (s.size() ? s[0] : 0.0);
  Eigen::MatrixXd s_inv = Eigen::MatrixXd::Zero(a.cols(), a.rows());
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > tol) {
      s_inv(i, i) = 1.0 / s[i];
      ++r;
    }
  }
  if (rank) *rank = r;
  return svd.matrixV() * s_inv * svd.matrixU().transpose();
}

int rank_of(const Eigen::MatrixXd& a) {
  int r = 0;
  pseudo_inverse(a, &r);
  return r;
}

/// Rows `rows` of a 6x4 matrix.
Eigen::MatrixXd rows_of(const Mat64& a, std::initializer_list<int> rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), a.cols());
  Eigen::Index k = 0;
  for (int r : rows) out.row(k++) = a.row(r);
  return out;
}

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
    spec.param_double("k_roll", 0.0).unit("1").range(0.0, 1.0).tunable()
        .doc("share of the roll moment asked of the lateral forces (no effect in damped, see "
             "README: rank)");
    spec.param_double("k_pitch", 0.0).unit("1").range(0.0, 1.0).tunable()
        .doc("share of the pitch moment asked of the lateral forces (no effect in damped)");
    spec.param_double("k_yaw", 1.0).unit("1").range(0.0, 1.0).tunable()
        .doc("share of the yaw moment made by the lateral forces (tilts); 1 - k_yaw by the "
             "rotors' drag differential");
    omniquad::declare_vehicle_params(spec, kVehicleGroups);
    spec.input<Wrench>("wrench_cmd",
                       "commanded force [N] and torque about the body origin [N m], frame 1 = B");
    spec.output<ActuatorCommand>(
        "actuator_cmd", "rotor speeds omega [rad/s] and tilt angles alpha [rad], count = 4, "
                        "saturated, unreachable_count");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext&) override {
    // Each value meets its declaration (mode one of three, each k in [0, 1]).
    mode_ = static_cast<Mode>(params.get_choice("mode"));
    k_ << params.get_double("k_roll"), params.get_double("k_pitch"), params.get_double("k_yaw");
    vehicle_ = omniquad::read_vehicle_params(params, kVehicleGroups);

    const Mat64 av = omniquad::vertical_matrix(vehicle_);
    const Mat64 al = omniquad::lateral_matrix(vehicle_);
    // Vertical part, a quadrotor mixer: rows Fz Mx My Mz of A^v, 4x4.
    const Eigen::MatrixXd av_zm = rows_of(av, {2, 3, 4, 5});
    const int rank_v = rank_of(av_zm);
    if (rank_v < 4) {
      throw ConfigError("the vertical allocation matrix A^v (rows Fz, Mx, My, Mz) has rank " +
                        std::to_string(rank_v) +
                        " < 4: the vertical forces cannot make every z force and moment "
                        "(rotor_k_m = " + format_double(vehicle_.rotor.k_m) +
                        " m; coincident arms or equal spins?)");
    }
    av_zm_inv_ = Eigen::Matrix4d(av_zm.inverse());
    al_m_ = rows_of(al, {3, 4, 5});

    const Eigen::MatrixXd al_xy = rows_of(al, {0, 1});
    const Eigen::MatrixXd al_mm = rows_of(al, {3, 4, 5});
    if (mode_ == Mode::kDamped) {
      // F_l = F0 + B^+ (K M - A_M F0), F0 = A_xy^+ [Fx; Fy], B = A_M N,
      // N = I - A_xy^+ A_xy (the lateral null space of Fx, Fy): the force
      // rows hold exactly, the moment rows as well as the null space allows.
      int rank_xy = 0;
      const Eigen::MatrixXd al_xy_pinv = pseudo_inverse(al_xy, &rank_xy);
      if (rank_xy < 2) {
        throw ConfigError("the lateral allocation matrix A^l (rows Fx, Fy) has rank " +
                          std::to_string(rank_xy) + " < 2: the tilts cannot make every lateral "
                          "force (check arms.angles_deg)");
      }
      const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(kRotors, kRotors) - al_xy_pinv * al_xy;
      const Eigen::MatrixXd b_pinv = pseudo_inverse(al_mm * n);
      p_f_ = (Eigen::MatrixXd::Identity(kRotors, kRotors) - b_pinv * al_mm) * al_xy_pinv;
      p_m_ = b_pinv;
    } else if (mode_ == Mode::kDampedLsq) {
      // F_l = pinv(A^l rows Fx Fy Mx My Mz) [Fx; Fy; K M]
      const Eigen::MatrixXd q = pseudo_inverse(rows_of(al, {0, 1, 3, 4, 5}));
      p_f_ = q.leftCols(2);
      p_m_ = q.rightCols(3);
    } else {
      Eigen::MatrixXd as(6, 2 * kRotors);
      as << av, al;  // A_s = [A^v A^l]
      int rank_s = 0;
      const Eigen::MatrixXd as_pinv = pseudo_inverse(as, &rank_s);
      if (rank_s < 6) {
        throw ConfigError("the allocation matrix [A^v A^l] has rank " + std::to_string(rank_s) +
                          " < 6: this vehicle cannot make every wrench");
      }
      pinv_ = as_pinv;
    }
    omega_min_ = vehicle_.rotor.omega_min;
    omega_max_ = vehicle_.rotor.omega_max;
    alpha_min_ = vehicle_.servo.alpha_min;
    alpha_max_ = vehicle_.servo.alpha_max;
    k_f_ = vehicle_.rotor.k_f;
    zero_thrust_ = kZeroThrust * vehicle_.rotor.max_thrust();
    in_ = &ports.input<Wrench>("wrench_cmd");
    out_ = &ports.output<ActuatorCommand>("actuator_cmd");
  }

  /// Non-real-time: counters to zero; the command before any good input is
  /// rotors at omega_min (0 by default) and tilts at zero: no thrust, not hover.
  void activate(const StepContext&) override {
    unreachable_count_ = 0;
    rejected_inputs_ = 0;
    last_good_ = ActuatorCommand{};
    last_good_.count = kRotors;
    bool unused = false;
    for (int i = 0; i < kRotors; ++i) {
      last_good_.omega[i] = omega_min_;
      last_good_.alpha[i] = wrap_or_clip(0.0, unused);
    }
    *out_ = last_good_;
  }

  /// Real-time.
  void step(const StepContext&) noexcept override {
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
    if (mode_ == Mode::kPinv) {
      const Eigen::Matrix<double, 8, 1> x = pinv_ * w;  // [F_v; F_l] = pinv(A_s) w
      f_v = x.head<4>();
      f_l = x.tail<4>();
    } else {
      const Eigen::Vector3d m = w.tail<3>();
      // F_l = P_f [Fx; Fy] + P_m K M   (eq. 4: a share k_j of moment j from the lateral forces)
      f_l = p_f_ * w.head<2>() + p_m_ * k_.cwiseProduct(m);
      // F_v = inv(A^v_zM) ([Fz; M] - A^l_M F_l)   (the rest, and the lateral forces' moments)
      Vec4 rhs;
      rhs << w[2], m - al_m_ * f_l;
      f_v = av_zm_inv_ * rhs;
    }
    bool saturated = false;
    for (int i = 0; i < kRotors; ++i) {
      const double f = std::sqrt(f_v[i] * f_v[i] + f_l[i] * f_l[i]);  // f_i
      double omega = std::sqrt(f / k_f_);                            // omega_i = sqrt(f_i / k_f)
      if (omega > omega_max_) {
        saturated = saturated || omega > omega_max_ * (1.0 + kClipTol);
        omega = omega_max_;
      } else if (omega < omega_min_) {
        saturated = saturated || omega < omega_min_ * (1.0 - kClipTol);
        omega = omega_min_;
      }
      double alpha = last_good_.alpha[i];  // no thrust: keep the tilt
      if (f > zero_thrust_) {
        // alpha_i = atan2(F_l,i, F_v,i), wrapped or clipped into the servo range
        alpha = wrap_or_clip(std::atan2(f_l[i], f_v[i]), saturated);
      }
      last_good_.omega[i] = omega;
      last_good_.alpha[i] = alpha;
    }
    if (saturated) ++unreachable_count_;
    last_good_.count = kRotors;
    last_good_.saturated = saturated ? 1.0 : 0.0;
    last_good_.unreachable_count = static_cast<double>(unreachable_count_);
    *out_ = last_good_;
  }

  /// Real-time: k_roll, k_pitch, k_yaw in [0, 1]. Only the gains change;
  /// the precomputed matrices do not depend on them.
  bool set_param(std::string_view name, double value) noexcept override {
    if (!(value >= 0.0 && value <= 1.0)) return false;
    if (name == "k_roll") {
      k_[0] = value;
    } else if (name == "k_pitch") {
      k_[1] = value;
    } else if (name == "k_yaw") {
      k_[2] = value;
    } else {
      return false;
    }
    return true;
  }

 private:
  /// alpha if it is in [alpha_min, alpha_max], else alpha +- 2 pi if that
  /// is, else the nearer limit (angular distance), flagging `saturated`.
  double wrap_or_clip(double alpha, bool& saturated) const noexcept {
    if (alpha >= alpha_min_ && alpha <= alpha_max_) return alpha;
    if (alpha + kTwoPi >= alpha_min_ && alpha + kTwoPi <= alpha_max_) return alpha + kTwoPi;
    if (alpha - kTwoPi >= alpha_min_ && alpha - kTwoPi <= alpha_max_) return alpha - kTwoPi;
    const double d_min = std::abs(std::remainder(alpha - alpha_min_, kTwoPi));
    const double d_max = std::abs(std::remainder(alpha - alpha_max_, kTwoPi));
    const double d = std::min(d_min, d_max);
    saturated = saturated || d > kClipTol;
    return d_min <= d_max ? alpha_min_ : alpha_max_;
  }

  Mode mode_ = Mode::kDamped;
  Eigen::Vector3d k_ = Eigen::Vector3d::Zero();  // k_roll, k_pitch, k_yaw
  omniquad::VehicleParams vehicle_;
  Eigen::Matrix4d av_zm_inv_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 3, 4> al_m_ = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 4, 2> p_f_ = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Matrix<double, 4, 3> p_m_ = Eigen::Matrix<double, 4, 3>::Zero();
  Eigen::Matrix<double, 8, 6> pinv_ = Eigen::Matrix<double, 8, 6>::Zero();
  double omega_min_ = 0.0;
  double omega_max_ = 0.0;
  double alpha_min_ = 0.0;
  double alpha_max_ = 0.0;
  double k_f_ = 1.0;
  double zero_thrust_ = 0.0;
  ActuatorCommand last_good_{};
  long unreachable_count_ = 0;
  long rejected_inputs_ = 0;
  const Wrench* in_ = nullptr;
  ActuatorCommand* out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::OmniStaticAllocator, "omni_static", "allocator", "1.0.0")
