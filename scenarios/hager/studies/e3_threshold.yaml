# E3, where underdamping begins: a 1 mm step (small enough that the speed limit and the
# perspective's curvature stay out of it), analog images, the gain in steps of 0.02; a run is
# underdamped when its task error swings past the goal (overshoot > 0). The paper predicted
# 3.18 from e(n+1) = e(n) - t k e(n-1) with t = 0.079 s; the sampled loop with the delay split
# into periods (vservo.analysis.hager.critical_gain) predicts 3.76.
# Run: vservo-sim sweep scenarios/hager/studies/e3_threshold.yaml --out runs/hager/e3_threshold
scenario: ../point_to_point.yaml
set:
  - stereo_rig.digitise=false
  - initial.q=[0.4994, 0.0006, 0.1006, 0, 0, 0]
  - simulation.step=0.0001
  - simulation.duration=8
axes:
  - key: controller.gain
    range: [2.5, 5.0, 0.02]
