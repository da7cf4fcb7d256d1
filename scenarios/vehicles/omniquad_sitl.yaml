# The OmniQuad as the authors' public SITL model describes it
# (tilties2/PX4-SITL_gazebo-classic, models/omniquad; DESIGN.md, "Realism"),
# beside omniquad.yaml (the paper's 2.1 kg figures). Same keys, same frames
# (B FLU, W z up). ../../docs/vehicle.md, "The SITL vehicle", gives every
# number's source, what was derived and what is a placeholder.
# Use it: --set vehicle=vehicles/omniquad_sitl.yaml (from a scenario in scenarios/).
name: omniquad_sitl

body:                       # the SITL base link
  mass: 2.2608              # kg
  inertia: [0.088329, 0.101628, 0.104362]   # kg m^2 (the file's small products of inertia left out)

arms:
  angles_deg: [45, -45, -135, 135]   # deg, X layout: rotors at (+-0.175, +-0.175) m
  length: 0.2475            # m, sqrt(0.175^2 + 0.175^2)
  spin: [-1, 1, -1, 1]      # the file's ccw, cw, ccw, cw (s_i = -1: a ccw rotor's drag torque on the body is cw)

arm_group:                  # a tilt arm (0.20312 kg) with its rotor (0.005 kg)
  mass: 0.20812             # kg each; total 2.2608 + 4 x 0.20812 = 3.0933 kg
  com_distance: 0.124       # m: placeholder, half the arm (the file's link origins were not re-derived)
  inertia: [1.829e-4, 1.829e-3, 1.7261e-3]  # kg m^2 (along, across, up): the file's (1.829e-4, 1.829e-3,
                            # 1.461e-3) breaks the triangle inequality; 'up' repaired as in omniquad.yaml
                            # (I_a + I_u - I_c = 8e-5 kg m^2), docs/vehicle.md

rotor:
  k_f: 9.84e-6              # N s^2/rad^2 (motorConstant): 11.9 N per rotor at omega_max
  k_m: 0.09                 # m (momentConstant)
  omega_min: 0.0            # rad/s
  omega_max: 1100.0         # rad/s (maxRotVelocity)
  tau_up: 0.0125            # s (timeConstantUp)
  tau_down: 0.025           # s (timeConstantDown)

servo:                      # the file's tilt joint: PD position loop p 10, d 0.25, effort +-2 N m, friction 1.0
  alpha_min: -2.0           # rad (joint limit)
  alpha_max: 2.0            # rad
  dead_time: 0.0            # s: lockstep simulation, no transport delay
  rate_limit: 8.0           # rad/s: effort limit / d = 2 / 0.25, the PD loop's speed at full effort (derived)
  time_constant: 0.025      # s: d / p, the PD loop's first-order time constant (derived; the arm's
                            # inertia about the tilt axis makes it overdamped, zeta about 2.9)

end_effector:               # not in the SITL model: the stick of omniquad.yaml (assumption)
  length: 0.3               # m

landing_gear:               # not in the SITL model: the feet of omniquad.yaml (assumption)
  radius: 0.17              # m
  height: 0.12              # m

imu:                        # the file's IMU (for a sensors plugin; no plugin reads these keys yet)
  gyro_noise_density: 1.8665e-4       # rad/s/sqrt(Hz)
  gyro_random_walk: 3.8785e-5         # rad/s^2/sqrt(Hz)
  gyro_bias_correlation_time: 1000.0  # s
  gyro_turn_on_bias_sigma: 0.0087     # rad/s
  accel_noise_density: 1.86e-3        # m/s^2/sqrt(Hz)
  accel_random_walk: 6.0e-3           # m/s^3/sqrt(Hz)
  accel_bias_correlation_time: 300.0  # s
  accel_turn_on_bias_sigma: 0.196     # m/s^2
