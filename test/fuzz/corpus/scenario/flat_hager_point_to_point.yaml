name: hager_point_to_point
description: 'Hager 1997 point-to-point: tool point onto target point from stereo
  images, k = 2, 27 Hz, 0.079 s delay'
robot: {type: free_body}
stereo_rig:
  fixation: [0.5, 0.0, 0.1]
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
  frame: body
- name: P
  point: [0.5, 0.0, 0.1]
controller:
  type: stereo_skill
  skills:
  - {type: point_to_point, tool: S, target: P}
  motion: translation
  gain: 2.0
  delay: 0.079
  max_speed: 0.08
  stop: {e_norm: 1.0e-05, at_convergence: false}
initial:
  q: [0.46, 0.05, 0.14, 0, 0, 0]
simulation: {step: 0.001, duration: 4.0}
output: {log_every: 10}
