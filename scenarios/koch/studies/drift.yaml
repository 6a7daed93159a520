# Tracker drift: each track's random walk (px per square root of a second).
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/drift.yaml --out runs/koch/studies/drift
scenario: ../grasp.yaml
axes:
  - key: tracker.drift
    values: [0, 0.2, 0.5, 1, 2, 4]
seeds: 20
