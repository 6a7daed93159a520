# E5: the right camera moved toward the left (the true baseline shorter than the calibrated
# 30 cm) at k = 2 (paper: predicted underdamped at 18 cm, observed at 16 cm), 30 cm down to
# 8 cm in steps of 0.5 cm, the 1 mm step, analog images.
# Run: vservo-sim sweep scenarios/hager/studies/e5_baseline.yaml --out runs/hager/e5_baseline
scenario: ../point_to_point.yaml
set:
  - stereo_rig.digitise=false
  - initial.q=[0.4994, 0.0006, 0.1006, 0, 0, 0]
  - simulation.step=0.0001
  - simulation.duration=8
axes:
  - key: stereo_rig.error.baseline     # m: the true baseline 0.30 + this
    range: [-0.22, 0.0, 0.005]
