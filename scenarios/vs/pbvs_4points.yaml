# Position-based visual servo on the canonical example (ibvs_4points.yaml's camera, target,
# start and goal): the target's pose is estimated from the four points' images (Gauss-Newton
# on the reprojection error, the nominal intrinsics), and s = (c*_t_c, theta u of c*_R_c),
# s* = 0, v = -lambda L+ e: the camera's origin moves along the straight line to the goal.
name: pbvs_4points
description: "PBVS, pose from four points, s = (c*t_c, theta-u), lambda = 0.5"
include: ibvs_4points.yaml
controller:
  scheme: pbvs
  translation: desired_to_current   # s = c*_t_c (camera_to_target: s = c_t_o)
  stop:
    e_norm: 1.0e-3        # |e| in m and rad
