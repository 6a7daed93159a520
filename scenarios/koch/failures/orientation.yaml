# Koch's trial 13: the bottle lies along the fingers' closing direction, longer than the hand
# opens: the fingertips land on it, the hand closes on nothing (docs/koch2010.md#failures).
name: koch_orientation
description: "Koch 2010 trial 13: a bottle lying along the fingers cannot be grasped from above"
include: ../grasp.yaml
objects:
  - {name: box, label: bottle, shape: cylinder, size: [0.05, 0.15, 0.05], position: [0.60, 0.02], yaw: 0.0, mass: 0.3}
