cameras:
  measurement: rendered
  render: {overhead_size: [2048, 2048], side_size: [256, 2048], blur: 0.5, pixel_noise: 2, distortion: [0.01, -0.001]}
simulation: {duration: 0.01}
