# The laser battlestation of the seed paper (RPLANES, NASA JSC, 1988), Figures 2-6,
# read as docs/reference.md, The seed model, says. Where the paper is silent, a field is invented;
# every invented family, field or spare is marked "INVENTED" with the reason.
#
# Figure 2's schemata, by part number:
#   part1 screw1, screw2, door1      part6  radar-receiver-transmitter
#   part2 blanket                    part7  radar-antenna
#   part3 radar-antenna-cable        part8  comm-receiver-transmitter
#   part4 radar-power-cable          part9  comm-antenna-cable
#   part5 radar-rt-cable             part10 comm-antenna
# Its comes-before and comes-after are transcribed literally, part by part; the
# screws' "comes-before laser-door1-part1" is read as coming before door1.

object: laser-station

robot: # Figure 6
  arms: [right-arm, left-arm]
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
  tools: [screwdriver]
  tool-rack: toolbox # Figure 9: (MOVE RIGHT-ARM TO TOOLBOX) (REPLACE NULL-TOOL-1)

families:
  screw: # Figure 4, screw-characteristics; arms from screw-1
    tool: screwdriver
    arms: [right-arm, left-arm]
    actions:
      detach: [unscrew, outset]
      remove: [unscrew, toolbox]
      adjust-in: [screw, inset]
      adjust-out: [unscrew, outset]
      stow: [slide-in, tool-box]
      unstow: [slide-out, freespace]
      attach: [screw, inset]
      replace: [screw, inset]

  door: # Figure 3, door1; its tool is null-tool-1 or null-tool-2, the arm's bare tool
    tool: bare
    arms: [right-arm, left-arm]
    actions:
      detach: [open, laser-station]
      attach: [close, laser-station]
      adjust-in: [close, closed]
      adjust-out: [open, opened]
      stow: [stow, rack]
      unstow: [unstow, freespace]
      replace: [attach, laser-station]
      remove: [detach, rack]
    dismantle: [detach] # docs/reference.md, Family fields: a door swings open
    reassemble: [attach]

  # The blanket: Figure 9's verbs (REMOVE, SLIDE-IN ... IN TOOL-BOX, SLIDE-OUT,
  # REPLACE ... TO SATELLITE) fix remove, stow, unstow and replace (docs/reference.md, The seed model).
  blanket:
    tool: bare # Figure 9: the right arm handles it holding NULL-TOOL-1
    arms: [right-arm, left-arm] # Figure 9: the right arm; left second, as for all
    actions:
      remove: [remove, freespace] # the paper prints no state after REMOVE: freespace INVENTED
      stow: [slide-in, tool-box]
      unstow: [slide-out, freespace]
      replace: [replace, satellite]
      detach: [remove, freespace] # INVENTED: the paper never detaches a blanket
      attach: [replace, satellite] # INVENTED: the paper never attaches a blanket
      adjust-in: [tuck-in, satellite] # INVENTED: the paper never adjusts a blanket
      adjust-out: [pull-back, satellite] # INVENTED: the paper never adjusts a blanket
    dismantle: [remove, stow] # Figure 9: REMOVE then SLIDE-IN
    reassemble: [unstow, replace] # Figure 9: SLIDE-OUT then REPLACE

  # The cable: Figure 9 (UNPLUG, DETACH, FOLD ... IN TOOL-BOX), docs/reference.md, The model file, and
  # Figure 5's new-cable (arms, slide-out, plug-in).
  cable:
    tool: bare # Figure 5: null-tool-1 null-tool-2
    arms: [left-arm, right-arm] # Figure 5: first left-arm, second right-arm
    unplug: unplug # Figure 9: (UNPLUG RADAR-ST-CABLE)
    plug: plug-in # docs/reference.md, The model file
    actions:
      detach: [detach, freespace] # docs/reference.md, The model file
      remove: [detach, freespace] # Figure 9: the stow script's remove prints DETACH
      stow: [fold, tool-box] # Figure 9: (FOLD RADAR-ST-CABLE), to tool-box as in Figure 5
      unstow: [slide-out, freespace] # Figure 5, new-cable
      attach: [attach, satellite] # INVENTED: the paper never reattaches a cable
      replace: [plug-in, satellite] # Figure 5, new-cable
      # no adjust-in / adjust-out: a cable is not adjusted

  # INVENTED family: the paper defines no receiver-transmitter. A box held by captive
  # screws, so it takes the station's only tool, the screwdriver.
  receiver-transmitter:
    tool: screwdriver
    arms: [right-arm, left-arm]
    actions:
      detach: [unfasten, freespace]
      remove: [unfasten, freespace]
      stow: [slide-in, rack]
      unstow: [slide-out, freespace]
      attach: [fasten, satellite]
      replace: [fasten, satellite]
      adjust-in: [tighten, satellite]
      adjust-out: [loosen, satellite]

  # INVENTED family: the paper defines no antenna. Clipped on by hand, so bare;
  # the left arm first, like the cables it is plugged to.
  antenna:
    tool: bare
    arms: [left-arm, right-arm]
    actions:
      detach: [unclip, freespace]
      remove: [unclip, freespace]
      stow: [stow, rack]
      unstow: [unstow, freespace]
      attach: [clip, satellite]
      replace: [clip, satellite]
      adjust-in: [tilt-in, inboard]
      adjust-out: [tilt-out, outboard]

units: # Figure 2
  screw1: {family: screw, comes-before: [door1]} # part1
  screw2: {family: screw, comes-before: [door1]} # part1
  door1: {family: door, comes-before: [blanket]} # part1 -> part2
  blanket: # part2
    family: blanket
    comes-before: [radar-antenna-cable, radar-power-cable, radar-rt-cable]
  radar-antenna-cable: # part3
    family: cable
    connects: [radar-receiver-transmitter, radar-antenna] # INVENTED: the paper has no connects
    comes-before:
      [radar-power-cable, radar-receiver-transmitter, radar-antenna, comm-receiver-transmitter]
  radar-power-cable: # part4
    family: cable
    connects: [radar-receiver-transmitter] # INVENTED: its other end is wired to the station bus
    comes-before: [radar-receiver-transmitter, comm-receiver-transmitter, comm-antenna-cable]
  radar-rt-cable: # part5; the paper's Figure 9 prints RADAR-ST-CABLE
    family: cable
    connects: [radar-receiver-transmitter, comm-receiver-transmitter] # Figure 9's two unplugs
    comes-before: [radar-power-cable, radar-receiver-transmitter, comm-receiver-transmitter]
  radar-receiver-transmitter: # part6
    family: receiver-transmitter
    comes-before: [comm-receiver-transmitter]
    comes-after: [blanket]
  radar-antenna: # part7
    family: antenna
    comes-after: [radar-receiver-transmitter, comm-receiver-transmitter]
  comm-receiver-transmitter: # part8
    family: receiver-transmitter
    comes-after: [radar-receiver-transmitter]
  comm-antenna-cable: # part9
    family: cable
    connects: [comm-receiver-transmitter, comm-antenna] # INVENTED: the paper has no connects
    comes-before: [comm-receiver-transmitter, comm-antenna]
  comm-antenna: # part10
    family: antenna
    comes-after: [comm-receiver-transmitter]

spares:
  new-door: # Figure 5; its own action table overrides the door family's
    family: door
    location: rack
    actions:
      replace: [attach, satellite]
      adjust-in: [push, rack]
      adjust-out: [pull, rack]
      stow: [stow, rack]
      unstow: [unstow, freespace]
      remove: [detach, satellite]
  new-cable: # Figure 5
    family: cable
    location: toolbox
    actions:
      replace: [plug-in, satellite]
      remove: [slide-out, satellite]
      stow: [fold, tool-box]
      unstow: [slide-out, freespace]
  # INVENTED spares, so that every unit can be the target of a swap.
  new-screw: {family: screw, location: tool-box} # INVENTED
  new-blanket: {family: blanket, location: rack} # INVENTED
  new-receiver-transmitter: {family: receiver-transmitter, location: rack} # INVENTED
  new-antenna: {family: antenna, location: rack} # INVENTED
