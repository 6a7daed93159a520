# Hager 1997's six-degree-of-freedom positioning (IV-B.3, V-D.3): one floppy disk stacked on
# another by a rigid link: the tool disk's bottom edge L (corner A to B) through the target
# disk's corner P and edge point S, its second edge M (A to C) through the target's point T:
# three line-to-point skills, 6 degrees of freedom. The disks are tilted (30 degrees about x,
# -40 about y) so that no edge lies near an epipolar plane (the edges along the baseline would).
# 7 Hz with tracking and control; random calibration errors (1 degree, 1 cm per axis and
# camera) and tracker noise as for the floppy insertion.
name: hager_stacking
description: "Hager 1997 V-D.3: stacking one disk on another, rigid link of three line-to-point skills, 7 Hz"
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
  frame_rate: 7              # Hz
  digitise: true
  noise: {sigma: 0.2}         # px
  error:
    random: {rotation: 0.0175, translation: 0.01}   # rad, m: per axis, per camera
scene:
  - {name: A, point: [0, 0, 0], frame: body}       # the tool disk's corner
  - {name: B, point: [0.09, 0, 0], frame: body}    # along its first bottom edge
  - {name: C, point: [0, 0.09, 0], frame: body}    # along its second
  # the target disk's top: its frame at the corner P, tilted (rotation vector, rad)
  - {name: P, point: [0, 0, 0], pose: {translation: [0.5, 0, 0.1], rotation: [0.501966, -0.681849, -0.182701]}}
  - {name: S, point: [0.09, 0, 0], pose: {translation: [0.5, 0, 0.1], rotation: [0.501966, -0.681849, -0.182701]}}
  - {name: T, point: [0, 0.09, 0], pose: {translation: [0.5, 0, 0.1], rotation: [0.501966, -0.681849, -0.182701]}}
controller:
  type: stereo_skill
  skills:
    - {type: rigid_link, name: stack, tool: [[A, B], [A, C]], target: [P, S, T]}
  centre: A
  gain: 0.8                   # k, 1/s
  delay: 0.18                 # s: 1/30 + 1/7 + 1/140 + 0.001
  max_speed: 0.08             # m/s
  stop:
    e_norm: 1.0e-3            # about a pixel (1/1250 normalised): rounded pixels leave a point-line residual
    at_convergence: false
initial:
  q: [0.48, 0.02, 0.12, 0.6, -0.6, -0.1]   # about 3 cm and 10 degrees off the stacked pose
simulation:
  step: 0.001
  duration: 15.0
output:
  log_every: 10
