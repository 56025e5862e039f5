# Three unrelated mistakes, all reported at once.
object: three
robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
  tools: [screwdriver]
  tool-rack: toolbox
families:
  door:
    tool: bare
    arms: [right-arm, left-arm]
    colour: grey
    actions: {detach: [open, station], attach: [close, station]}
    dismantle: [detach]
    reassemble: [attach]
units:
  door1: {family: door, comes-before: [blanket]}
  door2: {family: door}
durations: {move: 1.5}
