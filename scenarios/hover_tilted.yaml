# What a tilt-rotor can do and a quadrotor cannot: hover at a fixed position
# with the body rolled by 0.3 rad, the rotors tilted to keep the thrust
# vertical. OmniQuad on the CVODE plant, impedance control.
# Run: omniexec run scenarios/hover_tilted.yaml
name: hover_tilted
description: OmniQuad holds a 0.3 rad roll at a fixed position
duration: 12.0              # s
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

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
  - at: 2.0
    set: {reference.q_WB: {rpy: [0.3, 0, 0]}}   # rad: roll 0.3, position unchanged

record:
  rate: 100                 # Hz

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

expect:
  - name: position_held
    metric: norm(state.p_WB - reference.p_WB)
    stat: max
    window: [0, 12]
    below: 0.02             # m
  - name: roll_reached
    metric: abs(roll(state.q_WB) - 0.3)
    stat: final
    below: 0.005            # rad

metrics:
  - name: max_tilt
    metric: max(max(abs(actuator_state.alpha[0]), abs(actuator_state.alpha[1])), max(abs(actuator_state.alpha[2]), abs(actuator_state.alpha[3])))
    stat: max
  - name: final_roll
    metric: roll(state.q_WB)
    stat: final
