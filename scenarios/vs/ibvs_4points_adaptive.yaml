# The canonical IBVS (ibvs_4points.yaml) with ViSP's adaptive gain vpAdaptiveGain(4, 0.4, 30):
# lambda(x) = 3.6 exp(-30 x / 3.6) + 0.4, x = |e|_inf: slow far from the goal, fast near it.
name: ibvs_4points_adaptive
description: "IBVS, four points, adaptive gain lambda(0) = 4, lambda(inf) = 0.4, slope 30"
include: ibvs_4points.yaml
controller:
  gain:
    at_zero: 4.0          # 1/s
    at_infinity: 0.4      # 1/s
    slope_at_zero: 30.0   # 1/s per unit of |e|_inf
