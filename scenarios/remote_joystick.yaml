# The OmniQuad (simulated, CVODE plant) flown in real time from a remote
# haptic joystick over Cyclone DDS: omniexec-joystick (tools/joystick), a
# process of its own, here or on another host, publishes the sticks on
# omniexec/joystick/sticks; the dds_joystick task validates them and feeds
# rc_admittance (mode 2, rate control), whose feedback torques go back on
# omniexec/joystick/feedback. Impedance control, omni_static allocation,
# momentum observer. docs/dds.md walks through it.
#
# Pairing: the joystick and this executive share a vehicle id (vehicle_id
# below, omniexec-joystick --vehicle-id; default none). Of two executives on
# one id the one started first flies; the other holds (failsafe reason 32)
# and takes over when the first is gone (docs/dds.md).
#
# Failsafe: before the first sample, and whenever no valid sample arrived
# for failsafe_timeout (or the DDS deadline is missed, or the joystick's
# liveliness is lost, or the joystick itself says valid = 0), dds_joystick
# outputs sticks.valid = 0 and rc_admittance holds the pose (zero-velocity
# reference). Each transition is logged (link_lost, failsafe_reason), counted
# (summary metrics) and published on omniexec/events (reliable).
#
# Run, in two terminals (loopback, domain 0):
#   omniexec run scenarios/remote_joystick.yaml
#   omniexec-joystick --params "{profile_ry: step, amplitude: [0, 0, 0, 0.1, 0, 0], start: [0, 0, 0, 2, 0, 0], duration: [0, 0, 0, 5, 0, 0]}"
# With the real device behind the joystick process (its firmware centres the
# sticks itself): omniexec-joystick --device /dev/ttyUSB0, and here
# --set tasks.haptic.params.k_rec=0.
name: remote_joystick
description: OmniQuad on CVODE in real time, flown from a remote joystick process over Cyclone DDS, mode 2
duration: 60.0              # s of flying; stop earlier with Ctrl-C (the log stays complete)
seed: 1
rate: 1000                  # Hz
clock: realtime
realtime:
  priority: 80              # SCHED_FIFO for the tick thread (DDS threads stay SCHED_OTHER)
  overrun: skip
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: hovering at 1 m (the plant's start_at_hover)

plant:
  plugin: cvode

tasks:
  # Listed in name order (see joystick_device.yaml).
  allocator:
    plugin: omni_static
  controller:
    plugin: impedance
  estimator:
    plugin: momentum
  haptic:
    plugin: rc_admittance
    params:
      mode: mode2
      v_max: 1.0            # m/s: full throw commands v_max/2 = 0.5 m/s
      w_max: 1.0            # rad/s
  joystick:
    plugin: dds_joystick
    delayed: [haptic_feedback]   # last tick's torques: closes sticks -> haptic -> joystick
    params:
      domain: 0             # the joystick's --domain
      failsafe_timeout: 0.1 # s: no valid sample for this long: hold
      deadline: 0.1         # s: requested DDS deadline (omniexec-joystick offers 0.05 by default)
      liveliness: automatic
      lease: 0.2            # s: requested liveliness lease (omniexec-joystick offers 0.1 by default)
      vehicle_id: ""        # the joystick's --vehicle-id: "" = topics omniexec/joystick/...; e.g. uav1 =
                            # omniexec/uav1/joystick/... (the bridge's topics follow: omniexec/uav1/state, ...)

dds:
  domain: 0
  topics:                   # what the executive itself publishes (its view of the sticks included)
    state: {rate: 50}
    reference: {rate: 50}
    sticks: {rate: 50}
    haptic_feedback: {rate: 50}
    timing: {rate: 10}

record:
  rate: 100                 # Hz
  signals: [state, reference, sticks, haptic_feedback, failsafe, link_lost, failsafe_reason, sample_age,
            sample_latency, samples_ok, samples_non_finite, samples_out_of_range, samples_out_of_order,
            samples_stale, deadline_missed, liveliness_lost, writers, failsafe_entries, resumes, feedback_sent,
            other_executives, samples_unpaired]

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

metrics:
  - {name: link_lost_fraction, metric: link_lost.value, stat: mean}
  - {name: haptic_failsafe_fraction, metric: failsafe.value, stat: mean}
  - {name: failsafe_entries, metric: failsafe_entries.value, stat: final}
  - {name: resumes, metric: resumes.value, stat: final}
  - {name: samples_ok, metric: samples_ok.value, stat: final}
  - {name: samples_non_finite, metric: samples_non_finite.value, stat: final}
  - {name: samples_out_of_range, metric: samples_out_of_range.value, stat: final}
  - {name: samples_out_of_order, metric: samples_out_of_order.value, stat: final}
  - {name: samples_stale, metric: samples_stale.value, stat: final}
  - {name: deadline_missed, metric: deadline_missed.value, stat: final}
  - {name: liveliness_lost, metric: liveliness_lost.value, stat: final}
  - {name: feedback_sent, metric: feedback_sent.value, stat: final}
  - {name: other_executives, metric: other_executives.value, stat: max}   # another executive on this vehicle id
  - {name: samples_unpaired, metric: samples_unpaired.value, stat: final}  # not taken: not this executive's joystick
  - {name: max_sample_age_live, metric: "sample_age.value * (1 - link_lost.value)", stat: max}
  - {name: max_sample_latency, metric: sample_latency.value, stat: max}
  - {name: max_x, metric: state.p_WB.x, stat: max}
  - {name: deadline_misses, timing: deadline_misses}
