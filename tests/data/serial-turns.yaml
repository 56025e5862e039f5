object: random-object
robot:
  arms:
  - right-arm
  - left-arm
  bare:
    right-arm: null-tool-1
    left-arm: null-tool-2
  tools: []
  tool-rack: toolbox
families:
  fam0:
    tool: bare
    arms:
    - right-arm
    actions:
      detach:
      - loosen-fam0
      - freespace
      remove:
      - pull-fam0
      - freespace
      stow:
      - put-fam0
      - tool-box
      unstow:
      - take-fam0
      - freespace
      attach:
      - fix-fam0
      - satellite
      replace:
      - set-fam0
      - satellite
      adjust-in:
      - push-fam0
      - inset
      adjust-out:
      - pull-fam0
      - outset
    unplug: unplug-fam0
    plug: plug-fam0
  fam1:
    tool: bare
    arms:
    - left-arm
    actions:
      detach:
      - loosen-fam1
      - freespace
      remove:
      - pull-fam1
      - freespace
      stow:
      - put-fam1
      - tool-box
      unstow:
      - take-fam1
      - freespace
      attach:
      - fix-fam1
      - satellite
      replace:
      - set-fam1
      - satellite
      adjust-in:
      - push-fam1
      - inset
      adjust-out:
      - pull-fam1
      - outset
    unplug: unplug-fam1
    plug: plug-fam1
    dismantle:
    - detach
    reassemble:
    - attach
units:
  u0:
    family: fam1
    comes-before:
    - u1
  u1:
    family: fam0
