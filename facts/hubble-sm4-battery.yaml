# The change of a battery module in one of the Hubble Space Telescope's equipment
# bays, as two spacewalkers did it on Space Shuttle mission STS-125 (Servicing
# Mission 4, May 2009), written as an rplanes model.
#
# Public sources:
# - NASA, "STS-125: The Final Visit", Space Shuttle press kit (April 2009): the
#   spacewalk plan; the six nickel-hydrogen batteries in two modules of three, one
#   in equipment bay 2 and one in bay 3; each module about 460 lb, carried up on
#   the Super Lightweight Interchangeable Carrier (SLIC) in the payload bay.
# - NASA/GSFC and Lockheed Martin, "Hubble Space Telescope Servicing Mission 4
#   Media Reference Guide" (2009): the battery module change, the bay doors held
#   by latches, the pistol-grip tool (PGT) that drives the modules' bolts.
# - NASA STS-125 mission status reports and spacewalk summaries (May 2009): the
#   bay 2 battery module changed on the second spacewalk (Massimino and Good),
#   the bay 3 module on the fifth (Grunsfeld and Feustel), one crew member on the
#   shuttle's robot arm, the other free-floating, the module handed between them.
# - The Goddard battery engineers' accounts of the original 1990 batteries, which
#   had run for 19 years instead of the five planned, and of the new modules'
#   design for change on orbit (NASA Goddard news features, 2009).
# - Press reports of the spacewalks (e.g. Spaceflight Now and Associated Press
#   coverage, 15 and 18 May 2009).
# - NASA shuttle mission update, 15 May 2009 (second spacewalk): Good takes the
#   old module out of bay 2 (six connectors, 14 bolts) while Massimino frees the
#   new one from its stowage place in the SLIC (12 bolts); the two swap modules
#   at the carrier, Good installs the new one, Massimino stows the old one.
#
# The two spacewalkers are the robot's two arms: `ev1` rides the shuttle's robot
# arm on a foot restraint, `ev2` is free-floating. Each carries a pistol-grip tool
# of his own (two copies of one tool). The model is the bay 2 change.
#
# ASSUMPTIONS (not in the sources, chosen to be plausible; a tick is 5 minutes):
# - A1 the bay door is held by two latches, opened with the PGT; the door swings
#   open and is closed again at the end.
# - A2 the module is plugged into the bay's harness by one connector group,
#   demated and mated by hand.
# - A3 the module's 14 bolts in the bay need the PGT: its `remove` and `replace`
#   name that tool; the module is otherwise handled by hand (its connectors, and
#   sliding it out of and into the carrier slot), so its tool is the bare glove.
# - A4 the old module goes home in the carrier slot the new one came from (the
#   update's "stows the old"): `storage: {slic-slot: 1}` lets it in only once the
#   new one has left.
# - A5 the sites and how long travel between them takes: the airlock (where both
#   start and the tools are), the bay, the carrier; ticks as below.
# - A6 the durations of each act below.
# - A7 both spacewalkers may work on every part (the mission split the work, but
#   either could do each step; the update's split of the work is one plan of many).
# - A8 the 12 bolts that held the new module in the SLIC for launch are one unit,
#   `slic-launch-bolts`, at the carrier, driven with the PGT; it names the spare in
#   its `comes-before`, so they are out before the new module slides out.
# - A9 the launch bolts are driven again (put back) after the new module is out,
#   to hold the old one down for the landing; the model says "after the unstow",
#   not "over the old module", so a plan may drive them before the old one is in.

object: hubble-sm4-battery

robot:
  arms: [ev1, ev2]
  bare: {ev1: ev1-glove, ev2: ev2-glove}
  tools: [{pistol-grip-tool: 2}] # one each
  tool-rack: airlock-toolbox
  hand-over: true # the module passed from one spacewalker to the other

sites: # A5
  airlock: [home, airlock-toolbox]
  bay2: [bay2-latch-1, bay2-latch-2, bay2-door, battery-module, bay2-harness]
  carrier: [slic-slot, slic-launch-bolts]

storage: {slic-slot: 1} # A4: one module at a time

travel: # A5: ticks of 5 minutes, either way
  - [airlock, bay2, 3]
  - [airlock, carrier, 2]
  - [bay2, carrier, 4]

durations: # A6
  move: 1
  release: 1
  acquire: 1
  hand-over: 1
  drive-latch: 1
  swing-open: 1
  swing-shut: 1
  unbolt-module: 2
  bolt-module: 2
  slide-out: 1
  slide-in: 1
  unbolt-restraint: 3 # A8: 12 bolts
  bolt-restraint: 3
  demate-connectors: 1
  mate-connectors: 1

families:
  latch: # A1: a J-hook latch of the bay door, left on the door when open
    tool: pistol-grip-tool
    arms: [ev1, ev2]
    actions:
      detach: [drive-latch, open]
      attach: [drive-latch, closed]
    dismantle: [detach]
    reassemble: [attach]

  bay-door: # A1: swings open on its hinges
    tool: bare
    arms: [ev2, ev1]
    actions:
      detach: [swing-open, open]
      attach: [swing-shut, closed]
    dismantle: [detach]
    reassemble: [attach]

  harness: # A2: the bay's wiring the module plugs into; no goal here takes it out
    tool: bare
    arms: [ev1, ev2]
    actions:
      detach: [unclamp-harness, freespace]
      attach: [clamp-harness, bay2]
    dismantle: [detach]
    reassemble: [attach]

  launch-bolts: # A8, A9: the new module's launch restraint bolts at the carrier
    tool: pistol-grip-tool
    arms: [ev1, ev2]
    actions:
      detach: [unbolt-restraint, open]
      attach: [bolt-restraint, closed]
    dismantle: [detach]
    reassemble: [attach]

  battery-module: # A3: moved by hand, its bay bolts driven with the PGT
    tool: bare # the connectors are demated by hand, the slot is slid by hand
    arms: [ev1, ev2] # A7
    unplug: demate-connectors
    plug: mate-connectors
    actions:
      remove: [unbolt-module, freespace, pistol-grip-tool]
      stow: [slide-in, slic-slot]
      unstow: [slide-out, freespace]
      replace: [bolt-module, bay2, pistol-grip-tool]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]

units:
  bay2-latch-1: {family: latch, comes-before: [bay2-door]}
  bay2-latch-2: {family: latch, comes-before: [bay2-door]}
  bay2-door: {family: bay-door, comes-before: [battery-module, bay2-harness]}
  bay2-harness: {family: harness}
  battery-module: {family: battery-module, connects: [bay2-harness]}
  slic-launch-bolts: {family: launch-bolts, comes-before: [new-battery-module]} # A8

spares:
  new-battery-module: {family: battery-module, location: slic-slot}
