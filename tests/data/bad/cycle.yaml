# a comes before b, b before c, and c (through a comes-after on a) before a.
object: loop
robot:
  arms: [right-arm]
  bare: {right-arm: null-tool-1}
  tool-rack: toolbox
families:
  door:
    tool: bare
    arms: [right-arm]
    actions: {detach: [open, station], attach: [close, station]}
    dismantle: [detach]
    reassemble: [attach]
units:
  a: {family: door, comes-before: [b], comes-after: [c]}
  b: {family: door, comes-before: [c]}
  c: {family: door}
  d: {family: door, comes-before: [d]}
