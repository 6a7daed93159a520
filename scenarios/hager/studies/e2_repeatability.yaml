# E2: point-to-point repeatability under calibration errors of a few degrees and centimetres
# (paper: typically under 1 mm, "independent of the fidelity of the calibration"), against a
# position-based controller on the same trials (the target triangulated with the nominal
# calibration, the tool where the robot's kinematics put it: its error is the calibration's).
# 100 seeds, each a random turn (1 degree per axis, clipped at 3 sigma) and shift (1 cm per
# axis) of each true camera ("placing the cameras by hand ... typically orients them within
# a few degrees of their nominal positions") and a random target placement.
# Run: vservo-sim sweep scenarios/hager/studies/e2_repeatability.yaml --out runs/hager/e2
scenario: ../point_to_point.yaml
set:
  - stereo_rig.error.random.rotation=0.0175
  - stereo_rig.error.random.translation=0.01
  - scene.1.jitter=0.005
  - simulation.duration=6
axes:
  - key: controller.feedback
    values: [image, position]
seeds: 100
