"""Tests of rplanes.load.loader: the bundled models, merging, names, every conflict, goals."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from rplanes.errors import ModelError, Problem
from rplanes.load.loader import dismantle_set, load_model, model_from_text, resolve_goals
from rplanes.load.validate import render_key
from rplanes.model import SEED_SCRIPTS, ActionEntry, Goal, Model, ScriptStep

ROOT = Path(__file__).resolve().parent.parent
BAD = Path(__file__).resolve().parent / "data" / "bad"

# A small valid model that the conflict cases below break one edit at a time.
BASE = """\
object: tiny
robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
  tools: [screwdriver]
  tool-rack: toolbox
families:
  screw:
    tool: screwdriver
    arms: [right-arm, left-arm]
    actions:
      detach: [unscrew, outset]
      remove: [unscrew, outset]
      stow: [slide-in, tool-box]
      unstow: [slide-out, freespace]
      attach: [screw, inset]
      replace: [screw, inset]
  door:
    tool: bare
    arms: [right-arm, left-arm]
    actions:
      detach: [open, station]
      attach: [close, station]
      remove: [lift-off, freespace]
      stow: [stow, rack]
      unstow: [unstow, freespace]
      replace: [hang, station]
      adjust-in: [close, closed]
    dismantle: [detach]
    reassemble: [attach]
  cable:
    tool: bare
    arms: [left-arm, right-arm]
    unplug: unplug
    plug: plug-in
    actions:
      detach: [detach, freespace]
      remove: [detach, freespace]
      stow: [fold, tool-box]
      unstow: [unfold, freespace]
      attach: [attach, station]
      replace: [plug-in, station]
units:
  screw1: {family: screw, comes-before: [door1]}
  door1: {family: door, comes-before: [cable1]}
  cable1: {family: cable, connects: [box1]}
  box1: {family: screw, comes-after: [cable1]}
spares:
  new-screw: {family: screw, location: rack}
  new-cable: {family: cable, location: toolbox}
"""


def edit(old: str, new: str, text: str = BASE) -> str:
    """Return `text` with its one occurrence of `old` replaced by `new`."""
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def problems_of(text: str) -> list[Problem]:
    """Return the problems loading `text` reports (failing if it loads)."""
    with pytest.raises(ModelError) as caught:
        model_from_text(text, "t.yaml")
    return caught.value.problems


def position(text: str, needle: str, occurrence: int = 0) -> tuple[int, int]:
    """Return the 1-based line and column where `needle` starts in `text`."""
    at = -1
    for _ in range(occurrence + 1):
        at = text.index(needle, at + 1)
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


@pytest.fixture(scope="module")
def laser() -> Model:
    return load_model(ROOT / "facts" / "laser-station.yaml")


@pytest.fixture(scope="module")
def satellite() -> Model:
    return load_model(ROOT / "facts" / "simple-satellite.yaml")


# --- the bundled models ------------------------------------------------------------


def test_laser_station_transcribes_figure_2(laser: Model) -> None:
    assert laser.name == "laser-station"
    assert list(laser.units) == [
        "screw1",
        "screw2",
        "door1",
        "blanket",
        "radar-antenna-cable",
        "radar-power-cable",
        "radar-rt-cable",
        "radar-receiver-transmitter",
        "radar-antenna",
        "comm-receiver-transmitter",
        "comm-antenna-cable",
        "comm-antenna",
    ]
    assert laser.edges() == [
        ("screw1", "door1"),
        ("screw2", "door1"),
        ("door1", "blanket"),
        ("blanket", "radar-antenna-cable"),
        ("blanket", "radar-power-cable"),
        ("blanket", "radar-rt-cable"),
        ("blanket", "radar-receiver-transmitter"),
        ("radar-antenna-cable", "radar-power-cable"),
        ("radar-antenna-cable", "radar-receiver-transmitter"),
        ("radar-antenna-cable", "radar-antenna"),
        ("radar-antenna-cable", "comm-receiver-transmitter"),
        ("radar-power-cable", "radar-receiver-transmitter"),
        ("radar-power-cable", "comm-receiver-transmitter"),
        ("radar-power-cable", "comm-antenna-cable"),
        ("radar-rt-cable", "radar-power-cable"),
        ("radar-rt-cable", "radar-receiver-transmitter"),
        ("radar-rt-cable", "comm-receiver-transmitter"),
        ("radar-receiver-transmitter", "comm-receiver-transmitter"),
        ("radar-receiver-transmitter", "radar-antenna"),
        ("comm-receiver-transmitter", "radar-antenna"),
        ("comm-receiver-transmitter", "comm-antenna"),
        ("comm-antenna-cable", "comm-receiver-transmitter"),
        ("comm-antenna-cable", "comm-antenna"),
    ]
    assert laser.robot.bare == {"right-arm": "null-tool-1", "left-arm": "null-tool-2"}
    assert laser.robot.tools == ("screwdriver",)
    assert laser.robot.tool_rack == "toolbox"


def test_laser_station_reproduces_the_seed_goal(laser: Model) -> None:
    assert dismantle_set(laser, "radar-rt-cable") == ["screw1", "screw2", "door1", "blanket"]
    cable = laser.units["radar-rt-cable"]
    assert cable.connects == ("radar-receiver-transmitter", "comm-receiver-transmitter")
    assert (cable.unplug, cable.arms[0]) == ("unplug", "left-arm")
    assert cable.actions["remove"] == ActionEntry("detach", "freespace")
    assert cable.actions["stow"] == ActionEntry("fold", "tool-box")
    blanket = laser.units["blanket"]
    assert (blanket.dismantle, blanket.reassemble) == (("remove", "stow"), ("unstow", "replace"))
    assert blanket.actions["replace"] == ActionEntry("replace", "satellite")
    door = laser.units["door1"]
    assert (door.dismantle, door.reassemble, door.tool) == (("detach",), ("attach",), "bare")
    assert door.actions["detach"] == ActionEntry("open", "laser-station")
    screw = laser.units["screw1"]
    assert (screw.tool, screw.dismantle, screw.reassemble) == (
        "screwdriver",
        ("detach", "stow"),
        ("unstow", "attach"),
    )
    assert screw.actions["attach"] == ActionEntry("screw", "inset")


def test_laser_station_deepest_dismantle_sets(laser: Model) -> None:
    sizes = {name: len(dismantle_set(laser, name)) for name in laser.units}
    assert sizes["radar-antenna"] == sizes["comm-antenna"] == 10
    assert max(sizes.values()) == 10


def test_figure_5_spares_override_their_family(laser: Model) -> None:
    door = laser.spares["new-door"]
    assert (door.family, door.location) == ("door", "rack")
    assert door.actions["replace"] == ActionEntry("attach", "satellite")  # the spare's own
    assert door.actions["detach"] == ActionEntry("open", "laser-station")  # the family's
    cable = laser.spares["new-cable"]
    assert (cable.location, cable.arms, cable.plug) == (
        "toolbox",
        ("left-arm", "right-arm"),
        "plug-in",
    )
    assert cable.actions["remove"] == ActionEntry("slide-out", "satellite")
    assert set(laser.spares) == {
        "new-door",
        "new-cable",
        "new-screw",
        "new-blanket",
        "new-receiver-transmitter",
        "new-antenna",
    }


def test_every_laser_unit_is_a_stow_and_swap_target(laser: Model) -> None:
    for name, unit in laser.units.items():
        scripts = ["stow", "swap"] + [s for s in ("adjust-in", "adjust-out") if s in unit.actions]
        for script in scripts:
            [goal] = resolve_goals(laser, [Goal(script, name)])
            assert (goal.replacement is None) == (script != "swap")
    adjustable = [n for n, u in laser.units.items() if "adjust-in" in u.actions]
    assert len(adjustable) == 8  # all but the four cables


def test_simple_satellite(satellite: Model) -> None:
    assert len(satellite.units) == 14
    assert satellite.robot.tools == ("screwdriver", "hex-key")
    sizes = {name: len(dismantle_set(satellite, name)) for name in satellite.units}
    assert max(sizes.values()) == 6
    assert dismantle_set(satellite, "bus-harness") == [
        "latch-a1",
        "latch-a2",
        "door-a",
        "screw-b1",
        "screw-b2",
        "door-b",
    ]
    first_arms = {u.family: u.arms[0] for u in satellite.units.values()}
    assert len(set(first_arms.values())) == 2
    assert {s.family for s in satellite.spares.values()} == set(first_arms)
    assert satellite.units["bus-harness"].unplug == "unlock-connector"
    assert satellite.units["transponder"].actions["adjust-in"] == ActionEntry("point", "earth")
    assert satellite.units["transponder"].actions["detach"] == ActionEntry("unbolt", "freespace")
    assert satellite.durations == {"unbolt": 2, "bolt": 2}
    for name in satellite.units:
        resolve_goals(satellite, [Goal("stow", name)])
        resolve_goals(satellite, [Goal("swap", name)])


# --- merging, folding, scripts -------------------------------------------------------


def test_unit_overrides_any_family_field() -> None:
    text = edit(
        "  box1: {family: screw, comes-after: [cable1]}",
        """  box1:
    family: screw
    comes-after: [cable1]
    tool: bare
    arms: [left-arm]
    actions: {detach: [unbolt, freespace], adjust-in: [tighten, tight]}
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
    unplug: pull
    plug: push""",
    )
    box = model_from_text(text).units["box1"]
    assert (box.tool, box.arms, box.unplug, box.plug) == ("bare", ("left-arm",), "pull", "push")
    assert (box.dismantle, box.reassemble) == (("remove", "stow"), ("unstow", "replace"))
    assert box.actions == {
        "detach": ActionEntry("unbolt", "freespace"),
        "remove": ActionEntry("unscrew", "outset"),
        "stow": ActionEntry("slide-in", "tool-box"),
        "unstow": ActionEntry("slide-out", "freespace"),
        "attach": ActionEntry("screw", "inset"),
        "replace": ActionEntry("screw", "inset"),
        "adjust-in": ActionEntry("tighten", "tight"),
    }
    screw = model_from_text(text).units["screw1"]
    assert (screw.tool, screw.arms) == ("screwdriver", ("right-arm", "left-arm"))


def test_spare_overrides_family_fields() -> None:
    text = edit(
        "  new-screw: {family: screw, location: rack}",
        "  new-screw: {family: screw, location: rack, arms: [left-arm], unplug: x}",
    )
    spare = model_from_text(text).spares["new-screw"]
    assert (spare.arms, spare.unplug, spare.location) == (("left-arm",), "x", "rack")
    assert spare.actions["stow"] == ActionEntry("slide-in", "tool-box")


def test_defaults_of_dismantle_and_reassemble() -> None:
    model = model_from_text(BASE)
    assert model.units["cable1"].dismantle == ("detach", "stow")
    assert model.units["cable1"].reassemble == ("unstow", "attach")
    assert model.units["door1"].dismantle == ("detach",)


def test_comes_after_is_folded_in_order_without_duplicates() -> None:
    text = edit(
        "  box1: {family: screw, comes-after: [cable1]}",
        """  box1: {family: screw, comes-after: [cable1]}
  box2: {family: screw, comes-after: [cable1, screw1]}
  box3: {family: screw, comes-after: [cable1], comes-before: [box2, box2]}""",
    )
    model = model_from_text(
        edit("connects: [box1]}", "connects: [box1], comes-before: [box3]}", text)
    )
    assert model.units["cable1"].comes_before == ("box3", "box1", "box2")
    assert model.units["screw1"].comes_before == ("door1", "box2")
    assert model.units["box3"].comes_before == ("box2",)
    assert dismantle_set(model, "box2") == ["screw1", "door1", "cable1", "box3"]


def test_seed_scripts_are_always_there_and_a_model_adds_or_replaces() -> None:
    assert model_from_text(BASE).scripts == SEED_SCRIPTS
    text = BASE + "scripts:\n  stow: [detach target, stow target]\n  nudge: [adjust-in target]\n"
    scripts = model_from_text(text).scripts
    assert list(scripts) == ["swap", "stow", "adjust-in", "adjust-out", "nudge"]
    assert scripts["stow"] == (ScriptStep("detach", "target"), ScriptStep("stow", "target"))
    assert scripts["nudge"] == (ScriptStep("adjust-in", "target"),)
    assert scripts["swap"] == SEED_SCRIPTS["swap"]


def test_durations_are_positive_integers() -> None:
    model = model_from_text(BASE + "durations: {move: 2, unscrew: '3', plug: 01}\n")
    assert model.durations == {"move": 2, "unscrew": 3, "plug": 1}
    assert model.duration("act", "unscrew") == 3


NAMES = """\
object: "1"
robot:
  arms: [on, off]
  bare: {on: no, off: yes}
  tools: [null]
  tool-rack: ~
families:
  1:
    tool: "null"
    arms: [on, off]
    actions:
      detach: [true, 0]
      stow: [false, 1.5]
      unstow: [y, n]
      attach: [Yes, NO]
      remove: [detach, "#x"]
      replace: [put, "a: b"]
units:
  no: {family: 1, comes-before: ["a b"]}
  "a b": {family: 1, comes-before: ['Door"1']}
  'Door"1': {family: 1, comes-before: ["x). #false."]}
  "x). #false.": {family: 1, comes-before: [100%]}
  100%: {family: 1, comes-before: [on]}
  on: {family: 1}
spares:
  off: {family: 1, location: 2}
durations: {true: 3}
"""


def test_names_stay_the_strings_written() -> None:
    model = model_from_text(NAMES)
    assert model.name == "1"
    assert model.robot.arms == ("on", "off")
    assert model.robot.bare == {"on": "no", "off": "yes"}
    assert (model.robot.tools, model.robot.tool_rack) == (("null",), "~")
    assert list(model.units) == ["no", "a b", 'Door"1', "x). #false.", "100%", "on"]
    unit = model.units["no"]
    assert (unit.family, unit.tool, unit.comes_before) == ("1", "null", ("a b",))
    assert unit.actions["detach"] == ActionEntry("true", "0")
    assert unit.actions["stow"] == ActionEntry("false", "1.5")
    assert unit.actions["attach"] == ActionEntry("Yes", "NO")
    assert unit.actions["replace"] == ActionEntry("put", "a: b")
    assert model.spares["off"].location == "2"
    assert model.durations == {"true": 3}
    assert dismantle_set(model, "on") == ["no", "a b", 'Door"1', "x). #false.", "100%"]


def test_key_paths_quote_names_that_are_not_plain() -> None:
    assert render_key(("units", "door1", "comes-before", 0)) == "units.door1.comes-before[0]"
    assert render_key(("units", "a b", "family")) == 'units["a b"].family'
    assert render_key(("units", 'Door"1')) == 'units["Door\\"1"]'
    text = edit("comes-before: ['Door\"1']", "comes-before: [door9]", NAMES)
    [problem] = problems_of(text)
    assert problem.key == 'units["a b"].comes-before[0]'


# --- every conflict class --------------------------------------------------------------

ROBOT_BLOCK = BASE[BASE.index("robot:") : BASE.index("families:")]
UNITS_BLOCK = BASE[BASE.index("units:") : BASE.index("spares:")]
BOX1 = "  box1: {family: screw, comes-after: [cable1]}"
NEW_SCREW = "  new-screw: {family: screw, location: rack}"
SCREW_TOOL = "    tool: screwdriver\n    arms: [right-arm, left-arm]\n"

# (case, old text, new text, the key of the one problem expected, a part of its message)
CONFLICTS = [
    ("unknown top key", "object: tiny\n", "object: tiny\ncolour: red\n", "colour", "unknown key"),
    (
        "unknown robot key",
        "  tool-rack: toolbox\n",
        "  tool-rack: toolbox\n  legs: 2\n",
        "robot.legs",
        "unknown key legs",
    ),
    (
        "unknown family key",
        "    plug: plug-in\n",
        "    plug: plug-in\n    colour: red\n",
        "families.cable.colour",
        "unknown key colour",
    ),
    ("unknown unit key", BOX1, BOX1[:-1] + ", colour: red}", "units.box1.colour", "unknown key"),
    (
        "spares have no connects",
        NEW_SCREW,
        NEW_SCREW[:-1] + ", connects: [box1]}",
        "spares.new-screw.connects",
        "unknown key connects",
    ),
    (
        "action entry of one element",
        "      detach: [unscrew, outset]\n",
        "      detach: [unscrew]\n",
        "families.screw.actions.detach",
        "an action entry is a list [verb, where] or [verb, where, tool], found a list of 1",
    ),
    (
        "action entry a scalar",
        "      detach: [unscrew, outset]\n",
        "      detach: unscrew\n",
        "families.screw.actions.detach",
        "an action entry is a list [verb, where] or [verb, where, tool], found `unscrew`",
    ),
    ("missing object", "object: tiny\n", "", "object", "missing required key object"),
    ("missing robot", ROBOT_BLOCK, "", "robot", "missing required key robot"),
    (
        "missing robot.arms",
        "robot:\n  arms: [right-arm, left-arm]\n",
        "robot:\n",
        "robot.arms",
        "missing required key arms",
    ),
    (
        "missing robot.bare",
        "  bare: {right-arm: null-tool-1, left-arm: null-tool-2}\n",
        "",
        "robot.bare",
        "missing required key bare",
    ),
    (
        "missing robot.tool-rack",
        "  tool-rack: toolbox\n",
        "",
        "robot.tool-rack",
        "missing required key tool-rack",
    ),
    ("missing units", UNITS_BLOCK, "", "units", "missing required key units"),
    ("no units", UNITS_BLOCK, "units: {}\n", "units", "the object has no units"),
    (
        "unit without family",
        BOX1,
        "  box1: {comes-after: [cable1]}",
        "units.box1.family",
        "missing",
    ),
    (
        "spare without family",
        NEW_SCREW,
        "  new-screw: {location: rack}",
        "spares.new-screw.family",
        "missing required key family",
    ),
    (
        "spare without location",
        NEW_SCREW,
        "  new-screw: {family: screw}",
        "spares.new-screw.location",
        "missing required key location",
    ),
    (
        "a name where a list is needed",
        SCREW_TOOL,
        "    tool: screwdriver\n    arms: right-arm\n",
        "families.screw.arms",
        "expected a list, found `right-arm`",
    ),
    (
        "a list where a mapping is needed",
        "  door1: {family: door, comes-before: [cable1]}",
        "  door1: [door, cable1]",
        "units.door1",
        "expected a mapping, found a list of 2",
    ),
    (
        "a list where a name is needed",
        "  tool-rack: toolbox\n",
        "  tool-rack: [toolbox]\n",
        "robot.tool-rack",
        "expected a name, found a list of 1",
    ),
    (
        "an empty name",
        "  tool-rack: toolbox\n",
        "  tool-rack:\n",
        "robot.tool-rack",
        "expected a name, found nothing",
    ),
    (
        "a duplicate key",
        BOX1,
        "  box1: {family: screw, family: door, comes-after: [cable1]}",
        "units.box1.family",
        "duplicate key family",
    ),
    (
        "unknown unit in comes-before",
        "comes-before: [cable1]}",
        "comes-before: [cabel1]}",
        "units.door1.comes-before[0]",
        "unknown unit cabel1 (did you mean cable1?)",
    ),
    (
        "unknown unit in comes-after",
        BOX1,
        "  box1: {family: screw, comes-after: [cable1, box9]}",
        "units.box1.comes-after[1]",
        "unknown unit box9",
    ),
    (
        "unknown unit in connects",
        "connects: [box1]",
        "connects: [box2]",
        "units.cable1.connects[0]",
        "unknown unit box2 (did you mean box1?)",
    ),
    (
        "a unit plugged into itself",
        "connects: [box1]",
        "connects: [cable1]",
        "units.cable1.connects[0]",
        "a unit cannot plug into itself",
    ),
    (
        "unknown family",
        BOX1,
        "  box1: {family: screws, comes-after: [cable1]}",
        "units.box1.family",
        "unknown family screws (did you mean screw?)",
    ),
    (
        "unknown family of a spare",
        NEW_SCREW,
        "  new-screw: {family: bolt, location: rack}",
        "spares.new-screw.family",
        "unknown family bolt",
    ),
    (
        "unknown arm in a family's arms",
        "    arms: [left-arm, right-arm]\n",
        "    arms: [left-arm, rihgt-arm]\n",
        "families.cable.arms[1]",
        "unknown arm rihgt-arm (did you mean right-arm?)",
    ),
    (
        "unknown arm in a unit's arms",
        BOX1,
        BOX1[:-1] + ", arms: [middle-arm]}",
        "units.box1.arms[0]",
        "unknown arm middle-arm",
    ),
    (
        "unknown tool",
        "    tool: screwdriver\n",
        "    tool: screwdrier\n",
        "families.screw.tool",
        "unknown tool screwdrier (did you mean screwdriver?)",
    ),
    (
        "unknown tool of a unit",
        BOX1,
        BOX1[:-1] + ", tool: hammer}",
        "units.box1.tool",
        "unknown tool hammer",
    ),
    (
        "unknown abstract action in actions",
        "      adjust-in: [close, closed]\n",
        "      adjust-inn: [close, closed]\n",
        "families.door.actions.adjust-inn",
        "unknown abstract action adjust-inn (did you mean adjust-in?)",
    ),
    (
        "unknown abstract action in dismantle",
        "    dismantle: [detach]\n",
        "    dismantle: [dettach]\n",
        "families.door.dismantle[0]",
        "unknown abstract action dettach (did you mean detach?)",
    ),
    (
        "unknown abstract action in reassemble",
        "    reassemble: [attach]\n",
        "    reassemble: [atach]\n",
        "families.door.reassemble[0]",
        "unknown abstract action atach",
    ),
    (
        "unknown abstract action in a script",
        "spares:",
        "scripts:\n  fix: [remove target, polish target]\nspares:",
        "scripts.fix[1]",
        "unknown abstract action polish",
    ),
    (
        "unknown role in a script",
        "spares:",
        "scripts:\n  fix: [remove spare, stow target]\nspares:",
        "scripts.fix[0]",
        "unknown role spare",
    ),
    (
        "a script step that is not ACTION ROLE",
        "spares:",
        "scripts:\n  fix: [remove]\nspares:",
        "scripts.fix[0]",
        "a step is `ACTION ROLE`, found `remove`",
    ),
    (
        "an empty script",
        "spares:",
        "scripts:\n  fix: []\nspares:",
        "scripts.fix",
        "a script needs at least one step",
    ),
    (
        "a script out of status order",
        "spares:",
        "scripts:\n  fix: [stow target]\nspares:",
        "scripts.fix[0]",
        "the target: stow needs the part loose, but at that point it is attached",
    ),
    (
        "a script replacing a target that stays attached",
        "spares:",
        "scripts:\n  fix: [unstow replacement, replace replacement]\nspares:",
        "scripts.fix",
        "the replacement is put in place while the target stays attached",
    ),
    (
        "a comes-before cycle",
        BOX1,
        BOX1[:-1] + ", comes-before: [screw1]}",
        "units.screw1.comes-before[0]",
        "comes-before cycle: screw1 -> door1 -> cable1 -> box1 -> screw1",
    ),
    (
        "a unit that comes before itself",
        "comes-before: [cable1]}",
        "comes-before: [cable1, door1]}",
        "units.door1.comes-before[1]",
        "comes-before cycle: door1 -> door1",
    ),
    (
        "the family's table lacks an action of the default dismantle",
        "      stow: [slide-in, tool-box]\n",
        "",
        "families.screw.actions",
        "dismantle needs stow, which the action table of family screw lacks",
    ),
    (
        "a unit's dismantle needs an action its table lacks",
        BOX1,
        BOX1[:-1] + ", dismantle: [adjust-out, detach, stow]}",
        "units.box1.dismantle[0]",
        "dismantle needs adjust-out, which the action table of unit box1 lacks",
    ),
    (
        "connects but no unplug verb",
        "    unplug: unplug\n",
        "",
        "units.cable1.connects",
        "cable1 connects to box1 but has no unplug verb",
    ),
    (
        "connects but no plug verb",
        "    plug: plug-in\n",
        "",
        "units.cable1.connects",
        "cable1 connects to box1 but has no plug verb",
    ),
    (
        "no permitted arm can hold the tool",
        BOX1,
        BOX1[:-1] + ", tool: null-tool-1, arms: [left-arm]}",
        "units.box1.tool",
        "the tool of unit box1, null-tool-1, is the bare tool of right-arm, which is not "
        "one of its arms (left-arm): no arm can ever act on it",
    ),
    (
        "an arm listed twice in the robot",
        "  arms: [right-arm, left-arm]\n  bare",
        "  arms: [right-arm, left-arm, right-arm]\n  bare",
        "robot.arms[2]",
        "right-arm is listed twice",
    ),
    (
        "an arm listed twice in a family",
        "    arms: [left-arm, right-arm]\n",
        "    arms: [left-arm, left-arm]\n",
        "families.cable.arms[1]",
        "left-arm is listed twice",
    ),
    (
        "an unknown arm given a bare tool",
        "left-arm: null-tool-2}",
        "left-arm: null-tool-2, third-arm: null-tool-3}",
        "robot.bare.third-arm",
        "unknown arm third-arm",
    ),
    (
        "a bare tool shared by two arms",
        "left-arm: null-tool-2}",
        "left-arm: null-tool-1}",
        "robot.bare.left-arm",
        "null-tool-1 is already the bare tool of right-arm",
    ),
    (
        "a bare tool that is a robot tool",
        "left-arm: null-tool-2}",
        "left-arm: screwdriver}",
        "robot.bare.left-arm",
        "screwdriver is a robot tool, so it cannot be a bare tool too",
    ),
    (
        "a duration of a verb the model lacks",
        "spares:",
        "durations: {unscrw: 2}\nspares:",
        "durations.unscrw",
        "unscrw is neither a primitive kind nor a verb (did you mean unscrew?)",
    ),
    (
        "a dismantle that leaves the unit attached",
        "    dismantle: [detach]\n",
        "    dismantle: [adjust-in]\n",
        "families.door.dismantle",
        "dismantle leaves family door attached, so it would still be in the way",
    ),
    (
        "a dismantle out of status order",
        "    dismantle: [detach]\n",
        "    dismantle: [detach, unstow]\n",
        "families.door.dismantle[1]",
        "unstow needs the part stowed, but at that point it is loose",
    ),
    (
        "a reassemble that does not end attached",
        "    reassemble: [attach]\n",
        "    reassemble: []\n",
        "families.door.reassemble",
        "reassemble leaves family door loose, not attached again",
    ),
    (
        "a unit's reassemble out of status order",
        "  screw1: {family: screw, comes-before: [door1]}",
        "  screw1: {family: screw, comes-before: [door1], reassemble: [attach]}",
        "units.screw1.reassemble[0]",
        "attach needs the part loose, but at that point it is stowed (after dismantle)",
    ),
    (
        "a spare named like a unit",
        NEW_SCREW,
        NEW_SCREW + "\n  box1: {family: screw, location: rack}",
        "spares.box1",
        "a unit is also called box1",
    ),
]


@pytest.mark.parametrize(
    ("old", "new", "key", "message"),
    [case[1:] for case in CONFLICTS],
    ids=[case[0] for case in CONFLICTS],
)
def test_each_conflict_is_one_problem_at_its_key(
    old: str, new: str, key: str, message: str
) -> None:
    problems = problems_of(edit(old, new))
    assert [p.key for p in problems] == [key]
    assert message in problems[0].message
    assert problems[0].fix
    assert problems[0].file == "t.yaml"


@pytest.mark.parametrize("value", ["0", "-1", "1.5", "x", "''", "[1]", "\N{FULLWIDTH DIGIT ONE}"])
def test_a_duration_that_is_not_a_positive_integer(value: str) -> None:
    [problem] = problems_of(BASE + f"durations: {{move: {value}}}\n")
    assert problem.key == "durations.move"
    assert problem.line == BASE.count("\n") + 1


def test_a_problem_has_the_line_and_column_of_its_key() -> None:
    text = edit("comes-before: [cable1]}", "comes-before: [cabel1]}")
    [problem] = problems_of(text)
    assert (problem.line, problem.column) == position(text, "cabel1")
    text = edit("    plug: plug-in\n", "    plug: plug-in\n    colour: red\n")
    [problem] = problems_of(text)
    assert (problem.line, problem.column) == position(text, "colour")


def test_an_inherited_field_is_placed_at_its_unit() -> None:
    text = edit("    unplug: unplug\n", "")
    [problem] = problems_of(text)
    assert (problem.line, problem.column) == position(text, "connects: [box1]")


def test_an_unknown_bare_arm_also_leaves_an_arm_without_bare_tool() -> None:
    problems = problems_of(edit("left-arm: null-tool-2}", "left-leg: null-tool-2}"))
    assert [(p.key, p.message) for p in problems] == [
        ("robot.bare", "arm left-arm has no bare tool"),
        ("robot.bare.left-leg", "unknown arm left-leg (did you mean left-arm?)"),
    ]


def test_a_family_mistake_is_reported_once_not_per_unit() -> None:
    text = edit("    reassemble: [attach]\n", "    reassemble: [unstow]\n")
    text = edit("  box1: {family: screw,", "  door2: {family: door}\n  box1: {family: screw,", text)
    problems = problems_of(text)
    assert [p.key for p in problems] == ["families.door.reassemble[0]"]


def test_yaml_syntax_error_has_line_and_column() -> None:
    with pytest.raises(ModelError) as caught:
        load_model(BAD / "syntax.yaml")
    [problem] = caught.value.problems
    assert problem.file == str(BAD / "syntax.yaml")
    assert (problem.key, problem.line, problem.column) == ("", 5, 7)
    assert problem.message.startswith("YAML syntax error: expected ',' or ']'")


def test_a_second_document_is_a_syntax_error() -> None:
    [problem] = problems_of(BASE + "---\nobject: other\n")
    assert problem.message.startswith("YAML syntax error")
    assert problem.line == BASE.count("\n") + 1


def test_top_level_must_be_a_mapping() -> None:
    with pytest.raises(ModelError) as caught:
        load_model(BAD / "not-a-mapping.yaml")
    [problem] = caught.value.problems
    assert (problem.key, problem.line, problem.column) == ("", 2, 1)
    assert problem.message == "expected a mapping, found a list of 2"


def test_empty_file() -> None:
    [problem] = problems_of("# nothing\n")
    assert problem.message == "the file is empty"


def test_missing_file() -> None:
    with pytest.raises(ModelError) as caught:
        load_model(BAD / "no-such-file.yaml")
    assert caught.value.problems[0].message.startswith("cannot read the model file")


def test_all_problems_are_reported_at_once_in_file_order() -> None:
    with pytest.raises(ModelError) as caught:
        load_model(BAD / "three-problems.yaml")
    problems = caught.value.problems
    assert [(p.key, p.line, p.column) for p in problems] == [
        ("families.door.colour", 12, 5),
        ("units.door1.comes-before[0]", 17, 40),
        ("durations.move", 19, 13),
    ]
    assert str(caught.value).count("\n") == 2


def test_every_cycle_is_named_in_order() -> None:
    with pytest.raises(ModelError) as caught:
        load_model(BAD / "cycle.yaml")
    assert [(p.key, p.message) for p in caught.value.problems] == [
        ("units.a.comes-before[0]", "comes-before cycle: a -> b -> c -> a"),
        ("units.d.comes-before[0]", "comes-before cycle: d -> d"),
    ]


# --- goals -------------------------------------------------------------------------------


def goal_problems(model: Model, goals: list[Goal]) -> list[tuple[str, str]]:
    """Return (key, message) of each problem resolving `goals` reports."""
    with pytest.raises(ModelError) as caught:
        resolve_goals(model, goals)
    assert all(p.file == "goals" for p in caught.value.problems)
    return [(p.key, p.message) for p in caught.value.problems]


def test_a_swap_gets_the_first_spare_of_its_family(laser: Model) -> None:
    goals = resolve_goals(laser, [Goal("swap", "door1"), Goal("stow", "radar-rt-cable")])
    assert goals == [Goal("swap", "door1", "new-door"), Goal("stow", "radar-rt-cable", None)]


def test_a_chosen_spare_is_one_no_goal_names(satellite: Model) -> None:
    goals = resolve_goals(
        satellite,
        [Goal("swap", "data-cable"), Goal("swap", "power-cable", "new-cable-1")],
    )
    assert [g.replacement for g in goals] == ["new-cable-2", "new-cable-1"]


def test_a_swap_with_no_spare_left(laser: Model) -> None:
    problems = goal_problems(
        laser, [Goal("swap", "radar-rt-cable"), Goal("swap", "comm-antenna-cable")]
    )
    assert problems == [
        (
            "goals[1].replacement",
            "a swap with no spare of the target's family: no unused spare of family cable "
            "for comm-antenna-cable",
        )
    ]


def test_a_spare_of_another_family(laser: Model) -> None:
    assert goal_problems(laser, [Goal("swap", "door1", "new-cable")]) == [
        ("goals[0].replacement", "new-cable is of family cable, but door1 is of family door")
    ]


def test_a_replacement_for_a_script_without_one(laser: Model) -> None:
    assert goal_problems(laser, [Goal("stow", "door1", "new-door")]) == [
        ("goals[0].replacement", "script stow takes no replacement")
    ]


def test_unknown_spare_script_and_target(laser: Model) -> None:
    problems = goal_problems(
        laser,
        [Goal("swap", "door1", "new-dor"), Goal("swop", "screw1"), Goal("stow", "door2")],
    )
    assert problems == [
        (
            "goals[0].replacement",
            "new-dor is not a spare of laser-station (did you mean new-door?)",
        ),
        ("goals[1].script", "unknown script swop (did you mean swap?)"),
        ("goals[2].target", "door2 is not a unit of laser-station (did you mean door1?)"),
    ]


def test_an_unknown_target_lists_the_units_briefly(laser: Model) -> None:
    with pytest.raises(ModelError) as caught:
        resolve_goals(laser, [Goal("stow", "zzz")], source="command line")
    [problem] = caught.value.problems
    assert problem.file == "command line"
    assert problem.fix == (
        "target one of its units: screw1, screw2, door1, blanket, radar-antenna-cable, "
        "radar-power-cable and 6 more"
    )


def test_a_spare_is_not_a_target(laser: Model) -> None:
    assert goal_problems(laser, [Goal("stow", "new-door")]) == [
        ("goals[0].target", "new-door is a spare, not a unit of laser-station")
    ]


def test_two_goals_on_one_unit_and_one_spare_in_two_goals(laser: Model) -> None:
    problems = goal_problems(
        laser,
        [
            Goal("swap", "screw1", "new-screw"),
            Goal("swap", "screw2", "new-screw"),
            Goal("adjust-in", "screw1"),
        ],
    )
    assert problems == [
        ("goals[1].replacement", "new-screw is already the replacement of goals[0]"),
        ("goals[2].target", "screw1 is already the target of goals[0]"),
    ]


def test_a_step_the_target_cannot_do(laser: Model) -> None:
    assert goal_problems(laser, [Goal("adjust-in", "radar-rt-cable")]) == [
        (
            "goals[0].target",
            "script adjust-in needs adjust-in on radar-rt-cable, which its action table lacks",
        )
    ]


def test_a_step_the_spare_cannot_do(laser: Model) -> None:
    spare = laser.spares["new-cable"]
    actions = {k: v for k, v in spare.actions.items() if k != "unstow"}
    model = replace(laser, spares={**laser.spares, "new-cable": replace(spare, actions=actions)})
    assert goal_problems(model, [Goal("swap", "radar-rt-cable")]) == [
        (
            "goals[0].replacement",
            "script swap needs unstow on new-cable, which its action table lacks",
        )
    ]


def test_a_combined_action_list_out_of_status_order(laser: Model) -> None:
    scripts = {**laser.scripts, "odd": (ScriptStep("stow", "target"),)}
    model = replace(laser, scripts=scripts)
    assert goal_problems(model, [Goal("odd", "door1")]) == [
        (
            "goals[0].target",
            "door1 cannot run stow from attached: stow needs the part loose, "
            "but at that point it is attached",
        )
    ]


def test_a_target_that_stays_and_is_dismantled_for_another_goal(laser: Model) -> None:
    goals = [Goal("adjust-in", "door1"), Goal("stow", "radar-rt-cable")]
    assert resolve_goals(laser, goals) == goals
    door = replace(laser.units["door1"], reassemble=("unstow", "attach"))
    model = replace(laser, units={**laser.units, "door1": door})
    assert goal_problems(model, goals) == [
        (
            "goals[0].target",
            "door1 cannot run adjust-in, detach, unstow, attach from attached: "
            "unstow needs the part stowed, but at that point it is loose",
        )
    ]


def test_dismantle_set_is_in_file_order(satellite: Model) -> None:
    assert dismantle_set(satellite, "power-distribution-unit") == [
        "latch-a1",
        "latch-a2",
        "door-a",
        "power-cable",
        "battery-box",
    ]
    assert dismantle_set(satellite, "latch-a1") == []
    with pytest.raises(KeyError):
        dismantle_set(satellite, "nothing")
