# A simple satellite in the spirit of the seed's Figure 1 ("only areas within dashed
# lines can be reached from access doors"). The whole object is INVENTED: the paper
# draws the satellite but defines none of it.
#
# Two bays, each behind its own access door:
#   bay A: door-a, held by latch-a1 and latch-a2 (by hand); behind it the power
#          cable, the battery box (bolted: hex-key) and the power distribution unit.
#   bay B: door-b, held by screw-b1 and screw-b2 (screwdriver); behind it a thermal
#          blanket, the data cable, the flight computer and the transponder (bolted).
#   The bus harness runs from bay A to bay B: both doors must be open to reach it.
# Deepest dismantle sets: bus-harness 6 units, flight-computer, transponder and
# power-distribution-unit 5 each.

object: simple-satellite

robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: right-gripper, left-arm: left-gripper}
  tools: [screwdriver, hex-key]
  tool-rack: tool-caddy

families:
  latch: # flipped open by hand and left on the door, not carried
    tool: bare
    arms: [left-arm, right-arm]
    actions:
      detach: [unlatch, open]
      attach: [latch, closed]
      remove: [pull-out, freespace]
      replace: [press-in, closed]
      stow: [drop-in, parts-bin]
      unstow: [pick-up, freespace]
      adjust-in: [tighten, snug]
      adjust-out: [ease, slack]
    dismantle: [detach]
    reassemble: [attach]

  hatch: # an access door on hinges: it swings open
    tool: bare
    arms: [right-arm, left-arm]
    actions:
      detach: [open, satellite]
      attach: [close, satellite]
      remove: [unhinge, freespace]
      replace: [hinge, satellite]
      stow: [stow, storage-bin]
      unstow: [unstow, freespace]
      adjust-in: [close, closed]
      adjust-out: [open, opened]
    dismantle: [detach]
    reassemble: [attach]

  screw:
    tool: screwdriver
    arms: [right-arm, left-arm]
    actions:
      detach: [unscrew, outset]
      remove: [unscrew, outset]
      stow: [slide-in, parts-bin]
      unstow: [slide-out, freespace]
      attach: [screw, inset]
      replace: [screw, inset]
      adjust-in: [screw, inset]
      adjust-out: [unscrew, outset]

  blanket:
    tool: bare
    arms: [left-arm, right-arm]
    actions:
      remove: [peel-off, freespace]
      detach: [peel-off, freespace]
      stow: [roll-up, storage-bin]
      unstow: [unroll, freespace]
      replace: [smooth-on, satellite]
      attach: [smooth-on, satellite]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]

  cable:
    tool: bare
    arms: [left-arm, right-arm]
    unplug: disconnect
    plug: connect
    actions:
      detach: [unclip, freespace]
      remove: [unclip, freespace]
      stow: [coil, parts-bin]
      unstow: [uncoil, freespace]
      attach: [clip, satellite]
      replace: [clip, satellite]

  box: # a bolted box: the second tool
    tool: hex-key
    arms: [right-arm, left-arm]
    actions:
      detach: [unbolt, freespace]
      remove: [unbolt, freespace]
      stow: [slide-in, storage-bin]
      unstow: [slide-out, freespace]
      attach: [bolt, satellite]
      replace: [bolt, satellite]
      adjust-in: [torque, tight]
      adjust-out: [back-off, loose-fit]

units:
  # bay A
  latch-a1: {family: latch, comes-before: [door-a]}
  latch-a2: {family: latch, comes-before: [door-a]}
  door-a: {family: hatch, comes-before: [power-cable, bus-harness]}
  power-cable:
    family: cable
    connects: [battery-box, power-distribution-unit]
    comes-before: [battery-box]
  battery-box: {family: box, comes-before: [power-distribution-unit]}
  power-distribution-unit:
    family: box
    arms: [left-arm, right-arm] # mounted on the left wall of the bay
  # bay B
  screw-b1: {family: screw, comes-before: [door-b]}
  screw-b2: {family: screw, comes-before: [door-b]}
  door-b: {family: hatch, comes-before: [blanket-b, bus-harness]}
  blanket-b: {family: blanket, comes-before: [data-cable]}
  data-cable:
    family: cable
    connects: [flight-computer, transponder]
    comes-before: [flight-computer, transponder]
  flight-computer: {family: box}
  transponder:
    family: box
    actions: # pointed rather than torqued
      adjust-in: [point, earth]
      adjust-out: [point, sun]
  # both bays
  bus-harness:
    family: cable
    unplug: unlock-connector # a locking connector
    connects: [power-distribution-unit, flight-computer]
    comes-after: [door-a, door-b]

spares:
  new-latch: {family: latch, location: parts-bin}
  new-hatch: {family: hatch, location: storage-bin}
  new-screw: {family: screw, location: parts-bin}
  new-blanket: {family: blanket, location: storage-bin}
  new-cable-1: {family: cable, location: parts-bin}
  new-cable-2: {family: cable, location: parts-bin}
  new-box: {family: box, location: storage-bin}

durations: {unbolt: 2, bolt: 2} # bolts take longer than anything else
