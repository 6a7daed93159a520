# Thesis Fig 6.3-2: as Fig 6.3-1, but at 1.5 s joint 2 switches to the camera (full
# recovery: the trajectory is kept, gains unchanged). Thesis: the task is completed, with
# spikes in the joint-2 error.
name: fig6_3_2
description: "Fig 6.3-2: TRAJ3, joint-2 sensor fails at 1.5 s, full recovery by vision"
include: fig6_3_1.yaml
recovery:
  policy: full
  trigger: time
  time: 1.5                  # s, the failure time
