name: |
  multi
  line
description: >
  folded
  text
