# The paper's reason for the damping constants (DESIGN.md "Control
# allocation", experiment 4): servo lag x k_yaw on a yaw step and a hover in
# wind (a 4 N wind that also twists the body, 0.12 N m, and a gust doubling
# both), yaw oscillation as the metric. Run: omniexec sweep scenarios/sweeps/servo_lag_vs_k_yaw.yaml
# (40 runs of 8 s simulated each, about 6 s on 1 core). Results in docs/sweeps.md.
name: servo_lag_vs_k_yaw
description: servo lag {none, nominal, 2x, 4x} x k_yaw {0, 0.25, 0.5, 0.75, 1}; yaw-rate RMS
scenarios: [yaw_step.yaml, hover_wind.yaml]
grid:
  - name: servo_lag
    values:
      # dead time -> rate limit -> first-order lag (the plant's servo model)
      - {label: none, set: {plant.params.servo_dead_time: 0.0, plant.params.servo_rate_limit: 1000.0, plant.params.servo_time_constant: 0.0001}}
      - {label: nominal, set: {plant.params.servo_dead_time: 0.005, plant.params.servo_rate_limit: 6.5, plant.params.servo_time_constant: 0.03}}
      - {label: 2x, set: {plant.params.servo_dead_time: 0.010, plant.params.servo_rate_limit: 3.25, plant.params.servo_time_constant: 0.06}}
      - {label: 4x, set: {plant.params.servo_dead_time: 0.020, plant.params.servo_rate_limit: 1.625, plant.params.servo_time_constant: 0.12}}
  - name: k_yaw
    key: tasks.allocator.params.k_yaw
    values: [0, 0.25, 0.5, 0.75, 1]
metrics: [yaw_rate_rms, yaw_rate_max_late, final_yaw_error, max_tilt, max_yaw_deflection]  # the last: hover_wind only
