name: hager_positioned_alignment
description: 'Hager 1997 V-B: point-to-point + point-to-line, rotation about the tool
  corner, 9.5 Hz'
robot: {type: free_body}
stereo_rig:
  fixation: [0.5, 0.0, 0.1]
  direction: [1, 0, 0]
  up: [0, 0, 1]
  distance: 0.8
  baseline: 0.3
  size: [768, 493]
  focal_length: [1250, 1250]
  frame_rate: 9.5
  digitise: true
scene:
- name: S
  point: [0, 0, 0]
  frame: body
- name: T
  point: [0, 0.054, 0.072]
  frame: body
- name: P
  point: [0.5, 0.0, 0.1]
- name: Q
  point: [0.5, 0.054, 0.172]
controller:
  type: stereo_skill
  skills:
  - type: positioned_alignment
    name: disk
    tool: [S, T]
    target: [P, Q]
  centre: S
  gain: 1.5
  delay: 0.1467
  max_speed: 0.08
  stop: {e_norm: 0.001, at_convergence: false}
initial:
  q: [0.47, 0.03, 0.13, 0.12, -0.1, 0.08]
simulation: {step: 0.001, duration: 8.0}
output: {log_every: 10}
