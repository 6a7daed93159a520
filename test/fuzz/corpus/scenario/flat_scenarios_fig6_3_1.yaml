robot:
  link_lengths: [0.425, 0.375]
  base_height: 0.877
  stroke: [0.0, 0.2]
  masses: [10.0, 5.0, 2.5]
  friction: [0.15, 0.15, 2.5]
  friction_enabled: true
  gravity: 9.81
cameras:
  overhead:
    pixel_size: 0.001
    center: [1024, 1024]
    rounding: nearest
  side: {pixel_size: 0.0005, center: 0, rounding: nearest}
controller:
  kp: [20000, 5000, 20000]
  kd: [10, 150, 500]
  edot: reference
simulation: {step: 0.0001, duration: 8.0, integrator: semi_implicit_euler}
output: {log_every: 8}
metrics: {transient: 0.5}
name: fig6_3_1
description: 'Fig 6.3-1: TRAJ3, joint-2 sensor fails at 1.5 s, no recovery'
trajectory: {type: traj3, angular_velocity: 1.5707963267948966, z_velocity: 0.1}
sensors:
  source: [sensor, sensor, sensor]
faults:
- {joint: 2, time: 1.5, mode: silent}
recovery: {policy: none}
