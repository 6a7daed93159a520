# Thesis Fig 5.5: TRAJ3 with the light mass set and reduced gains.
# Uncertain in the scan: Kp1 = 1600 or 600 ("[1600 600 6000]"); 1600 chosen, 600 is in the
# ambiguity study of docs/reproduction.md.
name: fig5_5
description: "Fig 5.5: TRAJ3, light set"
include: [traj3.yaml, ../configs/scara_light.yaml]
controller:
  kp: [1600, 600, 6000]   # N m/rad, N m/rad, N/m
  kd: [60, 50, 100]       # N m s/rad, N m s/rad, N s/m
