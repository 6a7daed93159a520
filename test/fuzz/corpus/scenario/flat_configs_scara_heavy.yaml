robot:
  link_lengths: [0.425, 0.375]
  base_height: 0.877
  stroke: [0.0, 0.2]
  masses: [10.0, 5.0, 2.5]
  friction: [0.15, 0.15, 2.5]
  friction_enabled: true
  gravity: 9.81
