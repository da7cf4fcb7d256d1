# The SDK's example: a 3-D point mass on a spring-damper (plant msd, on
# SUNDIALS CVODE) held by a PID position controller (controller pid).
# It steps the reference, pushes the mass with an external force pulse and
# raises the proportional gain mid-run, then checks the tracking.
# Run: omniexec run scenarios/example_pid.yaml
name: example_pid
description: PID position control of a mass-spring-damper, with a step, a push and a gain change
duration: 10.0          # s
seed: 1
rate: 1000              # Hz, base rate (the plant advances once per tick)
clock: sim

initial_state:
  p_WB: [0, 0, 0]       # m

plant:
  plugin: msd
  params:
    mass: 2.0           # kg
    stiffness: 5.0      # N/m, to the anchor
    damping: 0.5        # N s/m
    anchor: [0, 0, 0]   # m
    gravity: 9.81       # m/s^2, along -z

signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 0.5]}   # m
  external_wrench:
    type: wrench
    init: {frame: 0}            # world frame

tasks:
  controller:
    plugin: pid
    rate: 500                   # Hz: every second tick
    params:
      kp: [40, 40, 40]          # N/m
      ki: [60, 60, 60]          # N/(m s)
      kd: [12, 12, 12]          # N s/m
      mass: 2.0                 # kg, feed-forward
      gravity: 9.81             # m/s^2, gravity compensation
      integral_limit: 20        # N
      force_limit: 80           # N

timeline:
  - at: 2.0
    set: {reference.p_WB: [1.0, -0.5, 1.0]}
  - at: 5.0
    for: 1.0
    set: {external_wrench.f: [3, 0, 0]}     # N, a 1 s push along x
  - at: 7.0
    param: {task: controller, name: kp_scale, value: 1.5}

record:
  rate: 100                     # Hz

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: left_the_area
    when: norm(state.p_WB) > 10             # m from the origin

expect:
  - name: settled_after_step
    metric: norm(state.p_WB - reference.p_WB)
    stat: max
    window: [4.5, 5.0]
    below: 0.01                 # m
  - name: push_rejected
    metric: norm(state.p_WB - reference.p_WB)
    stat: max
    window: [5.0, 6.0]
    below: 0.1                  # m
  - name: final_error
    metric: norm(state.p_WB - reference.p_WB)
    stat: final
    below: 0.005                # m

metrics:
  - name: rms_tracking_error
    metric: norm(state.p_WB - reference.p_WB)
    stat: rms
  - name: peak_force
    metric: norm(wrench_cmd.f)
    stat: max
