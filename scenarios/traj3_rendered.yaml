# TRAJ3 (Fig 5.4-1) measured from rendered camera images instead of the analytic projection:
# both cameras' images are drawn at 1 kHz and the marks found from their pixels (threshold,
# grey-level moments, sub-pixel). See docs/camera-images.md.
name: traj3_rendered
description: "TRAJ3 with rendered 1 kHz cameras"
include: traj3.yaml
cameras:
  measurement: rendered
  overhead:
    frame_rate: 1000     # Hz
  side:
    frame_rate: 1000     # Hz
  render:
    overhead_size: [2048, 2048]   # px
    side_size: [256, 2048]        # px
    marker_radius: 0.015          # m
    blur: 0.0                     # px
    pixel_noise: 0.0              # grey levels
