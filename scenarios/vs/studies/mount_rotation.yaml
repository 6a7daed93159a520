# Study: a hand-eye (mount) rotation error on the canonical example (../ibvs_4points.yaml): the
# true camera turned about its x axis by 0, 1, 2, 5 and 10 deg (theta-u, rad) from the mount
# the law assumes, so the twist is executed in a turned frame; IBVS x PBVS x 2.5D: 5 x 3 = 15
# runs (no random input).
# Run: vservo-sim sweep scenarios/vs/studies/mount_rotation.yaml --out runs/classical_vs/mount_rotation
scenario: ../ibvs_4points.yaml
axes:
  - key: cameras.0.error.mount.rotation   # rad, theta-u
    values: [[0, 0, 0], [0.017453292519943295, 0, 0], [0.03490658503988659, 0, 0],
             [0.08726646259971647, 0, 0], [0.17453292519943295, 0, 0]]
  - zip:                          # the three schemes (2.5D with the depth from the pose)
      - key: controller.scheme
        values: [ibvs, pbvs, 2.5d]
      - key: controller.depth
        values: [current, current, estimated]
seeds: 1
