"""The lower objective levels (docs/levels.md): the optimum costs are those of before.

asp/objectives.lp counts levels 2 and 3 with fewer literals than it first did
(one tuple per step at level 2, the steps' share of level 3 a constant), which
made the last solve call of the incremental formulation much faster. These
are the optimum costs [level 2, level 3] that the first formulation proved
(commit 2b11c78, measured with bench/levels.py); every plan goes through the
checker.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, resolve_goals
from rplanes.check.checker import format_violations
from rplanes.search.solve import solve_goals

FACTS = Path(__file__).resolve().parent.parent / "facts"

# (model, script, unit): (makespan, [second choices, primitives]) as proven at 2b11c78
BEFORE = {
    ("laser-station", "swap", "door1"): (20, [4, 25]),
    ("laser-station", "stow", "radar-rt-cable"): (30, [7, 44]),
    ("laser-station", "swap", "radar-antenna-cable"): (34, [10, 53]),
    ("simple-satellite", "swap", "battery-box"): (25, [2, 40]),
    ("simple-satellite", "stow", "power-distribution-unit"): (30, [4, 44]),
    ("simple-satellite", "adjust-in", "flight-computer"): (38, [3, 57]),
}
# proven at 2b11c78 in 6-9 s of solving; not proven within 60 s there:
# simple-satellite swap flight-computer (best found [2, 59], now proven)
SLOW = {
    ("laser-station", "swap", "radar-power-cable"): (46, [16, 78]),
    ("laser-station", "stow", "radar-receiver-transmitter"): (51, [14, 88]),
    ("simple-satellite", "swap", "flight-computer"): (44, [2, 59]),
}


def _solve(name: str, script: str, unit: str) -> tuple[int, list[int]]:
    model = load_model(FACTS / f"{name}.yaml")
    goals = resolve_goals(model, [Goal(script, unit)])
    result = solve_goals(model, goals, SolveOptions(time_limit=120))
    assert result.status is Status.OPTIMAL
    problems = check_plan(model, result.plan)
    assert not problems, format_violations(problems)
    return result.plan.makespan, result.costs


@pytest.mark.parametrize(("name", "script", "unit"), sorted(BEFORE))
def test_optimum_costs_are_unchanged(name: str, script: str, unit: str) -> None:
    assert _solve(name, script, unit) == BEFORE[(name, script, unit)]


@pytest.mark.slow
@pytest.mark.deep
@pytest.mark.parametrize(("name", "script", "unit"), sorted(SLOW))
def test_optimum_costs_are_unchanged_on_deep_goals(name: str, script: str, unit: str) -> None:
    assert _solve(name, script, unit) == SLOW[(name, script, unit)]
