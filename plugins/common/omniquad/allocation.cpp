// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniquad/allocation.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniquad {
namespace {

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

}  // namespace

void declare_moment_shares(omniexec::PluginSpec& spec) {
  spec.param_double("k_roll", 0.0).unit("1").range(0.0, 1.0).tunable()
      .doc("share of the roll moment asked of the lateral forces (no effect in the damped mode: "
           "omni_static README, rank)");
  spec.param_double("k_pitch", 0.0).unit("1").range(0.0, 1.0).tunable()
      .doc("share of the pitch moment asked of the lateral forces (no effect in the damped mode)");
  spec.param_double("k_yaw", 1.0).unit("1").range(0.0, 1.0).tunable()
      .doc("share of the yaw moment made by the lateral forces (tilts); 1 - k_yaw by the "
           "rotors' drag differential");
}

void declare_disarm_input(omniexec::PluginSpec& spec) {
  spec.input<omniexec::Scalar>("disarm",
                               "1: disarmed, rotors at omega_min and tilts at zero (e.g. a supervisor's disarm "
                               "output); 0 or unconnected: flying",
                               true);
}

const omniexec::Scalar* bind_disarm_input(const omniexec::Ports& ports) {
  return ports.connected("disarm") ? &ports.input<omniexec::Scalar>("disarm") : nullptr;
}

Eigen::Vector3d read_moment_shares(const omniexec::Params& params) {
  return {params.get_double("k_roll"), params.get_double("k_pitch"), params.get_double("k_yaw")};
}

bool set_moment_share(Eigen::Vector3d& k, std::string_view name, double value) noexcept {
  if (!(value >= 0.0 && value <= 1.0)) return false;
  const int axis = name == "k_roll" ? 0 : name == "k_pitch" ? 1 : name == "k_yaw" ? 2 : -1;
  if (axis < 0) return false;
  k[axis] = value;
  return true;
}

void StaticAllocation::configure(const VehicleParams& vehicle, Mode mode) {
  mode_ = mode;
  vehicle_ = vehicle;
  const Mat64 av = vertical_matrix(vehicle_);
  const Mat64 al = lateral_matrix(vehicle_);
  // Vertical part, a quadrotor mixer: rows Fz Mx My Mz of A^v, 4x4.
  const Eigen::MatrixXd av_zm = rows_of(av, {2, 3, 4, 5});
  const int rank_v = rank_of(av_zm);
  if (rank_v < 4) {
    throw omniexec::ConfigError("the vertical allocation matrix A^v (rows Fz, Mx, My, Mz) has rank " +
                                std::to_string(rank_v) +
                                " < 4: the vertical forces cannot make every z force and moment "
                                "(rotor_k_m = " + omniexec::format_double(vehicle_.rotor.k_m) +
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
      throw omniexec::ConfigError("the lateral allocation matrix A^l (rows Fx, Fy) has rank " +
                                  std::to_string(rank_xy) +
                                  " < 2: the tilts cannot make every lateral force (check arms.angles_deg)");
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
      throw omniexec::ConfigError("the allocation matrix [A^v A^l] has rank " + std::to_string(rank_s) +
                                  " < 6: this vehicle cannot make every wrench");
    }
    pinv_ = as_pinv;
  }
  zero_thrust_ = kZeroThrust * vehicle_.rotor.max_thrust();
}

void StaticAllocation::split(const Vec6& w, const Eigen::Vector3d& k, Vec4& f_v, Vec4& f_l) const noexcept {
  if (mode_ == Mode::kPinv) {
    const Eigen::Matrix<double, 8, 1> x = pinv_ * w;  // [F_v; F_l] = pinv(A_s) w
    f_v = x.head<4>();
    f_l = x.tail<4>();
    return;
  }
  const Eigen::Vector3d m = w.tail<3>();
  // F_l = P_f [Fx; Fy] + P_m K M   (eq. 4: a share k_j of moment j from the lateral forces)
  f_l = p_f_ * w.head<2>() + p_m_ * k.cwiseProduct(m);
  // F_v = inv(A^v_zM) ([Fz; M] - A^l_M F_l)   (the rest, and the lateral forces' moments)
  Vec4 rhs;
  rhs << w[2], m - al_m_ * f_l;
  f_v = av_zm_inv_ * rhs;
}

bool StaticAllocation::to_actuators(const Vec4& f_v, const Vec4& f_l, const double* alpha_prev, double* omega_out,
                                    double* alpha_out) const noexcept {
  const RotorParams& r = vehicle_.rotor;
  bool saturated = false;
  for (int i = 0; i < kRotors; ++i) {
    const double f = std::sqrt(f_v[i] * f_v[i] + f_l[i] * f_l[i]);  // f_i
    double omega = std::sqrt(f / r.k_f);                           // omega_i = sqrt(f_i / k_f)
    if (omega > r.omega_max) {
      saturated = saturated || omega > r.omega_max * (1.0 + kClipTol);
      omega = r.omega_max;
    } else if (omega < r.omega_min) {
      saturated = saturated || omega < r.omega_min * (1.0 - kClipTol);
      omega = r.omega_min;
    }
    double alpha = alpha_prev[i];  // no thrust: keep the tilt
    // alpha_i = atan2(F_l,i, F_v,i), wrapped or clipped into the servo range
    if (f > zero_thrust_) alpha = wrap_or_clip(std::atan2(f_l[i], f_v[i]), saturated);
    omega_out[i] = omega;
    alpha_out[i] = alpha;
  }
  return saturated;
}

void StaticAllocation::rest_command(double* omega, double* alpha) const noexcept {
  bool unused = false;
  for (int i = 0; i < kRotors; ++i) {
    omega[i] = vehicle_.rotor.omega_min;
    alpha[i] = wrap_or_clip(0.0, unused);
  }
}

double StaticAllocation::wrap_or_clip(double alpha, bool& saturated) const noexcept {
  const double lo = vehicle_.servo.alpha_min;
  const double hi = vehicle_.servo.alpha_max;
  if (alpha >= lo && alpha <= hi) return alpha;
  if (alpha + kTwoPi >= lo && alpha + kTwoPi <= hi) return alpha + kTwoPi;
  if (alpha - kTwoPi >= lo && alpha - kTwoPi <= hi) return alpha - kTwoPi;
  const double d_min = std::abs(std::remainder(alpha - lo, kTwoPi));
  const double d_max = std::abs(std::remainder(alpha - hi, kTwoPi));
  const double d = std::min(d_min, d_max);
  saturated = saturated || d > kClipTol;
  return d_min <= d_max ? lo : hi;
}

}  // namespace omniquad
