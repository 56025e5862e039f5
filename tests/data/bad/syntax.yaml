# A flow list that is never closed: the YAML parser stops at line 5.
object: broken
robot:
  arms: [right-arm, left-arm
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
units: {}
