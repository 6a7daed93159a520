# E1: the accuracy one pixel of localisation allows at Hager's geometry (paper: +-0.32 mm
# lateral, +-1.75 mm in depth). The point-to-point skill on digitised images stops where the
# tool's and the target's pixels coincide; where that leaves the tool depends on where the
# target sits within its pixels: 200 seeds each place it at random (uniform, +-5 mm per axis)
# and the final true error is split into depth (along the cameras' mean axis) and the rest.
# Run: vservo-sim sweep scenarios/hager/studies/e1_accuracy.yaml --out runs/hager/e1
scenario: ../point_to_point.yaml
set:
  - scene.1.jitter=0.005          # m: the target point placed at random per seed
  - controller.stop.at_convergence=true
axes:
  - key: controller.gain          # one axis value: the sweep's seeds are the Monte Carlo
    values: [2.0]
seeds: 200
