# PBVS (pbvs_4points.yaml's law) through the PUMA 560 (puma_ibvs_4points.yaml's arm and camera):
# the pose is estimated from the digitised points at 30 Hz.
name: puma_pbvs_4points
description: "PBVS, pose from four digitised points, PUMA 560 eye-in-hand with dynamics"
include: puma_ibvs_4points.yaml
controller:
  scheme: pbvs
  translation: desired_to_current
  stop:
    e_norm: 3.0e-3            # m and rad
