# Hover in wind for the servo-lag vs k_yaw sweep (servo_lag_vs_k_yaw.yaml).
# A wind along x_W from 1 s pushes with 4 N, and since the vehicle is not
# symmetric to it (the end-effector stick, battery and cables make more
# frontal area on one side) the drag's centre of pressure sits 3 cm beside
# the centre of mass: the wind also twists the body about z with
# 4 N * 0.03 m = 0.12 N m (an assumption, not a measurement). A gust from
# 4.0 to 4.5 s doubles both (8 N, 0.24 N m). Both go in through the plants'
# external_wrench input (force and torque about the body origin, in W), which
# the CVODE and Simbody plants apply the same way. The yaw rate from 3 to 8 s
# (the gust and what follows it) is the oscillation metric; the largest yaw
# deflection measures how well the yaw loop rejects the twist.
# Run alone: omniexec run scenarios/sweeps/hover_wind.yaml
name: hover_wind
description: OmniQuad hover at 1 m in a 4 N wind along x_W with a 0.12 N m yaw moment (from 1 s), gust x2 at 4 s; yaw-rate RMS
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
    set:                                # the wind from 1 s on, in W
      external_wrench.f: [4.0, 0, 0]    # N: drag along x_W
      external_wrench.tau: [0, 0, 0.12] # N m: 4 N at 3 cm beside the centre of mass
  - at: 4.0
    for: 0.5                            # s: a gust, restored to the steady wind after it
    set:
      external_wrench.f: [8.0, 0, 0]    # N
      external_wrench.tau: [0, 0, 0.24] # N m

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
    # rad/s: RMS of the body yaw rate from 3 s (the wind's onset settled), the gust included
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
  - name: max_yaw_deflection
    # rad: the largest yaw away from the reference (0) under the wind's twist and the gust
    metric: abs(wrap(yaw(state.q_WB) - yaw(reference.q_WB)))
    stat: max
    window: [1.0, 8.0]
