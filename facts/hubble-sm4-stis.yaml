# The in-place repair of the Space Telescope Imaging Spectrograph (STIS) on the
# Hubble Space Telescope, fourth servicing mission (STS-125), fourth spacewalk,
# 17 May 2009, as it was done. Written from public sources:
#   - NASA, "Hubble Servicing Mission 4" pages and the STS-125 press kit
#     (EVA 4 timeline: STIS repair) and the STS-125 mission status reports of
#     17 May 2009;
#   - NASA Goddard, the STIS repair press materials ("STIS Repair" fact sheet:
#     the fastener capture plate over the electronics box cover, the 111
#     fasteners, the low-voltage power supply board LVPS-2, the new cover with
#     its latches);
#   - ESA/Hubble, "Servicing Mission 4" pages (the STIS repair, the aliveness test);
#   - press reports of EVA 4 (the stubborn handrail bolt that had to be forced;
#     the handrail put in a disposal bag; the aliveness test passed that evening).
# Nothing here is a NASA procedure: durations and groupings are estimates.
# Every estimate or modelling choice is marked "ASSUMPTION" with its reason.
#
# The order the plan must show (and, by the rules, can only show):
#   handrail and clamp off and bagged -> capture plate on -> the fasteners out
#   -> the two wire bundles cut -> the old cover off with the plate -> the
#   power-supply board swapped -> the new cover latched -> the aliveness test.
# Nothing that stayed off in 2009 (handrail, clamp, fasteners, wires, plate,
# old cover) is ever put back: they have `put-back: false` or leave with a goal.

object: hubble-stis

robot:
  # ASSUMPTION: the two spacewalkers of EVA 4 stand for the robot's two arms;
  # the one at the worksite (on the foot restraint) is the first choice.
  arms: [worksite-arm, support-arm]
  bare: {worksite-arm: worksite-glove, support-arm: support-glove}
  # ASSUMPTION: one of each tool (the mission carried spares; one is enough to plan).
  tools: [power-tool, wire-cutter, card-extraction-tool]
  tool-rack: tool-caddy # ASSUMPTION: the tool caddy on the worksite stands for the rack

families:
  # The handrail across the STIS access panel: four bolts, one of which was
  # stripped and forced in 2009. Off and into the disposal bag, never refitted.
  handrail:
    tool: power-tool
    arms: [worksite-arm, support-arm]
    put-back: false
    actions:
      detach: [unbolt, freespace]
      stow: [bag, disposal-bag]
    dismantle: [detach, stow]
    # ASSUMPTION: four bolts, the stripped one forced: 6 ticks (a tick is about a minute)
    durations: {unbolt: 6}

  clamp:
    tool: bare
    arms: [worksite-arm, support-arm]
    put-back: false
    actions:
      detach: [unclamp, freespace]
      stow: [bag, disposal-bag]
    dismantle: [detach, stow]

  # ASSUMPTION: fitting the fastener capture plate is the one act on the unit
  # `capture-plate` (its place is the cover face it is fitted to); once on, it
  # stays with the old cover and leaves with it, so it is never touched again.
  capture-plate:
    tool: bare
    arms: [worksite-arm, support-arm]
    put-back: false
    actions:
      detach: [fit, over-cover]
    dismantle: [detach]
    durations: {fit: 3} # ASSUMPTION: 3 ticks to seat and clip the plate

  # The 111 fasteners of the electronics box cover, backed out into the capture
  # plate and left there (they leave with the cover).
  # ASSUMPTION: six groups of 18 and one of 3 (18 + ... + 3 = 111), each group one
  # unit; a fastener takes about 20 s, so a group of 18 takes 6 ticks.
  fasteners:
    tool: power-tool
    arms: [worksite-arm, support-arm]
    put-back: false
    actions:
      detach: [back-out, into-capture-plate]
    dismantle: [detach]
    durations: {back-out: 6}

  # The two wire bundles cut to free the cover: no plan can splice them again.
  wire-bundle:
    tool: wire-cutter
    arms: [worksite-arm, support-arm]
    put-back: false
    actions:
      detach: [cut, cut]
    dismantle: [detach]

  # The electronics box cover: the old one leaves with the plate and the
  # fasteners; the new one has two latches instead of 111 fasteners.
  cover:
    tool: bare
    arms: [worksite-arm, support-arm]
    actions:
      remove: [lift-off, freespace]
      stow: [bag, disposal-bag]
      unstow: [unpack, freespace]
      replace: [latch, closed]
      # The aliveness test, run once the box is closed. ASSUMPTION: in 2009 the
      # ground powered the instrument after the closeout and the new board
      # answered; an inspect touches its part (R5), and the closed box is what
      # can be touched then, so the test is the new cover's (it stands for the
      # box it closes).
      inspect: [aliveness-test, tested]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
    durations: {latch: 2, aliveness-test: 4} # ASSUMPTION: one tick per latch; four for the test


  # The low-voltage power supply board (LVPS-2), pulled with the card extraction tool.
  power-supply-board:
    tool: card-extraction-tool
    arms: [worksite-arm, support-arm]
    actions:
      remove: [pull, freespace]
      stow: [bag, disposal-bag]
      unstow: [unpack, freespace]
      replace: [seat, seated]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
    durations: {pull: 3, seat: 3} # ASSUMPTION: estimates

units:
  handrail: {family: handrail, comes-before: [capture-plate]}
  clamp: {family: clamp, comes-before: [capture-plate]}
  capture-plate:
    family: capture-plate
    comes-before:
      [fasteners-1, fasteners-2, fasteners-3, fasteners-4, fasteners-5, fasteners-6, fasteners-7]
  fasteners-1: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-2: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-3: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-4: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-5: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-6: {family: fasteners, comes-before: [wires-1, wires-2]}
  fasteners-7: # the last three fasteners
    family: fasteners
    comes-before: [wires-1, wires-2]
    durations: {back-out: 1}
  wires-1: {family: wire-bundle, comes-before: [old-cover]}
  wires-2: {family: wire-bundle, comes-before: [old-cover]}
  old-cover: {family: cover, comes-before: [lvps-2]}
  lvps-2: {family: power-supply-board}

spares:
  # ASSUMPTION: the repair kit's box at the worksite holds the new cover and board.
  new-cover: {family: cover, location: repair-kit}
  new-lvps-2: {family: power-supply-board, location: repair-kit}

scripts:
  # the box is tested once its new cover is latched
  swap-and-test:
    [remove target, stow target, unstow replacement, replace replacement, inspect replacement]

durations: {move: 2} # ASSUMPTION: two ticks between two places of the worksite
