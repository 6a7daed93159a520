controller: {kp: [1, 2,
  kd: "unterminated
