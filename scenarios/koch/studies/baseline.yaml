# The sideways move's baseline b (m): Z = b f / d, so the initial estimate's error goes as 1 / b.
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/baseline.yaml --out runs/koch/studies/baseline
scenario: ../grasp.yaml
axes:
  - key: controller.phases.1.baseline
    values: [0.01, 0.02, 0.03, 0.05, 0.08]
seeds: 20
