name: hager_floppy
description: 'Hager 1997 V-D.2: floppy disk into a drive slot, positioned alignment,
  uncalibrated cameras'
robot: {type: free_body}
stereo_rig:
  fixation: [0.5, 0.0, 0.1]
  direction: [1, 0, 0]
  up: [0, 0, 1]
  distance: 0.8
  baseline: 0.3
  size: [768, 493]
  focal_length: [1250, 1250]
  frame_rate: 12
  digitise: true
  noise: {sigma: 0.2}
  error:
    random: {rotation: 0.0175, translation: 0.01}
scene:
- name: S
  point: [0, 0, 0]
  frame: body
- name: T
  point: [0, 0.078, 0.045]
  frame: body
- name: P
  point: [0.5, 0.0, 0.1]
- name: Q
  point: [0.5, 0.078, 0.145]
controller:
  type: stereo_skill
  skills:
  - type: positioned_alignment
    name: slot
    tool: [S, T]
    target: [P, Q]
  centre: S
  gain: 1.0
  delay: 0.125
  max_speed: 0.08
  stop: {e_norm: 0.001, at_convergence: false}
initial:
  q: [0.45, 0.03, 0.12, -0.1, 0.15, 0.1]
simulation: {step: 0.001, duration: 10.0}
output: {log_every: 10}
