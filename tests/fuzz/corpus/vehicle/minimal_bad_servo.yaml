name: minimal
rotor: {k_f: 1e-6, omega_max: 3000}
servo: {alpha_min: 0.5, alpha_max: 0.4}
