# 2.5D (ibvs25d_4points.yaml's law) through the PUMA 560 (puma_ibvs_4points.yaml's arm and camera).
name: puma_ibvs25d_4points
description: "2.5D, reference point p1, PUMA 560 eye-in-hand with dynamics"
include: puma_ibvs_4points.yaml
controller:
  scheme: 2.5d
  reference_point: p1
  depth: estimated
