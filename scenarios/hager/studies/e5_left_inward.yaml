# E5: calibration sensitivity at k = 2 (27 Hz, 0.079 s): the true left camera turned inward
# while the calibration stays (paper: observably underdamped after 7 degrees), 0 to 14 degrees
# in steps of 0.25 degree, a 1 mm step as the "jostled target", analog images.
# Run: vservo-sim sweep scenarios/hager/studies/e5_left_inward.yaml --out runs/hager/e5_left
scenario: ../point_to_point.yaml
set:
  - stereo_rig.digitise=false
  - initial.q=[0.4994, 0.0006, 0.1006, 0, 0, 0]
  - simulation.step=0.0001
  - simulation.duration=8
axes:
  - key: stereo_rig.error.left_rotation     # rad, + inward
    range: [0.0, 0.2443, 0.004363323129985824]
