# Thesis Fig 5.2-5: TRAJ1 with a coarser overhead camera, 2 mm per pixel.
# Thesis: more spikes in acceleration and torque than Fig 5.2-2.
name: fig5_2_5
description: "Fig 5.2-5: TRAJ1, overhead camera 0.002 m/px"
include: traj1.yaml
cameras:
  overhead:
    pixel_size: 0.002   # m/px
