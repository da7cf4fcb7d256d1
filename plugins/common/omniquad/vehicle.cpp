// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The omnidirectional tilt-rotor quadrotor's shared model: vehicle
// parameters (declaration, reading, validation), mass properties, rotor
// geometry, the static allocation matrices A^v, A^l and the wrench of given
// actuator states. Conventions in vehicle.hpp and docs/vehicle.md.

#include "vehicle.hpp"

#include "plugin_util.hpp"

#include <charconv>
#include <numbers>
#include <string>

namespace omniquad {
namespace {

using omniexec::ConfigError;
using omniexec::Params;
using omniexec::PluginSpec;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;
// Relative slop of the inertia triangle inequality: rounding of the sum
// only, not a physical tolerance.
constexpr double kTriangleSlop = 1e-12;

/// " (vehicle scenarios/vehicles/omniquad.yaml:28:14)" and the like.
std::string from(const Params& p, const char* name) { return " (" + p.where(name) + ")"; }

/// A diagonal inertia (principal moments, each > 0 by its declaration) must
/// satisfy the triangle inequality I_a + I_b >= I_c for every permutation;
/// otherwise no mass distribution has it and physics engines refuse it.
Vec3 read_inertia(const Params& p, const char* name) {
  const std::span<const double> a = p.get_array(name);
  const Vec3 j(a[0], a[1], a[2]);
  static constexpr const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int c = 0; c < 3; ++c) {
    const int a0 = (c + 1) % 3;
    const int b0 = (c + 2) % 3;
    const double sum = j[a0] + j[b0];
    if (sum < j[c] * (1.0 - kTriangleSlop)) {
      throw ConfigError(std::string(name) + " = " + format_doubles(a) +
                        " kg m^2 breaks the triangle inequality: " + name + kAxis[a0] + " + " +
                        name + kAxis[b0] + " = " + format_double(sum) + " < " + name + kAxis[c] + " = " +
                        format_double(j[c]) + " (no mass distribution has these principal moments)" +
                        from(p, name));
    }
  }
  return j;
}

}  // namespace

// ---------------------------------------------------------------- geometry

Vec3 VehicleParams::arm_axis(int i) const {
  return Vec3(std::cos(arm_angle[i]), std::sin(arm_angle[i]), 0.0);  // a_i
}

Vec3 VehicleParams::tangent(int i) const {
  return arm_axis(i).cross(Vec3::UnitZ());  // t_i = a_i x z = (sin th_i, -cos th_i, 0)
}

Vec3 VehicleParams::rotor_position(int i) const { return arm_length * arm_axis(i); }  // p_i = r a_i

Vec3 VehicleParams::arm_group_position(int i) const { return arm_group_com * arm_axis(i); }

const VehicleParams::ArmTrig& VehicleParams::arm_trig() const noexcept {
  bool same = trig_.valid;
  for (int i = 0; i < kRotors && same; ++i) same = trig_.angle[i] == arm_angle[i];
  if (!same) {
    for (int i = 0; i < kRotors; ++i) {
      trig_.angle[i] = arm_angle[i];
      trig_.c[i] = std::cos(arm_angle[i]);
      trig_.s[i] = std::sin(arm_angle[i]);
    }
    trig_.valid = true;
  }
  return trig_;
}

Vec3 VehicleParams::thrust_direction(int i, double alpha) const noexcept {
  // n_i = cos(alpha_i) z + sin(alpha_i) t_i,  t_i = (sin th_i, -cos th_i, 0)
  const ArmTrig& g = arm_trig();
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);
  return Vec3(sa * g.s[i], -sa * g.c[i], ca);
}

Mat3 VehicleParams::total_inertia() const {
  // J = J_body + sum_i [ R_i diag(J_arm) R_i^T + m_a (|c_i|^2 I - c_i c_i^T) ],
  // R_i = [a_i, z x a_i, z] (arm axes at tilt zero), c_i = d a_i.
  Mat3 j = body_inertia.asDiagonal();
  for (int i = 0; i < kRotors; ++i) {
    Mat3 r;
    r.col(0) = arm_axis(i);
    r.col(2) = Vec3::UnitZ();
    r.col(1) = r.col(2).cross(r.col(0));
    const Vec3 c = arm_group_position(i);
    j += r * arm_group_inertia.asDiagonal() * r.transpose();
    j += arm_group_mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }
  return j;
}

// -------------------------------------------------------------- parameters

RigidBody rigid_body(const Params& params) {
  const VehicleParams v = read_vehicle_params(params, kMassProperties);
  return RigidBody{v.total_mass(), v.total_inertia()};
}

void declare_vehicle_params(PluginSpec& spec, unsigned groups) {
  const VehicleParams d;  // the defaults, equal to scenarios/vehicles/omniquad.yaml
  if (groups & kMassProperties) {
    spec.param_double("body_mass", d.body_mass).unit("kg").range(0.0, 1000.0).greater_than(0.0).vehicle("body.mass")
        .doc("mass of the base (frame, battery, electronics) without the arm groups, > 0");
    spec.param_array("body_inertia", {d.body_inertia[0], d.body_inertia[1], d.body_inertia[2]})
        .unit("kg m^2").range(0.0, 1000.0).greater_than(0.0).vehicle("body.inertia")
        .doc("base inertia, diagonal (x, y, z of B) about the CoM; > 0, triangle inequality");
    spec.param_double("arm_group_mass", d.arm_group_mass).unit("kg").range(0.0, 100.0).greater_than(0.0)
        .vehicle("arm_group.mass").doc("mass of one arm group (servo, motor, propeller), > 0");
    spec.param_double("arm_group_com", d.arm_group_com).unit("m").range(0.0, 10.0)
        .vehicle("arm_group.com_distance")
        .doc("distance of an arm group's centre of mass from the body origin, along its arm");
    spec.param_array("arm_group_inertia",
                     {d.arm_group_inertia[0], d.arm_group_inertia[1], d.arm_group_inertia[2]})
        .unit("kg m^2").range(0.0, 100.0).greater_than(0.0).vehicle("arm_group.inertia")
        .doc("arm group inertia about its CoM, diagonal in arm axes (along the arm = tilt axis, "
             "across, up); > 0, triangle inequality");
  }
  if (groups & kGeometry) {
    spec.param_array("arm_angles_deg", {45.0, -45.0, -135.0, 135.0}).unit("deg")
        .range(-360.0, 360.0)
        .vehicle("arms.angles_deg").doc("arm direction theta_i about z of B, arm i = 0..3");
    spec.param_double("arm_length", d.arm_length).unit("m").range(0.0, 10.0).greater_than(0.0).vehicle("arms.length")
        .doc("distance r of each rotor centre from the body origin, > 0");
    spec.param_array("arm_spin", {d.spin[0], d.spin[1], d.spin[2], d.spin[3]}).unit("1")
        .range(-1.0, 1.0).vehicle("arms.spin")
        .doc("spin s_i = +1 or -1 of rotor i: its drag torque is s_i k_m f_i n_i");
  }
  if (groups & kRotor) {
    const RotorParams& r = d.rotor;
    spec.param_double("rotor_k_f", r.k_f).unit("N s^2/rad^2").range(0.0, 1.0).greater_than(0.0).vehicle("rotor.k_f")
        .doc("thrust constant: f_i = k_f omega_i^2, > 0");
    spec.param_double("rotor_k_m", r.k_m).unit("m").range(0.0, 1.0).vehicle("rotor.k_m")
        .doc("drag torque constant: |drag torque| = k_m f_i");
    spec.param_double("rotor_omega_min", r.omega_min).unit("rad/s").range(0.0, 1e5)
        .vehicle("rotor.omega_min").doc("lowest rotor speed, < rotor_omega_max");
    spec.param_double("rotor_omega_max", r.omega_max).unit("rad/s").range(0.0, 1e5).greater_than(0.0)
        .vehicle("rotor.omega_max").doc("highest rotor speed");
    spec.param_double("rotor_tau_up", r.tau_up).unit("s").range(0.0, 10.0).greater_than(0.0).vehicle("rotor.tau_up")
        .doc("rotor speed first-order time constant while speeding up, > 0");
    spec.param_double("rotor_tau_down", r.tau_down).unit("s").range(0.0, 10.0).greater_than(0.0)
        .vehicle("rotor.tau_down")
        .doc("rotor speed first-order time constant while slowing down, > 0");
  }
  if (groups & kServo) {
    const ServoParams& s = d.servo;
    spec.param_double("servo_alpha_min", s.alpha_min).unit("rad").range(-kTwoPi, kTwoPi)
        .vehicle("servo.alpha_min").doc("lowest tilt angle, < servo_alpha_max");
    spec.param_double("servo_alpha_max", s.alpha_max).unit("rad").range(-kTwoPi, kTwoPi)
        .vehicle("servo.alpha_max").doc("highest tilt angle");
    spec.param_double("servo_dead_time", s.dead_time).unit("s").range(0.0, 1.0)
        .vehicle("servo.dead_time").doc("servo dead time (transport delay), >= 0");
    spec.param_double("servo_rate_limit", s.rate_limit).unit("rad/s").range(0.0, 1000.0).greater_than(0.0)
        .vehicle("servo.rate_limit").doc("servo slew rate limit, > 0");
    spec.param_double("servo_time_constant", s.time_constant).unit("s").range(0.0, 10.0).greater_than(0.0)
        .vehicle("servo.time_constant").doc("servo first-order lag after the rate limit, > 0");
  }
}

// Each value meets its declaration (declare_vehicle_params: sizes, ranges,
// > 0 where a quantity must be), checked by the executive before any
// plugin reads it; what is left here is how values go together.
VehicleParams read_vehicle_params(const Params& p, unsigned groups) {
  VehicleParams v;
  if (groups & kMassProperties) {
    v.body_mass = p.get_double("body_mass");
    v.body_inertia = read_inertia(p, "body_inertia");
    v.arm_group_mass = p.get_double("arm_group_mass");
    v.arm_group_com = p.get_double("arm_group_com");
    v.arm_group_inertia = read_inertia(p, "arm_group_inertia");
  }
  if (groups & kGeometry) {
    const std::span<const double> deg = p.get_array("arm_angles_deg");
    for (int i = 0; i < kRotors; ++i) v.arm_angle[i] = deg[i] * kDegToRad;
    v.arm_length = p.get_double("arm_length");
    const std::span<const double> spin = p.get_array("arm_spin");
    for (int i = 0; i < kRotors; ++i) {
      if (spin[i] != 1.0 && spin[i] != -1.0) {
        throw ConfigError("arm_spin[" + std::to_string(i) + "] = " + format_double(spin[i]) +
                          " must be +1 or -1 (arm_spin = " + format_doubles(spin) + ")" +
                          from(p, "arm_spin"));
      }
      v.spin[i] = spin[i];
    }
  }
  if (groups & kRotor) {
    RotorParams& r = v.rotor;
    r.k_f = p.get_double("rotor_k_f");
    r.k_m = p.get_double("rotor_k_m");
    r.omega_min = p.get_double("rotor_omega_min");
    r.omega_max = p.get_double("rotor_omega_max");
    if (!(r.omega_min < r.omega_max)) {
      throw ConfigError("rotor_omega_min = " + format_double(r.omega_min) +
                        " rad/s must be < rotor_omega_max = " + format_double(r.omega_max) + " rad/s" +
                        from(p, "rotor_omega_min"));
    }
    r.tau_up = p.get_double("rotor_tau_up");
    r.tau_down = p.get_double("rotor_tau_down");
  }
  if (groups & kServo) {
    ServoParams& s = v.servo;
    s.alpha_min = p.get_double("servo_alpha_min");
    s.alpha_max = p.get_double("servo_alpha_max");
    if (!(s.alpha_min < s.alpha_max)) {
      throw ConfigError("servo_alpha_min = " + format_double(s.alpha_min) +
                        " rad must be < servo_alpha_max = " + format_double(s.alpha_max) + " rad" +
                        from(p, "servo_alpha_min"));
    }
    s.dead_time = p.get_double("servo_dead_time");
    s.rate_limit = p.get_double("servo_rate_limit");
    s.time_constant = p.get_double("servo_time_constant");
  }
  return v;
}

// ---------------------------------------------------------------- wrench map

Mat64 vertical_matrix(const VehicleParams& v) {
  // Column i: the wrench of a unit force along z at p_i, with its drag
  // torque: [z; p_i x z + s_i k_m z] = [0, 0, 1, r sin th_i, -r cos th_i, s_i k_m].
  Mat64 a;
  for (int i = 0; i < kRotors; ++i) {
    const Vec3 z = Vec3::UnitZ();
    a.col(i).head<3>() = z;
    a.col(i).tail<3>() = v.rotor_position(i).cross(z) + v.spin[i] * v.rotor.k_m * z;
  }
  return a;
}

Mat64 lateral_matrix(const VehicleParams& v) {
  // Column i: the wrench of a unit force along t_i at p_i, with its drag
  // torque: [t_i; p_i x t_i + s_i k_m t_i]
  //   = [sin th_i, -cos th_i, 0, s_i k_m sin th_i, -s_i k_m cos th_i, -r].
  Mat64 a;
  for (int i = 0; i < kRotors; ++i) {
    const Vec3 t = v.tangent(i);
    a.col(i).head<3>() = t;
    a.col(i).tail<3>() = v.rotor_position(i).cross(t) + v.spin[i] * v.rotor.k_m * t;
  }
  return a;
}

Vec6 wrench_from_actuators(const VehicleParams& v, const double* omega,
                           const double* alpha) noexcept {
  // [F; M] = sum_i [ f_i n_i ; p_i x f_i n_i + s_i k_m f_i n_i ],  f_i = k_f omega_i^2
  Vec3 f = Vec3::Zero();
  Vec3 m = Vec3::Zero();
  const VehicleParams::ArmTrig& g = v.arm_trig();
  for (int i = 0; i < kRotors; ++i) {
    const Vec3 force = v.rotor.thrust(omega[i]) * v.thrust_direction(i, alpha[i]);
    const Vec3 p_i(v.arm_length * g.c[i], v.arm_length * g.s[i], 0.0);  // p_i = r a_i
    f += force;
    m += p_i.cross(force) + v.spin[i] * v.rotor.k_m * force;
  }
  Vec6 w;
  w << f, m;
  return w;
}

}  // namespace omniquad
