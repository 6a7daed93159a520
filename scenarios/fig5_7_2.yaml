# Thesis Fig 5.7-2: TRAJ3, light set, dynamic disturbance 5 cos 5t.
# Uncertain in the scan: Kp1 = 160 or 1600: the leading "1" is read as the scan's "[" (see
# fig5_5.yaml), so 160; 1600 is in the study.
name: fig5_7_2
description: "Fig 5.7-2: TRAJ3, light set, disturbance 5 cos 5t"
include: [traj3.yaml, ../configs/scara_light.yaml]
controller:
  kp: [160, 1600, 6000]    # N m/rad, N m/rad, N/m
  kd: [50, 50, 100]        # N m s/rad, N m s/rad, N s/m
errors:
  disturbance:
    amplitude: [5, 5, 5]   # N m, N m, N
    frequency: [5, 5, 5]   # rad/s
