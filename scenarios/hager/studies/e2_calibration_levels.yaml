# E2, the calibration error's size: the skill's error against the position-based comparator's
# as the random calibration error grows (rotation sigma 0.5 to 4 degrees per axis, shift
# sigma 0.5 to 4 cm), 20 seeds each.
# Run: vservo-sim sweep scenarios/hager/studies/e2_calibration_levels.yaml --out runs/hager/e2_levels
scenario: ../point_to_point.yaml
set:
  - scene.1.jitter=0.005
  - simulation.duration=6
axes:
  - zip:
      - key: stereo_rig.error.random.rotation       # rad, per axis
        values: [0.0087, 0.0175, 0.035, 0.07]
      - key: stereo_rig.error.random.translation    # m, per axis
        values: [0.005, 0.01, 0.02, 0.04]
  - key: controller.feedback
    values: [image, position]
seeds: 20
