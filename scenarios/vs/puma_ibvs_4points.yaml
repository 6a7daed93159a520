# The canonical IBVS (ibvs_4points.yaml: the same target, initial and desired camera-to-target
# poses, lambda = 0.5) through a real arm: the PUMA 560 of configs/puma560.urdf with its KDL
# dynamics, the camera on its tool (eye-in-hand), 640 x 480 px, f = 800 px, digitised, 30 Hz
# with one frame of latency. Each new frame gives a camera twist; every step it becomes a
# joint-velocity reference through the nominal Jacobian, tracked by the inner joint loop
# (velocity PI, nominal gravity fed forward) with the torques limited to the PUMA's.
name: puma_ibvs_4points
description: "IBVS, four points, PUMA 560 eye-in-hand with dynamics, 30 Hz digitised camera, latency 1 frame"
robot:
  type: urdf
  file: ../../configs/puma560.urdf
cameras:
  - name: cam
    type: pinhole
    size: [640, 480]          # px
    focal_length: [800, 800]  # px
    mount: {frame: tool}      # the optical axis along the tool's z
    frame_rate: 30            # Hz
    latency: 1                # frames
    digitise: true            # pixel coordinates rounded to the nearest pixel
scene:                        # the target, in its own frame (m)
  - {name: p1, point: [-0.1, -0.1, 0]}
  - {name: p2, point: [0.1, -0.1, 0]}
  - {name: p3, point: [0.1, 0.1, 0]}
  - {name: p4, point: [-0.1, 0.1, 0]}
controller:
  type: visual_servo
  camera: cam
  scheme: ibvs
  interaction: current
  depth: current
  gain: 0.5                   # lambda, 1/s
  goal:
    translation: [0, 0, 0.75]
  stop:
    e_norm: 3.0e-3            # a pixel is 1.25e-3 in normalised units: digitisation's floor
    iterations: 900           # camera frames (30 s)
  inner:
    kv: [100, 200, 100, 1, 1, 0.02]          # N m s/rad
    ki: [1000, 2000, 1000, 10, 10, 0.2]      # N m/rad
    gravity: true
limits:
  torque:
    enabled: true
    max: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]   # N m, the PUMA 560's rated peaks
initial:
  q: [0, 0.7853981633974483, -0.7853981633974483, 0, -1.5707963267948966, 0]  # rad: tool forward
  camera_to_target:
    translation: [0.15, -0.1, 1.0]                                               # m
    rotation: [0.17453292519943295, -0.17453292519943295, 0.8726646259971648]    # rad (10, -10, 50 deg)
simulation:
  step: 5.0e-4                # s
  duration: 30.0              # s
output:
  log_every: 20               # 100 rows per second
