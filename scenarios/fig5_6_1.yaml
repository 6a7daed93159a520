# Thesis Fig 5.6-1: TRAJ3 (as Fig 5.4-1) with random image coordinate error.
# Noise: normal, "maximum 0.5 mm/pixel": read as max 0.5 px, sigma = max / 3, clipped, on
# every measured coordinate before digitisation (the object-space reading is in the study).
# Thesis: more digital noise on the output curves.
name: fig5_6_1
description: "Fig 5.6-1: TRAJ3, image coordinate error"
include: traj3.yaml
seed: 1
errors:
  image_noise:
    enabled: true
    unit: px
    max: 0.5            # px
