controller:
  kp: [1e308, 0.0, -0]
  kd: [4.9e-324, 1.7976931348623157e308, +5]
errors:
  disturbance:
    amplitude: [-1e308, 1e-300, 0x10]
    phase: [.nan, .inf, -.inf]
