# The approach's sinusoidal excitation: its amplitude per metre of distance left (at most 5 cm); 0 is a straight approach.
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/excitation.yaml --out runs/koch/studies/excitation
scenario: ../grasp.yaml
axes:
  - key: controller.phases.2.excitation.gain
    values: [0, 0.1, 0.25, 0.5, 1.0]
seeds: 20
