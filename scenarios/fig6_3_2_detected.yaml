# Beyond the thesis: Fig 6.3-2 with the failure found by the simulator's fault detector
# (sensor vs camera residual) instead of being announced. The sensor freezes: its reading
# looks valid, only the disagreement with the camera gives it away.
name: fig6_3_2_detected
description: "Fig 6.3-2 with fault detection: joint-2 sensor freezes at 1.5 s"
include: fig6_3_1.yaml
faults:
  - joint: 2
    time: 1.5                # s
    mode: freeze
detection:
  enabled: true
  samples: 3                 # consecutive samples above the threshold
recovery:
  policy: full
  trigger: detection
