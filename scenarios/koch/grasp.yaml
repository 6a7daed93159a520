# Koch 2010's extended visual servoing for grasping (docs/koch2010.md, docs/grasping.md): one
# camera on the side of the hand of a 7-DOF arm centres an object on the table, estimates its
# depth from a sideways move (Z = b f / d), approaches an intermediate position 10 cm above it
# with translations position-based and rotations image-based while a sinusoidal sideways
# excitation lets each new ray refine the estimate by triangulation, then descends until the
# hand's force sensor feels the object, closes the hand and lifts.
# The arm is the Panda of configs/panda.urdf, velocity-resolved (its joints follow the
# commanded motion, as Koch's position-controlled Meka arm followed its inverse-kinematics
# targets); the hand a parallel gripper at the flange; the camera 7 cm to its side, 640 x 480
# at 30 frames/s, turned 22 degrees toward the hand's axis so that the object is centred when
# the hand is above it. Default error model (docs/grasping.md#errors): 1 px of pixel noise
# (clipped at 3), digitised, 0.2 px/sqrt(s) of tracker drift, encoders with 1e-4 rad of noise,
# 0.05 N of force noise; no calibration error (the study adds one).
name: koch_grasp
description: "Koch 2010: centre, depth from a sideways move, hybrid approach with triangulation, guarded descent, grasp, lift"
seed: 1
robot:
  type: urdf
  file: ../../configs/panda.urdf
  kinematic: true
cameras:
  - name: hand_cam
    type: pinhole
    size: [640, 480]            # px
    focal_length: [525, 525]    # px: a 63 degree horizontal field of view
    mount:
      frame: panda_link8        # the flange
      pose:
        translation: [0, 0.07, 0.03]    # m: on the side of the hand, not at the TCP
        rotation: [0.3836, 0, 0]        # rad: turned 22 degrees toward the hand's axis
    frame_rate: 30              # Hz
    digitise: true
    noise: {sigma: 1.0, max: 3.0}   # px: a feature tracker's localisation on a weakly textured object
table: {height: 0.0}            # m: the table's top is the world's z = 0 (the arm's base plane)
objects:
  - {name: box, label: box, shape: box, size: [0.06, 0.05, 0.05], position: [0.60, 0.02], yaw: 0.3, mass: 0.2}
hand:
  frame: panda_link8
  tcp: {translation: [0, 0, 0.1034]}   # m: between the fingertips
  opening: 0.08                 # m
  finger_length: 0.04           # m
  finger_width: 0.02            # m
  palm_size: 0.04               # m
  grip_force: 20                # N per finger
  friction: 0.5
  lifted: 0.05                  # m: lifted this far = success
contact: {stiffness: 5000, damping: 50}   # N/m, N s/m
force_sensor: {noise: 0.05}     # N
tracker:
  camera: hand_cam
  object: box
  drift: 0.2                    # px/sqrt(s)
  border: 4                     # px
  occluded: [[0, 0, 640, 40]]   # px: the fingertips at the top of the image
  min_features: 3
sensors:
  noise: [1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]   # rad, the encoders'
controller:
  type: phases
  motion: inverse_kinematics    # the hand's pose one period ahead, solved for the joints (Koch's way)
  centering: 0.05               # the redundancy: each seed 5 % of the way to the joints' mid-ranges
  phases:
    - name: center
      do: center
      gain: 3.0                 # 1/s
      until: {e_below: 3.0, updates: 3}   # px
      timeout: 5.0
      on_limit: features_lost
    - name: depth
      do: lateral
      baseline: 0.05            # m
      speed: 0.03               # m/s
      axis: x
      timeout: 5.0
    - name: approach
      do: approach
      gain: 0.1                 # per update
      offset: [0, 0, 0.10]      # m: the intermediate position above the estimate
      max_speed: 0.03           # m/s
      rotation_gain: 3.0        # 1/s
      excitation: {gain: 0.5, max: 0.05, frequency: 0.4}   # m/m, m, Hz: half the distance left, at most 5 cm
      triangulation: {method: least_squares}
      freeze_within: 0.03       # m
      until: {e_below: 0.0005, updates: 3}  # m
      timeout: 30.0
    - name: descend
      do: move
      direction: [0, 0, -1]
      speed: 0.02               # m/s
      until: {force_above: 3.0} # N
      max_travel: 0.25          # m
      on_limit: no_contact
    - name: close
      do: gripper
      close: true
      until: {after: 0.5}       # s
    - name: lift
      do: move
      direction: [0, 0, 1]
      speed: 0.05               # m/s
      until: {travelled: 0.10}  # m
initial:
  camera_pose:
    position: [0.36, -0.02, 0.30]   # m: about 40 cm from the box, behind and above it
    look_at: [0.58, 0.04, 0.03]     # m: the box a little off the image centre
    seed: [0, -0.3, 0, -2.2, 0, 2.0, 0.785]
simulation:
  step: 0.001                   # s
  duration: 60.0                # s, at most: the run ends with the last phase
output:
  log_every: 10
