# Koch's trial 5: a wrong estimate puts the hand beside the object. The cause here: the tracker
# slips for good by 60 px along u at 4 s (the selection re-made on the background), so the rays
# after it aim beside the box and the estimate follows them (docs/koch2010.md#failures).
name: koch_wrong_estimate
description: "Koch 2010 trial 5: the tracker slips, the estimate follows, the hand closes beside the box"
include: ../grasp.yaml
tracker:
  jumps:
    - {time: 4.0, shift: [60, 0]}    # s, px
