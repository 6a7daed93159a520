# Thesis Fig 6.4-1: TRAJ1 at 4 rad/s on joint sensors; the joint-2 sensor fails at 2.5 s and
# every joint is told to stop at once (desired velocity zero, hold position), without the
# failed sensor being replaced. Thesis: the robot cannot stop smoothly at this speed.
name: fig6_4_1
description: "Fig 6.4-1: fast TRAJ1, joint-2 sensor fails at 2.5 s, immediate stop"
include: traj1.yaml
trajectory:
  joint_velocity: [4.0, 4.0, 0.1]   # rad/s, rad/s, m/s
controller:
  kp: [30000, 35000, 70000]   # N m/rad, N m/rad, N/m
  kd: [200, 200, 500]         # N m s/rad, N m s/rad, N s/m
sensors:
  source: [sensor, sensor, sensor]
faults:
  - joint: 2
    time: 2.5                 # s
    mode: silent
recovery:
  policy: stop
  trigger: time
  time: 2.5                   # s
  stop_uses_camera: false     # "stop without the sensor"
