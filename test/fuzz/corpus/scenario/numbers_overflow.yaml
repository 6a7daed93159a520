seed: 1e400
simulation: {duration: 1e309}
