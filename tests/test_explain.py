"""Tests of `rplanes explain`: comes-before chains, and minimal conflicts found by cores.

The infeasible models under tests/data/explain/ are broken on purpose, each in
its own way; every expected conflict is the exact minimal set of sentences.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from rplanes.cli.main import main
from rplanes.errors import ModelError
from rplanes.explain import conflicts as explain
from rplanes.explain.conflicts import Conflict, UndecidedError, conflicts, why
from rplanes.explain.relaxed import load_relaxed, relaxed_from_text
from rplanes.load.loader import load_model
from rplanes.model import Goal

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
DATA = ROOT / "tests" / "data" / "explain"
REACH = str(DATA / "reach.yaml")
FIRST = str(DATA / "first-choice.yaml")
PANEL = str(DATA / "panel.yaml")


def run(argv: list[str]) -> tuple[int, str, str]:
    """Run `main(argv)` in-process; return (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


# ---------------------------------------------------------------- why


def test_why_gives_the_shortest_chain_to_the_target() -> None:
    model = load_model(LASER)
    assert why(model, [Goal("stow", "radar-rt-cable")]) == {
        "screw1": ["screw1", "door1", "blanket", "radar-rt-cable"],
        "screw2": ["screw2", "door1", "blanket", "radar-rt-cable"],
        "door1": ["door1", "blanket", "radar-rt-cable"],
        "blanket": ["blanket", "radar-rt-cable"],
        "radar-rt-cable": ["radar-rt-cable"],
    }


def test_why_names_the_spare_of_a_swap_and_shortest_chains() -> None:
    chains = why(load_model(LASER), [Goal("swap", "radar-antenna")])
    assert chains["new-antenna"] == ["new-antenna", "radar-antenna"]
    # blanket -> radar-rt-cable -> radar-receiver-transmitter -> radar-antenna is longer
    assert chains["blanket"] == ["blanket", "radar-antenna-cable", "radar-antenna"]
    assert chains["screw1"][-3:] == ["blanket", "radar-antenna-cable", "radar-antenna"]
    assert "comm-antenna" not in chains


def test_explain_prints_chains_and_which_goal_each_serves() -> None:
    code, out, _ = run(["explain", LASER, "adjust-in", "door1", "--goal", "stow radar-rt-cable"])
    assert code == 0
    assert out.splitlines() == [
        "screw1 -> door1 (target of adjust-in door1); also needed by stow radar-rt-cable",
        "screw2 -> door1 (target of adjust-in door1); also needed by stow radar-rt-cable",
        "door1 (target of adjust-in door1); also needed by stow radar-rt-cable",
        "blanket -> radar-rt-cable (target of stow radar-rt-cable)",
        "radar-rt-cable (target of stow radar-rt-cable)",
    ]


def test_explain_of_a_swap_says_which_spare_replaces_the_target() -> None:
    code, out, _ = run(["explain", LASER, "swap", "radar-antenna", "--replacement", "new-antenna"])
    assert code == 0
    assert out.splitlines()[-1] == (
        "new-antenna -> radar-antenna (target of swap radar-antenna new-antenna, "
        "which new-antenna replaces)"
    )


# ---------------------------------------------------------------- conflicts


def test_a_feasible_task_has_no_conflict() -> None:
    assert conflicts(load_model(LASER), [Goal("stow", "radar-rt-cable")]) == []
    assert conflicts(load_relaxed(FIRST), [Goal("adjust-in", "knob1")]) == []


CASES = {
    "the only permitted arm cannot hold the tool": (
        REACH,
        [Goal("adjust-in", "knob1")],
        False,
        [
            "goal 1: adjust-in knob1",
            "null-tool-2 is the bare tool of left-arm, which no other arm may hold "
            "(robot.bare.left-arm)",
            "every action on knob1 needs tool null-tool-2 (families.knob.tool)",
            "only right-arm may act on knob1 (families.knob.arms)",
        ],
    ),
    "first-choice mode leaves no arm that can hold the tool": (
        FIRST,
        [Goal("adjust-in", "knob1")],
        True,
        [
            "goal 1: adjust-in knob1",
            "null-tool-2 is the bare tool of left-arm, which no other arm may hold "
            "(robot.bare.left-arm)",
            "every action on knob1 needs tool null-tool-2 (families.knob.tool)",
            "in first-choice mode only the first arm of knob1, right-arm, may act on it "
            "(families.knob.arms[0])",
        ],
    ),
    "a script step missing from the target's table": (
        PANEL,
        [Goal("stow", "latch1")],
        False,
        [
            "goal 1: stow latch1",
            "the action table of latch1 has no stow entry (families.latch.actions)",
        ],
    ),
    "a dismantle step missing from a blocker's table": (
        PANEL,
        [Goal("adjust-in", "dial")],
        False,
        [
            "goal 1: adjust-in dial",
            "latch1 comes before dial (units.latch1.comes-before[0])",
            "the action table of latch1 has no stow entry (families.latch.actions)",
        ],
    ),
    "a cycle in comes-before": (
        PANEL,
        [Goal("adjust-in", "box")],
        False,
        [
            "goal 1: adjust-in box",
            "cover comes before tray (units.cover.comes-before[0])",
            "tray comes before box (units.tray.comes-before[0])",
            "box comes before cover (units.box.comes-before[0])",
        ],
    ),
    "a dismantle list out of order, behind a comes-after": (
        PANEL,
        [Goal("adjust-in", "gauge")],
        False,
        [
            "goal 1: adjust-in gauge",
            "flap comes before gauge (units.gauge.comes-after[0])",
            "the dismantle list of flap is [stow, detach] (units.flap.dismantle)",
        ],
    ),
    "a script of the model out of status order": (
        PANEL,
        [Goal("refit", "dial")],
        False,
        ["goal 1: refit dial (script refit: attach target, detach target; scripts.refit)"],
    ),
}


def test_a_model_read_from_text_gets_the_keys_of_its_units() -> None:
    model = relaxed_from_text(Path(REACH).read_text(encoding="utf-8"))
    found = conflicts(model, [Goal("adjust-in", "knob1")])
    assert [c.key for c in found] == [
        "",
        "robot.bare.left-arm",
        "units.knob1.tool",
        "units.knob1.arms",
    ]


@pytest.mark.parametrize("case", list(CASES))
def test_conflicts_are_the_minimal_core_in_the_models_words(case: str) -> None:
    path, goals, first_choice, expected = CASES[case]
    found = conflicts(load_relaxed(path), goals, first_choice=first_choice)
    assert [c.text for c in found] == expected


def test_conflicts_say_their_kind_and_key() -> None:
    found = conflicts(load_relaxed(REACH), [Goal("adjust-in", "knob1")])
    assert found[0] == Conflict("goal 1: adjust-in knob1", "goal", "")
    assert [(c.kind, c.key) for c in found[1:]] == [
        ("tool", "robot.bare.left-arm"),
        ("tool", "families.knob.tool"),
        ("arm", "families.knob.arms"),
    ]


def test_only_the_goal_that_conflicts_is_named() -> None:
    goals = [Goal("adjust-in", "flap"), Goal("stow", "latch1")]
    assert [c.text for c in conflicts(load_relaxed(PANEL), goals)] == [
        "goal 2: stow latch1",
        "the action table of latch1 has no stow entry (families.latch.actions)",
    ]


def test_solve_rejects_what_explain_reads_for_the_cores() -> None:
    for path in (REACH, PANEL):
        with pytest.raises(ModelError):
            load_model(path)
    code, _, err = run(["solve", FIRST, "adjust-in", "knob1", "--first-choice", "--quiet"])
    assert code == 1 and "no plan" in err


def test_explain_exits_1_and_prints_the_conflict() -> None:
    code, out, _ = run(["explain", PANEL, "adjust-in", "box"])
    assert code == 1
    assert out.splitlines() == [
        "no plan: these statements of panel cannot all hold "
        "(without any one of them, the rest can):",
        "  goal 1: adjust-in box",
        "  cover comes before tray (units.cover.comes-before[0])",
        "  tray comes before box (units.tray.comes-before[0])",
        "  box comes before cover (units.box.comes-before[0])",
    ]
    code, out, _ = run(["explain", FIRST, "adjust-in", "knob1", "--first-choice"])
    assert code == 1 and "in first-choice mode" in out
    code, out, _ = run(["explain", PANEL, "refit", "dial"])
    assert (code, out.splitlines()[0]) == (1, "no plan: this statement of panel cannot hold:")


@pytest.mark.parametrize(
    "argv",
    [
        ["explain", str(ROOT / "tests" / "data" / "bad" / "syntax.yaml"), "stow", "x"],
        ["explain", LASER, "stow", "no-such-unit"],
        ["explain", LASER, "stow", "door1", "--goal", "adjust-in door1"],
        ["explain", LASER, "swap", "door1", "--replacement", "new-cable"],
        ["explain", LASER],
    ],
)
def test_explain_exits_2_on_bad_input(argv: list[str]) -> None:
    code, out, err = run(argv)
    assert code == 2 and out == "" and err


def test_names_never_change_the_program(tmp_path: Path) -> None:
    name = 'x"). #false. :- not a("'
    path = tmp_path / "panel.yaml"
    path.write_text(Path(PANEL).read_text(encoding="utf-8").replace("latch1", f"'{name}'"))
    model = load_relaxed(path)
    found = conflicts(model, [Goal("stow", name)])
    assert [c.text for c in found] == [
        f"goal 1: stow {name}",
        f"the action table of {name} has no stow entry (families.latch.actions)",
    ]


def test_the_schedule_decides_where_the_quick_plan_does_not(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Without the quick plan every question goes to the schedule encodings, at
    # the horizon explain.horizon gives: the answers must not change.
    monkeypatch.setattr(explain, "_quick_plan", lambda *args: False)
    monkeypatch.setattr(explain._Oracle, "_quick", lambda self, atoms: False)
    assert conflicts(load_relaxed(FIRST), [Goal("adjust-in", "knob1")]) == []
    path, goals, first_choice, expected = CASES[
        "a dismantle list out of order, behind a comes-after"
    ]
    found = conflicts(load_relaxed(path), goals, first_choice=first_choice)
    assert [c.text for c in found] == expected


def test_a_time_limit_too_short_to_decide_raises(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(explain, "_quick_plan", lambda *args: False)
    with pytest.raises(UndecidedError):
        conflicts(load_model(LASER), [Goal("swap", "radar-antenna")], time_limit=1e-9)
