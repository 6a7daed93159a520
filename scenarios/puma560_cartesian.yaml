# The PUMA 560 of configs/puma560.urdf (KDL dynamics) under the Cartesian velocity law: the
# tool frame driven to the pose the joint-space cosine gives it (nominal forward kinematics),
# qd_ref = J^+ (v_des + gain err) through the nominal Jacobian, tracked by the inner joint
# loop (velocity PI with the nominal gravity fed forward) through the dynamics. The joints
# are measured by ideal sensors. Two cameras watch: one eye-in-hand on the tool (looking
# forward along the tool's z axis at four points on a wall 0.87 m ahead), one fixed 1.5 m above
# the tool looking down at a mark on it; both 640 x 480, f = 800 px, digitised, 30 Hz with one
# frame of latency. Their images go to the CSV (hand_wN_*, top_mark_*), with visibility.
name: puma560_cartesian
description: "PUMA 560, Cartesian velocity law with inner joint loop, eye-in-hand and fixed cameras"
robot:
  type: urdf
  file: ../configs/puma560.urdf
controller:
  type: cartesian_velocity
  frame: tool
  task: pose
  gain: 10.0                                 # 1/s
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]          # N m s/rad
    ki: [1000, 2000, 1000, 10, 10, 0.2]      # N m/rad
    gravity: true
trajectory:
  type: joints
  start: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]  # rad
  amplitude: [0.05, 0.03, -0.03, 0.05, 0.03, 0.2]                                    # rad
  frequency: [1.0, 1.2, 1.5, 2.0, 2.0, 2.5]                                          # rad/s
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
    mount:                                   # 1.5 m above the tool's start, looking down
      pose: {translation: [0.3256, -0.1501, 2.237], rotation: [3.141592653589793, 0, 0]}
    frame_rate: 30
    latency: 1
    digitise: true
scene:
  - {name: w1, point: [1.2, -0.15, 0.637]}
  - {name: w2, point: [1.2, 0.05, 0.637]}
  - {name: w3, point: [1.2, 0.05, 0.837]}
  - {name: w4, point: [1.2, -0.15, 0.837]}
  - {name: mark, frame: tool, point: [0, 0, 0.05]}
simulation:
  step: 1.0e-4
  duration: 4.0
output:
  log_every: 10
