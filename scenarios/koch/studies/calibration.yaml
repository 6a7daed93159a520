# The hand-eye calibration: the true camera mount turned at random per axis (rad, from the seed) and not shifted (error.random.translation 0).
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/calibration.yaml --out runs/koch/studies/calibration
scenario: ../grasp.yaml
axes:
  - key: cameras.0.error.random.rotation
    values: [0, 0.005, 0.01, 0.02, 0.04]
seeds: 20
