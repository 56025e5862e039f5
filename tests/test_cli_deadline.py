"""`rplanes solve --deadline D --optional GOAL`: exit codes, messages, the plan file."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest

from rplanes import check_plan, load_model
from rplanes.cli.main import main
from rplanes.plan import plan_from_json

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
SATELLITE = str(ROOT / "facts" / "simple-satellite.yaml")
STOW_CABLE = ["solve", LASER, "stow", "radar-rt-cable"]  # optimum 30
# stow door-a takes 7 ticks, with stow screw-b1 10; stow door-b alone takes 18
OPTIONAL = ["solve", SATELLITE, "stow", "door-a", "--deadline", "12"]
OPTIONAL += ["--optional", "stow door-b", "--optional", "stow screw-b1"]


def run(argv: list[str]) -> tuple[int, str, str]:
    """Run `main(argv)` in-process; return (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_one_tick_below_the_optimum_exits_1_naming_the_optimum() -> None:
    code, out, err = run([*STOW_CABLE, "--deadline", "29", "--quiet"])
    assert code == 1 and out == ""
    assert err == "no plan ends by tick 29: the shortest plan takes 30 ticks (proven)\n"


def test_at_the_optimum_the_plan_is_printed() -> None:
    code, out, _ = run([*STOW_CABLE, "--deadline", "30", "--json", "--quiet"])
    assert code == 0
    plan = plan_from_json(json.loads(out))
    assert plan.makespan == 30 and plan.optimal
    assert check_plan(load_model(LASER), plan) == []


def test_optional_goals_done_and_dropped_are_in_the_plan_file() -> None:
    code, out, err = run([*OPTIONAL, "--json"])
    assert code == 0
    data = json.loads(out)
    assert [g["target"] for g in data["goals"]] == ["door-a", "screw-b1"]
    assert data["dropped"] == [
        {
            "script": "stow",
            "target": "door-b",
            "replacement": None,
            "reason": "does not fit by tick 12",
        }
    ]
    assert check_plan(load_model(SATELLITE), plan_from_json(data)) == []
    assert "optional goal `stow door-b` dropped: does not fit by tick 12" in err


def test_the_table_ends_with_the_optional_goals() -> None:
    code, out, _ = run([*OPTIONAL, "--quiet"])
    assert code == 0
    assert out.splitlines()[-2:] == [
        "optional goal done: stow screw-b1",
        "optional goal dropped: stow door-b: does not fit by tick 12",
    ]


@pytest.mark.parametrize(
    ("more", "expected"),
    [
        (["--deadline", "-1"], "--deadline must be a tick, 0 or more, not -1"),
        (["--deadline", "soon"], "not a whole number: 'soon'"),
        (["--optional", "stow"], "argument --optional: bad goal 'stow'"),
        (["--optional", "stow nothing"], "goals[1].target: nothing is not a unit"),
    ],
)
def test_a_bad_deadline_or_optional_goal_exits_2(more: list[str], expected: str) -> None:
    code, out, err = run([*STOW_CABLE, *more])
    assert code == 2 and out == ""
    assert expected in err
