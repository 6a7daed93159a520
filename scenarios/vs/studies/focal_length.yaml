# Study: a focal length calibration error on the canonical example (../ibvs_4points.yaml): the
# true camera's fx and fy both offset (px; nominal 800 px, the law uses the nominal), from
# -10 % to +10 %, IBVS x PBVS x 2.5D: 5 x 3 = 15 runs (no random input).
# Run: vservo-sim sweep scenarios/vs/studies/focal_length.yaml --out runs/classical_vs/focal_length
scenario: ../ibvs_4points.yaml
axes:
  - zip:
      - key: cameras.0.error.fx   # px
        values: [-80, -40, 0, 40, 80]
      - key: cameras.0.error.fy   # px
        values: [-80, -40, 0, 40, 80]
  - zip:                          # the three schemes (2.5D with the depth from the pose)
      - key: controller.scheme
        values: [ibvs, pbvs, 2.5d]
      - key: controller.depth
        values: [current, current, estimated]
seeds: 1
