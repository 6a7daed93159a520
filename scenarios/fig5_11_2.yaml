# Thesis Fig 5.11-2: TRAJ1 with torque limits and adjusted gains.
# Thesis: joint 1 converges in 1-1.5 s, then stays within +-0.003 rad.
name: fig5_11_2
description: "Fig 5.11-2: TRAJ1, torque limits, adjusted gains"
include: fig5_11_1.yaml
controller:
  kp: [50000, 20000, 25000]   # N m/rad, N m/rad, N/m
  kd: [150, 150, 300]         # N m s/rad, N m s/rad, N s/m
