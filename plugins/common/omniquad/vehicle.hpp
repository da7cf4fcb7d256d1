// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The omnidirectional tilt-rotor quadrotor's model, shared by its plugins
// (plants, estimator, controllers, allocator): parameters read from the
// vehicle file, mass properties, rotor geometry and the static allocation
// matrices. Non-real-time set-up; the evaluation functions are real-time safe
// (fixed-size Eigen, no allocation).
//
// Conventions (docs/vehicle.md): body B is FLU, world W z up. Arm i points
// along a_i = (cos th_i, sin th_i, 0); rotor i sits at p_i = r a_i. Servo i
// tilts rotor i by alpha_i about a_i, so its thrust direction is
//   n_i = cos(alpha_i) z + sin(alpha_i) t_i,   t_i = a_i x z = (sin th_i, -cos th_i, 0).
// Thrust f_i = k_f omega_i^2 along n_i; rotor drag torque s_i k_m f_i n_i
// (s_i = +-1 from the vehicle file's arms.spin).
//
// Include as "omniquad/vehicle.hpp" and link the static library
// omniquad_model (plugins/common/omniquad/CMakeLists.txt).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cmath>
#include <numbers>

#include "omniexec/plugin.hpp"

namespace omniquad {

inline constexpr int kRotors = 4;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat64 = Eigen::Matrix<double, 6, 4>;
using Mat68 = Eigen::Matrix<double, 6, 8>;

struct RotorParams {
  double k_f = 2.585e-6;      ///< N s^2/rad^2, thrust f = k_f omega^2
  double k_m = 0.05;          ///< m, drag torque magnitude k_m f
  double omega_min = 0.0;     ///< rad/s
  double omega_max = 2199.17; ///< rad/s
  double tau_up = 0.0125;     ///< s, first-order time constant while speeding up
  double tau_down = 0.025;    ///< s, first-order time constant while slowing down

  /// Thrust [N] at rotor speed omega [rad/s]: k_f omega^2 for omega >= 0
  /// (k_f omega |omega| in general: a reversed rotor pushes the other way).
  double thrust(double omega) const noexcept { return k_f * omega * std::abs(omega); }
  /// Largest thrust of one rotor [N]: k_f omega_max^2.
  double max_thrust() const noexcept { return k_f * omega_max * omega_max; }
};

struct ServoParams {
  double alpha_min = -3.14159;  ///< rad
  double alpha_max = 3.14159;   ///< rad
  double dead_time = 0.005;     ///< s
  double rate_limit = 6.5;      ///< rad/s
  double time_constant = 0.03;  ///< s
};

/// Everything the vehicle file says, in SI units.
struct VehicleParams {
  double body_mass = 1.3;                 ///< kg, the base without the arm groups
  Vec3 body_inertia{0.088, 0.102, 0.104}; ///< kg m^2, diagonal, about the CoM
  /// rad, theta_i (the vehicle file gives degrees: arms.angles_deg)
  std::array<double, kRotors> arm_angle{45.0 * (std::numbers::pi / 180.0),
                                        -45.0 * (std::numbers::pi / 180.0),
                                        -135.0 * (std::numbers::pi / 180.0),
                                        135.0 * (std::numbers::pi / 180.0)};
  double arm_length = 0.235;              ///< m
  std::array<double, kRotors> spin{1.0, -1.0, 1.0, -1.0};  ///< s_i = +-1
  double arm_group_mass = 0.2;            ///< kg each
  double arm_group_com = 0.12;            ///< m along the arm
  /// kg m^2, diagonal in arm axes (along a_i, across z x a_i, up z), tilt zero
  Vec3 arm_group_inertia{1.8e-4, 1.7e-3, 1.6e-3};
  RotorParams rotor;
  ServoParams servo;

  double total_mass() const { return body_mass + kRotors * arm_group_mass; }
  /// Inertia of the whole vehicle about its CoM (= body origin) with all
  /// tilt angles zero, in B: base + arm groups (parallel-axis theorem).
  Mat3 total_inertia() const;
  /// Rotor position p_i in B [m].
  Vec3 rotor_position(int i) const;
  /// Arm axis a_i and tangent t_i = a_i x z in B.
  Vec3 arm_axis(int i) const;
  Vec3 tangent(int i) const;
  /// Centre of mass of arm group i in B [m]: arm_group_com a_i.
  Vec3 arm_group_position(int i) const;
  /// Thrust direction n_i = cos(alpha) z + sin(alpha) t_i in B. Real-time safe.
  Vec3 thrust_direction(int i, double alpha) const noexcept;

  /// cos and sin of the arm angles, recomputed only when arm_angle changed
  /// since the last call (so writing arm_angle directly stays correct).
  /// Real-time safe; not for concurrent use of one VehicleParams.
  struct ArmTrig {
    std::array<double, kRotors> angle{}, c{}, s{};
    bool valid = false;
  };
  const ArmTrig& arm_trig() const noexcept;

 private:
  mutable ArmTrig trig_;

 public:
};

/// Which groups of vehicle parameters a plugin declares.
enum ParamGroups : unsigned {
  kMassProperties = 1u << 0,  ///< body.*, arm_group.*
  kGeometry = 1u << 1,        ///< arms.*
  kRotor = 1u << 2,           ///< rotor.*
  kServo = 1u << 3,           ///< servo.*
  kAll = 0xfu,
};

/// The vehicle as one rigid body, tilts at zero: total mass [kg] and inertia
/// about the body origin [kg m^2], in B. From the kMassProperties parameters.
struct RigidBody {
  double mass = 0;
  Mat3 inertia = Mat3::Zero();
};
RigidBody rigid_body(const omniexec::Params& params);

/// Declare the vehicle parameters of `groups` on a plugin, each with its
/// unit, range, default and vehicle-file key (e.g. parameter "rotor_k_f"
/// with vehicle key "rotor.k_f"). One declaration for every plugin.
///
///   kMassProperties: body_mass (body.mass), body_inertia (body.inertia),
///                    arm_group_mass (arm_group.mass), arm_group_com
///                    (arm_group.com_distance), arm_group_inertia (arm_group.inertia)
///   kGeometry:       arm_angles_deg (arms.angles_deg), arm_length (arms.length),
///                    arm_spin (arms.spin)
///   kRotor:          rotor_k_f, rotor_k_m, rotor_omega_min, rotor_omega_max,
///                    rotor_tau_up, rotor_tau_down (rotor.*)
///   kServo:          servo_alpha_min, servo_alpha_max, servo_dead_time,
///                    servo_rate_limit, servo_time_constant (servo.*)
void declare_vehicle_params(omniexec::PluginSpec& spec, unsigned groups = kAll);
/// Read back what declare_vehicle_params declared (others keep defaults).
/// Each value has met its declaration already (the executive checks it);
/// throws omniexec::ConfigError for values that do not go together (an
/// inertia that breaks the triangle inequality, omega_min >= omega_max,
/// alpha_min >= alpha_max, a spin other than +1 or -1), naming the
/// parameter, its value and where it came from.
VehicleParams read_vehicle_params(const omniexec::Params& params, unsigned groups = kAll);

/// The static allocation matrices (DESIGN "Control allocation", Kamel et al.
/// 2018): columns of A^v (vertical forces F_v,i = f_i cos alpha_i) and A^l
/// (lateral forces F_l,i = f_i sin alpha_i along t_i); rows Fx Fy Fz Mx My Mz
/// in B. [F; M] = A^v F_v + A^l F_l.
///   vertical i: [ 0,         0,         1, r sin th_i,        -r cos th_i,        s_i k_m ]
///   lateral  i: [ sin th_i, -cos th_i,  0, s_i k_m sin th_i,  -s_i k_m cos th_i,  -r      ]
Mat64 vertical_matrix(const VehicleParams& v);
Mat64 lateral_matrix(const VehicleParams& v);

/// The wrench in B [N; N m] that rotor speeds omega [rad/s] and tilt angles
/// alpha [rad] produce (thrust, drag torque and their moments about the
/// body origin). Real-time safe.
///   [F; M] = sum_i [ f_i n_i ; p_i x f_i n_i + s_i k_m f_i n_i ],  f_i = k_f omega_i^2
Vec6 wrench_from_actuators(const VehicleParams& v, const double* omega,
                           const double* alpha) noexcept;

}  // namespace omniquad
