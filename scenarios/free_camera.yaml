# A free-flying camera (robot.type: free_body, kinematic) brought from an offset pose to 0.75 m
# in front of a square of four points, by the Cartesian velocity law on its own pose (a
# position-based step with an exact pose sensor). The camera looks along its z axis; its
# digitised 640 x 480 images of the four points, 30 Hz with one frame of latency, go to the CSV
# columns cam_pN_u, cam_pN_v, cam_pN_seen: the image path the motion produces. Image-based laws
# that close the loop on those images are the classical schemes' (IBVS, PBVS, 2.5D).
name: free_camera
description: "free-flying camera, Cartesian velocity law on its pose, four points seen by a pinhole camera"
robot:
  type: free_body
controller:
  type: cartesian_velocity
  frame: body
  task: pose
  gain: 1.0             # 1/s
trajectory:             # the goal pose, held: camera at z = -0.75 m looking along +z at the points
  type: joints
  start: [0, 0, -0.75, 0, 0, 0]      # m, m, m, rad, rad, rad (theta-u)
  amplitude: [0, 0, 0, 0, 0, 0]
initial:
  q: [0.15, -0.1, -1.1, 0.15, -0.15, 0.6]  # m, rad
cameras:
  - name: cam
    type: pinhole
    size: [640, 480]
    focal_length: [800, 800]
    mount: {frame: body}
    frame_rate: 30
    latency: 1
    digitise: true
scene:
  - {name: p1, point: [-0.1, -0.1, 0]}
  - {name: p2, point: [0.1, -0.1, 0]}
  - {name: p3, point: [0.1, 0.1, 0]}
  - {name: p4, point: [-0.1, 0.1, 0]}
simulation:
  step: 0.001
  duration: 6.0
output:
  log_every: 10
