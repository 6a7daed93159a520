# Thesis Fig 6.4-2: as Fig 6.4-1, but joint 2 switches to the camera and every joint's
# desired velocity decays harmonically (TRAJ2's form) from its value at 2.5 s to zero; a joint
# below 0.001 rad/s (m/s) is stopped and held. Thesis: a smooth harmonic stop.
name: fig6_4_2
description: "Fig 6.4-2: fast TRAJ1, joint-2 sensor fails at 2.5 s, partial recovery"
include: fig6_4_1.yaml
recovery:
  policy: partial
  trigger: time
  time: 2.5                       # s
  decel_time: 1.0                 # s from the switch to standstill (a choice)
  stop_speed: [0.001, 0.001, 0.001]   # rad/s, rad/s, m/s
