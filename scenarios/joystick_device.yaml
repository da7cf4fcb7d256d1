# The OmniQuad (simulated, CVODE plant) flown in real time from the real
# Haptic-OmniQuad joystick on its USB serial link: the serial_joystick
# driver reads the sticks and the joystick body's tilt and writes the
# feedback torques; rc_admittance (mode 2) turns the sticks into a
# rate-control reference and computes the torques (recentering is left to
# the firmware's own spring, external-wrench feedback from the momentum
# observer); impedance control, omni_static allocation.
#
# Failsafe: when the joystick falls silent for more than 100 ms (or before
# its first frame: opening the port resets the ESP32, ~3 s), the driver
# outputs sticks.valid = 0 and link_lost = 1, and rc_admittance holds the
# pose (zero-velocity reference); both are logged and summarised below.
#
# Run (the device must be there: configure opens it, `check` included):
#   omniexec run scenarios/joystick_device.yaml --set tasks.joystick.params.device=/dev/ttyUSB0
# See plugins/driver/serial_joystick/README.md ("Running with the real
# joystick") for checking the stick mapping and the torque polarity first.
name: joystick_device
description: OmniQuad on CVODE in real time, flown from the real haptic joystick (serial link), mode 2
duration: 120.0             # s of flying; stop earlier with Ctrl-C (the log stays complete)
seed: 1
rate: 1000                  # Hz
clock: realtime
realtime:
  priority: 80              # SCHED_FIFO for the tick thread (the I/O thread stays SCHED_OTHER)
  overrun: skip
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: hovering at 1 m (the plant's start_at_hover)

plant:
  plugin: cvode

signals:
  external_wrench:
    type: wrench
    init: {frame: 0}        # W

tasks:
  # Listed in name order on purpose: loading sorts the tasks by name, and a
  # sort that moves them currently mixes up their params (yaml-cpp node
  # assignment in the scenario loader; reported with issue 5).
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
      stick_full_throw: 0.45  # rad: about 300 servo counts, the authors' host script's full throw
      k_rec: 0.0            # N m/rad: the firmware already centres the sticks with its own spring
  joystick:
    plugin: serial_joystick
    delayed: [haptic_feedback]   # last tick's torques: closes sticks -> haptic -> joystick
    params:
      device: /dev/ttyUSB0
      silence_timeout: 0.1  # s
      send_rate: 50         # Hz
      # mapping, signs and scaling: the README's defaults (mode 2 as the
      # authors' host script wires it); override here after checking them.

timeline:
  - at: 60.0
    for: 5.0
    set: {external_wrench.f: [5.0, 0, 0]}   # N: a push along x_W to feel through the sticks

record:
  rate: 100                 # Hz
  signals: [state, reference, sticks, haptic_feedback, failsafe, link_lost, frames_ok,
            frames_malformed, frames_truncated, frames_out_of_range, feedback_sent,
            feedback_limited, io_errors, wrench_est]

stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

metrics:
  - {name: link_lost_fraction, metric: link_lost.value, stat: mean}
  - {name: link_lost_at_end, metric: link_lost.value, stat: final}
  - {name: haptic_failsafe_fraction, metric: failsafe.value, stat: mean}
  - {name: frames_ok, metric: frames_ok.value, stat: final}
  - {name: frames_malformed, metric: frames_malformed.value, stat: final}
  - {name: frames_truncated, metric: frames_truncated.value, stat: final}
  - {name: frames_out_of_range, metric: frames_out_of_range.value, stat: final}
  - {name: feedback_frames_sent, metric: feedback_sent.value, stat: final}
  - {name: feedback_limited_steps, metric: feedback_limited.value, stat: final}
  - {name: serial_io_errors, metric: io_errors.value, stat: final}
  - {name: max_feedback_torque, metric: "max(max(abs(haptic_feedback.tau[0]), abs(haptic_feedback.tau[1])), max(abs(haptic_feedback.tau[2]), abs(haptic_feedback.tau[3])))", stat: max}
  - {name: deadline_misses, timing: deadline_misses}   # a virtual machine misses some (docs/timing.md)
