# Thesis Fig 5.11-1: TRAJ1 with torque/force limits 100 N m, 100 N m, 100 N.
# Thesis: about 2.5 s to converge; max errors 0.02 rad (joint 1), 0.008 rad (joint 2) at the
# start.
name: fig5_11_1
description: "Fig 5.11-1: TRAJ1, torque limits"
include: traj1.yaml
limits:
  torque:
    enabled: true
    max: [100, 100, 100]   # N m, N m, N
