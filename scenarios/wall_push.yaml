# The paper's last experiment (Mellet, Berra et al., section IV): fly to a
# vertical wall, touch it with the end-effector stick, push along x_B for
# 12 s, back off. OmniQuad on the CVODE plant, impedance control, momentum
# observer.
#
# The wall is the plane x = 1.5 m facing -x (normal -x_W); the stick
# (end_effector.length = 0.3 m along +x_B, vehicle file) touches it when
# p_WB.x = 1.2 m. The push comes from the impedance controller's stiffness:
# the reference is moved into the wall and, at rest, the controller pushes
# with f = K_x (p_ref.x - p.x), K_x = 18.9 N/m (its default), so a reference
# 0.265 m behind the contact point pushes with 5 N along x_B (= x_W, the
# attitude is held level). Timeline: fly to 20 cm (tip to wall) in front of
# the wall, approach with a target 6 cm into the wall (touch at about
# 6.94 s at 0.14 m/s), push from 8 s to 20 s, back off.
# Contact law: omniquad/contact.hpp (Hunt-Crossley normal force, tanh
# Coulomb friction), the same in every plant and under the same parameter
# names, so the plant swaps by one line.
# Run: omniexec run scenarios/wall_push.yaml
# Swap the plant: --set plant.plugin=simbody
name: wall_push
description: OmniQuad flies to a wall, touches it with the stick, pushes along x_B for 12 s, backs off
duration: 26.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: starts hovering at 1 m

plant:
  plugin: cvode
  params:
    contact_enabled: true
    wall_point: [1.5, 0, 0]         # m, W: the wall plane x = 1.5 m
    wall_normal: [-1, 0, 0]         # out of the wall, into free space
    contact_stiffness: 2000         # N/m: 2.5 mm at 5 N (a padded tip; assumption)
    contact_damping: 50000          # N s/m^2: f_n = delta (k + c delta_dot); no bounce at the touch
    contact_exponent: 1             # linear spring
    contact_friction: 0.3           # mu
    contact_slip_velocity: 0.01     # m/s, tanh regularisation

signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 1.0]}           # m, hold
  external_wrench:
    type: wrench
    init: {frame: 0}                    # none here; a scenario may add a disturbance

tasks:
  estimator:
    plugin: momentum
  controller:
    plugin: impedance
  allocator:
    plugin: omni_static

timeline:
  - at: 1.0
    set: {reference.p_WB: [1.0, 0, 1.0]}    # m: fly to the wall, tip 20 cm in front of it
  - at: 6.0
    set: {reference.p_WB: [1.26, 0, 1.0]}   # m: approach, target 6 cm into the wall (1.1 N)
  - at: 8.0
    set: {reference.p_WB: [1.465, 0, 1.0]}  # m: push along x_B: 18.9 N/m * 0.265 m = 5 N
  - at: 20.0
    set: {reference.p_WB: [1.0, 0, 1.0]}    # m: back off

record:
  rate: 100                             # Hz; the log has every signal (actuator_state.alpha[0..3] included)

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

expect:
  - name: contact_held
    # the tip touches at 6.94 s; from 2 s after the touch to the end of the
    # push the normal force never drops near zero
    metric: contact_normal_force.value
    stat: min
    window: [9.0, 20.0]
    above: 0.5                          # N
  - name: pushing
    metric: contact_normal_force.value
    stat: mean
    window: [9.0, 20.0]
    above: 4.0                          # N (5 N commanded)
  - name: force_estimated
    # the momentum observer's force against the plant's true external force
    # (here the contact force alone: no external_wrench, no drag), both in B,
    # relative, during steady contact
    metric: norm(wrench_est.f - truth_wrench.f) / norm(truth_wrench.f)
    stat: max
    window: [9.0, 20.0]
    below: 0.10
  - name: backed_off
    metric: contact_normal_force.value
    stat: max
    window: [21.0, 26.0]
    below: 1e-9                         # N: the tip has left the wall
  - name: final_position_error
    metric: norm(state.p_WB - reference.p_WB)
    stat: final
    below: 0.01                         # m

metrics:
  - name: rms_position_error
    # m: tracking in free flight, from the move to the wall (1 s) to the approach (6 s)
    metric: norm(state.p_WB - reference.p_WB)
    stat: rms
    window: [1.0, 6.0]
  - name: settling_time
    # s after the move at 1 s until the position stays within 2 cm (of the 1 m
    # move), up to the tick before the approach at 6 s (its sample already sees
    # the new reference)
    metric: norm(state.p_WB - reference.p_WB)
    stat: settling_time
    band: 0.02                          # m
    window: [1.0, 5.999]
  - name: push_force_error
    # N: mean normal force minus the 5 N the push asks for (K_x * 0.265 m), in steady contact
    metric: contact_normal_force.value - 5.0
    stat: mean
    window: [10.0, 20.0]
  - name: force_settling_time
    # s after the push starts (8 s) until the normal force stays within 5 % of 5 N
    metric: contact_normal_force.value - 5.0
    stat: settling_time
    band: 0.25                          # N
    window: [8.0, 20.0]
  - name: mean_alpha_1
    # the paper reports alpha_1 averaging 0.05 rad while pushing
    metric: actuator_state.alpha[0]
    stat: mean
    window: [8.0, 20.0]
  - name: mean_normal_force
    metric: contact_normal_force.value
    stat: mean
    window: [9.0, 20.0]
  - name: mean_penetration
    metric: contact_penetration.value
    stat: mean
    window: [9.0, 20.0]
  - name: peak_normal_force
    metric: contact_normal_force.value
    stat: max
  - name: min_normal_force_after_touch
    metric: contact_normal_force.value
    stat: min
    window: [7.0, 20.0]
  - name: max_estimate_error
    metric: norm(wrench_est.f - truth_wrench.f)
    stat: max
    window: [9.0, 20.0]
  - name: max_contact_torque
    metric: norm(truth_wrench.tau)
    stat: max
    window: [9.0, 20.0]
  - name: max_pitch_in_contact
    metric: abs(pitch(state.q_WB))
    stat: max
    window: [7.0, 20.0]
  - name: max_tilt
    metric: max(max(abs(actuator_state.alpha[0]), abs(actuator_state.alpha[1])), max(abs(actuator_state.alpha[2]), abs(actuator_state.alpha[3])))
    stat: max

derived:
  yaw: {expr: "yaw(state.q_WB)", unit: rad}
  yaw_ref: {expr: "yaw(reference.q_WB)", unit: rad}
  roll: {expr: "roll(state.q_WB)", unit: rad}
  pitch: {expr: "pitch(state.q_WB)", unit: rad}

plots:                      # OUT/plots/<name>.png after the run (gnuplot)
  - name: position
    title: position and reference (W); the tip touches the wall at x = 1.2 m
    ylabel: m
    series:
      - {column: reference.p_WB.x, style: dotted, label: x_ref}
      - {column: state.p_WB.x, label: x}
      - {column: reference.p_WB.y, style: dotted, label: y_ref}
      - {column: state.p_WB.y, label: y}
      - {column: reference.p_WB.z, style: dotted, label: z_ref}
      - {column: state.p_WB.z, label: z}
  - name: attitude
    title: roll, pitch, yaw (ZYX) and the yaw reference
    ylabel: rad
    series:
      - {column: derived.yaw_ref, style: dotted, label: yaw_ref}
      - {column: derived.yaw, label: yaw}
      - {column: derived.roll, label: roll}
      - {column: derived.pitch, label: pitch}
  - name: rotor_speeds
    title: rotor speeds (actual)
    ylabel: rad/s
    series:
      - {column: actuator_state.omega.0, label: omega_1}
      - {column: actuator_state.omega.1, label: omega_2}
      - {column: actuator_state.omega.2, label: omega_3}
      - {column: actuator_state.omega.3, label: omega_4}
  - name: contact_force
    title: contact, normal force and the external force in B, estimated (dotted) and true
    ylabel: N
    window: [5, 23]
    series:
      - {column: contact_normal_force.value, label: f_n}
      - {column: truth_wrench.f.x, label: f_x true}
      - {column: wrench_est.f.x, style: dotted, label: f_x estimated}
      - {column: truth_wrench.f.z, label: f_z true (friction)}
      - {column: wrench_est.f.z, style: dotted, label: f_z estimated}
  - name: approach
    title: position along the wall normal and its reference; the tip touches at p_x = 1.2 m
    ylabel: m
    series:
      - {column: reference.p_WB.x, style: dotted, label: x_ref}
      - {column: state.p_WB.x, label: x}
  - name: penetration
    title: penetration of the stick tip (> 0 in contact, < 0 the distance to the wall)
    ylabel: m
    window: [6, 21]
    series:
      - {column: contact_penetration.value, label: delta}
  - name: tilt_angles
    title: tilt angles, commanded (dotted) and actual
    ylabel: rad
    series:
      - {column: actuator_cmd.alpha.0, style: dotted, label: alpha_1 cmd}
      - {column: actuator_state.alpha.0, label: alpha_1}
      - {column: actuator_state.alpha.1, label: alpha_2}
      - {column: actuator_state.alpha.2, label: alpha_3}
      - {column: actuator_state.alpha.3, label: alpha_4}
