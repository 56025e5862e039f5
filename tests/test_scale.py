"""Bigger tasks: the ground limit, list scheduling, generated satellites.

The slow instances of the benchmark (bench/scale.py) stay out of the default
run; one small instance of each kind is planned here and checked.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rplanes import (
    Goal,
    Plan,
    SolveOptions,
    Status,
    check_plan,
    load_model,
    plan,
    resolve_goals,
)
from rplanes.bounds.compute import compute_bounds
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start
from rplanes.quick.list_search import Budget, Task, improve_list_plan
from rplanes.search.solve import ground_estimate, quick_steps

LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")


def test_a_task_over_the_ground_limit_gets_the_checked_quick_plan_and_why() -> None:
    options = SolveOptions(ground_limit=100, time_limit=3)
    result = plan(LASER, [Goal("swap", "radar-antenna")], options)
    assert result.status is Status.FEASIBLE
    assert not result.plan.optimal
    assert result.lower_bound <= result.plan.makespan <= result.quick_makespan
    assert check_plan(LASER, result.plan) == []
    assert "over the limit of 100" in result.reason and "--ground-limit" in result.reason
    assert "list-scheduled plans" in result.reason
    assert result.atoms == 0  # nothing was grounded


def test_more_list_scheduling_passes_never_give_a_worse_plan() -> None:
    goals = resolve_goals(LASER, [Goal("swap", "radar-antenna")])
    start = default_start(LASER)
    graph = build_task_graph(build_facts(LASER, goals, start))
    bounds = compute_bounds(graph, start)
    first = quick_steps(LASER, graph, bounds, start, serial=False)
    best, passes = improve_list_plan(Task(LASER, graph, bounds, start), first, Budget(0.5))
    assert passes > 0
    assert max(s.end for s in best) <= max(s.end for s in first)
    assert check_plan(LASER, Plan(LASER.name, goals, best)) == []


def test_the_ground_estimate_counts_start_windows_on_allowed_arms() -> None:
    goals = [Goal("stow", "screw1")]
    start = default_start(LASER)
    graph = build_task_graph(build_facts(LASER, goals, start))
    bounds = compute_bounds(graph, start)
    # stow screw1: two jobs (unscrew, slide-in), both arms allowed
    assert len(graph.jobs) == 2
    windows = {j: bounds.lower - bounds.tail[j] - bounds.earliest[j] + 1 for j in graph.jobs}
    assert ground_estimate(graph, bounds, bounds.lower) == 2 * sum(windows.values())
    assert ground_estimate(graph, bounds, bounds.lower + 3) == 2 * (sum(windows.values()) + 6)


def test_the_bisecting_search_finds_the_optimum() -> None:
    result = plan(LASER, [Goal("swap", "blanket")], SolveOptions(formulation="bisect"))
    assert result.status is Status.OPTIMAL
    assert result.plan.makespan == 25
    assert check_plan(LASER, result.plan) == []


def test_a_small_generated_satellite_is_planned_and_checked() -> None:
    generated = generate_model(10, seed=1)
    result = plan(generated.model, generated.goals()[:1], SolveOptions(time_limit=10))
    assert check_plan(generated.model, result.plan) == []
    assert result.plan.makespan <= result.quick_makespan


@pytest.mark.parametrize("units", [50, 100])
def test_a_big_generated_satellite_gets_a_valid_quick_plan_at_once(units: int) -> None:
    generated = generate_model(units, seed=1)
    model = generated.model
    result = plan(model, generated.goals()[:1], SolveOptions(time_limit=5))
    assert check_plan(model, result.plan) == []
    assert result.lower_bound <= result.plan.makespan
    assert "start atoms" in result.reason  # over the default ground limit: not grounded


def test_the_two_arm_quick_plan_beats_the_serial_one_on_a_generated_satellite() -> None:
    generated = generate_model(25, seed=2)
    model, goals = generated.model, generated.goals()[:1]
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    bounds = compute_bounds(graph, start)
    parallel = quick_steps(model, graph, bounds, start, serial=False)
    serial = quick_steps(model, graph, bounds, start, serial=True)
    assert max(s.end for s in parallel) < max(s.end for s in serial)
    assert {s.arm for s in parallel} == set(start.arm_place)


def test_a_small_task_far_from_its_bound_is_proven_from_the_top_down(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # stow blanket: bound 18, quick plan 25, optimum 21; the gap made to count
    monkeypatch.setattr("rplanes.search.strategy.TOP_DOWN_GAP", 5)
    said: list[str] = []
    result = plan(LASER, [Goal("stow", "blanket")], progress=said.append)
    assert any(m.startswith("strategy: fixed after LNS 1 s windows") for m in said)
    assert result.status is Status.OPTIMAL and result.lower_bound == 21
    assert result.plan.makespan == 21
    assert check_plan(LASER, result.plan) == []
    monkeypatch.setattr("rplanes.search.strategy.TOP_DOWN_GAP", 8)
    said.clear()
    again = plan(LASER, [Goal("stow", "blanket")], progress=said.append)
    assert again.plan.makespan == 21
    assert any(m.startswith("strategy: incremental") for m in said)
    assert result.costs == again.costs  # the lower levels too


def test_the_top_down_search_proves_the_serial_seed_task_alike(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    serial = SolveOptions(serial=True)
    goals = [Goal("stow", "radar-rt-cable")]
    incremental = plan(LASER, goals, serial)
    monkeypatch.setattr("rplanes.search.strategy.TOP_DOWN_GAP", 1)
    said: list[str] = []
    top_down = plan(LASER, goals, serial, progress=said.append)
    assert any(m.startswith("strategy: fixed after LNS 1 s windows") for m in said)
    assert top_down.status is incremental.status is Status.OPTIMAL
    assert top_down.costs == incremental.costs
    assert top_down.plan.makespan == 37 and check_plan(LASER, top_down.plan) == []
