name: koch_orientation
description: 'Koch 2010 trial 13: a bottle lying along the fingers cannot be grasped
  from above'
seed: 1
robot: {type: urdf, file: configs/panda.urdf, kinematic: true}
cameras:
- name: hand_cam
  type: pinhole
  size: [640, 480]
  focal_length: [525, 525]
  mount:
    frame: panda_link8
    pose:
      translation: [0, 0.07, 0.03]
      rotation: [0.3836, 0, 0]
  frame_rate: 30
  digitise: true
  noise: {sigma: 1.0, max: 3.0}
table: {height: 0.0}
objects:
- name: box
  label: bottle
  shape: cylinder
  size: [0.05, 0.15, 0.05]
  position: [0.6, 0.02]
  yaw: 0.0
  mass: 0.3
hand:
  frame: panda_link8
  tcp:
    translation: [0, 0, 0.1034]
  opening: 0.08
  finger_length: 0.04
  finger_width: 0.02
  palm_size: 0.04
  grip_force: 20
  friction: 0.5
  lifted: 0.05
contact: {stiffness: 5000, damping: 50}
force_sensor: {noise: 0.05}
tracker:
  camera: hand_cam
  object: box
  drift: 0.2
  border: 4
  occluded:
  - [0, 0, 640, 40]
  min_features: 3
sensors:
  noise: [0.0001, 0.0001, 0.0001, 0.0001, 0.0001, 0.0001, 0.0001]
controller:
  type: phases
  motion: inverse_kinematics
  centering: 0.05
  phases:
  - name: center
    do: center
    gain: 3.0
    until: {e_below: 3.0, updates: 3}
    timeout: 5.0
    on_limit: features_lost
  - {name: depth, do: lateral, baseline: 0.05, speed: 0.03, axis: x, timeout: 5.0}
  - name: approach
    do: approach
    gain: 0.1
    offset: [0, 0, 0.1]
    max_speed: 0.03
    rotation_gain: 3.0
    excitation: {gain: 0.5, max: 0.05, frequency: 0.4}
    triangulation: {method: least_squares}
    freeze_within: 0.03
    until: {e_below: 0.0005, updates: 3}
    timeout: 30.0
  - name: descend
    do: move
    direction: [0, 0, -1]
    speed: 0.02
    until: {force_above: 3.0}
    max_travel: 0.25
    on_limit: no_contact
  - name: close
    do: gripper
    close: true
    until: {after: 0.5}
  - name: lift
    do: move
    direction: [0, 0, 1]
    speed: 0.05
    until: {travelled: 0.1}
initial:
  camera_pose:
    position: [0.36, -0.02, 0.3]
    look_at: [0.58, 0.04, 0.03]
    seed: [0, -0.3, 0, -2.2, 0, 2.0, 0.785]
simulation: {step: 0.001, duration: 60.0}
output: {log_every: 10}
