# Thesis Fig 5.3: TRAJ2, harmonic joint motion, heavy set, default gains.
# Thesis: more fluctuation than TRAJ1, milder start.
name: traj2
description: "Fig 5.3: TRAJ2, heavy set, default gains"
include: [../configs/scara_heavy.yaml, ../configs/thesis_defaults.yaml]
trajectory:
  type: traj2
  peak_velocity: [1.0, 1.0, 0.1]    # w1, w2 (rad/s), v3 (m/s): A_i = w_i / n_i
  frequency: [1.0, 1.0, 1.0]        # n1, n2, n3, rad/s (choice: the thesis varies them)
  center3: 0.1                      # d3, m: q3 swings over the 0-0.2 m stroke
