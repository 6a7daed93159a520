# Hager 1997's point-to-point skill (section IV-A.1, experiments V-A): two fixed cameras 80 cm
# from the workspace, 30 cm apart, each turned inward about 10.6 degrees so that their optical
# axes cross at the target; f = 12.5 mm with 0.01 mm pixels (1250 px), 640 x 480, digitised,
# 27 frames/s, 0.079 s from image to motion. The tool (a free-flying body: Hager's Cartesian
# velocity integrator) carries the point S at its origin; the target point P is fixed. The law
# drives the stereo image error s - p to zero by translating the tool (w = 0, Hager eq. 30),
# u = -k J+ e, J at the point triangulated with the nominal calibration; speed at most 8 cm/s.
name: hager_point_to_point
description: "Hager 1997 point-to-point: tool point onto target point from stereo images, k = 2, 27 Hz, 0.079 s delay"
robot:
  type: free_body
stereo_rig:
  fixation: [0.5, 0.0, 0.1]   # m, world: the point both optical axes cross
  direction: [1, 0, 0]        # from the fixation point toward the rig: the cameras look back along -x
  up: [0, 0, 1]
  distance: 0.80              # m, fixation point to the baseline's midpoint
  baseline: 0.30              # m
  # vergence: 0.1853          # rad each camera, inward; default: the axes cross at the fixation point
  size: [768, 493]            # px: the Sony XC-77's effective pixels
  focal_length: [1250, 1250]  # px: 12.5 mm / 0.01 mm
  frame_rate: 27              # Hz: the whole loop's rate (tracking and control)
  digitise: true
scene:
  - {name: S, point: [0, 0, 0], frame: body}   # the tool point: the body's origin
  - {name: P, point: [0.5, 0.0, 0.1]}          # the target point, world (m)
controller:
  type: stereo_skill
  skills:
    - {type: point_to_point, tool: S, target: P}
  motion: translation         # w = 0: the tool translates (Hager eq. 30)
  gain: 2.0                   # k, 1/s
  delay: 0.079                # s, image to motion (Hager's worst case: 1/30 + 1/27 + 1/140 + 0.001)
  max_speed: 0.08             # m/s
  stop:
    e_norm: 1.0e-5            # |e| in normalised image units: 1/80 of a pixel
    at_convergence: false     # run the whole duration: the settling is part of the record
initial:
  q: [0.46, 0.05, 0.14, 0, 0, 0]   # the tool's start: 4 cm toward the rig, 5 cm aside, 4 cm up
simulation:
  step: 0.001                 # s
  duration: 4.0               # s
output:
  log_every: 10
