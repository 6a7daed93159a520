# Thesis Fig 5.10: a fast TRAJ3 (w = 1.5 pi rad/s, z at 1 m/s) with joint velocity limits.
# Joint 3's limit (1.5 m/s) is a choice: unreadable in the scan.
# Thesis: errors much larger; speed raises the digitisation error.
name: fig5_10
description: "Fig 5.10: fast TRAJ3, velocity limits"
include: traj3.yaml
trajectory:
  angular_velocity: 4.71238898038469   # 1.5 pi rad/s
  z_velocity: 1.0                      # m/s
controller:
  kp: [15000, 15000, 20000]   # N m/rad, N m/rad, N/m
  kd: [10, 10, 100]           # N m s/rad, N m s/rad, N s/m
limits:
  velocity:
    enabled: true
    max: [6, 6, 1.5]          # rad/s, rad/s, m/s
