# The paper's single-axis experiment (Mellet, Berra et al., section IV-A,
# Table I): for each of the six body-frame axes in turn, the simulated
# operator moves one stick axis (or tilts the joystick body) back and forth
# for 30 s; the haptic task turns it into a rate-control reference (mode 2),
# the impedance controller flies the OmniQuad on the CVODE plant, and the run
# measures, on every axis, the mean absolute error between the measured body
# velocity (or rate) and its reference over each 30 s phase: a 6x6 table,
# commanded axis by column, affected axis by row.
#
#   phase  window [s]  commanded axis  operator input (mode 2, docs/haptics.md)
#   1      0 - 30      x_dot           right stick vertical    (muscle torque on ry)
#   2      30 - 60     y_dot           right stick horizontal  (muscle torque on rx)
#   3      60 - 90     z_dot           left stick vertical     (muscle torque on ly)
#   4      90 - 120    roll_rate       joystick body roll      (scripted angle)
#   5      120 - 150   pitch_rate      joystick body pitch     (scripted angle)
#   6      150 - 180   yaw_rate        left stick horizontal   (muscle torque on lx)
#
# Run: omniexec run scenarios/single_axis.yaml
# Out: OUT/single_axis_mae.csv and .md (the table), OUT/plots/<axis>.png.
name: single_axis
description: haptic joystick single-axis reference generation (paper Table I), mode 2, impedance control on CVODE
duration: 180.0             # s: six 30 s phases
seed: 1
rate: 1000                  # Hz
vehicle: vehicles/omniquad.yaml

initial_state:
  p_WB: [0, 0, 1.0]         # m: hovering at 1 m (the plant's start_at_hover)

plant:
  plugin: cvode

tasks:
  allocator:
    plugin: omni_static
  controller:
    plugin: impedance
  estimator:
    plugin: momentum        # wrench_est (B): the external-feedback torques
  haptic:
    plugin: rc_admittance   # mode 2, rate control (eq. 7-9), feedback (eq. 10-11)
    params:
      mode: mode2
      v_max: 1.0            # m/s: full throw commands v_max/2 = 0.5 m/s
      w_max: 1.0            # rad/s: full throw commands 0.5 rad/s
  operator:
    plugin: finger          # the simulated operator on the simulated joystick (eq. 5-6)
    delayed: [haptic_feedback]   # reads last tick's torques: closes the haptic loop
    params:
      # one back_and_forth per phase: A clamp(sqrt(2) sin(2 pi (t - start) / 9 s), -1, 1),
      # three full periods (27 s) ending at zero, then 3 s of rest so that the axis has
      # settled before the next phase's window opens. Sticks: muscle torque [N m], 0.15 N m holds
      # the stick at asin(0.15 / k_rec) = 0.30 rad (67 % of full throw) against the
      # recentering spring; body: tilt angle [rad], 0.12 rad = 24 % of full throw.
      profile_lx: back_and_forth
      profile_ly: back_and_forth
      profile_rx: back_and_forth
      profile_ry: back_and_forth
      profile_roll: back_and_forth
      profile_pitch: back_and_forth
      #          lx      ly      rx      ry      roll     pitch
      amplitude: [0.15,   0.15,   0.15,   0.15,   0.12,    0.12]
      period:    [9,      9,      9,      9,      9,       9]
      start:     [150,    60,     30,     0,      90,      120]
      duration:  [27,     27,     27,     27,     27,      27]

record:
  rate: 100                 # Hz
  signals: [state, reference, sticks, haptic_feedback, failsafe, wrench_est]

# Body-frame components: measured (state) and reference, and their absolute
# differences (the MAE integrands). Rates need no derived column for the
# plots (state.w_WB_B.x, reference.w_WB_B.x are logged).
derived:
  vx: {expr: "body(state.q_WB, state.v_WB_W)[0]", unit: m/s}
  vy: {expr: "body(state.q_WB, state.v_WB_W)[1]", unit: m/s}
  vz: {expr: "body(state.q_WB, state.v_WB_W)[2]", unit: m/s}
  vx_ref: {expr: "body(reference.q_WB, reference.v_WB_W)[0]", unit: m/s}
  vy_ref: {expr: "body(reference.q_WB, reference.v_WB_W)[1]", unit: m/s}
  vz_ref: {expr: "body(reference.q_WB, reference.v_WB_W)[2]", unit: m/s}
  err_x_dot: {expr: "abs(body(state.q_WB, state.v_WB_W)[0] - body(reference.q_WB, reference.v_WB_W)[0])", unit: m/s}
  err_y_dot: {expr: "abs(body(state.q_WB, state.v_WB_W)[1] - body(reference.q_WB, reference.v_WB_W)[1])", unit: m/s}
  err_z_dot: {expr: "abs(body(state.q_WB, state.v_WB_W)[2] - body(reference.q_WB, reference.v_WB_W)[2])", unit: m/s}
  err_roll_rate: {expr: "abs(state.w_WB_B.x - reference.w_WB_B.x)", unit: rad/s}
  err_pitch_rate: {expr: "abs(state.w_WB_B.y - reference.w_WB_B.y)", unit: rad/s}
  err_yaw_rate: {expr: "abs(state.w_WB_B.z - reference.w_WB_B.z)", unit: rad/s}

# Off-axis MAEs (row = affected axis, column = commanded axis): each below 0.26,
# the largest off-axis value in the paper's Table I. Plus: the failsafe never engages.
stop_if:                    # the run ends there (exit 1) at the first tick one holds
  - name: flipped
    when: abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2   # rad
  - name: hit_the_ground
    when: ground_clearance.value < 0        # a foot touched the ground (z = 0): a crash in this flight
  - name: left_the_area
    when: norm(state_true.p_WB) > 20        # m from the origin

expect:
  - {name: no_failsafe, metric: failsafe.value, stat: max, below: 0.5}
  # commanded x_dot: right stick vertical (ry), window [0, 30] s
  - {name: mae_y_dot_x_dot, metric: derived.err_y_dot, stat: mean, window: [0, 30], below: 0.26}
  - {name: mae_z_dot_x_dot, metric: derived.err_z_dot, stat: mean, window: [0, 30], below: 0.26}
  - {name: mae_roll_rate_x_dot, metric: derived.err_roll_rate, stat: mean, window: [0, 30], below: 0.26}
  - {name: mae_pitch_rate_x_dot, metric: derived.err_pitch_rate, stat: mean, window: [0, 30], below: 0.26}
  - {name: mae_yaw_rate_x_dot, metric: derived.err_yaw_rate, stat: mean, window: [0, 30], below: 0.26}
  # commanded y_dot: right stick horizontal (rx), window [30, 60] s
  - {name: mae_x_dot_y_dot, metric: derived.err_x_dot, stat: mean, window: [30, 60], below: 0.26}
  - {name: mae_z_dot_y_dot, metric: derived.err_z_dot, stat: mean, window: [30, 60], below: 0.26}
  - {name: mae_roll_rate_y_dot, metric: derived.err_roll_rate, stat: mean, window: [30, 60], below: 0.26}
  - {name: mae_pitch_rate_y_dot, metric: derived.err_pitch_rate, stat: mean, window: [30, 60], below: 0.26}
  - {name: mae_yaw_rate_y_dot, metric: derived.err_yaw_rate, stat: mean, window: [30, 60], below: 0.26}
  # commanded z_dot: left stick vertical (ly), window [60, 90] s
  - {name: mae_x_dot_z_dot, metric: derived.err_x_dot, stat: mean, window: [60, 90], below: 0.26}
  - {name: mae_y_dot_z_dot, metric: derived.err_y_dot, stat: mean, window: [60, 90], below: 0.26}
  - {name: mae_roll_rate_z_dot, metric: derived.err_roll_rate, stat: mean, window: [60, 90], below: 0.26}
  - {name: mae_pitch_rate_z_dot, metric: derived.err_pitch_rate, stat: mean, window: [60, 90], below: 0.26}
  - {name: mae_yaw_rate_z_dot, metric: derived.err_yaw_rate, stat: mean, window: [60, 90], below: 0.26}
  # commanded roll_rate: joystick body roll, window [90, 120] s
  - {name: mae_x_dot_roll_rate, metric: derived.err_x_dot, stat: mean, window: [90, 120], below: 0.26}
  - {name: mae_y_dot_roll_rate, metric: derived.err_y_dot, stat: mean, window: [90, 120], below: 0.26}
  - {name: mae_z_dot_roll_rate, metric: derived.err_z_dot, stat: mean, window: [90, 120], below: 0.26}
  - {name: mae_pitch_rate_roll_rate, metric: derived.err_pitch_rate, stat: mean, window: [90, 120], below: 0.26}
  - {name: mae_yaw_rate_roll_rate, metric: derived.err_yaw_rate, stat: mean, window: [90, 120], below: 0.26}
  # commanded pitch_rate: joystick body pitch, window [120, 150] s
  - {name: mae_x_dot_pitch_rate, metric: derived.err_x_dot, stat: mean, window: [120, 150], below: 0.26}
  - {name: mae_y_dot_pitch_rate, metric: derived.err_y_dot, stat: mean, window: [120, 150], below: 0.26}
  - {name: mae_z_dot_pitch_rate, metric: derived.err_z_dot, stat: mean, window: [120, 150], below: 0.26}
  - {name: mae_roll_rate_pitch_rate, metric: derived.err_roll_rate, stat: mean, window: [120, 150], below: 0.26}
  - {name: mae_yaw_rate_pitch_rate, metric: derived.err_yaw_rate, stat: mean, window: [120, 150], below: 0.26}
  # commanded yaw_rate: left stick horizontal (lx), window [150, 180] s
  - {name: mae_x_dot_yaw_rate, metric: derived.err_x_dot, stat: mean, window: [150, 180], below: 0.26}
  - {name: mae_y_dot_yaw_rate, metric: derived.err_y_dot, stat: mean, window: [150, 180], below: 0.26}
  - {name: mae_z_dot_yaw_rate, metric: derived.err_z_dot, stat: mean, window: [150, 180], below: 0.26}
  - {name: mae_roll_rate_yaw_rate, metric: derived.err_roll_rate, stat: mean, window: [150, 180], below: 0.26}
  - {name: mae_pitch_rate_yaw_rate, metric: derived.err_pitch_rate, stat: mean, window: [150, 180], below: 0.26}

# On-axis MAEs (tracking of the commanded axis itself): reported, never fail.
metrics:
  - {name: mae_x_dot_x_dot, metric: derived.err_x_dot, stat: mean, window: [0, 30]}
  - {name: mae_y_dot_y_dot, metric: derived.err_y_dot, stat: mean, window: [30, 60]}
  - {name: mae_z_dot_z_dot, metric: derived.err_z_dot, stat: mean, window: [60, 90]}
  - {name: mae_roll_rate_roll_rate, metric: derived.err_roll_rate, stat: mean, window: [90, 120]}
  - {name: mae_pitch_rate_pitch_rate, metric: derived.err_pitch_rate, stat: mean, window: [120, 150]}
  - {name: mae_yaw_rate_yaw_rate, metric: derived.err_yaw_rate, stat: mean, window: [150, 180]}
  - {name: max_feedback_torque, metric: "max(max(abs(haptic_feedback.tau[0]), abs(haptic_feedback.tau[1])), max(abs(haptic_feedback.tau[2]), abs(haptic_feedback.tau[3])))", stat: max}
  - {name: max_roll, metric: abs(roll(state.q_WB)), stat: max}
  - {name: max_pitch, metric: abs(pitch(state.q_WB)), stat: max}

tables:
  - name: single_axis_mae
    title: "Single-axis reference generation: MAE |measured - reference| per 30 s phase (m/s, rad/s, body frame); column = commanded axis, row = affected axis (paper Table I)"
    rows: [x_dot, y_dot, z_dot, roll_rate, pitch_rate, yaw_rate]
    columns: [x_dot, y_dot, z_dot, roll_rate, pitch_rate, yaw_rate]
    cell: "mae_{row}_{column}"
    format: "%.4f"

plots:
  - name: x_dot
    title: "x_dot commanded by the right stick vertical (ry): reference (dotted) and measured (solid), body frame"
    window: [0, 30]
    ylabel: "m/s"
    series:
      - {column: derived.vx_ref, style: dotted, label: reference}
      - {column: derived.vx, style: solid, label: measured}
  - name: y_dot
    title: "y_dot commanded by the right stick horizontal (rx): reference (dotted) and measured (solid), body frame"
    window: [30, 60]
    ylabel: "m/s"
    series:
      - {column: derived.vy_ref, style: dotted, label: reference}
      - {column: derived.vy, style: solid, label: measured}
  - name: z_dot
    title: "z_dot commanded by the left stick vertical (ly): reference (dotted) and measured (solid), body frame"
    window: [60, 90]
    ylabel: "m/s"
    series:
      - {column: derived.vz_ref, style: dotted, label: reference}
      - {column: derived.vz, style: solid, label: measured}
  - name: roll_rate
    title: "roll_rate commanded by the joystick body roll: reference (dotted) and measured (solid), body frame"
    window: [90, 120]
    ylabel: "rad/s"
    series:
      - {column: reference.w_WB_B.x, style: dotted, label: reference}
      - {column: state.w_WB_B.x, style: solid, label: measured}
  - name: pitch_rate
    title: "pitch_rate commanded by the joystick body pitch: reference (dotted) and measured (solid), body frame"
    window: [120, 150]
    ylabel: "rad/s"
    series:
      - {column: reference.w_WB_B.y, style: dotted, label: reference}
      - {column: state.w_WB_B.y, style: solid, label: measured}
  - name: yaw_rate
    title: "yaw_rate commanded by the left stick horizontal (lx): reference (dotted) and measured (solid), body frame"
    window: [150, 180]
    ylabel: "rad/s"
    series:
      - {column: reference.w_WB_B.z, style: dotted, label: reference}
      - {column: state.w_WB_B.z, style: solid, label: measured}
