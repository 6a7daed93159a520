name: puma_lines_noise
description: 'Thesis 6.3: PUMA 560, line-segment marks, digitised, 0.5 px image noise'
robot:
  type: urdf
  file: configs/puma560.urdf
  lock: {joint4: 0, joint5: 0, joint6: 0}
vision:
  type: puma_lines
  camera:
    height: 2.5
    focal_length: 2200
    size: [2048, 2048]
    digitise: true
  mark_length: 0.1
  noise: {sigma: 0.1667, max: 0.5}
controller:
  kp: [2000, 4000, 2000]
  kd: [100, 200, 100]
trajectory:
  type: joints
  start: [0, 0.5, -0.5]
  amplitude: [0.6, 0.3, -0.4]
  frequency: [0.8, 1.0, 1.2]
simulation: {step: 0.0001, duration: 6.0}
output: {log_every: 10}
