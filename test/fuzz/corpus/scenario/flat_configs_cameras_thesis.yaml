cameras:
  overhead:
    pixel_size: 0.001
    center: [1024, 1024]
    rounding: nearest
  side: {pixel_size: 0.0005, center: 0, rounding: nearest}
