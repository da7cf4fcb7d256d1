// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The Simbody multibody model of the omnidirectional tilt-rotor quadrotor,
// behind a plain interface: this header includes nothing from Simbody and
// nothing from omniexec, and compiles as C++17 and as C++20. Its .cpp is
// the only file of the plant that includes Simbody; it is compiled as C++17
// and without NDEBUG (its own static library, see CMakeLists.txt), because
// Debian's Simbody 3.7 headers do not compile as C++20 with g++ 12
// (ambiguous operator== between SimTK index types under C++20's rewritten
// comparisons) and Debian builds Simbody with asserts on, so its class
// layouts differ under -DNDEBUG (docs/architecture.md, "Dependency pitfalls").
//
// The model (README.md has the equations):
//  - base B on a free mobilizer (MobilizedBody::Free) from the ground;
//  - arm group i (servo + motor + propeller, one rigid body A_i with its
//    centre of mass on the arm axis, arm_group_com out) on a pin mobilizer
//    about the arm axis a_i, so a tilt turns the arm group's inertia with it
//    and the servo's torque acts on the base as a reaction;
//  - the pin angle is the tilt alpha_i, driven by the shared servo model
//    through a custom Motion (prescribed motion: see begin_period());
//  - rotor thrust f_i along the arm body's tilted z axis at the rotor centre
//    and drag torque along the same axis, as forces on the arm bodies;
//  - uniform gravity on every body; the external, drag and contact loads on
//    the base (Drive::base_loads).
// The actuator values, the loads on the base and their laws come from the
// plugin through Drive (implemented there on the shared omniquad models), so
// no law is written twice.
//
// Real-time boundary: the constructor and reset() allocate and may throw
// std::runtime_error; begin_period(), advance_to() and the noexcept
// accessors allocate nothing from the heap. Simbody 3.7 itself builds a
// temporary Vector in every realisation of the accelerations (and its
// Integrators more per step): advance_to() runs inside an
// omniexec::ScratchScope, so those come from the model's preallocated
// scratch arena (omniexec/scratch.hpp; README.md, "Allocations").
#pragma once

#include <cstdint>

namespace omniexec::simbody_plant {

inline constexpr int kArms = 4;

/// Mass properties and geometry, SI, in the conventions of docs/vehicle.md.
struct VehicleModelConfig {
  double base_mass = 1.3;                          ///< kg, the base without the arm groups
  double base_inertia[3] = {0.088, 0.102, 0.104};  ///< kg m^2, principal, B axes, about B's origin
  double arm_angle[kArms] = {0.7853981633974483, -0.7853981633974483, -2.356194490192345,
                             2.356194490192345};  ///< rad, theta_i
  double rotor_distance = 0.235;                   ///< m, r: rotor centre at r a_i
  double arm_group_mass = 0.2;                     ///< kg, each
  double arm_group_com = 0.12;                     ///< m, CoM at arm_group_com a_i
  /// kg m^2, arm group about its CoM in arm axes (along a_i, across z x a_i, up z), tilt 0
  double arm_group_inertia[3] = {1.8e-4, 1.7e-3, 1.6e-3};
  double gravity = 9.81;                           ///< m/s^2 along -z of W (0: none)
  double stick_tip_B[3] = {0.3, 0.0, 0.0};         ///< m, where Drive's tip force acts, in B
};

/// Fixed-step integrators (no error control is used: each takes exactly one
/// step of `step` seconds at a time).
enum class IntegratorKind : std::uint8_t {
  /// Semi-explicit Euler, 1st order, 1 realisation per step: omniexec's own
  /// loop over Simbody's realisations (the step of Simbody's
  /// SemiExplicitEulerIntegrator without its per-step bookkeeping)
  kSemiExplicitEuler,
  kRungeKutta2,        ///< RungeKutta2Integrator (explicit trapezoid), 2 evaluations
  kRungeKutta3,        ///< RungeKutta3Integrator, 3 evaluations
  kRungeKuttaMerson,   ///< RungeKuttaMersonIntegrator (4th order), 5 evaluations
};

struct SolverConfig {
  IntegratorKind integrator = IntegratorKind::kSemiExplicitEuler;
  double step = 1e-3;  ///< s, fixed step; a period is a whole number of steps
};

/// The base's kinematics as the loads need them (omniexec conventions).
struct BodyKinematics {
  double p_WB[3];    ///< m, W
  double R_WB[9];    ///< rotation B -> W, row-major
  double v_WB_W[3];  ///< m/s, velocity of B's origin, W
  double w_WB_B[3];  ///< rad/s, angular velocity, B
};

/// Loads on the base, about / at its points, expressed in W.
struct BaseLoads {
  double force_W[3];      ///< N, at the body origin
  double torque_W[3];     ///< N m
  double tip_force_W[3];  ///< N, at VehicleModelConfig::stick_tip_B
};

/// What drives the model, implemented by the plugin on the shared models.
/// Called from inside Simbody's realisation at the integrator's own times:
/// real-time, noexcept, no allocation. t lies in the current period.
class Drive {
 public:
  /// Thrust [N] of rotor i along its thrust axis and its drag torque [N m]
  /// about that axis (signed: s_i k_m f_i), at time t.
  virtual void rotors(double t, double* thrust, double* drag_torque) const noexcept = 0;
  /// Tilt of servo i: alpha [rad] and alpha' [rad/s] at t (the period's
  /// start or end: see VehicleModel::begin_period).
  virtual void tilt(int i, double t, double& alpha, double& alpha_dot) const noexcept = 0;
  /// External, drag and contact loads on the base at time t, state `kin`.
  virtual void base_loads(double t, const BodyKinematics& kin, BaseLoads& out) const noexcept = 0;

 protected:
  ~Drive() = default;
};

/// Base state in omniexec conventions (q_WB scalar first, unit).
struct BodyState {
  double p_WB[3];
  double q_WB[4];
  double v_WB_W[3];
  double w_WB_B[3];
};

/// What the scratch arena served (omniexec::ScratchArena::Stats, cumulative).
struct ScratchUse {
  long allocations;  ///< Simbody's temporaries served from the arena
  long overflows;    ///< those that did not fit and went to the heap
  long high_water;   ///< bytes
  long capacity;     ///< bytes
};

class VehicleModel {
 public:
  /// Non-real-time. Builds the multibody system once (topology, bodies,
  /// mobilizers, motions, forces, the integrator). `drive` must outlive the
  /// model. Throws std::invalid_argument (bad numbers, named) or
  /// std::runtime_error (Simbody refused the model).
  VehicleModel(const VehicleModelConfig& config, const SolverConfig& solver, const Drive& drive);
  ~VehicleModel();
  VehicleModel(const VehicleModel&) = delete;
  VehicleModel& operator=(const VehicleModel&) = delete;

  /// Non-real-time (copies a Simbody State). The base at x0 at time t0, the
  /// tilt joints where the drive says at t0, the held command zero.
  /// Throws std::runtime_error when Simbody cannot start.
  void reset(double t0, const BodyState& x0);

  /// Real-time. A new period [t_k, t1] starts at the current time t_k:
  ///  - the tilt joints' q_i, u_i are set to the servo model's alpha_i(t_k),
  ///    alpha_i'(t_k) (Drive::tilt), and their prescribed acceleration over
  ///    the period to the servo model's mean acceleration
  ///      udot_i = (alpha_i'(t1) - alpha_i'(t_k)) / (t1 - t_k),
  ///    so the joint rate ends the period at alpha_i'(t1) exactly and the
  ///    base receives exactly the arm group's change of momentum (see
  ///    README.md, "The tilt drive", for why not alpha''(t) pointwise);
  ///  - that acceleration and the held command (omega_cmd[4], alpha_cmd[4],
  ///    as the Drive's models hold them) are stored in the Simbody State's
  ///    discrete variable, which invalidates every result computed with the
  ///    old ones (the integrator cannot reuse a derivative of the last period).
  void begin_period(double t1, const double* omega_cmd, const double* alpha_cmd) noexcept;

  /// Real-time. Integrate to exactly t1 in fixed steps, no interpolation.
  /// False on a Simbody failure or a non-finite state (last_error()).
  bool advance_to(double t1) noexcept;

  double time() const noexcept;
  void body_state(BodyState& out) const noexcept;
  /// The tilt joints' own angles and rates [rad, rad/s] (the multibody's
  /// q and u, integrated within a period from the prescribed acceleration).
  void tilt_joints(double* alpha, double* alpha_dot) const noexcept;
  /// What the State's discrete variable holds for the current period: the
  /// held command (omega[4], alpha[4]) and the tilt joints' prescribed
  /// acceleration udot[4] [rad/s^2].
  void period_variable(double* omega_cmd, double* alpha_cmd, double* tilt_udot) const noexcept;
  /// Non-real-time (diagnostics). Angular momentum about the system's centre
  /// of mass [N m s] and linear momentum [kg m/s] of all five bodies, in W.
  void central_momentum(double* L_W, double* P_W) const;
  long realizations() const noexcept;  ///< cumulative realisations of the accelerations (Integrators: Simbody's count)
  long steps() const noexcept;         ///< cumulative integrator steps
  ScratchUse scratch_use() const noexcept;
  const char* method_name() const noexcept;
  /// The last failure as text ("" when none).
  const char* last_error() const noexcept;

 private:
  struct Impl;
  Impl* impl_ = nullptr;
};

}  // namespace omniexec::simbody_plant
