# Thesis Fig 6.3-1: TRAJ3 on joint sensors; the joint-2 sensor stops answering at 1.5 s and
# the controller keeps using it (no recovery). Thesis: control of the robot is lost.
# Uncertain in the scan: Kd1 = 10 or 100. The scan prints "[IO 150 5001'": here the bracket
# survived and "IO" is "10", so 10 (100 tracks as well: see docs/reproduction.md).
name: fig6_3_1
description: "Fig 6.3-1: TRAJ3, joint-2 sensor fails at 1.5 s, no recovery"
include: traj3.yaml
controller:
  kp: [20000, 5000, 20000]   # N m/rad, N m/rad, N/m
  kd: [10, 150, 500]         # N m s/rad, N m s/rad, N s/m
sensors:
  source: [sensor, sensor, sensor]   # joint space before the failure
faults:
  - joint: 2
    time: 1.5                # s
    mode: silent             # no answer: the controller keeps the last reading
recovery:
  policy: none
