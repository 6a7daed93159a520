robot: [1, 2]
cameras: scalar
controller: {kp: {a: 1}, edot: [reference]}
trajectory: {type: traj2, frequency: [0, 1, 1]}
