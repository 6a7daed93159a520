name: puma560_joints
description: PUMA 560, joint sensors, independent-joint PD, joint-space cosines
robot: {type: urdf, file: configs/puma560.urdf}
controller:
  kp: [2000, 4000, 2000, 50, 50, 5]
  kd: [100, 200, 100, 1, 1, 0.02]
trajectory:
  type: joints
  start: [0, 0.7853981633974483, -0.7853981633974483, 0, 0.7853981633974483, 0]
  amplitude: [0.5, 0.3, -0.4, 0.5, 0.4, 0.5]
  frequency: [1.0, 1.2, 1.5, 2.0, 2.0, 2.5]
simulation: {step: 0.0001, duration: 4.0}
output: {log_every: 10}
