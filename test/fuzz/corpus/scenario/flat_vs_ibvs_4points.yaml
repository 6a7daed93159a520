name: ibvs_4points
description: IBVS, four points, free-flying camera, lambda = 0.5, L at the current
  features
robot: {type: free_body}
cameras:
- name: cam
  type: pinhole
  size: [640, 480]
  focal_length: [800, 800]
  mount: {frame: body}
scene:
- name: p1
  point: [-0.1, -0.1, 0]
- name: p2
  point: [0.1, -0.1, 0]
- name: p3
  point: [0.1, 0.1, 0]
- name: p4
  point: [-0.1, 0.1, 0]
controller:
  type: visual_servo
  camera: cam
  scheme: ibvs
  interaction: current
  depth: current
  gain: 0.5
  goal:
    translation: [0, 0, 0.75]
  stop: {e_norm: 0.001, iterations: 1000}
initial:
  camera_to_target:
    translation: [0.15, -0.1, 1.0]
    rotation: [0.17453292519943295, -0.17453292519943295, 0.8726646259971648]
simulation: {step: 0.04, duration: 40.0}
output: {log_every: 1}
