simulation: {step: 1e-300}
