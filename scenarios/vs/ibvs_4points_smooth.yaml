# The canonical IBVS (ibvs_4points.yaml) with a smooth start (ViSP's computeControlLaw(t)):
# v = -lambda (L+ e - exp(-mu (t - t0)) L+(0) e(0)), so the twist starts from zero.
name: ibvs_4points_smooth
description: "IBVS, four points, lambda = 0.5, smooth start mu = 4 1/s"
include: ibvs_4points.yaml
controller:
  smooth_start: 4.0       # mu, 1/s
