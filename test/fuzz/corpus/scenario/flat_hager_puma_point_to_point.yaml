name: hager_puma_point_to_point
description: Hager 1997 point-to-point on a PUMA 560 with dynamics, stereo rig 80
  cm away, k = 2
robot: {type: urdf, file: configs/puma560.urdf}
stereo_rig:
  fixation: [0.3656, -0.1201, 0.707]
  direction: [1, 0, 0]
  up: [0, 0, 1]
  distance: 0.8
  baseline: 0.3
  size: [768, 493]
  focal_length: [1250, 1250]
  frame_rate: 27
  digitise: true
scene:
- name: S
  point: [0, 0, 0]
  frame: tool
- name: P
  point: [0.3656, -0.1201, 0.707]
controller:
  type: stereo_skill
  frame: tool
  skills:
  - {type: point_to_point, tool: S, target: P}
  motion: translation
  gain: 2.0
  delay: 0.079
  max_speed: 0.08
  stop: {e_norm: 1.0e-05, at_convergence: false}
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]
    ki: [1000, 2000, 1000, 10, 10, 0.2]
    gravity: true
limits:
  torque:
    enabled: true
    max: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
initial:
  q: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]
simulation: {step: 0.0005, duration: 5.0}
output: {log_every: 20}
