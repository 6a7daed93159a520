# Study: focal-length error: the true fx and fy offset by this (px; nominal 800).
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
  - zip:                    # the two focal lengths together
      - {key: cameras.0.error.fx, values: [-80, -40, 0, 40, 80]}
      - {key: cameras.0.error.fy, values: [-80, -40, 0, 40, 80]}
seeds: 1
