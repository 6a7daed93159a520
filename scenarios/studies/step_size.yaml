# Study: integration/control step and integrator on TRAJ1 (thesis Figs 5.2-1 and 5.2-3:
# dt = 0.1 ms shows digitisation spikes in acceleration and torque, dt = 0.08 ms does not,
# "except the initial ones"). dt from 0.2 ms down to 0.02 ms, semi-implicit Euler (the
# thesis') and RK4: 5 x 2 = 10 runs, 8 s each (TRAJ1 has no random input: one seed).
# log_every does not matter (no traces are written). Run and plot: scripts/study_step_size.sh
#   vservo-sim sweep scenarios/studies/step_size.yaml --out runs/studies/step_size
scenario: ../traj1.yaml
axes:
  - key: simulation.step        # s
    values: [2.0e-4, 1.0e-4, 8.0e-5, 5.0e-5, 2.0e-5]
  - key: simulation.integrator
    values: [semi_implicit_euler, rk4]
seeds: 1
