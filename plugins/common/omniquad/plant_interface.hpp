// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The interface every OmniQuad plant declares, so a scenario swaps plants
// with one line (`plant: simbody`): the vehicle parameters, gravity, drag,
// the start at hover, the wall contact, the sensor noise, and the ports.
// Each plant then declares its own solver settings.
#pragma once

#include "omniexec/plugin.hpp"
#include "omniquad/actuators.hpp"
#include "omniquad/contact.hpp"
#include "omniquad/sensor_noise.hpp"
#include "omniquad/vehicle.hpp"

namespace omniquad {

/// Declare the shared plant parameters and all ports:
///   inputs  actuator_cmd (ActuatorCommand), external_wrench (Wrench, optional)
///   outputs state, state_true (State), actuator_state (ActuatorState),
///           truth_wrench, contact (Wrench), contact_normal_force,
///           contact_penetration, ground_normal_force, ground_clearance (Scalar)
/// Parameters: the vehicle's (kAll), gravity, drag_translational,
/// drag_rotational, start_at_hover, the contact law's, noise_position,
/// noise_attitude, noise_velocity, noise_angular_rate.
void declare_plant_interface(omniexec::PluginSpec& spec);

/// What those shared parameters say about drag and sensor noise, each
/// checked finite and >= 0 (ConfigError naming the parameter otherwise).
struct DragAndNoise {
  Vec3 drag_translational;  ///< N s/m
  Vec3 drag_rotational;     ///< N m s/rad
  StateNoiseParams noise;   ///< m, rad, m/s, rad/s (standard deviations)
};
DragAndNoise read_drag_and_noise(const omniexec::Params& params);

/// The outputs every plant writes besides its state: actuator_state,
/// truth_wrench, contact, contact_normal_force, contact_penetration.
struct PlantOutputs {
  omniexec::ActuatorState* actuator = nullptr;
  omniexec::Wrench* truth = nullptr;
  omniexec::Wrench* contact = nullptr;
  omniexec::Scalar* normal_force = nullptr;
  omniexec::Scalar* penetration = nullptr;
  omniexec::Scalar* ground_force = nullptr;
  omniexec::Scalar* ground_clearance = nullptr;

  /// Non-real-time: resolve the ports declared by declare_plant_interface.
  void bind(const omniexec::Ports& ports);
  /// Real-time: actuator_state from the models at time t; truth_wrench in B
  /// = the external input (f, tau given in B when ext_in_body, else in W) +
  /// linear drag + the wall contact + the ground, all at the true state s;
  /// the contact outputs (force and its torque about the body origin in W)
  /// and the ground's (normal force, clearance).
  void write(const omniexec::State& s, const ActuatorModels& actuators, double t,
             const Vec3& ext_f, const Vec3& ext_tau, bool ext_in_body, const Vec3& drag_translational,
             const Vec3& drag_rotational, const ContactParams& contact, const GroundParams& ground) noexcept;
};

}  // namespace omniquad
