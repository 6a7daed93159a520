scenario: ../traj3.yaml
axes:
- key: controller.kp.0
  values: [1000, 2000, 4000, 8000, 16000]
- key: controller.kd.0
  values: [25, 50, 100, 200, 400]
seeds: 1
