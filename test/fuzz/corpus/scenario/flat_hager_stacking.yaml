name: hager_stacking
description: 'Hager 1997 V-D.3: stacking one disk on another, rigid link of three
  line-to-point skills, 7 Hz'
robot: {type: free_body}
stereo_rig:
  fixation: [0.5, 0.0, 0.1]
  direction: [1, 0, 0]
  up: [0, 0, 1]
  distance: 0.8
  baseline: 0.3
  size: [768, 493]
  focal_length: [1250, 1250]
  frame_rate: 7
  digitise: true
  noise: {sigma: 0.2}
  error:
    random: {rotation: 0.0175, translation: 0.01}
scene:
- name: A
  point: [0, 0, 0]
  frame: body
- name: B
  point: [0.09, 0, 0]
  frame: body
- name: C
  point: [0, 0.09, 0]
  frame: body
- name: P
  point: [0, 0, 0]
  pose:
    translation: [0.5, 0, 0.1]
    rotation: [0.501966, -0.681849, -0.182701]
- name: S
  point: [0.09, 0, 0]
  pose:
    translation: [0.5, 0, 0.1]
    rotation: [0.501966, -0.681849, -0.182701]
- name: T
  point: [0, 0.09, 0]
  pose:
    translation: [0.5, 0, 0.1]
    rotation: [0.501966, -0.681849, -0.182701]
controller:
  type: stereo_skill
  skills:
  - type: rigid_link
    name: stack
    tool:
    - [A, B]
    - [A, C]
    target: [P, S, T]
  centre: A
  gain: 0.8
  delay: 0.18
  max_speed: 0.08
  stop: {e_norm: 0.001, at_convergence: false}
initial:
  q: [0.48, 0.02, 0.12, 0.6, -0.6, -0.1]
simulation: {step: 0.001, duration: 15.0}
output: {log_every: 10}
