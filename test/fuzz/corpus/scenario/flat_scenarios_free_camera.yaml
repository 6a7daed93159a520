name: free_camera
description: free-flying camera, Cartesian velocity law on its pose, four points seen
  by a pinhole camera
robot: {type: free_body}
controller: {type: cartesian_velocity, frame: body, task: pose, gain: 1.0}
trajectory:
  type: joints
  start: [0, 0, -0.75, 0, 0, 0]
  amplitude: [0, 0, 0, 0, 0, 0]
initial:
  q: [0.15, -0.1, -1.1, 0.15, -0.15, 0.6]
cameras:
- name: cam
  type: pinhole
  size: [640, 480]
  focal_length: [800, 800]
  mount: {frame: body}
  frame_rate: 30
  latency: 1
  digitise: true
scene:
- name: p1
  point: [-0.1, -0.1, 0]
- name: p2
  point: [0.1, -0.1, 0]
- name: p3
  point: [0.1, 0.1, 0]
- name: p4
  point: [-0.1, 0.1, 0]
simulation: {step: 0.001, duration: 6.0}
output: {log_every: 10}
