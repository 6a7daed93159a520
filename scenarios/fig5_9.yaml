# Thesis Figs 5.9-1/5.9-2: TRAJ3, light set (as Fig 5.5), link-length errors.
# Thesis: joint 3 error about -1 to -0.5 mm.
name: fig5_9
description: "Figs 5.9-1/2: TRAJ3, light set, link-length error"
include: fig5_5.yaml
seed: 1
errors:
  link_length:
    enabled: true
    max: 0.002            # m
