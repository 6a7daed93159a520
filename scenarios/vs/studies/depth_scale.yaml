# Study: a wrong depth in the law (controller.depth_scale multiplies the depth the law uses:
# IBVS's interaction matrix, 2.5D's reference depth) on the canonical example
# (../ibvs_4points.yaml), IBVS x PBVS x 2.5D: 5 scales x 3 schemes = 15 runs (no random input).
# Run: vservo-sim sweep scenarios/vs/studies/depth_scale.yaml --out runs/classical_vs/depth_scale
scenario: ../ibvs_4points.yaml
axes:
  - key: controller.depth_scale
    values: [0.5, 0.75, 1.0, 1.5, 2.0]
  - zip:                          # the three schemes (2.5D with the depth from the pose)
      - key: controller.scheme
        values: [ibvs, pbvs, 2.5d]
      - key: controller.depth
        values: [current, current, estimated]
seeds: 1
