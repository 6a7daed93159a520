# Study: image noise on the canonical example (../ibvs_4points.yaml: free-flying camera, 40 ms,
# lambda = 0.5), IBVS x PBVS x 2.5D. Normal pixel noise on the delivered points, clipped at
# 3 sigma: 4 sigmas x 3 schemes x 10 seeds = 120 runs of at most 1000 control updates.
# Run: vservo-sim sweep scenarios/vs/studies/noise.yaml --out runs/classical_vs/noise
# (scripts/classical_vs_report.py runs it and writes docs/classical-vs.md)
scenario: ../ibvs_4points.yaml
axes:
  - key: cameras.0.noise.sigma    # px
    values: [0, 0.25, 0.5, 1.0]
  - zip:                          # the three schemes (2.5D with the depth from the pose)
      - key: controller.scheme
        values: [ibvs, pbvs, 2.5d]
      - key: controller.depth
        values: [current, current, estimated]
seeds: 10
