# Study: camera-to-end-effector rotation error: the true mount turned about the camera's y axis (rad).
# Against the final pose error and the convergence time, for each
# scheme (IBVS, PBVS, 2.5D) on the PUMA 560 (../puma_ibvs_4points.yaml: dynamics, 30 Hz
# digitised camera, one frame of latency). The runs go on to 20 s after converging, so the
# final errors are measured where the loop settles. docs/classical-vs.md.
scenario: ../puma_ibvs_4points.yaml
set:
  - controller.stop.at_convergence=false
  - simulation.duration=20
  - controller.depth=estimated       # every scheme takes its depths from the pose estimate
axes:
  - {key: controller.scheme, values: [ibvs, pbvs, 2.5d]}
  - key: cameras.0.error.mount.rotation     # theta-u, rad: about the camera's y axis
    values: [[0, -0.1, 0], [0, -0.05, 0], [0, 0, 0], [0, 0.05, 0], [0, 0.1, 0]]
seeds: 1
