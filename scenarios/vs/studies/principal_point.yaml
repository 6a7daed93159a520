# Study: a principal point calibration error on the canonical example (../ibvs_4points.yaml):
# the true camera's cx and cy both offset (px; nominal (320, 240)), IBVS x PBVS x 2.5D:
# 5 x 3 = 15 runs (no random input).
# Run: vservo-sim sweep scenarios/vs/studies/principal_point.yaml --out runs/classical_vs/principal_point
scenario: ../ibvs_4points.yaml
axes:
  - zip:
      - key: cameras.0.error.cx   # px
        values: [-20, -10, 0, 10, 20]
      - key: cameras.0.error.cy   # px
        values: [-20, -10, 0, 10, 20]
  - zip:                          # the three schemes (2.5D with the depth from the pose)
      - key: controller.scheme
        values: [ibvs, pbvs, 2.5d]
      - key: controller.depth
        values: [current, current, estimated]
seeds: 1
