// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Small helpers shared by the OmniQuad plugins: input checks on the
// real-time path, SO(3) helpers, and parameter reading with located errors.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <span>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"

namespace omniquad {

using omniexec::format_double;
using omniexec::format_doubles;

/// Unit quaternion (w, x, y, z) -> rotation matrix R. False when the
/// quaternion is not finite or far from unit length (norm outside [0.5, 2]);
/// a slightly non-unit one is normalised. Real-time safe.
inline bool rotation_from(const double (&q)[4], Eigen::Matrix3d& r) noexcept {
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(n2 >= 0.25 && n2 <= 4.0)) return false;  // also catches NaN and inf
  const double s = 1.0 / std::sqrt(n2);
  r = Eigen::Quaterniond(q[0] * s, q[1] * s, q[2] * s, q[3] * s).toRotationMatrix();
  return true;
}

/// The first n entries of v are finite. Real-time safe.
inline bool all_finite(const double* v, int n) noexcept {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}
inline bool finite3(const double (&v)[3]) noexcept { return all_finite(v, 3); }

/// vee(A - A^T) = 2 (skew part of A)^vee. Real-time safe.
inline Eigen::Vector3d vee_of_difference(const Eigen::Matrix3d& a) noexcept {
  return Eigen::Vector3d(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
}

/// Check the measured state and the reference (every field finite, the
/// quaternions near unit) and give their rotation matrices. Real-time safe.
inline bool state_and_reference(const omniexec::State& x, const omniexec::Reference& r,
                                Eigen::Matrix3d& R_WB, Eigen::Matrix3d& R_ref) noexcept {
  return finite3(x.p_WB) && finite3(x.v_WB_W) && finite3(x.w_WB_B) && finite3(r.p_WB) &&
         finite3(r.v_WB_W) && finite3(r.w_WB_B) && finite3(r.a_WB_W) &&
         rotation_from(x.q_WB, R_WB) && rotation_from(r.q_WB, R_ref);
}

/// A wrench as written, in its own frame: f, tau and whether it is in B.
/// False (and zero, in W) for a non-finite component or an unknown frame
/// code: such an input is no wrench. Real-time safe.
inline bool wrench_as_given(const omniexec::Wrench& w, Eigen::Vector3d& f, Eigen::Vector3d& tau,
                            bool& in_body) noexcept {
  if (!finite3(w.f) || !finite3(w.tau) || !omniexec::valid_wrench_frame(w.frame)) {
    f.setZero();
    tau.setZero();
    in_body = false;
    return false;
  }
  f = Eigen::Vector3d(w.f[0], w.f[1], w.f[2]);
  tau = Eigen::Vector3d(w.tau[0], w.tau[1], w.tau[2]);
  in_body = w.frame == omniexec::kWrenchInBody;
  return true;
}

/// A wrench expressed in B (rotating one given in W by R_BW); false for a
/// non-finite wrench or an unknown frame code. Real-time safe.
inline bool wrench_in_body(const omniexec::Wrench& w, const Eigen::Matrix3d& R_BW,
                           Eigen::Vector3d& f_B, Eigen::Vector3d& tau_B) noexcept {
  bool in_body = false;
  if (!wrench_as_given(w, f_B, tau_B, in_body)) return false;
  if (!in_body) {  // given in W: express in B
    f_B = R_BW * f_B;
    tau_B = R_BW * tau_B;
  }
  return true;
}

/// A declared array parameter of 3 values (its declaration fixes the size
/// and the range; the executive checked them), as a vector.
inline Eigen::Vector3d read3(const omniexec::Params& params, const char* name) {
  const std::span<const double> a = params.get_array(name);
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

}  // namespace omniquad
