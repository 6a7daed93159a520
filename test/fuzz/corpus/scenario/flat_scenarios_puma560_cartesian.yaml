name: puma560_cartesian
description: PUMA 560, Cartesian velocity law with inner joint loop, eye-in-hand and
  fixed cameras
robot: {type: urdf, file: configs/puma560.urdf}
controller:
  type: cartesian_velocity
  frame: tool
  task: pose
  gain: 10.0
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]
    ki: [1000, 2000, 1000, 10, 10, 0.2]
    gravity: true
trajectory:
  type: joints
  start: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]
  amplitude: [0.05, 0.03, -0.03, 0.05, 0.03, 0.2]
  frequency: [1.0, 1.2, 1.5, 2.0, 2.0, 2.5]
cameras:
- name: hand
  size: [640, 480]
  focal_length: [800, 800]
  mount: {frame: tool}
  frame_rate: 30
  latency: 1
  digitise: true
- name: top
  size: [640, 480]
  focal_length: [800, 800]
  mount:
    pose:
      translation: [0.3256, -0.1501, 2.237]
      rotation: [3.141592653589793, 0, 0]
  frame_rate: 30
  latency: 1
  digitise: true
scene:
- name: w1
  point: [1.2, -0.15, 0.637]
- name: w2
  point: [1.2, 0.05, 0.637]
- name: w3
  point: [1.2, 0.05, 0.837]
- name: w4
  point: [1.2, -0.15, 0.837]
- name: mark
  frame: tool
  point: [0, 0, 0.05]
simulation: {step: 0.0001, duration: 4.0}
output: {log_every: 10}
