"""The lower bound in every answer: the plan file's, the progress lines', never above the optimum.

The bundled goals here have optima proven in tests/test_solve.py (OPTIMA);
each formulation's bound, while it rises during the search and at the end,
must stay at or below them.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from test_cli import run_main

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan, resolve_goals
from rplanes.check.bound import disprove_bound
from rplanes.generate.satellite import generate_yaml
from rplanes.plan import Plan, gap_ratio
from rplanes.quick.whole import quick_plan

LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")
RISE = re.compile(r"lower bound (\d+) at \d+\.\d\d s \(horizon (\d+) refuted(.*)\)$")
FOUND = re.compile(r"makespan (\d+) at \d+\.\d\d s \(makespan / lower bound = (\d+\.\d\d)\)$")
# (goal, proven two-arm optimum): tests/test_solve.py's OPTIMA
GOALS = [(Goal("stow", "radar-rt-cable"), 30), (Goal("swap", "screw1"), 10)]


@pytest.mark.parametrize("formulation", ["incremental", "bisect", "fixed", "auto"])
@pytest.mark.parametrize(("goal", "optimum"), GOALS)
def test_every_bound_said_is_at_most_the_optimum(
    goal: Goal, optimum: int, formulation: str
) -> None:
    lines: list[str] = []
    result = plan(LASER, [goal], SolveOptions(formulation=formulation), progress=lines.append)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert result.plan.makespan == optimum
    assert result.plan.lower_bound == result.lower_bound == optimum  # optimal: its own bound
    assert check_plan(LASER, result.plan) == []
    rises = [m for m in map(RISE.match, lines) if m]
    bounds = [int(m.group(1)) for m in rises]
    assert all(b <= optimum for b in bounds), lines
    assert bounds == sorted(set(bounds))  # said once each, only when it rises
    assert all(int(m.group(2)) == int(m.group(1)) - 1 for m in rises)
    for line in lines:
        if line.startswith("makespan "):
            assert FOUND.match(line), line


def test_the_bisecting_search_says_each_refuted_horizon() -> None:
    # from the quick plan's 32 down to the optimum 30, then the horizons below it refuted
    lines: list[str] = []
    options = SolveOptions(formulation="bisect", lns=0.0)
    result = plan(LASER, [Goal("stow", "radar-rt-cable")], options, progress=lines.append)
    assert result.plan is not None and result.plan.optimal
    bounds = [int(m.group(1)) for m in map(RISE.match, lines) if m]
    assert bounds and bounds[-1] == 30, lines


def test_the_incremental_search_says_each_horizon_it_climbs_past() -> None:
    lines: list[str] = []
    options = SolveOptions(formulation="incremental")
    result = plan(LASER, [Goal("stow", "radar-rt-cable")], options, progress=lines.append)
    first = re.match(r"quick plan: makespan (\d+), lower bound (\d+) ", lines[0])
    assert first is not None, lines[0]
    start = int(first.group(2))
    bounds = [int(m.group(1)) for m in map(RISE.match, lines) if m]
    assert bounds == list(range(start + 1, 31))  # every horizon from the bound to 29 refuted
    assert result.plan is not None and result.plan.lower_bound == 30


def test_a_solve_cut_short_keeps_the_bound_it_proved() -> None:
    # swap radar-antenna: optimum 70 (tests/test_solve.py), seconds to prove
    lines: list[str] = []
    options = SolveOptions(formulation="incremental", time_limit=2.0)
    result = plan(LASER, [Goal("swap", "radar-antenna")], options, progress=lines.append)
    assert result.plan is not None and check_plan(LASER, result.plan) == []
    assert result.plan.lower_bound == result.lower_bound <= min(70, result.plan.makespan)
    said = [int(m.group(1)) for m in map(RISE.match, lines) if m]
    if said:  # the bound in the answer is the last one said
        assert result.lower_bound == said[-1]
    if not result.plan.optimal:
        assert '"optimal": false, "lower_bound": ' in result.plan.dumps()
    assert gap_ratio(result.plan.makespan, result.lower_bound) >= 1.0


# ---------------------------------------------------------------- what check can disprove


def _serial_seed_plan() -> Plan:
    """The seed's Figure 9 task in serial first-choice mode: optimal at 44."""
    options = SolveOptions(serial=True, first_choice=True)
    result = plan(LASER, [Goal("stow", "radar-rt-cable")], options)
    assert result.plan is not None and result.plan.optimal
    assert result.plan.lower_bound == result.plan.makespan == 44
    return result.plan


def test_a_shorter_valid_plan_disproves_a_bound_in_the_modes_it_is_valid_in() -> None:
    serial = _serial_seed_plan()
    # checked as a two-arm plan, it is valid, and the two-arm quick plan ends before 44
    assert check_plan(LASER, serial) == []
    witness = quick_plan(LASER, serial.goals)
    found = disprove_bound(LASER, serial, witness, how="the quick plan")
    assert found is not None and found.claimed == 44 and found.witness == witness.makespan < 44
    assert str(found).startswith(
        "the claimed lower bound (and its claim of optimality) 44 does not hold for "
        "two-arm plans: the quick plan, of makespan "
    )
    # in the modes it was proven in, no plan the checker accepts ends before it
    modes = {"serial": True, "first_choice": True}
    ours = quick_plan(LASER, serial.goals, **modes)
    assert ours.makespan >= 44
    assert disprove_bound(LASER, serial, ours, **modes) is None
    # nor does a shorter plan that is not valid in those modes
    assert disprove_bound(LASER, serial, witness, **modes) is None


def test_nothing_is_said_without_a_claim_or_of_a_witness_for_other_goals() -> None:
    serial = _serial_seed_plan()
    witness = quick_plan(LASER, serial.goals)
    unclaimed = Plan(serial.object, serial.goals, list(serial.steps), makespan=serial.makespan)
    assert unclaimed.lower_bound is None
    assert disprove_bound(LASER, unclaimed, witness) is None
    other = resolve_goals(LASER, [Goal("stow", "screw1")])
    assert disprove_bound(LASER, serial, quick_plan(LASER, other)) is None
    broken = Plan(witness.object, witness.goals, list(witness.steps[:-1]))
    assert disprove_bound(LASER, serial, broken) is None  # a witness must be valid


# ---------------------------------------------------------------- on the command line

LASER_FILE = str(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")


def test_solve_json_carries_the_bound_and_the_progress_says_the_ratio() -> None:
    code, out, err = run_main(["solve", LASER_FILE, "stow", "radar-rt-cable", "--json"])
    assert code == 0
    data = json.loads(out)
    assert data["optimal"] is True and data["lower_bound"] == data["makespan"] == 30
    lines = err.splitlines()
    assert re.fullmatch(
        r"quick plan: makespan \d+, lower bound \d+ \(makespan / lower bound = \d\.\d\d\)",
        lines[0],
    )
    assert any(RISE.match(line) for line in lines), err
    assert lines[-1] == "makespan 30, proven optimal (makespan / lower bound = 1.00)"


def test_check_says_a_bound_is_false_only_in_the_modes_a_shorter_plan_is_valid_in(
    tmp_path: Path,
) -> None:
    path = tmp_path / "serial.json"
    path.write_text(_serial_seed_plan().dumps(), encoding="utf-8")
    code, out, err = run_main(["check", LASER_FILE, str(path)])
    assert (code, err) == (1, "")
    valid, false = out.splitlines()
    assert valid == "valid: 44 steps, makespan 44"
    assert false.startswith(
        "false bound: the claimed lower bound (and its claim of optimality) 44 does not hold "
        "for two-arm plans: the quick plan for its goals, of makespan "
    )
    code, out, _ = run_main(["check", LASER_FILE, str(path), "--serial", "--first-choice"])
    assert code == 0
    assert out.splitlines()[1].startswith("lower bound 44: not disproved by the quick plan")


def test_check_refuses_a_plan_file_whose_bound_contradicts_its_claims(tmp_path: Path) -> None:
    data = json.loads(_serial_seed_plan().dumps())
    data["lower_bound"] = 40  # and still "optimal": true
    path = tmp_path / "claims.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    code, out, err = run_main(["check", LASER_FILE, str(path), "--serial", "--first-choice"])
    assert (code, out) == (2, "")
    assert "'lower_bound' is 40, but the plan claims 'optimal': true" in err
    assert "set 'lower_bound' to 44, or 'optimal' to false" in err
    assert "Traceback" not in err


def test_generate_writes_each_style(tmp_path: Path) -> None:
    out = tmp_path / "deep.yaml"
    argv = ["generate", "--units", "25", "--seed", "1", "--style", "deep", "--out", str(out)]
    code, stdout, stderr = run_main(argv)
    assert code == 0 and stdout == ""
    assert out.read_text(encoding="utf-8") == generate_yaml(25, 1, style="deep")
    assert stderr.rstrip().endswith("depth 8, 32 units in all, style deep)")
    code, _, stderr = run_main(["generate", "--units", "25", "--seed", "1", "--style", "tall"])
    assert code == 2 and "invalid choice: 'tall'" in stderr and "Traceback" not in stderr
