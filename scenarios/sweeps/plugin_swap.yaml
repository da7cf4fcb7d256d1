# Plugin-swap comparison: the controller {impedance, impedance with a virtual
# mass twice the vehicle's (with and without the external-wrench estimate),
# pd_geometric} x the plant {CVODE, Simbody}, on hover_step and wall_push
# (same scenario, other plugins). Results and their explanation: docs/sweeps.md.
# Run: omniexec sweep scenarios/sweeps/plugin_swap.yaml   (16 runs)
name: plugin_swap
description: controller {impedance M_v = M, M_v = 2M, M_v = 2M without estimate, pd_geometric} x plant {cvode, simbody} on hover_step and wall_push
scenarios: [../hover_step.yaml, ../wall_push.yaml]
grid:
  - name: controller
    values:
      # M_v = M (virtual_inertia 0 = the vehicle's own): the estimate drops out
      - {label: impedance, set: {tasks.controller.plugin: impedance}}
      # M_v = 2 m = 4.2 kg on x, y, z (attitude M_v = J): zeta 1 -> 0.71, omega_n 3 -> 2.1 rad/s;
      # the estimate term (M M_v^-1 - I) tau_ext_hat keeps the static stiffness K
      - {label: impedance_Mv2, set: {tasks.controller.plugin: impedance,
                                      tasks.controller.params.virtual_inertia: [4.2, 4.2, 4.2, 0, 0, 0]}}
      # the same without the estimate: static stiffness K M / M_v = K / 2
      - {label: impedance_Mv2_no_est, set: {tasks.controller.plugin: impedance,
                                             tasks.controller.params.virtual_inertia: [4.2, 4.2, 4.2, 0, 0, 0],
                                             tasks.controller.params.use_estimate: false}}
      - {label: pd_geometric, set: {tasks.controller.plugin: pd_geometric}}
  - name: plant
    key: plant.plugin
    values: [cvode, simbody]
metrics: [rms_position_error, settling_time, push_deflection, push_force_estimated, max_estimate_error,
          push_force_error, force_settling_time,
          timing.estimator.p50_ns, timing.controller.p50_ns, timing.allocator.p50_ns,
          timing.plant.p50_ns, timing.tick.p50_ns]  # medians: robust to the VM's ms outliers
