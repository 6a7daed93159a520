# Thesis Figs 5.2-1/5.2-2: TRAJ1 with no error input (heavy set, default gains, dt = 0.1 ms).
# Thesis: joint 1-2 errors < 0.003 rad; joint 3 error between -1.5 and -1 mm; spikes of
# acceleration (-36 rad/s^2) and torque (5667 N m) at the start.
name: fig5_2_1
description: "Figs 5.2-1/2: TRAJ1, no error input"
include: traj1.yaml
