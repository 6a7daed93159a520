name: !!str 123
seed: !!int 7
robot:
  gravity: !!float 9.81
  friction_enabled: !!bool true
  masses: !!seq [10, 5, 2.5]
description: !custom tagged
simulation: !!map {step: 1.0e-4}
