# 2.5D visual servo (Malis) on the canonical example: s = (x, y, log(Z/Z*), theta u of
# c*_R_c) of the reference point p1, its depth and the rotation from the estimated pose. The
# image point moves straight to its goal and the rotation is decoupled: every point stays in
# the image.
name: ibvs25d_4points
description: "2.5D, reference point p1, pose from four points, lambda = 0.5"
include: ibvs_4points.yaml
controller:
  scheme: 2.5d
  reference_point: p1
  depth: estimated        # Z of the reference point from the pose estimate
