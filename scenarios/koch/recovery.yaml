# Koch's trial 16: a poor initial estimate (~15 cm of depth error) that the approach's
# triangulation recovers from (docs/koch2010.md#recovery). The cause here: a tracker glitch, every
# track off by 23 px along u from 2.0 s to 2.7 s, across the end of the sideways move, so the
# disparity is 23 px short and Z = b f / d far too large; the rays of the approach are clean.
name: koch_recovery
description: "Koch 2010 trial 16: a 15 cm initial depth error, recovered by the approach's triangulation"
include: grasp.yaml
tracker:
  jumps:
    - {time: 2.0, shift: [23, 0]}    # s, px
    - {time: 2.7, shift: [-23, 0]}
