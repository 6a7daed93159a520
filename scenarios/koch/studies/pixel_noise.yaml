# Pixel noise: the camera's localisation noise sigma (px, clipped at 3 sigma).
# Each level over 20 seeds of scenarios/koch/grasp.yaml (the box, its start pose; every other
# error source at its default): the 3-D error, the estimate's errors and the failures per level
# (docs/koch2010.md#error-sources).
# Run: vservo-sim sweep scenarios/koch/studies/pixel_noise.yaml --out runs/koch/studies/pixel_noise
scenario: ../grasp.yaml
axes:
  - key: cameras.0.noise.sigma
    values: [0, 0.5, 1, 2, 4]
seeds: 20
