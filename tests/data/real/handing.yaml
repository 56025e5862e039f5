# A part that only a hand-over can move: the left arm's gripper takes it off, the
# right arm's gripper sets it in the bin (each action names its own tool).
object: handing
robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: right-gripper, left-arm: left-gripper}
  tools: [wrench]
  tool-rack: rack
  hand-over: true
families:
  box:
    tool: bare
    arms: [right-arm, left-arm]
    actions:
      remove: [pull, freespace, left-gripper]
      stow: [drop, bin, right-gripper]
      unstow: [lift, freespace, right-gripper]
      replace: [push, mount, left-gripper]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
units:
  box: {family: box}
