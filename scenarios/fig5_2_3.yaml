# Thesis Figs 5.2-3/5.2-4: TRAJ1 as Fig 5.2-1 with the step 0.08 ms.
# Thesis: the digitisation spikes disappear except the initial ones.
name: fig5_2_3
description: "Figs 5.2-3/4: TRAJ1, step 0.08 ms"
include: traj1.yaml
simulation:
  step: 8.0e-5      # s
output:
  log_every: 10     # 100 000 steps -> 10 000 rows
