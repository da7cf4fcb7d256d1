# The OmniQuad stands on its landing gear (the ground z = 0 of the plant,
# omniquad/contact.hpp), takes off to 1 m, moves 0.5 m sideways, comes back
# and lands: the ground holds it before and after the flight.
# Run: omniexec run scenarios/takeoff_land.yaml
# On the multibody plant: --set plant.plugin=simbody
name: takeoff_land
description: OmniQuad on the ground, take-off to 1 m, a lateral move, landing; impedance control
duration: 16.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 0.1195]      # m: on its feet (landing_gear.height 0.12 m, 0.5 mm into the ground)

plant:
  plugin: cvode
  params:
    start_at_hover: false   # rotors at rest until the allocator commands them

signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 0.1195]}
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
    set: {reference.p_WB: [0, 0, 1.0]}       # take off
  - at: 6.0
    set: {reference.p_WB: [0.5, 0, 1.0]}     # sideways
  - at: 9.0
    set: {reference.p_WB: [0, 0, 1.0]}
  - at: 11.0
    set: {reference.p_WB: [0, 0, -0.4]}      # land: the reference 0.52 m below the standing height, so the
                                             # impedance presses the feet down (K_z 0.52 m) once it touches

record:
  rate: 100

stop_if:
  - name: flipped
    when: abs(roll(state.q_WB)) > 1.0 || abs(pitch(state.q_WB)) > 1.0
  - name: left_the_area
    when: norm(state.p_WB) > 20
  - name: hard_landing
    # a foot in the ground while sinking faster than 3 m/s
    when: ground_clearance.value < 0.01 && state.v_WB_W.z < -3

expect:
  - name: stands_before_take_off
    # the ground carries the vehicle: the body stays within 1 cm of its start
    metric: abs(state.p_WB.z - 0.1195)
    stat: max
    window: [0.0, 1.0]
    below: 0.01
  - name: airborne
    metric: ground_clearance.value
    stat: min
    window: [4.0, 10.0]
    above: 0.5                                 # m
  - name: landed
    # on the ground at the end: feet loaded, body within 1 cm of its standing height
    metric: abs(state.p_WB.z - 0.1195)
    stat: final
    below: 0.01
  - name: carried_by_the_ground
    metric: ground_normal_force.value
    stat: final
    above: 5.0                                 # N, of the 20.6 N weight

metrics:
  - name: max_landing_speed
    metric: -state.v_WB_W.z
    stat: max
    window: [11.0, 16.0]
  - name: max_tilt_angle
    metric: angle(state.q_WB, reference.q_WB)
    stat: max
  - name: final_ground_force
    metric: ground_normal_force.value
    stat: final

plots:
  - name: height
    title: height and reference, and the lowest foot's clearance (W)
    ylabel: m
    series:
      - {column: reference.p_WB.z, style: dotted, label: z_ref}
      - {column: state.p_WB.z, label: z}
      - {column: ground_clearance.value, label: clearance}
  - name: ground_force
    title: ground normal force on the feet
    ylabel: N
    series:
      - {column: ground_normal_force.value, label: f_n}
