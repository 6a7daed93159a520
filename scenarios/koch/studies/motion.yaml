# Joint motion: Koch's inverse kinematics (the hand's pose a period ahead) against the differential law through the Jacobian.
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/motion.yaml --out runs/koch/studies/motion
scenario: ../grasp.yaml
axes:
  - key: controller.motion
    values: [inverse_kinematics, jacobian]
seeds: 20
