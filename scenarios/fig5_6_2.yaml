# Thesis Fig 5.6-2: TRAJ3 with the light set (as Fig 5.5) and random image coordinate error.
name: fig5_6_2
description: "Fig 5.6-2: TRAJ3, light set, image coordinate error"
include: fig5_5.yaml
seed: 1
errors:
  image_noise:
    enabled: true
    unit: px
    max: 0.5            # px
