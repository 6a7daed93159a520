# The stacking task over 20 seeded trials: each seed draws the true cameras' calibration errors
# (and the trackers' noise); the success criterion is in docs/hager1997.md.
# Run: vservo-sim sweep scenarios/hager/studies/e_stacking.yaml --out runs/hager/stacking
scenario: ../stacking.yaml
axes:
  - key: controller.gain
    values: [0.8]
seeds: 20
