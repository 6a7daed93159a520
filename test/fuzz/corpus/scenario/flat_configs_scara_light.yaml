robot:
  link_lengths: [0.425, 0.375]
  base_height: 0.877
  stroke: [0.0, 0.2]
  masses: [1.0, 0.8, 0.5]
  friction: [0.2, 0.2, 0.8]
  friction_enabled: true
  gravity: 9.81
