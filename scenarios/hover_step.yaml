# The OmniQuad (Mellet, Berra et al.) in simulated time on the CVODE plant:
# hold at 1 m, step to (1.0, 0.5, 1.5) m with a yaw of +0.5 rad, then a 5 N
# lateral push for 2 s that the momentum observer must estimate.
# Run: omniexec run scenarios/hover_step.yaml
# Swap the controller: --set tasks.controller.plugin=pd_geometric
name: hover_step
description: OmniQuad hover, position and yaw step, lateral push; impedance control, momentum observer
duration: 20.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: starts hovering at 1 m (the plant's start_at_hover)

plant:
  plugin: cvode

signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 1.0]}           # m, hold
  external_wrench:
    type: wrench
    init: {frame: 0}                    # expressed in W

tasks:
  estimator:
    plugin: momentum
  controller:
    plugin: impedance
  allocator:
    plugin: omni_static

timeline:
  - at: 3.0
    set:
      reference.p_WB: [1.0, 0.5, 1.5]   # m
      reference.q_WB: {rpy: [0, 0, 0.5]}  # rad: yaw +0.5
  - at: 12.0
    for: 2.0
    set: {external_wrench.f: [0, 5.0, 0]}  # N, lateral push along y_W for 2 s

record:
  rate: 100                             # Hz

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

expect:
  - name: final_position_error
    metric: norm(state.p_WB - reference.p_WB)
    stat: final
    below: 0.01                         # m
  - name: final_yaw_error
    metric: abs(wrap(yaw(state.q_WB) - yaw(reference.q_WB)))
    stat: final
    below: 0.01                         # rad
  - name: push_force_estimated
    # after 1 s of push: |f_est - f_true| relative to the 5 N push, in B
    metric: norm(wrench_est.f - truth_wrench.f) / 5.0
    stat: max
    window: [13.0, 14.0]
    below: 0.10

metrics:
  - name: rms_position_error
    metric: norm(state.p_WB - reference.p_WB)
    stat: rms
  - name: settling_time
    # s after the step at 3 s until the position stays within 2 cm (of a
    # 1.22 m step), up to the tick before the push at 12 s
    metric: norm(state.p_WB - reference.p_WB)
    stat: settling_time
    band: 0.02                          # m
    window: [3.0, 11.999]
  - name: push_deflection
    # m: the largest position error under the 5 N push (1 / K_x = 0.265 m at rest)
    metric: norm(state.p_WB - reference.p_WB)
    stat: max
    window: [12.0, 16.0]
  - name: max_roll
    metric: abs(roll(state.q_WB))
    stat: max
  - name: max_pitch
    metric: abs(pitch(state.q_WB))
    stat: max
  - name: mean_rotor_speed_fraction
    # hover fraction of omega_max (2199.17 rad/s), while holding at 1 m
    metric: (actuator_state.omega[0] + actuator_state.omega[1] + actuator_state.omega[2] + actuator_state.omega[3]) / (4 * 2199.17)
    stat: mean
    window: [0.5, 3.0]
  - name: max_tilt
    metric: max(max(abs(actuator_state.alpha[0]), abs(actuator_state.alpha[1])), max(abs(actuator_state.alpha[2]), abs(actuator_state.alpha[3])))
    stat: max

derived:
  yaw: {expr: "yaw(state.q_WB)", unit: rad}
  yaw_ref: {expr: "yaw(reference.q_WB)", unit: rad}
  roll: {expr: "roll(state.q_WB)", unit: rad}
  pitch: {expr: "pitch(state.q_WB)", unit: rad}

plots:
  - name: position
    title: position and reference (W)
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
  - name: tilt_angles
    title: tilt angles, commanded (dotted) and actual
    ylabel: rad
    series:
      - {column: actuator_cmd.alpha.0, style: dotted, label: alpha_1 cmd}
      - {column: actuator_state.alpha.0, label: alpha_1}
      - {column: actuator_state.alpha.1, label: alpha_2}
      - {column: actuator_state.alpha.2, label: alpha_3}
      - {column: actuator_state.alpha.3, label: alpha_4}
  - name: external_force
    title: external force in B, estimated (dotted) and true
    ylabel: N
    series:
      - {column: wrench_est.f.y, style: dotted, label: f_y estimated}
      - {column: truth_wrench.f.y, label: f_y true}
      - {column: wrench_est.f.x, style: dotted, label: f_x estimated}
      - {column: truth_wrench.f.x, label: f_x true}
