# Beyond the thesis: Fig 6.4-2 with the failure found by the fault detector.
name: fig6_4_2_detected
description: "Fig 6.4-2 with fault detection: joint-2 sensor freezes at 2.5 s"
include: fig6_4_2.yaml
faults:
  - joint: 2
    time: 2.5                 # s
    mode: freeze
detection:
  enabled: true
  samples: 3
recovery:
  trigger: detection
