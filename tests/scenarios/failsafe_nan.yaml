# Flight protection, a broken controller: the impedance controller's
# command passes through the test plugin broken_controller
# (tests/plugins), which writes NaN from 5 s on. With a supervisor in the
# stack the executive contains the fault: the controller stage's outputs
# are set back to their last good values and the failsafe supervisor is told.
# It holds with the last good command, blending to its fallback controller
# (blend_time), lands after fault_hold_time and disarms on touchdown.
# expect_faults: true says the fault is the point of this scenario; without
# it the run fails its automatic expectation no_contained_faults.
# Needs the test plugins: OMNIEXEC_PLUGIN_PATH=<build>/tests/plugins.
name: failsafe_nan
description: OmniQuad hovering; its controller writes NaN at 5 s; hold with the last good command, land, disarm
duration: 12.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: ../../scenarios/vehicles/omniquad.yaml
expect_faults: true

initial_state:
  p_WB: [0, 0, 1.0]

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
    remap: {reference: reference_cmd, wrench_cmd: wrench_raw}
    delayed: [reference]
  broken:
    plugin: broken_controller
    remap: {wrench_in: wrench_raw, wrench_cmd: wrench_request}
    params: {nan_at: 5.0}   # s
  supervisor:
    plugin: failsafe
    params:
      fault_hold_time: 1.0  # s
      blend_time: 0.2       # s
  allocator:
    plugin: omni_static

timeline:
  - at: 1.0
    set: {reference.p_WB: [0.5, 0, 1.0]}

record:
  rate: 100

stop_if:
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2
  - name: hard_landing
    when: ground_clearance.value < 0.01 && state_true.v_WB_W.z < -1.5

expect:
  - name: fault_seen
    metric: supervisor_status.faults
    stat: final
    above: 0.5
  - name: held
    # the second after the fault: the fallback holds the pose of 5 s
    metric: norm(state.v_WB_W)
    stat: max
    window: [5.0, 6.0]
    below: 0.05                         # m/s
  - name: landed_and_disarmed
    metric: supervisor_status.mode
    stat: final
    above: 3.5
  - name: on_the_ground
    metric: state_true.p_WB.z
    stat: final
    below: 0.13

metrics:
  - name: max_tilt_angle
    metric: max(abs(roll(state.q_WB)), abs(pitch(state.q_WB)))
    stat: max
