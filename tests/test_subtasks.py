"""Sub-task bounds: a sub-task's optimum never exceeds the whole task's, and the
portfolio's bound worker publishes what its sub-tasks refute."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest
from clingo import Function, Number, String, Symbol

from rplanes import Goal, SolveOptions, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Model, default_start
from rplanes.plan import Plan
from rplanes.search import portfolio, subtasks
from rplanes.search.solve import solve_goals
from rplanes.search.strategy import plan_strategy

LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")
OPTIONS = SolveOptions(time_limit=60, threads=2)


def fact(name: str, *args: str | int) -> Symbol:
    return Function(name, [Number(a) if isinstance(a, int) else String(a) for a in args])


def test_a_deleted_unit_takes_its_own_and_its_forbidding_facts_with_it() -> None:
    facts = [
        fact("unit", "a"),
        fact("unit", "b"),
        fact("comes_before", "a", "b"),
        fact("comes_before", "b", "a"),
        fact("holds_down", "a", "spare"),
        fact("dismantle_step", "a", 1),
        fact("init_at", "left", "base"),
    ]
    kept = subtasks.restricted_facts(facts, frozenset({"a"}))
    assert kept == [fact("unit", "b"), fact("init_at", "left", "base")]


def test_a_kept_fact_naming_a_deleted_unit_refuses_the_sub_task() -> None:
    # b stays plugged into a: leaving a out would drop b's own unplug, not a plain relaxation
    facts = [fact("unit", "a"), fact("unit", "b"), fact("connects", "b", "a")]
    assert subtasks.restricted_facts(facts, frozenset({"a"})) is None
    assert subtasks.restricted_facts(facts, frozenset({"b"})) == [fact("unit", "a")]


def sub_optima(model: Model, goals: list[Goal]) -> list[tuple[int, bool]]:
    """Return each sub-task's optimum (refuted from 0 up), alone and inside the whole
    task's windows, and whether a plan fit it."""
    start = default_start(model)
    facts = build_facts(model, goals, start)
    graph = build_task_graph(facts)
    assert subtasks.applies(graph, start, OPTIONS, mid_work=False)
    out = []
    for sub in subtasks.subtasks(facts, graph, start, OPTIONS):
        assert set(sub.graph.jobs) < set(graph.jobs)  # a sub-task's jobs are the whole's
        out.append(_optimum(sub, None))
        out.append(_optimum(sub, compute_bounds(graph, start)))
    return out


def _optimum(sub: subtasks.SubTask, whole: Bounds | None) -> tuple[int, bool]:
    lower = [0]

    def up(bound: int) -> None:
        lower[0] = max(lower[0], bound)

    until = time.perf_counter() + 30
    strategy = plan_strategy(1000, 5, OPTIONS)
    stop = threading.Event()
    fit = subtasks.refute(
        sub, SolveOptions(), strategy, lambda: lower[0], up, until, stop, stop.is_set
    )
    return lower[0], fit


@pytest.mark.parametrize(
    ("script", "target", "optimum"),
    [("swap", "door1", 20), ("stow", "radar-power-cable", 42), ("swap", "radar-power-cable", 46)],
)
def test_no_laser_sub_task_is_above_the_known_optimum(
    script: str, target: str, optimum: int
) -> None:
    found = sub_optima(LASER, resolve_goals(LASER, [Goal(script, target)]))
    assert found
    assert all(sub <= optimum and fit for sub, fit in found)


def test_no_generated_sub_task_is_above_the_known_optimum() -> None:
    generated = generate_model(10, 1)  # the swap of its deep target: 46 (test_bounds.py)
    found = sub_optima(generated.model, resolve_goals(generated.model, generated.goals()[:1]))
    assert found
    assert all(sub <= 46 and fit for sub, fit in found)


def test_the_bound_worker_publishes_what_its_sub_tasks_refute() -> None:
    # swap radar-power-cable: bound 38 from the graph, a sub-task's optimum 40, the optimum 46
    goals = resolve_goals(LASER, [Goal("swap", "radar-power-cable")])
    start = default_start(LASER)
    facts = build_facts(LASER, goals, start)
    graph = build_task_graph(facts)
    bounds = compute_bounds(graph, start)
    assert bounds.lower < 40
    quick = Plan(LASER.name, goals, [])
    task = portfolio.Task(
        LASER,
        goals,
        facts,
        graph,
        bounds,
        start,
        quick,
        OPTIONS,
        plan_strategy(10_000, 8, OPTIONS),
        0,
        time.perf_counter(),
    )
    lines: list[str] = []
    shared = portfolio.Shared([], 46, bounds.lower, task.began, lines.append)
    portfolio._subtask_phase(task, shared, threading.Event())
    assert 40 <= shared.lower <= 46
    assert shared.statistics["subtasks"] >= 1
    assert any(line.startswith(f"lower bound {shared.lower} ") for line in lines)


def test_a_portfolio_solve_with_sub_tasks_keeps_its_plan_checked_and_its_bound_valid() -> None:
    goals = resolve_goals(LASER, [Goal("swap", "radar-power-cable")])
    result = solve_goals(LASER, goals, SolveOptions(time_limit=15, threads=2))
    assert result.lower_bound <= 46 <= result.plan.makespan
    assert not check_plan(LASER, result.plan)
