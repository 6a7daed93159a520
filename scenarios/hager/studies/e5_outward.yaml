# E5: both cameras turned outward (paper: left 12.5, right 14.5 degrees with no observable
# instability; the target then near the field of view's edge), and the baseline 60 cm (paper:
# no apparent effect; here the right camera moved 30 cm out and turned 18.7 degrees further in
# to see the target again, the calibration unchanged), at k = 2, with the 1 mm step, analog
# images; the nominal rig for reference.
# Run: vservo-sim sweep scenarios/hager/studies/e5_outward.yaml --out runs/hager/e5_outward
scenario: ../point_to_point.yaml
set:
  - stereo_rig.digitise=false
  - initial.q=[0.4994, 0.0006, 0.1006, 0, 0, 0]
  - simulation.step=0.0001
  - simulation.duration=8
axes:
  - zip:
      - key: stereo_rig.error.left_rotation    # rad (- outward)
        values: [0.0, -0.2182, 0.0]
      - key: stereo_rig.error.right_rotation
        values: [0.0, -0.2531, 0.3272]
      - key: stereo_rig.error.baseline         # m
        values: [0.0, 0.0, 0.30]
