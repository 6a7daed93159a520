# puma_ibvs_4points.yaml with a computed-torque inner loop: each joint's velocity error made to
# obey d(e_v)/dt = -kv e_v - ki integral(e_v) through the nominal robot's M(q) and b(q, qd),
# instead of the PI with gravity fed forward (docs/control-laws.md).
name: puma_ibvs_4points_ct
description: "IBVS, four points, PUMA 560 eye-in-hand, computed-torque inner loop"
include: puma_ibvs_4points.yaml
controller:
  inner:
    type: computed_torque
    kv: [40, 40, 40, 40, 40, 40]          # 1/s
    ki: [400, 400, 400, 400, 400, 400]    # 1/s^2
    gravity: true
