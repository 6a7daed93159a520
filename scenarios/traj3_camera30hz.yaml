# TRAJ3 with 30 Hz cameras and one frame in flight (analytic measurement). The thesis' default
# gains are unstable here (joint 3 diverges at 0.77 s: its 89 rad/s natural frequency is beyond
# what a 30 Hz, 1-frame-late measurement can hold); these reduced gains are stable. See
# docs/camera-images.md for the gain search.
name: traj3_camera30hz
description: "TRAJ3, 30 Hz cameras with 1 frame latency, reduced gains"
include: traj3.yaml
cameras:
  overhead:
    frame_rate: 30       # Hz
    latency: 1           # frames
  side:
    frame_rate: 30       # Hz
    latency: 1           # frames
controller:
  kp: [1000, 800, 2000]   # N m/rad, N m/rad, N/m
  kd: [100, 100, 200]     # N m s/rad, N m s/rad, N s/m
