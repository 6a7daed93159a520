# Thesis Fig 5.3: TRAJ2 (harmonic), heavy set, default gains.
# Thesis: more fluctuation than TRAJ1; milder start.
name: fig5_3
description: "Fig 5.3: TRAJ2, no error input"
include: traj2.yaml
