# Thesis Figs 5.8-1/5.8-2: TRAJ3 with link-length errors (normal, max 0.002 m, drawn once).
# The cameras see the true robot; the desired image keeps the nominal lengths.
# Thesis: larger errors of the O1, O2 image coordinates.
name: fig5_8
description: "Figs 5.8-1/2: TRAJ3, link-length error"
include: traj3.yaml
seed: 1
errors:
  link_length:
    enabled: true
    max: 0.002            # m
    redraw_period: 0      # s: drawn once per run
