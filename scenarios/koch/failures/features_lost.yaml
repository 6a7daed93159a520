# Koch's trials 7 and 15: the inverse kinematics returns a pose on another branch of the arm,
# the joints swing toward it and the tracked features leave the field of view: the trial ends as
# "features lost" (docs/koch2010.md#failures). The cause: each update's inverse kinematics seeded
# from a fixed posture far from the arm's (controller.ik_seed), as a solver with a default seed
# would be.
# expect: exit 4 (features lost: test/conformance/matrix.py)
name: koch_features_lost
description: "Koch 2010 trials 7/15: an inverse-kinematics excursion loses the features"
include: ../grasp.yaml
controller:
  ik_seed: [2.0, 0.0, -2.0, -1.5, 1.0, 1.0, 0.0]   # rad
