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
  kp: [30000, 35000, 70000]
  kd: [200, 200, 500]
  edot: reference
simulation: {step: 0.0001, duration: 8.0, integrator: semi_implicit_euler}
output: {log_every: 8}
metrics: {transient: 0.5}
name: fig6_4_1
description: 'Fig 6.4-1: fast TRAJ1, joint-2 sensor fails at 2.5 s, immediate stop'
trajectory:
  type: traj1
  joint_velocity: [4.0, 4.0, 0.1]
sensors:
  source: [sensor, sensor, sensor]
faults:
- {joint: 2, time: 2.5, mode: silent}
recovery: {policy: stop, trigger: time, time: 2.5, stop_uses_camera: false}
