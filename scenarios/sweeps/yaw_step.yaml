# Yaw step for the servo-lag vs k_yaw sweep (servo_lag_vs_k_yaw.yaml): hover
# at 1 m, yaw +0.5 rad at 1 s; the yaw rate after the step settles (3 to 8 s)
# is the oscillation metric. Run alone: omniexec run scenarios/sweeps/yaw_step.yaml
name: yaw_step
description: OmniQuad hover, yaw step +0.5 rad at 1 s; yaw-rate RMS after it settles
duration: 8.0               # s
seed: 1
rate: 1000                  # Hz
vehicle: ../vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m

plant:
  plugin: cvode

signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 1.0]}
  external_wrench:
    type: wrench
    init: {frame: 0}

tasks:
  estimator:
    plugin: momentum
  controller:
    plugin: impedance
  allocator:
    plugin: omni_static

timeline:
  - at: 1.0
    set:
      reference.q_WB: {rpy: [0, 0, 0.5]}  # rad

record:
  rate: 100

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

metrics:
  - name: yaw_rate_rms
    # rad/s: RMS of the body yaw rate once the step should have settled
    metric: state.w_WB_B.z
    stat: rms
    window: [3.0, 8.0]
  - name: yaw_rate_max_late
    # rad/s: the largest yaw rate in the last second (growing = diverging)
    metric: abs(state.w_WB_B.z)
    stat: max
    window: [7.0, 8.0]
  - name: final_yaw_error
    metric: abs(wrap(yaw(state.q_WB) - yaw(reference.q_WB)))
    stat: final
  - name: max_tilt
    metric: max(max(abs(actuator_state.alpha[0]), abs(actuator_state.alpha[1])), max(abs(actuator_state.alpha[2]), abs(actuator_state.alpha[3])))
    stat: max
