# What every thesis experiment shares: cameras, default gains, integrator (docs/model.md, sections 3, 4, 8).
include: cameras_thesis.yaml
controller:
  kp: [4000, 3000, 20000]    # N m/rad, N m/rad, N/m
  kd: [100, 100, 200]        # N m s/rad, N m s/rad, N s/m
  edot: reference            # reference | difference | filtered
simulation:
  step: 1.0e-4               # s
  duration: 8.0              # s
  integrator: semi_implicit_euler
output:
  log_every: 8               # 80 000 steps -> 10 000 rows
metrics:
  transient: 0.5             # s
