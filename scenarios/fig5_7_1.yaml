# Thesis Fig 5.7-1: TRAJ3 with the dynamic disturbance 50 cos 5t on every joint.
# Uncertain in the scan: Kp1 = 1200 or 11200 (OCR "11200"): the leading "1" is read as the
# scan's rendering of "[" (see fig5_5.yaml), so 1200; 11200 is in the study.
# Thesis: the disturbance dominates the digitisation effects.
name: fig5_7_1
description: "Fig 5.7-1: TRAJ3, disturbance 50 cos 5t"
include: traj3.yaml
controller:
  kp: [1200, 1600, 40000]    # N m/rad, N m/rad, N/m
  kd: [50, 80, 200]          # N m s/rad, N m s/rad, N s/m
errors:
  disturbance:
    amplitude: [50, 50, 50]  # N m, N m, N
    frequency: [5, 5, 5]     # rad/s
