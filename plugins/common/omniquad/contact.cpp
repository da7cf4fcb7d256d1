// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The wall contact law of the end-effector stick (contact.hpp): parameters
// (declaration, reading, validation) and the real-time evaluation, shared by
// the cvode and simbody plants.

#include "contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "omniquad/plugin_util.hpp"  // format_double()

namespace omniquad {
namespace {

using omniexec::ConfigError;
using omniexec::Params;
using omniexec::PluginSpec;

// Below this |v_t| / v_s, tanh(x) / x is 1 to within x^2 / 3 < 3e-17:
// f_t = -mu f_n v_t / v_s without dividing by a vanishing |v_t|.
constexpr double kSmallSlip = 1e-8;
// The normal may be given unnormalised, but not (nearly) zero.
constexpr double kMinNormalNorm = 1e-9;

std::string from(const Params& p, const char* name) { return " (" + p.where(name) + ")"; }

std::string with_unit(const std::string& value, const char* unit) {
  return *unit != '\0' ? value + " " + unit : value;
}

Vec3 read_vec3(const Params& p, const char* name, const char* unit) {
  const std::span<const double> a = p.get_array(name);
  if (a.size() != 3) {
    throw ConfigError(std::string(name) + " has " + std::to_string(a.size()) +
                      " values, expected 3" + from(p, name));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(a[i])) {
      throw ConfigError(std::string(name) + " = " + with_unit(format_doubles(a), unit) + ": element " +
                        std::to_string(i) + " is not finite" + from(p, name));
    }
  }
  return Vec3(a[0], a[1], a[2]);
}

double read_at_least(const Params& p, const char* name, const char* unit, double lo,
                     bool strict) {
  const double v = p.get_double(name);
  const bool ok = std::isfinite(v) && (strict ? v > lo : v >= lo);
  if (!ok) {
    throw ConfigError(std::string(name) + " = " + with_unit(format_double(v), unit) + " must be finite and " +
                      (strict ? "> " : ">= ") + format_double(lo) + from(p, name));
  }
  return v;
}

// The law at one point: its offset from a point of the plane (offset . n =
// height above it), its velocity, the plane's unit normal n.
struct PointForce {
  bool in_contact = false;
  double delta = 0;         // penetration, > 0 in contact
  double normal_force = 0;  // f_n >= 0
  Vec3 force_W = Vec3::Zero();
};

PointForce point_force(double k, double c, double e, double mu, double v_s, const Vec3& offset_W,
                       const Vec3& v_W, const Vec3& n) noexcept {
  PointForce r;
  r.delta = -offset_W.dot(n);  // delta = -(p - p_plane) . n
  if (!(r.delta > 0.0)) return r;
  r.in_contact = true;
  const double v_n = v_W.dot(n);
  const double delta_dot = -v_n;  // delta_dot = -v . n
  const double delta_e = e == 1.0 ? r.delta : std::pow(r.delta, e);
  // f_n = max(0, delta^e (k + c delta_dot)): Hunt-Crossley, never pulling.
  const double f_n = std::max(0.0, delta_e * (k + c * delta_dot));
  r.normal_force = f_n;
  // f_t = -mu f_n tanh(|v_t| / v_s) v_t / |v_t|,  v_t = v - (v . n) n
  const Vec3 v_t = v_W - v_n * n;
  const double speed = v_t.norm();
  const double x = speed / v_s;
  const double gain = x > kSmallSlip ? std::tanh(x) / speed : 1.0 / v_s;
  r.force_W = f_n * n - (mu * f_n * gain) * v_t;
  return r;
}

}  // namespace

void declare_ground_params(PluginSpec& spec) {
  const GroundParams d;
  spec.param_bool("ground_enabled", d.enabled)
      .doc("the ground: the landing gear's feet touch the plane z = ground_height of W (omniquad/contact.hpp)");
  spec.param_double("ground_height", d.height).unit("m").range(-1e6, 1e6).doc("z of the ground plane in W");
  spec.param_double("ground_stiffness", d.stiffness).unit("N/m^e").range(0.0, 1e9).greater_than(0.0)
      .doc("k per foot of f_n = max(0, delta^e (k + c delta_dot))");
  spec.param_double("ground_damping", d.damping).unit("N s/m^(e+1)").range(0.0, 1e12)
      .doc("Hunt-Crossley damping c per foot");
  spec.param_double("ground_exponent", d.exponent).unit("1").range(1.0, 3.0).doc("exponent e of the penetration");
  spec.param_double("ground_friction", d.friction).unit("1").range(0.0, 10.0).doc("Coulomb coefficient mu of a foot");
  spec.param_double("ground_slip_velocity", d.slip_velocity).unit("m/s").range(0.0, 100.0).greater_than(0.0)
      .doc("v_s of the feet's friction tanh regularisation");
  spec.param_double("gear_radius", d.gear_radius).unit("m").range(0.0, 10.0).vehicle("landing_gear.radius")
      .doc("the feet's distance from z_B, under the arms");
  spec.param_double("gear_height", d.gear_height).unit("m").range(0.0, 10.0).vehicle("landing_gear.height")
      .doc("the feet's depth below the body origin");
}

GroundParams read_ground_params(const Params& p, const VehicleParams& vehicle) {
  GroundParams g;
  g.enabled = p.get_bool("ground_enabled");
  g.height = p.get_double("ground_height");
  g.stiffness = p.get_double("ground_stiffness");
  g.damping = p.get_double("ground_damping");
  g.exponent = p.get_double("ground_exponent");
  g.friction = p.get_double("ground_friction");
  g.slip_velocity = p.get_double("ground_slip_velocity");
  g.gear_radius = p.get_double("gear_radius");
  g.gear_height = p.get_double("gear_height");
  for (int i = 0; i < kRotors; ++i) {
    const double th = vehicle.arm_angle[static_cast<std::size_t>(i)];
    g.feet_B[static_cast<std::size_t>(i)] = Vec3(g.gear_radius * std::cos(th), g.gear_radius * std::sin(th), -g.gear_height);
  }
  return g;
}

GroundResult ground_contact(const GroundParams& g, const Vec3& p_WB, const Mat3& R_WB, const Vec3& v_WB_W,
                            const Vec3& w_WB_B) noexcept {
  GroundResult r;
  r.clearance = p_WB.z() - g.height;
  if (!g.enabled) return r;
  const Vec3 n = Vec3::UnitZ();
  const Vec3 plane(0.0, 0.0, g.height);
  r.clearance = std::numeric_limits<double>::infinity();
  for (const Vec3& foot_B : g.feet_B) {
    const Vec3 foot_W = p_WB + R_WB * foot_B;
    const Vec3 v_foot_W = v_WB_W + R_WB * w_WB_B.cross(foot_B);
    const PointForce f = point_force(g.stiffness, g.damping, g.exponent, g.friction, g.slip_velocity,
                                     foot_W - plane, v_foot_W, n);
    r.clearance = std::min(r.clearance, -f.delta);
    if (!f.in_contact) continue;
    ++r.feet_in_contact;
    r.normal_force += f.normal_force;
    r.force_W += f.force_W;
    const Vec3 f_B = R_WB.transpose() * f.force_W;
    r.force_B += f_B;
    r.torque_B += foot_B.cross(f_B);  // r_i x f_i, about the origin
  }
  return r;
}

void declare_contact_params(PluginSpec& spec) {
  const ContactParams d;  // the defaults
  spec.param_bool("contact_enabled", d.enabled)
      .doc("wall contact of the end-effector stick tip (omniquad/contact.hpp); false = no wall");
  spec.param_array("wall_point", {d.wall_point_W[0], d.wall_point_W[1], d.wall_point_W[2]})
      .unit("m").range(-1e6, 1e6)
      .doc("a point on the wall plane, in W (the wall is the half-space behind it)");
  spec.param_array("wall_normal", {d.normal_W[0], d.normal_W[1], d.normal_W[2]})
      .unit("1").range(-1e6, 1e6)
      .doc("wall normal n_W in W, out of the wall into free space; normalised, not zero "
           "(vertical wall: n_W.z = 0)");
  spec.param_double("contact_stiffness", d.stiffness).unit("N/m^e").range(0.0, 1e9)
      .doc("k of the normal force f_n = max(0, delta^e (k + c delta_dot)), > 0");
  spec.param_double("contact_damping", d.damping).unit("N s/m^(e+1)").range(0.0, 1e12)
      .doc("Hunt-Crossley damping c (the damping force is c delta^e delta_dot), >= 0");
  spec.param_double("contact_exponent", d.exponent).unit("1").range(1.0, 3.0)
      .doc("exponent e of the penetration delta (1 = linear spring, 1.5 = Hertz)");
  spec.param_double("contact_friction", d.friction).unit("1").range(0.0, 10.0)
      .doc("Coulomb coefficient mu: |f_t| <= mu f_n");
  spec.param_double("contact_slip_velocity", d.slip_velocity).unit("m/s").range(0.0, 100.0)
      .doc("v_s of the friction f_t = -mu f_n tanh(|v_t| / v_s) v_t / |v_t|, > 0");
  spec.param_double("end_effector_length", d.stick_length).unit("m").range(0.0, 10.0)
      .vehicle("end_effector.length")
      .doc("stick length L: the tip is at L e_x in B");
}

ContactParams read_contact_params(const Params& p) {
  ContactParams c;
  c.enabled = p.get_bool("contact_enabled");
  c.wall_point_W = read_vec3(p, "wall_point", "m");
  const Vec3 n = read_vec3(p, "wall_normal", "");
  const double norm = n.norm();
  if (!(norm > kMinNormalNorm) || !std::isfinite(norm)) {
    const double a[3] = {n[0], n[1], n[2]};
    throw ConfigError("wall_normal = " + format_doubles(a, 3) + " has norm " +
                      format_double(norm) + ": not a direction" + from(p, "wall_normal"));
  }
  c.normal_W = n / norm;
  c.stiffness = read_at_least(p, "contact_stiffness", "N/m^e", 0.0, true);
  c.damping = read_at_least(p, "contact_damping", "N s/m^(e+1)", 0.0, false);
  c.exponent = read_at_least(p, "contact_exponent", "", 1.0, false);
  if (c.exponent > 3.0) {
    throw ConfigError("contact_exponent = " + format_double(c.exponent) + " must be in [1, 3]" +
                      from(p, "contact_exponent"));
  }
  c.friction = read_at_least(p, "contact_friction", "", 0.0, false);
  c.slip_velocity = read_at_least(p, "contact_slip_velocity", "m/s", 0.0, true);
  c.stick_length = read_at_least(p, "end_effector_length", "m", 0.0, false);
  return c;
}

ContactResult wall_contact(const ContactParams& c, const Vec3& p_WB, const Mat3& R_WB,
                           const Vec3& v_WB_W, const Vec3& w_WB_B) noexcept {
  ContactResult r;
  const Vec3 r_B(c.stick_length, 0.0, 0.0);  // tip in B: L e_x
  r.tip_W = p_WB + R_WB * r_B;                // p_tip_W = p_WB + R_WB (L e_x)
  r.tip_velocity_W = v_WB_W + R_WB * w_WB_B.cross(r_B);  // v_tip_W = v_WB_W + R_WB (w x L e_x)
  if (!c.enabled) return r;

  const PointForce f = point_force(c.stiffness, c.damping, c.exponent, c.friction, c.slip_velocity,
                                   r.tip_W - c.wall_point_W, r.tip_velocity_W, c.normal_W);
  r.penetration = f.delta;
  if (!f.in_contact) return r;  // free (also for a non-finite pose)
  r.in_contact = true;
  r.normal_force = f.normal_force;
  r.force_W = f.force_W;
  r.force_B = R_WB.transpose() * r.force_W;  // f_B = R_WB^T (f_n n + f_t)
  r.torque_B = r_B.cross(r.force_B);         // tau_B = (L e_x) x f_B
  return r;
}

}  // namespace omniquad
