# E3, Fig. 3: the point-to-point motion from a fixed start for several gains (paper: well
# behaved up to 3.0, slightly underdamped at 4.0, clearly at 5.0), digitised images, 27 Hz,
# 0.079 s from image to motion, 8 cm/s at most. The traces are the figure.
# Run: vservo-sim sweep scenarios/hager/studies/e3_gains.yaml --keep-traces --out runs/hager/e3
scenario: ../point_to_point.yaml
axes:
  - key: controller.gain
    values: [1.0, 2.0, 3.0, 4.0, 5.0]
