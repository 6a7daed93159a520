# Study: Monte Carlo of the image-coordinate noise of thesis Fig 5.6-1 (TRAJ3, heavy set,
# default gains, normal noise clipped at 0.5 px, sigma = max / 3): 200 seeds of the one
# scenario. Seed 1 is the scenario's own run; the others are derived from it.
# Run and plot: scripts/study_noise_mc.sh
#   vservo-sim sweep scenarios/studies/fig5_6_1_noise_mc.yaml --out runs/studies/fig5_6_1_noise_mc
scenario: ../fig5_6_1.yaml
# No grid: only the seeds vary.
seeds: 200
