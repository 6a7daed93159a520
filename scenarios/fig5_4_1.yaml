# Thesis Fig 5.4-1: TRAJ3 (spiral), heavy set, default gains.
# Thesis: joint 1-2 errors within +-0.0024 rad; joint 3 between -1.5 and -1 mm.
name: fig5_4_1
description: "Fig 5.4-1: TRAJ3, no error input"
include: traj3.yaml
