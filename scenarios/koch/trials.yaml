# Koch 2010's 20 trials (Tables 4.1-4.2) in simulation: his objects in his order (box 1-8 and
# 17-19, cube 9, the metal sphere 10, 15, 16, the frame 11-12, the bottle 13-14, the wooden
# sphere 20), each at its own place and turn on the table and seen from its own start pose, the
# hand's travel 24-41 cm as in his table. The values were drawn once (uniform: the object
# within 4 cm of (0.60, 0) m in x and 6 cm in y, turned up to 0.4 rad; the camera 16-30 cm
# behind it, up to 0.35 rad aside, 24-34 cm above the table, looking within 2.5 cm of it) and
# are written out here; every trial runs with the scenario's seed and error model.
# Sizes (m): box 0.06 x 0.05 x 0.05, cube 0.05, metal sphere 0.05 (0.5 kg), wooden sphere 0.06,
# frame 0.04 x 0.09 x 0.03 (grasped across), bottle 0.065 x 0.18 lying, its axis along the
# hand's open fingers' normal (both bottle trials graspable; docs/koch2010.md).
# Run: vservo-sim sweep scenarios/koch/trials.yaml --out runs/koch/trials
# Noise-free: add --set tracker.drift=0 --set cameras.0.noise.sigma=0 ... (scripts/reproduce_koch.sh)
scenario: grasp.yaml
axes:
  - zip:
      - key: objects.0.label
        values: [box, box, box, box, box, box, box, box, cube, sph1, frame, frame, bottle, bottle, sph1, sph1, box, box, box, sph2]
      - key: objects.0.shape
        values: [box, box, box, box, box, box, box, box, box, sphere, box, box, cylinder, cylinder, sphere, sphere, box, box, box, sphere]
      - key: objects.0.size
        values: [[0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.05, 0.05, 0.05], [0.05, 0.05, 0.05], [0.04, 0.09, 0.03], [0.04, 0.09, 0.03], [0.05, 0.15, 0.05], [0.05, 0.15, 0.05], [0.05, 0.05, 0.05], [0.05, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.05, 0.05], [0.06, 0.06, 0.06]]
      - key: objects.0.mass
        values: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.15, 0.5, 0.1, 0.1, 0.3, 0.3, 0.5, 0.5, 0.2, 0.2, 0.2, 0.1]
      - key: objects.0.position
        values: [[0.651, -0.002], [0.655, 0.031], [0.703, -0.033], [0.655, -0.015], [0.651, 0.038], [0.707, -0.058], [0.716, 0.034], [0.690, -0.019], [0.641, -0.022], [0.659, 0.006], [0.662, 0.044], [0.698, 0.029], [0.642, -0.005], [0.659, 0.001], [0.662, -0.002], [0.717, 0.020], [0.673, 0.001], [0.719, -0.029], [0.668, 0.036], [0.685, -0.037]]
      - key: objects.0.yaw
        values: [0.379, -0.003, 0.125, -0.315, 0.065, 0.388, 0.372, -0.065, 0.259, 0.138, -1.807, -1.704, -1.526, -1.736, 0.047, -0.240, 0.127, -0.319, 0.267, -0.218]
      - key: initial.camera_pose.position
        values: [[0.439, -0.009, 0.285], [0.438, 0.015, 0.280], [0.519, -0.052, 0.260], [0.377, -0.110, 0.254], [0.455, 0.064, 0.335], [0.530, -0.006, 0.249], [0.489, -0.031, 0.272], [0.391, -0.115, 0.261], [0.347, 0.078, 0.284], [0.461, -0.000, 0.336], [0.352, 0.087, 0.323], [0.400, 0.043, 0.240], [0.400, -0.011, 0.293], [0.392, 0.058, 0.250], [0.354, -0.011, 0.295], [0.521, 0.078, 0.333], [0.483, 0.045, 0.294], [0.496, -0.036, 0.247], [0.446, 0.052, 0.294], [0.409, 0.023, 0.312]]
      - key: initial.camera_pose.look_at
        values: [[0.639, 0.017, 0.020], [0.661, 0.031, 0.020], [0.724, -0.046, 0.020], [0.630, 0.009, 0.020], [0.644, 0.044, 0.020], [0.694, -0.054, 0.020], [0.700, 0.020, 0.020], [0.707, -0.029, 0.020], [0.665, -0.033, 0.020], [0.638, -0.009, 0.020], [0.678, 0.044, 0.020], [0.695, 0.015, 0.020], [0.622, -0.029, 0.020], [0.640, -0.003, 0.020], [0.641, -0.023, 0.020], [0.710, 0.006, 0.020], [0.672, 0.015, 0.020], [0.733, -0.018, 0.020], [0.650, 0.034, 0.020], [0.687, -0.023, 0.020]]
seeds: 1
