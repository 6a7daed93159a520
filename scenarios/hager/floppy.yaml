# Hager 1997's floppy-disk insertion (IV-B.2, V-D.2): the disk's corner S onto the slot's end P
# and a second corner T of its front edge onto the slot's line P-Q (a positioned alignment).
# The cameras were moved and turned for a better view of the slot without recalibrating: each
# true camera is off its nominal pose by a random turn (1 degree per axis) and shift (1 cm
# per axis), drawn from the seed. The drive's face looks at the cameras (the disk goes in
# along -x); the disk is 2.5 mm thick, the slot 4 mm wide: the insertion succeeds when both
# corners are within 0.75 mm of the slot's line across the slot (along (0, 0.5, -0.866),
# perpendicular to the slot and to the insertion).
name: hager_floppy
description: "Hager 1997 V-D.2: floppy disk into a drive slot, positioned alignment, uncalibrated cameras"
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
  frame_rate: 12              # Hz
  digitise: true
  noise: {sigma: 0.2}         # px, the trackers' localisation noise (before rounding)
  error:
    random: {rotation: 0.0175, translation: 0.01}   # rad, m: per axis, per camera
scene:
  - {name: S, point: [0, 0, 0], frame: body}          # the disk's front corner
  - {name: T, point: [0, 0.078, 0.045], frame: body}  # 9 cm along its front edge
  - {name: P, point: [0.5, 0.0, 0.1]}                 # the slot's end, world (m)
  - {name: Q, point: [0.5, 0.078, 0.145]}             # 9 cm along the slot (30 degrees up from the baseline's direction)
controller:
  type: stereo_skill
  skills:
    - {type: positioned_alignment, name: slot, tool: [S, T], target: [P, Q]}
  centre: S
  gain: 1.0                   # k, 1/s
  delay: 0.125                # s
  max_speed: 0.08             # m/s
  stop:
    e_norm: 1.0e-3            # about a pixel (1/1250 normalised): rounded pixels leave a point-line residual
    at_convergence: false
initial:
  q: [0.45, 0.03, 0.12, -0.1, 0.15, 0.1]
simulation:
  step: 0.001
  duration: 10.0
output:
  log_every: 10
