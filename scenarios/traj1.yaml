# Thesis Fig 5.2-1/2: TRAJ1, constant joint velocities, heavy set, default gains, no error input.
# Thesis: joint 1-2 errors < 0.003 rad; joint 3 error between -1.5 and -1 mm.
name: traj1
description: "Fig 5.2-1: TRAJ1, heavy set, default gains, dt = 0.1 ms, 8 s"
include: [../configs/scara_heavy.yaml, ../configs/thesis_defaults.yaml]
trajectory:
  type: traj1
  joint_velocity: [1.0, 1.0, 0.1]   # w1, w2 (rad/s), v3 (m/s); q3 reverses at the stroke ends
