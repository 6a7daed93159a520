# The screwdriver task over 20 seeded trials: each seed draws the true cameras' calibration errors
# (and the trackers' noise); the success criterion is in docs/hager1997.md.
# Run: vservo-sim sweep scenarios/hager/studies/e_screwdriver.yaml --out runs/hager/screwdriver
scenario: ../screwdriver.yaml
axes:
  - key: controller.gain
    values: [1.0]
seeds: 20
