robot:
  masses: &m [10, 5, 2.5]
  friction: *m
limits:
  velocity: {enabled: true, max: &v [6, 6, 1.5]}
  torque: {enabled: true, max: *v}
