base: &gains {kp: [4000, 3000, 20000], kd: [100, 100, 200]}
controller:
  <<: *gains
  edot: filtered
