name: puma_pbvs_4points
description: PBVS, pose from four digitised points, PUMA 560 eye-in-hand with dynamics
robot: {type: urdf, file: configs/puma560.urdf}
cameras:
- name: cam
  type: pinhole
  size: [640, 480]
  focal_length: [800, 800]
  mount: {frame: tool}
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
controller:
  type: visual_servo
  camera: cam
  scheme: pbvs
  interaction: current
  depth: current
  gain: 0.5
  goal:
    translation: [0, 0, 0.75]
  stop: {e_norm: 0.003, iterations: 900}
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]
    ki: [1000, 2000, 1000, 10, 10, 0.2]
    gravity: true
  translation: desired_to_current
limits:
  torque:
    enabled: true
    max: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
initial:
  q: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]
  camera_to_target:
    translation: [0.15, -0.1, 1.0]
    rotation: [0.17453292519943295, -0.17453292519943295, 0.8726646259971648]
simulation: {step: 0.0005, duration: 30.0}
output: {log_every: 20}
