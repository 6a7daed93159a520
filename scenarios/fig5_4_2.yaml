# Thesis Fig 5.4-2: TRAJ3 with adjusted gains.
# Thesis: smaller errors than Fig 5.4-1; joint 3 errors multiples of 0.5 mm.
name: fig5_4_2
description: "Fig 5.4-2: TRAJ3, adjusted gains"
include: traj3.yaml
controller:
  kp: [20000, 5000, 20000]   # N m/rad, N m/rad, N/m
  kd: [100, 150, 500]        # N m s/rad, N m s/rad, N s/m
