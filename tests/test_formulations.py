"""Every formulation finds the same optimum, and plans past the horizon never appear."""

from __future__ import annotations

from pathlib import Path

import pytest

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan

FACTS = Path(__file__).resolve().parent.parent / "facts"

# small goals on both models, including swaps whose quick plan is longer than the optimum
CASES = [
    ("simple-satellite", Goal("swap", "latch-a1")),
    ("laser-station", Goal("swap", "blanket")),
    ("simple-satellite", Goal("stow", "door-a")),
    ("laser-station", Goal("stow", "blanket")),
    ("laser-station", Goal("adjust-in", "door1")),
]


@pytest.mark.parametrize(("model_name", "goal"), CASES, ids=lambda x: str(x))
def test_the_formulations_agree_on_every_level(model_name: str, goal: Goal) -> None:
    model = load_model(FACTS / f"{model_name}.yaml")
    results = {
        f: plan(model, [goal], SolveOptions(formulation=f))
        for f in ("fixed", "incremental", "bisect")
    }
    # the fixed horizon after the neighbourhood search: auto's top-down search
    results["fixed+lns"] = plan(model, [goal], SolveOptions(formulation="fixed", lns=1.0))
    for result in results.values():
        assert result.status is Status.OPTIMAL
        assert check_plan(model, result.plan) == []
    fixed, incremental = results["fixed"], results["incremental"]
    assert fixed.plan.makespan == incremental.plan.makespan
    # fixed minimises the makespan at a level of its own; the lower levels are the same
    assert fixed.costs == incremental.costs
    for name in ("bisect", "fixed+lns"):
        other = results[name]
        assert other.plan.makespan == incremental.plan.makespan
        assert other.costs == incremental.costs


@pytest.mark.parametrize("formulation", ["fixed", "bisect"])
def test_swap_blanket_optimum_is_below_its_quick_plan(formulation: str) -> None:
    # the no-gap dominance once forced fixed-horizon plans to fill their horizon
    model = load_model(FACTS / "laser-station.yaml")
    options = SolveOptions(formulation=formulation, nogap=True)
    result = plan(model, [Goal("swap", "blanket")], options)
    assert result.quick_makespan == 29
    assert result.plan.makespan == 25
