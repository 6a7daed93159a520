# Thesis Fig 5.2-6: TRAJ1 without friction.
# Thesis: digitisation effects more visible; mean joint 3 error close to -1 mm.
name: fig5_2_6
description: "Fig 5.2-6: TRAJ1, no friction"
include: traj1.yaml
robot:
  friction_enabled: false
