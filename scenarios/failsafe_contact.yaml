# Flight protection, contact: the wall push of scenarios/wall_push.yaml, but
# the pilot's reference goes 0.6 m into the wall, which the impedance
# controller alone would turn into a K_x * 0.6 m = 11.3 N push. The failsafe
# supervisor sees the contact in the momentum observer's estimate (|f_est|
# above contact_force for contact_time), switches to contact, and holds the
# reference back along the estimated contact normal so the push settles at
# force_limit (4 N); its haptic_wrench output (what a joystick would render)
# adds a wall of haptic_wall N/m per metre held back, so the pilot feels the
# limit instead of pushing through it. When the pilot backs off the
# distance is given back and the mode returns to free flight (released).
# Run: omniexec run scenarios/failsafe_contact.yaml
# Without the limit: --set tasks.supervisor.params.force_limit=100
name: failsafe_contact
description: OmniQuad pushes on a wall with a reference 0.6 m into it; the supervisor limits the push to 4 N
duration: 26.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: hovering at 1 m

plant:
  plugin: cvode
  params:                   # the wall of wall_push.yaml: the plane x = 1.5 m; the stick's tip touches at p_WB.x = 1.2 m
    contact_enabled: true
    wall_point: [1.5, 0, 0]
    wall_normal: [-1, 0, 0]
    contact_stiffness: 2000
    contact_damping: 50000
    contact_exponent: 1
    contact_friction: 0.3
    contact_slip_velocity: 0.01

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
  supervisor:
    plugin: failsafe
    params:
      contact_force: 2.0    # N: |f_est| above this for contact_time: contact
      contact_time: 0.05    # s
      release_force: 1.0    # N
      force_limit: 4.0      # N
      limit_rate: 0.05      # m/(N s)
  controller:
    plugin: impedance
    remap: {reference: reference_cmd, wrench_cmd: wrench_request}
    delayed: [reference]
  allocator:
    plugin: omni_static

timeline:
  - at: 1.0
    set: {reference.p_WB: [1.0, 0, 1.0]}    # m: fly to the wall, tip 20 cm in front of it
  - at: 6.0
    set: {reference.p_WB: [1.26, 0, 1.0]}   # m: approach, target 6 cm into the wall
  - at: 8.0
    set: {reference.p_WB: [1.8, 0, 1.0]}    # m: the pilot pushes on, 0.6 m into the wall (11.3 N unlimited)
  - at: 20.0
    set: {reference.p_WB: [1.0, 0, 1.0]}    # m: back off

record:
  rate: 100

stop_if:
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2
  - name: hit_the_ground
    when: ground_clearance.value < 0
  - name: left_the_area
    when: norm(state_true.p_WB) > 20

expect:
  - name: in_contact_mode
    metric: supervisor_status.mode
    stat: min
    window: [10.0, 20.0]
    above: 0.5                          # 1 = contact throughout the push
  - name: push_limited
    metric: contact_normal_force.value
    stat: mean
    window: [14.0, 20.0]
    below: 4.5                          # N: the limit (4 N) and the estimate's error
  - name: still_pushing
    metric: contact_normal_force.value
    stat: min
    window: [14.0, 20.0]
    above: 3.0                          # N
  - name: never_the_unlimited_push
    # from the pilot's push on (8 s); the touch at 6.95 s has its own impact
    # transient (about 10 N, as in wall_push), before any limit can act
    metric: contact_normal_force.value
    stat: max
    window: [8.0, 20.0]
    below: 4.5                          # N (11.3 N without the supervisor)
  - name: haptic_says_limited
    # what a joystick would render (haptic_wrench, against the push: -x)
    # beyond the true contact force: the wall of the held-back distance
    metric: -haptic_wrench.f.x - contact_normal_force.value
    stat: mean
    window: [14.0, 20.0]
    above: 5.0                          # N (0 without the limit)
  - name: released
    metric: supervisor_status.mode
    stat: final
    below: 0.5                          # free flight again after backing off
  - name: backed_off
    metric: contact_normal_force.value
    stat: max
    window: [22.0, 26.0]
    below: 1e-9

metrics:
  - name: mean_normal_force
    metric: contact_normal_force.value
    stat: mean
    window: [14.0, 20.0]
  - name: peak_normal_force
    metric: contact_normal_force.value
    stat: max
  - name: max_push_offset
    metric: supervisor_status.push_offset
    stat: max
  - name: max_haptic_force
    metric: norm(haptic_wrench.f)
    stat: max

plots:
  - name: position
    title: the pilot's reference, the one flown (held back) and the position (x, W); the wall at 1.2 m
    ylabel: m
    series:
      - {column: reference.p_WB.x, style: dotted, label: x pilot}
      - {column: reference_cmd.p_WB.x, style: dashed, label: x flown}
      - {column: state.p_WB.x, label: x}
  - name: force
    title: normal force, true and estimated, and the haptic force
    ylabel: N
    series:
      - {column: contact_normal_force.value, label: f_n true}
      - {column: supervisor_status.contact_force, style: dotted, label: f estimated}
      - {column: haptic_wrench.f.x, style: dashed, label: haptic f_x}
  - name: mode
    title: supervisor mode (0 free, 1 contact, 2 hold, 3 land, 4 disarm)
    ylabel: "1"
    series:
      - {column: supervisor_status.mode, label: mode}
