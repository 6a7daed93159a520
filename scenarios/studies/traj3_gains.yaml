# Study: joint-1 PD gains around the thesis' defaults on TRAJ3 (Fig 5.4-1: heavy set,
# Kp = (4000, 3000, 20000), Kd = (100, 100, 200)). Kp1 and Kd1 each from a quarter to four
# times the default, factor 2 apart: 5 x 5 = 25 runs (TRAJ3 has no random input: one seed).
# About 1 s on 2 cores. Run and plot: scripts/study_gains.sh
#   vservo-sim sweep scenarios/studies/traj3_gains.yaml --out runs/studies/traj3_gains
scenario: ../traj3.yaml
axes:
  - key: controller.kp.0      # Kp1, N m/rad (default 4000)
    values: [1000, 2000, 4000, 8000, 16000]
  - key: controller.kd.0      # Kd1, N m s/rad (default 100)
    values: [25, 50, 100, 200, 400]
seeds: 1
