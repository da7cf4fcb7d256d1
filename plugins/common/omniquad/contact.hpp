// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Wall contact of the end-effector stick, ONE contact law shared by every
// plant (CVODE and Simbody): a vertical wall (a plane through wall_point_W
// with unit normal n_W pointing out of the wall, into free space) and the
// stick tip at p_tip_W = p_WB + R_WB (L e_x), L the stick length (vehicle
// file end_effector.length). The wall is a half-space: everything behind
// the plane is wall.
//
// Tip velocity v_tip_W = v_WB_W + R_WB (w_WB_B x L e_x).
// Penetration delta = -(p_tip_W - wall_point_W) . n_W (> 0 in contact),
// penetration rate delta_dot = -v_tip_W . n_W (> 0 moving into the wall).
// Normal force (Hunt-Crossley, K. H. Hunt, F. R. E. Crossley, J. Appl.
// Mech. 42(2), 1975):
//   f_n = max(0, k delta^e + c delta^e delta_dot) = max(0, delta^e (k + c delta_dot))
// along n_W for delta > 0, zero for delta <= 0. The damping is scaled by
// delta^e, so the force is continuous at the touch (no jump of c v as a
// Kelvin-Voigt spring-damper k delta + c delta_dot would have: an integrator
// sees a kink, not a step); the damping resists penetration and the clamp
// keeps the wall from pulling while the tip leaves faster than k / c.
// e = 1 is a linear spring whose damping grows with the penetration.
// Friction (Coulomb, regularised by tanh: smooth, no stick state):
//   f_t = -mu f_n tanh(|v_t| / v_s) v_t / |v_t|,  v_t = v_tip_W - (v_tip_W . n_W) n_W
// (the tip velocity in the wall plane); |f_t| <= mu f_n, about mu f_n for
// |v_t| >> v_s, and a viscous -mu f_n v_t / v_s for |v_t| << v_s.
// The wrench on the body about its origin, in B:
//   f_B = R_WB^T (f_n n_W + f_t),  tau_B = (L e_x) x f_B.
//
// The ground (ground_contact below) is the same law at each foot of the
// landing gear: a horizontal plane z = h (normal e_z), foot i at
// r_i = (rho cos theta_i, rho sin theta_i, -d) in B (under arm i: radius rho
// = landing_gear.radius, depth d = landing_gear.height of the vehicle file),
// so a vehicle can stand, take off and land. Each foot in contact adds
// f_i (normal along e_z and friction in the plane), the wrench about the
// origin is sum_i [R_WB^T f_i; r_i x R_WB^T f_i] in B.
//
// Real-time safe (fixed-size Eigen, no allocation, noexcept). Include as
// "omniquad/contact.hpp", link omniquad_model. Parameters, defaults and
// measurements: plugins/plant/cvode/README.md, "Wall contact".
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

#include "omniexec/plugin.hpp"
#include "omniquad/vehicle.hpp"

namespace omniquad {

/// The contact parameters. The defaults equal the declared ones
/// (declare_contact_params) and the vehicle file's stick length. They are
/// assumptions for a stick with a padded tip (the paper gives no contact
/// model): k = 2000 N/m takes 2.5 mm at a 5 N push; c / k = 25 s/m stops a
/// touch at 0.14 m/s without a bounce, and the wall stops pushing while the
/// tip leaves faster than k / c = 4 cm/s.
struct ContactParams {
  bool enabled = false;           ///< no wall when false
  Vec3 wall_point_W{2.0, 0, 0};   ///< m, a point on the wall plane, in W
  Vec3 normal_W{-1.0, 0, 0};      ///< unit, out of the wall into free space, in W
  double stiffness = 2000.0;      ///< k, N/m^e
  double damping = 50000.0;       ///< c, N s/m^(e+1) (Hunt-Crossley: damping c delta^e)
  double exponent = 1.0;          ///< e in [1, 3]; 1 = linear spring
  double friction = 0.3;          ///< mu, Coulomb coefficient
  double slip_velocity = 0.01;    ///< v_s, m/s: tanh regularisation of the friction
  double stick_length = 0.3;      ///< L, m (vehicle file end_effector.length)
};

struct ContactResult {
  bool in_contact = false;  ///< delta > 0 (the tip is behind the wall plane)
  /// delta, m: > 0 penetration, <= 0 minus the tip's distance from the
  /// wall plane; 0 when the contact is disabled.
  double penetration = 0;
  double normal_force = 0;       ///< f_n >= 0, N
  Vec3 force_W = Vec3::Zero();   ///< total contact force on the tip (f_n n_W + f_t), W
  Vec3 force_B = Vec3::Zero();   ///< the same in B
  Vec3 torque_B = Vec3::Zero();  ///< about the body origin, B: (L e_x) x force_B
  Vec3 tip_W = Vec3::Zero();     ///< tip position p_tip_W, m, W
  Vec3 tip_velocity_W = Vec3::Zero();  ///< tip velocity v_tip_W, m/s, W
};

/// The ground: the plane z = height of W, the gear's feet in B, and the law
/// (defaults: each foot k = 5000 N/m, so the 2.1 kg vehicle stands 1 mm
/// deep on four feet; c / k = 25 s/m as the wall's, no bounce from a
/// 1 m/s landing; mu = 0.5).
struct GroundParams {
  bool enabled = true;            ///< no ground when false
  double height = 0.0;            ///< m, z of the ground plane in W
  double stiffness = 5000.0;      ///< k per foot, N/m^e
  double damping = 1.25e5;        ///< c per foot, N s/m^(e+1)
  double exponent = 1.0;          ///< e in [1, 3]
  double friction = 0.5;          ///< mu
  double slip_velocity = 0.01;    ///< v_s, m/s
  double gear_radius = 0.17;      ///< m, feet at this distance from z_B under the arms
  double gear_height = 0.12;      ///< m, feet this far below the body origin
  std::array<Vec3, kRotors> feet_B{};  ///< foot positions in B (from the above and the arm angles)
};

struct GroundResult {
  int feet_in_contact = 0;
  double normal_force = 0;       ///< sum of the feet's normal forces, N
  /// m: the lowest foot's height above the ground (< 0: penetration); the
  /// body origin's height when the ground is disabled.
  double clearance = 0;
  Vec3 force_W = Vec3::Zero();   ///< total ground force, W
  Vec3 force_B = Vec3::Zero();   ///< the same in B
  Vec3 torque_B = Vec3::Zero();  ///< about the body origin, B
};

/// Declare the ground parameters: ground_enabled (bool, true), ground_height
/// (m, 0), ground_stiffness, ground_damping, ground_exponent,
/// ground_friction, ground_slip_velocity; gear_radius (m, vehicle key
/// landing_gear.radius), gear_height (m, landing_gear.height).
void declare_ground_params(omniexec::PluginSpec& spec);
/// Read them; the feet from the arm angles of `vehicle`.
GroundParams read_ground_params(const omniexec::Params& params, const VehicleParams& vehicle);
/// The ground law for a body at p_WB, R_WB, v_WB_W, w_WB_B. Real-time safe.
GroundResult ground_contact(const GroundParams& g, const Vec3& p_WB, const Mat3& R_WB, const Vec3& v_WB_W,
                            const Vec3& w_WB_B) noexcept;

/// Declare the contact parameters on a plant, each with unit, range and
/// default; one declaration for every plant:
///   contact_enabled (bool, false), wall_point (m, W, [2, 0, 0]),
///   wall_normal (1, W, [-1, 0, 0]), contact_stiffness (N/m^e, 2000),
///   contact_damping (N s/m^(e+1), 50000), contact_exponent (1, [1, 3], 1),
///   contact_friction (1, 0.3), contact_slip_velocity (m/s, 0.01);
///   end_effector_length (m, vehicle key end_effector.length, 0.3).
void declare_contact_params(omniexec::PluginSpec& spec);
/// Read and validate them (the normal is normalised; refuses a non-finite
/// or zero normal, a non-finite wall point, a stiffness <= 0, negative
/// coefficients, a slip velocity <= 0, an exponent outside [1, 3]), naming
/// the parameter, its value and where it came from. Throws
/// omniexec::ConfigError. The wall is checked also when contact_enabled is
/// false (a scenario that switches it on later must not fail then).
ContactParams read_contact_params(const omniexec::Params& params);

/// The contact law above for a body at p_WB, orientation R_WB, velocity
/// v_WB_W and angular velocity w_WB_B. Real-time safe. A non-finite pose
/// gives no contact (delta > 0 is false); a non-finite velocity in contact
/// gives a non-finite force, for the plant's own non-finite check.
ContactResult wall_contact(const ContactParams& c, const Vec3& p_WB, const Mat3& R_WB,
                           const Vec3& v_WB_W, const Vec3& w_WB_B) noexcept;

}  // namespace omniquad
