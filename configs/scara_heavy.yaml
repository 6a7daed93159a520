# Thesis robot, heavy mass set (Figs 5.2-5.4, 5.6-1, 5.7-1, 5.8, 5.11, 6.x).
# Adept One link lengths; heavy-set friction is a documented choice (docs/model.md, sections 1-2):
# 10% of the mean |tau| of a frictionless TRAJ1 run.
robot:
  link_lengths: [0.425, 0.375]   # a1, a2, m
  base_height: 0.877             # d1, m
  stroke: [0.0, 0.2]             # prismatic joint range, m
  masses: [10.0, 5.0, 2.5]       # kg
  friction: [0.15, 0.15, 2.5]    # Coulomb b_i: N m, N m, N
  friction_enabled: true
  gravity: 9.81                  # m/s^2
