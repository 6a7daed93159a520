seed: |
  not
  a number
