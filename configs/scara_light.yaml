# Thesis robot, light mass set (Figs 5.5, 5.6-2, 5.7-2, 5.9), friction given by the thesis.
robot:
  link_lengths: [0.425, 0.375]   # a1, a2, m
  base_height: 0.877             # d1, m
  stroke: [0.0, 0.2]             # m
  masses: [1.0, 0.8, 0.5]        # kg
  friction: [0.2, 0.2, 0.8]      # N m, N m, N
  friction_enabled: true
  gravity: 9.81                  # m/s^2
