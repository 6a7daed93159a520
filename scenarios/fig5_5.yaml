# Thesis Fig 5.5: TRAJ3 with the light mass set and reduced gains.
# Uncertain in the scan: Kp1 = 600 or 1600 (OCR "1600 600 60001T"). The scan renders the
# brackets of these vectors as "1" (the default Kd prints as "1100 100 2001T" for
# [100 100 200]), so 600 is taken; 1600 is in the ambiguity study of docs/reproduction.md.
name: fig5_5
description: "Fig 5.5: TRAJ3, light set"
include: [traj3.yaml, ../configs/scara_light.yaml]
controller:
  kp: [600, 600, 6000]    # N m/rad, N m/rad, N/m
  kd: [60, 50, 100]       # N m s/rad, N m s/rad, N s/m
