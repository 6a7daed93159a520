# An object too heavy for the grip: 2 mu F = 20 N of friction against 29 N of weight.
name: koch_slipped
description: "a 3 kg box slips out of the fingers"
include: ../grasp.yaml
objects:
  - {name: box, label: box, shape: box, size: [0.06, 0.05, 0.05], position: [0.60, 0.02], yaw: 0.3, mass: 3.0}
