# E4, Fig. 4: point-to-point + point-to-line at 9.5 Hz for several gains (paper: overdamped up
# to 1.7 predicted; 1.5 good, 2.0 minor oscillation, 3.0 clear oscillation; alignment within
# 1 degree). The traces are the figure.
# Run: vservo-sim sweep scenarios/hager/studies/e4_gains.yaml --keep-traces --out runs/hager/e4
scenario: ../positioned_alignment.yaml
axes:
  - key: controller.gain
    values: [1.0, 1.5, 2.0, 3.0]
