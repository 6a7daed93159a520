# Hager's point-to-point skill through a real arm: the PUMA 560 of configs/puma560.urdf with its
# KDL dynamics carries the tool point S (the tool frame's origin); the rig, the timing (27 Hz,
# 0.079 s) and the gain (k = 2) are point_to_point.yaml's. Each screw becomes the tool frame's
# twist and, through the nominal Jacobian, a joint-velocity reference that the inner joint loop
# (velocity PI, nominal gravity fed forward) tracks with the torques limited to the PUMA's: the
# arm's own lag adds to the loop's delay.
name: hager_puma_point_to_point
description: "Hager 1997 point-to-point on a PUMA 560 with dynamics, stereo rig 80 cm away, k = 2"
robot:
  type: urdf
  file: ../../configs/puma560.urdf
stereo_rig:
  fixation: [0.3656, -0.1201, 0.707]   # m, world: the target point
  direction: [1, 0, 0]
  up: [0, 0, 1]
  distance: 0.80
  baseline: 0.30
  size: [768, 493]
  focal_length: [1250, 1250]
  frame_rate: 27
  digitise: true
scene:
  - {name: S, point: [0, 0, 0], frame: tool}   # the tool point: the tool frame's origin
  - {name: P, point: [0.3656, -0.1201, 0.707]} # the target point, world (m)
controller:
  type: stereo_skill
  frame: tool
  skills:
    - {type: point_to_point, tool: S, target: P}
  motion: translation
  gain: 2.0
  delay: 0.079
  max_speed: 0.08
  stop:
    e_norm: 1.0e-5
    at_convergence: false
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]          # N m s/rad
    ki: [1000, 2000, 1000, 10, 10, 0.2]      # N m/rad
    gravity: true
limits:
  torque:
    enabled: true
    max: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]   # N m
initial:
  q: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]  # rad: the tool at (0.3256, -0.1501, 0.737) m
simulation:
  step: 5.0e-4
  duration: 5.0
output:
  log_every: 20
