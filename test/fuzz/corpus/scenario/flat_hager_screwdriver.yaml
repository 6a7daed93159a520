name: hager_screwdriver
description: 'Hager 1997 V-D.1: screwdriver onto a screw, alignment + approach, 50
  cm rig run on the 80 cm calibration'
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
    distance: -0.3
    baseline: -0.1
    random: {rotation: 0.0087, translation: 0.005}
scene:
- name: A
  point: [0, 0, 0]
  frame: body
- name: B
  point: [0, 0, 0.04]
  frame: body
- name: S
  point: [0.5, 0.0, 0.1]
- name: T
  point: [0.5, 0.0, 0.08]
controller:
  type: stereo_skill
  skills:
  - type: alignment
    name: axis
    tool: [A, B]
    target: [S, T]
  centre: A
  gain: 1.0
  delay: 0.125
  max_speed: 0.08
  approach:
    axis: [T, S]
    tool: A
    target: S
    speed: 0.01
    gain: 1.0
    when_e_below: 0.002
    tolerance: 0.0005
  stop: {e_norm: 0.001}
initial:
  q: [0.48, 0.02, 0.125, 0.2, -0.15, 0.0]
simulation: {step: 0.001, duration: 20.0}
output: {log_every: 10}
