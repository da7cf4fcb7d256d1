// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniquad/plant_interface.hpp"

#include <Eigen/Geometry>
#include <limits>

#include "omniquad/contact.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"

namespace omniquad {

void declare_plant_interface(omniexec::PluginSpec& spec) {
  using omniexec::ActuatorCommand;
  using omniexec::ActuatorState;
  using omniexec::Scalar;
  using omniexec::State;
  using omniexec::Wrench;
  declare_vehicle_params(spec, kAll);
  spec.param_double("gravity", 9.81).unit("m/s^2").range(0.0, 1000.0)
      .doc("gravitational acceleration g along -z of W; 0 = none");
  spec.param_array("drag_translational", {0.0, 0.0, 0.0}).unit("N s/m").nonnegative()
      .doc("linear aerodynamic drag D_t per B axis: f_drag_B = -D_t R_WB^T v_WB_W");
  spec.param_array("drag_rotational", {0.0, 0.0, 0.0}).unit("N m s/rad").nonnegative()
      .doc("linear rotational drag D_r per B axis: tau_drag_B = -D_r w_WB_B");
  spec.param_bool("start_at_hover", true)
      .doc("start the rotors at the hover speed sqrt(m g / (4 k_f)) and the tilts at 0; "
           "false: at the actuator command present at activation (zeros before the "
           "allocator has run)");
  declare_contact_params(spec);
  declare_ground_params(spec);
  spec.param_double("noise_position", 0.0).unit("m").nonnegative()
      .doc("standard deviation of the noise on p_WB of `state`, per axis of W");
  spec.param_double("noise_attitude", 0.0).unit("rad").range(0.0, 1.0)
      .doc("standard deviation of a small rotation applied to q_WB of `state`, per axis of B");
  spec.param_double("noise_velocity", 0.0).unit("m/s").nonnegative()
      .doc("standard deviation of the noise on v_WB_W of `state`, per axis of W");
  spec.param_double("noise_angular_rate", 0.0).unit("rad/s").nonnegative()
      .doc("standard deviation of the noise on w_WB_B of `state`, per axis of B");
  spec.input<ActuatorCommand>(
      "actuator_cmd",
      "rotor speeds omega[0..3] [rad/s] and tilt angles alpha[0..3] [rad], held over the "
      "period; clipped to the actuator limits; `count` is not read");
  spec.input<Wrench>("external_wrench",
                     "external wrench [N, N m] applied at the body origin, frame per its "
                     "`frame` field (0 = W, 1 = B); unconnected = none",
                     true);
  spec.output<State>("state", "measured state: the true state plus the configured noise");
  spec.output<State>("state_true", "true state p_WB, q_WB (unit), v_WB_W, w_WB_B");
  spec.output<ActuatorState>("actuator_state",
                             "actual rotor speeds [rad/s] and tilt angles [rad], count 4");
  spec.output<Wrench>("truth_wrench",
                      "true external wrench on the body, frame 1 = B: the external input plus "
                      "aerodynamic drag plus the wall contact (what a momentum observer sees)");
  spec.output<Wrench>("contact",
                      "wall contact, frame 0 = W: f the contact force on the stick tip [N], tau "
                      "its torque about the body origin [N m], both in W; zero when free");
  spec.output<Scalar>("contact_normal_force", "normal contact force f_n >= 0 [N] (value; 0 when free)");
  spec.output<Scalar>("contact_penetration",
                      "penetration delta of the tip into the wall [m] (value): > 0 in contact, "
                      "< 0 minus the tip's distance from the wall; 0 without a wall");
  spec.output<Scalar>("ground_normal_force",
                      "sum of the landing gear feet's normal forces from the ground [N] (value; 0 in the air)");
  spec.output<Scalar>("ground_clearance",
                      "height of the lowest foot above the ground [m] (value): < 0 pressed into it; the body "
                      "origin's height when ground_enabled is false");
}

void PlantOutputs::bind(const omniexec::Ports& ports) {
  actuator = &ports.output<omniexec::ActuatorState>("actuator_state");
  truth = &ports.output<omniexec::Wrench>("truth_wrench");
  contact = &ports.output<omniexec::Wrench>("contact");
  normal_force = &ports.output<omniexec::Scalar>("contact_normal_force");
  penetration = &ports.output<omniexec::Scalar>("contact_penetration");
  ground_force = &ports.output<omniexec::Scalar>("ground_normal_force");
  ground_clearance = &ports.output<omniexec::Scalar>("ground_clearance");
}

void PlantOutputs::write(const omniexec::State& s, const ActuatorModels& actuators, double t,
                         const Vec3& ext_f, const Vec3& ext_tau, bool ext_in_body,
                         const Vec3& drag_translational, const Vec3& drag_rotational,
                         const ContactParams& contact_params, const GroundParams& ground) noexcept {
  omniexec::ActuatorState& a = *actuator;
  for (int i = 0; i < kRotors; ++i) {
    a.omega[i] = actuators.rotor(i).speed(t);
    a.alpha[i] = actuators.servo(i).angle(t);
  }
  for (int i = kRotors; i < omniexec::kMaxActuators; ++i) {
    a.omega[i] = 0.0;
    a.alpha[i] = 0.0;
  }
  a.count = kRotors;

  const Mat3 R_WB = Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]).toRotationMatrix();
  const Eigen::Map<const Vec3> p_W(s.p_WB);
  const Eigen::Map<const Vec3> v_W(s.v_WB_W);
  const Eigen::Map<const Vec3> w_B(s.w_WB_B);
  Vec3 f_B = ext_in_body ? ext_f : Vec3(R_WB.transpose() * ext_f);
  Vec3 tau_B = ext_in_body ? ext_tau : Vec3(R_WB.transpose() * ext_tau);
  f_B -= drag_translational.cwiseProduct(R_WB.transpose() * v_W);
  tau_B -= drag_rotational.cwiseProduct(w_B);
  const ContactResult c = wall_contact(contact_params, p_W, R_WB, v_W, w_B);
  f_B += c.force_B;
  tau_B += c.torque_B;
  const GroundResult g = ground_contact(ground, p_W, R_WB, v_W, w_B);
  if (g.feet_in_contact > 0) {
    f_B += g.force_B;
    tau_B += g.torque_B;
  }
  ground_force->value = g.normal_force;
  ground_clearance->value = g.clearance;
  const Vec3 tau_c_W = R_WB * c.torque_B;
  for (int i = 0; i < 3; ++i) {
    contact->f[i] = c.force_W[i];
    contact->tau[i] = tau_c_W[i];
    truth->f[i] = f_B[i];
    truth->tau[i] = tau_B[i];
  }
  contact->frame = omniexec::kWrenchInWorld;
  truth->frame = omniexec::kWrenchInBody;
  normal_force->value = c.normal_force;
  penetration->value = c.penetration;
}

DragAndNoise read_drag_and_noise(const omniexec::Params& params) {
  DragAndNoise d;
  d.drag_translational = read3(params, "drag_translational");
  d.drag_rotational = read3(params, "drag_rotational");
  d.noise.position = params.get_double("noise_position");
  d.noise.attitude = params.get_double("noise_attitude");
  d.noise.velocity = params.get_double("noise_velocity");
  d.noise.angular_rate = params.get_double("noise_angular_rate");
  return d;
}

}  // namespace omniquad
