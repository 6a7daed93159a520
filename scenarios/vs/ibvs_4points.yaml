# The canonical image-based visual servo (ViSP's tutorial-ibvs-4pts, Corke's IBVS example): a
# free-flying camera (robot.type: free_body, kinematic: the commanded twist is held over each
# 40 ms control period and integrated exactly, as ViSP's vpSimulatorCamera does) servoed on
# the images of four points, v = -lambda L+ (s - s*), L at the current features with the
# current depths. The camera starts at the world origin; the target is placed so that the
# camera sees it at the initial camera-to-target pose.
name: ibvs_4points
description: "IBVS, four points, free-flying camera, lambda = 0.5, L at the current features"
robot:
  type: free_body
cameras:
  - name: cam
    type: pinhole
    size: [640, 480]          # px
    focal_length: [800, 800]  # px; the law works in normalised coordinates
    mount: {frame: body}      # eye-in-hand: the camera is the body
    # no frame_rate: a frame every step (every control period); latency 0; analog pixels
scene:                        # the target, in its own frame (m)
  - {name: p1, point: [-0.1, -0.1, 0]}
  - {name: p2, point: [0.1, -0.1, 0]}
  - {name: p3, point: [0.1, 0.1, 0]}
  - {name: p4, point: [-0.1, 0.1, 0]}
controller:
  type: visual_servo
  camera: cam
  scheme: ibvs                # one image point per scene point
  interaction: current        # L at the current features
  depth: current              # the points' depths delivered with the image
  gain: 0.5                   # lambda, 1/s
  goal:                       # c*_T_o: 0.75 m in front, no rotation
    translation: [0, 0, 0.75]
  stop:
    e_norm: 1.0e-3            # |e| (normalised image units) below this: converged
    iterations: 1000          # or stop after this many control updates
initial:
  camera_to_target:           # c_T_o at t = 0, as vpHomogeneousMatrix(0.15, -0.1, 1, 10 deg, -10 deg, 50 deg)
    translation: [0.15, -0.1, 1.0]                                     # m
    rotation: [0.17453292519943295, -0.17453292519943295, 0.8726646259971648]  # theta-u, rad (10, -10, 50 deg)
simulation:
  step: 0.04                  # s, the control period
  duration: 40.0              # s, at most 1000 periods
output:
  log_every: 1                # one row per control period
