# Hager 1997's screwdriver placement (IV-B.1, V-D.1): the screwdriver's axis (its tip A and a
# point B up the shaft) aligned with the screw's (the head's top S and where the screw meets the
# surface, T) by two line-to-point skills (4 degrees of freedom: the turn about and the slide
# along the axis free), then the approach along the estimated axis superimposed in the
# alignment's null space once the alignment error is small, until the tip is on the head.
# As in the experiment the cameras were moved to 50 cm with a 20 cm baseline and the 80 cm /
# 30 cm calibration kept: the true rig is 30 cm nearer and its baseline 10 cm shorter. The
# rotation centre is the tip, so aligning does not move it. 12 Hz with control. Each seed adds a
# random turn (0.5 degree per axis) and shift (5 mm) of each camera and the trackers' noise.
name: hager_screwdriver
description: "Hager 1997 V-D.1: screwdriver onto a screw, alignment + approach, 50 cm rig run on the 80 cm calibration"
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
    distance: -0.30           # m: the true cameras 50 cm from the screw
    baseline: -0.10           # m: the true baseline 20 cm
    random: {rotation: 0.0087, translation: 0.005}   # rad, m: per axis, per camera
scene:
  - {name: A, point: [0, 0, 0], frame: body}      # the screwdriver's tip (the body's origin)
  - {name: B, point: [0, 0, 0.04], frame: body}   # 4 cm up the shaft
  - {name: S, point: [0.5, 0.0, 0.1]}             # the screw head's top, world (m)
  - {name: T, point: [0.5, 0.0, 0.08]}            # where the screw meets the surface
controller:
  type: stereo_skill
  skills:
    - {type: alignment, name: axis, tool: [A, B], target: [S, T]}
  centre: A
  gain: 1.0                   # k, 1/s
  delay: 0.125                # s: 1/30 + 1/12 + 1/140 + 0.001
  max_speed: 0.08             # m/s
  approach:
    axis: [T, S]              # the screw's axis, pointing out of the surface
    tool: A                   # the distance left: from the tip ...
    target: S                 # ... to the head, along the axis (estimated)
    speed: 0.01               # m/s at most
    gain: 1.0                 # 1/s
    when_e_below: 2.0e-3      # normalised: move down only once aligned (about 2.5 px)
    tolerance: 5.0e-4         # m
  stop:
    e_norm: 1.0e-3            # about a pixel: the trackers' noise keeps |e| above a few tenths of one
initial:
  q: [0.48, 0.02, 0.125, 0.2, -0.15, 0.0]   # the tip 2.5 cm above, 3 cm aside; the shaft tilted 14 degrees
simulation:
  step: 0.001
  duration: 20.0
output:
  log_every: 10
