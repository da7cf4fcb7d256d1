# Flight protection, link loss: the OmniQuad flown from the haptic joystick
# (rc_admittance, mode 2) loses the joystick's link in flight. The failsafe
# supervisor (plugins/supervisor/failsafe) holds the pose when the sticks
# have been invalid for link_timeout, lands when the link is still gone
# after hold_time, and disarms on touchdown: the vehicle ends on its gear,
# rotors stopped. Every mode change is an event (console, events.csv,
# summary.json; on stderr in real-time runs; on omniexec/events with DDS).
#
# The joystick here is the scenario signal `sticks`, as dds_joystick or
# serial_joystick would write it: valid = 1 while live, 0 in their failsafe
# (no sample for their timeout, DDS deadline or liveliness lost). The same
# wiring flies from the real link: replace the signal by a dds_joystick task
# (scenarios/remote_joystick.yaml).
#
# The stack, with the supervisor in it twice (the controller reads its
# reference one tick late: the loop supervisor -> controller -> supervisor
# needs one delay):
#   sticks -> haptic -> reference -> supervisor -> reference_cmd -> controller
#   controller -> wrench_request -> supervisor -> wrench_cmd, disarm -> allocator
# Run: omniexec run scenarios/failsafe_link_loss.yaml
name: failsafe_link_loss
description: OmniQuad flown from the joystick; the link is lost at 6 s; hold, land, disarm (failsafe supervisor)
duration: 16.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: hovering at 1 m

plant:
  plugin: cvode

signals:
  sticks:
    type: sticks
    init: {valid: 1}        # live, centred
  external_wrench:
    type: wrench
    init: {frame: 0}

tasks:
  estimator:
    plugin: momentum
  haptic:
    plugin: rc_admittance
    remap: {wrench_est: haptic_wrench}   # the supervisor's: the estimate plus the force limit's wall
    delayed: [wrench_est]
    params:
      mode: mode2
      v_max: 1.0            # m/s
  supervisor:
    plugin: failsafe
    params:
      link_timeout: 0.05    # s: sticks invalid this long: hold
      hold_time: 2.0        # s: still lost: land
      land_speed: 0.3       # m/s
  controller:
    plugin: impedance
    remap: {reference: reference_cmd, wrench_cmd: wrench_request}
    delayed: [reference]
  allocator:
    plugin: omni_static

timeline:
  - at: 1.0                 # forward (right stick up, mode 2: +x_B) at a quarter throw: 0.125 m/s
    set: {sticks.right: [0, 0.1125]}
  - at: 4.0
    set: {sticks.right: [0, 0]}
  - at: 6.0                 # the link is lost (and stays lost)
    set: {sticks.valid: 0}

record:
  rate: 100                 # Hz

stop_if:
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m
  - name: hard_landing
    when: ground_clearance.value < 0.01 && state_true.v_WB_W.z < -1.5   # m/s: the land mode descends at 0.3

expect:
  - name: flew_before_the_loss
    metric: state.p_WB.x
    stat: final
    window: [0.0, 6.0]
    above: 0.3                          # m: 3 s at 0.125 m/s, then held
  - name: held_after_the_loss
    # hold from 6.05 s (link_timeout) to 8.05 s (hold_time): the pose kept
    metric: norm(state.v_WB_W)
    stat: max
    window: [6.1, 8.0]
    below: 0.02                         # m/s
  - name: landed_and_disarmed
    metric: supervisor_status.mode
    stat: final
    above: 3.5                          # 4 = disarm
  - name: on_the_ground
    metric: state_true.p_WB.z
    stat: final
    below: 0.13                         # m: on its gear (landing_gear.height 0.12 m)
  - name: three_transitions
    # free -> hold (link_lost), hold -> land (hold_timeout), land -> disarm (touchdown)
    metric: supervisor_status.transitions
    stat: final
    below: 3.5
  - name: rotors_stopped
    metric: actuator_state.omega[0] + actuator_state.omega[1] + actuator_state.omega[2] + actuator_state.omega[3]
    stat: final
    below: 1.0                          # rad/s

metrics:
  - name: touchdown_speed
    metric: abs(state_true.v_WB_W.z)
    stat: max
    window: [8.05, 16.0]
  - name: max_tilt_angle
    metric: max(abs(roll(state.q_WB)), abs(pitch(state.q_WB)))
    stat: max

plots:
  - name: position
    title: position (W) and the reference the controller flew
    ylabel: m
    series:
      - {column: reference_cmd.p_WB.x, style: dotted, label: x_cmd}
      - {column: state.p_WB.x, label: x}
      - {column: reference_cmd.p_WB.z, style: dotted, label: z_cmd}
      - {column: state.p_WB.z, label: z}
  - name: mode
    title: supervisor mode (0 free, 1 contact, 2 hold, 3 land, 4 disarm) and sticks.valid
    ylabel: "1"
    series:
      - {column: supervisor_status.mode, label: mode}
      - {column: sticks.valid, style: dotted, label: sticks valid}
  - name: rotor_speeds
    title: rotor speeds (actual)
    ylabel: rad/s
    series:
      - {column: actuator_state.omega.0, label: omega_1}
      - {column: actuator_state.omega.1, label: omega_2}
      - {column: actuator_state.omega.2, label: omega_3}
      - {column: actuator_state.omega.3, label: omega_4}
