# Hager 1997's position and orientation experiment (V-B): point-to-point on one corner of the
# disks and point-to-line on a second corner of the tool's disk onto the target disk's edge
# (a positioned alignment, 5 degrees of freedom: only the turn about the edge is free), the
# rotation centre at the tool's corner so that translation and alignment decouple. With the
# heavier tracking the loop ran at 9.5 Hz: delay 1/30 + 1/9.5 + 1/140 + 0.001 = 0.1467 s.
name: hager_positioned_alignment
description: "Hager 1997 V-B: point-to-point + point-to-line, rotation about the tool corner, 9.5 Hz"
robot:
  type: free_body
stereo_rig:
  fixation: [0.5, 0.0, 0.1]   # m, world: the point both optical axes cross
  direction: [1, 0, 0]        # from the fixation point toward the rig: the cameras look back along -x
  up: [0, 0, 1]
  distance: 0.80              # m
  baseline: 0.30              # m
  size: [768, 493]            # px: the Sony XC-77's effective pixels
  focal_length: [1250, 1250]  # px: 12.5 mm / 0.01 mm
  frame_rate: 9.5              # Hz
  digitise: true
scene:
  - {name: S, point: [0, 0, 0], frame: body}            # the tool disk's corner (the body's origin)
  - {name: T, point: [0, 0.054, 0.072], frame: body}    # a second corner, 9 cm along its edge
  - {name: P, point: [0.5, 0.0, 0.1]}                   # the target disk's corner, world (m)
  - {name: Q, point: [0.5, 0.054, 0.172]}               # a point 9 cm along the target disk's edge
controller:
  type: stereo_skill
  skills:
    - {type: positioned_alignment, name: disk, tool: [S, T], target: [P, Q]}   # S onto P, T onto the line P-Q
  centre: S                   # rotations about the tool's corner
  gain: 1.5                   # k, 1/s
  delay: 0.1467               # s
  max_speed: 0.08             # m/s
  stop:
    e_norm: 1.0e-3            # about a pixel (1/1250 normalised): rounded pixels leave a point-line residual
    at_convergence: false
initial:
  q: [0.47, 0.03, 0.13, 0.12, -0.1, 0.08]   # m, rotation vector (rad): about 9 degrees off
simulation:
  step: 0.001
  duration: 8.0
output:
  log_every: 10
