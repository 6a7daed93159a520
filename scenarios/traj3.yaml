# Thesis Fig 5.4-1: TRAJ3, spiral of the end point through inverse kinematics, heavy set,
# default gains. Thesis: joint 1-2 errors within +-0.0024 rad; joint 3 between -1.5 and -1 mm.
# Starts at full extension; the positive elbow root makes qd2_des jump at t = 4 s.
name: traj3
description: "Fig 5.4-1: TRAJ3, heavy set, default gains"
include: [../configs/scara_heavy.yaml, ../configs/thesis_defaults.yaml]
trajectory:
  type: traj3
  angular_velocity: 1.5707963267948966   # w, rad/s: two circles in 8 s
  z_velocity: 0.1                        # m/s, reversing at the stroke ends
