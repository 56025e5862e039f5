"""Loading what real jobs add: sites, travel, tool copies, a tool per action, hand-over.

Every bad value is one problem at its key path, line and column, with a fix;
`rplanes solve` exits 2 on it.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from rplanes.errors import ModelError, Problem
from rplanes.load.loader import model_from_text
from rplanes.model import ActionEntry

BASE = """\
object: bay
robot:
  arms: [ev1, ev2]
  bare: {ev1: glove-1, ev2: glove-2}
  tools: [{pgt: 2}, wrench]
  tool-rack: toolbox
  hand-over: true
sites:
  bay2: [door, module]
  carrier: [slot-a, slot-b]
travel:
  - [bay2, carrier, 6]
  - [bay2, toolbox, 3]
durations: {travel: 4, hand-over: 2}
families:
  module:
    tool: bare
    arms: [ev1, ev2]
    actions:
      remove: [unbolt, freespace, pgt]
      stow: [bolt, slot-b, pgt]
      unstow: [unbolt, freespace, pgt]
      replace: [bolt, bay2, pgt]
      detach: [unhook, freespace]
      attach: [hook, bay2]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
units:
  door: {family: module, comes-before: [module], dismantle: [detach], reassemble: [attach]}
  module: {family: module}
spares:
  new-module: {family: module, location: slot-a}
"""


def edit(old: str, new: str, text: str = BASE) -> str:
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def problems_of(text: str) -> list[Problem]:
    with pytest.raises(ModelError) as caught:
        model_from_text(text, "t.yaml")
    return caught.value.problems


def test_the_keys_of_real_jobs_load() -> None:
    model = model_from_text(BASE, "t.yaml")
    assert model.robot.tools == ("pgt", "wrench")
    assert model.robot.copies == {"pgt": 2}
    assert model.robot.copies_of("pgt") == 2 and model.robot.copies_of("wrench") == 1
    assert model.robot.hand_over
    assert model.sites == {"bay2": ("door", "module"), "carrier": ("slot-a", "slot-b")}
    assert model.travel == {frozenset(("bay2", "carrier")): 6, frozenset(("bay2", "toolbox")): 3}
    assert model.units["module"].actions["remove"] == ActionEntry("unbolt", "freespace", "pgt")
    assert model.units["module"].actions["detach"].tool is None
    assert model.units["module"].tool_for("remove") == "pgt"
    assert model.units["module"].tool_for(None) == "bare"  # unplug and plug keep the part's


def test_move_lengths_by_site() -> None:
    model = model_from_text(BASE, "t.yaml")
    assert model.move_ticks("door", "module") == 1  # one site: durations.move
    assert model.move_ticks("module", "slot-a") == 6  # travel, either order
    assert model.move_ticks("slot-a", "door") == 6
    assert model.move_ticks("toolbox", "door") == 3  # a place in no site stands for itself
    assert model.move_ticks("home", "slot-a") == 4  # no pair given: durations.travel
    assert model.move_ticks("door", "door") == 1  # a move to where the arm is


def test_a_model_without_the_new_keys_means_what_it_meant() -> None:
    model = model_from_text(Path("facts/laser-station.yaml").read_text(), "laser.yaml")
    assert model.sites == {} and model.travel == {} and model.robot.copies == {}
    assert not model.robot.hand_over
    assert all(e.tool is None for u in model.units.values() for e in u.actions.values())


@pytest.mark.parametrize(
    ("old", "new", "key", "message", "line", "column"),
    [
        (
            "carrier: [slot-a, slot-b]",
            "carrier: [slot-a, door]",
            "sites.carrier[1]",
            "door is already in site bay2",
            10,
            21,
        ),
        (
            "carrier: [slot-a, slot-b]",
            "carrier: [slot-a, slot-z]",
            "sites.carrier[1]",
            "slot-z is no place of the model",
            10,
            21,
        ),
        (
            "- [bay2, carrier, 6]",
            "- [bay2, cargo, 6]",
            "travel[0][1]",
            "unknown site cargo",
            12,
            12,
        ),
        ("- [bay2, carrier, 6]", "- [bay2, carrier, 0]", "travel[0][2]", "found `0`", 12, 21),
        ("- [bay2, carrier, 6]", "- [bay2, carrier, -2]", "travel[0][2]", "found `-2`", 12, 21),
        ("- [bay2, carrier, 6]", "- [bay2, bay2, 6]", "travel[0]", "paired with itself", 12, 5),
        (
            "- [bay2, carrier, 6]",
            "- [bay2, carrier, 9]",
            "travel[0]",
            "lasts 9 ticks, but the walk bay2 -> toolbox -> carrier lasts 7",
            12,
            5,
        ),
        (
            "durations: {travel: 4, hand-over: 2}",
            "durations: {travel: 4, hand-over: 2, move: 7}",
            "sites.bay2",
            "going out to toolbox and back lasts 6",
            9,
            3,
        ),
        (
            "- [bay2, toolbox, 3]",
            "- [carrier, bay2, 3]",
            "travel[1]",
            "bay2 are already paired",
            13,
            5,
        ),
        (
            "- [bay2, carrier, 6]",
            "- [door, carrier, 6]",
            "travel[0][0]",
            "travel names the site",
            12,
            6,
        ),
        ("{pgt: 2}", "{pgt: 0}", "robot.tools[0]", "copies a whole number of 1 or more", 5, 11),
        ("{pgt: 2}", "{pgt: many}", "robot.tools[0]", "copies a whole number of 1 or more", 5, 11),
        (
            "remove: [unbolt, freespace, pgt]",
            "remove: [unbolt, freespace, pgtt]",
            "families.module.actions.remove[2]",
            "unknown tool pgtt",
            20,
            35,
        ),
        ("hand-over: true", "hand-over: maybe", "robot.hand-over", "true or false", 7, 3),
        (
            "detach: [unhook, freespace]",
            "detach: [travel, freespace]",
            "families.module.actions.detach[0]",
            "travel is a kind of primitive",
            24,
            16,
        ),
        (
            "attach: [hook, bay2]",
            "attach: [hand-over, bay2]",
            "families.module.actions.attach[0]",
            "hand-over is a kind of primitive",
            25,
            16,
        ),
    ],
)
def test_each_bad_value_is_one_problem_at_its_key(
    old: str, new: str, key: str, message: str, line: int, column: int
) -> None:
    problems = problems_of(edit(old, new))
    assert [p.key for p in problems] == [key], problems
    assert message in problems[0].message
    assert (problems[0].line, problems[0].column) == (line, column)
    assert problems[0].fix


def test_a_hand_over_needs_two_arms() -> None:
    text = edit(
        "arms: [ev1, ev2]\n  bare: {ev1: glove-1, ev2: glove-2}",
        "arms: [ev1]\n  bare: {ev1: glove-1}",
    )
    text = text.replace("arms: [ev1, ev2]", "arms: [ev1]")
    problems = problems_of(text)
    assert [p.key for p in problems] == ["robot.hand-over"]
    assert "two arms" in problems[0].message


def test_a_bad_value_exits_2_with_its_place(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(edit("- [bay2, carrier, 6]", "- [bay2, carrier, 0]"))
    done = subprocess.run(
        [sys.executable, "-m", "rplanes", "solve", str(path), "stow", "module"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert f"{path}:12:21: travel[0][2]" in done.stderr
    assert "Traceback" not in done.stderr
