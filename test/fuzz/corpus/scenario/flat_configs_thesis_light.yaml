cameras:
  overhead:
    pixel_size: 0.001
    center: [1024, 1024]
    rounding: nearest
  side: {pixel_size: 0.0005, center: 0, rounding: nearest}
controller:
  kp: [4000, 3000, 20000]
  kd: [100, 100, 200]
  edot: reference
simulation: {step: 0.0001, duration: 8.0, integrator: semi_implicit_euler}
output: {log_every: 8}
metrics: {transient: 0.5}
robot:
  link_lengths: [0.425, 0.375]
  base_height: 0.877
  stroke: [0.0, 0.2]
  masses: [1.0, 0.8, 0.5]
  friction: [0.2, 0.2, 0.8]
  friction_enabled: true
  gravity: 9.81
