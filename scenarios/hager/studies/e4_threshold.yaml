# E4, where underdamping begins at 9.5 Hz with the 0.1467 s delay: a small step of the tool's
# corner and a small turn, analog images, the gain in steps of 0.02.
# Run: vservo-sim sweep scenarios/hager/studies/e4_threshold.yaml --out runs/hager/e4_threshold
scenario: ../positioned_alignment.yaml
set:
  - stereo_rig.digitise=false
  - initial.q=[0.4994, 0.0006, 0.1006, 0.001, -0.001, 0.001]
  - simulation.step=0.0001
  - simulation.duration=15
axes:
  - key: controller.gain
    range: [1.0, 3.0, 0.02]
