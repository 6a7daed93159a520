scenario: ../traj1.yaml
axes:
- key: simulation.step
  values: [0.0002, 0.0001, 8.0e-05, 5.0e-05, 2.0e-05]
- key: simulation.integrator
  values: [semi_implicit_euler, rk4]
seeds: 1
