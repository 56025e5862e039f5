"""The band search for tasks over the ground limit: its windows and its plans."""

from __future__ import annotations

from clingo import Function, Number

from rplanes import SolveOptions, Status, check_plan, plan, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start
from rplanes.plan import Plan
from rplanes.quick.list_schedule import list_plan
from rplanes.search.banded import band, banded_search, job_starts, radius_for
from rplanes.search.strategy import plan_strategy
from rplanes.search.task import Clock, Search, Task


def test_a_band_cuts_each_window_around_the_start_and_never_widens_it() -> None:
    a, b = Function("a"), Function("b")
    bounds = Bounds(earliest={a: 0, b: 6}, tail={a: 10, b: 1}, work={}, lower=12, order=[a, b])
    narrowed = band(bounds, {a: 3, b: 7}, makespan=20, radius=2)
    # a may start in [1, 5] (tail 15 keeps it by 20 - 15), b in [6, 9] (earliest 6 stays)
    assert narrowed.earliest == {a: 1, b: 6}
    assert narrowed.tail == {a: 15, b: 11}
    assert (narrowed.lower, narrowed.order) == (12, [a, b])


def test_the_radius_keeps_the_grounding_under_the_limit() -> None:
    made = generate_model(10, seed=1)
    start = default_start(made.model)
    graph = build_task_graph(build_facts(made.model, made.goals()[:1], start))
    per_tick = sum(len(job.ranks) for job in graph.jobs.values())
    for limit in (100, 1000, 30_000):
        radius = radius_for(graph, limit)
        assert radius >= 1
        assert radius == 1 or per_tick * (2 * radius + 1) <= limit
        assert per_tick * (2 * radius + 3) > limit  # one tick wider would not fit


def test_job_starts_reads_the_tick_of_each_job() -> None:
    atom = Function("start", [Function("a"), Function("j"), Number(4)])
    assert job_starts([atom, Function("query", [Number(3)])]) == {Function("j"): 4}


def test_the_band_search_shortens_a_plan_and_keeps_it_valid() -> None:
    made = generate_model(10, seed=1)
    goals = resolve_goals(made.model, made.goals()[:1])
    start = default_start(made.model)
    facts = build_facts(made.model, goals, start)
    graph = build_task_graph(facts)
    bounds = compute_bounds(graph, start)
    # the first rules alone, no perturbed passes: a plan with room to save
    steps = list_plan(made.model, graph, bounds, start, tries=0, rules=("start", "finish"))
    first = Plan(made.model.name, goals, steps)
    options = SolveOptions(ground_limit=1200, lns=1.0)
    strategy = plan_strategy(10**6, 0, options)  # over the limit: bands
    assert strategy.bands
    assert strategy.search_until is not None  # the bands end then, seconds from now
    task = Task(made.model, tuple(goals), options, start, tuple(facts), graph)
    search = Search(task, Clock.now(print, None), bounds, first, first.makespan, strategy)
    found = banded_search(search, first)
    shorter = Plan(made.model.name, goals, found.steps)
    assert check_plan(made.model, shorter) == []
    assert bounds.lower <= shorter.makespan < first.makespan
    assert found.bands >= 1 and found.radius == radius_for(graph, 1200)


def test_over_the_limit_bands_only_when_asked_each_plan_with_its_reason_and_no_proof() -> None:
    made = generate_model(10, seed=1)
    goals = resolve_goals(made.model, made.goals()[:1])
    start = default_start(made.model)
    bound = compute_bounds(build_task_graph(build_facts(made.model, goals, start)), start).lower
    listed = plan(made.model, goals, SolveOptions(ground_limit=1200, time_limit=4))
    banded = plan(made.model, goals, SolveOptions(ground_limit=1200, lns=1.0, time_limit=10))
    for result in (listed, banded):
        assert result.status is Status.FEASIBLE  # a band proves nothing
        assert check_plan(made.model, result.plan) == []
        assert result.lower_bound == bound  # the computed one
    assert "large-neighbourhood search in" in banded.reason
    assert "large-neighbourhood" not in listed.reason
