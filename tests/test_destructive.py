"""The destructive bound (rplanes.bounds.destructive) and its propagation (rplanes.bounds.shaving).

Each rule of the propagation on tiny problems with the exact windows or the
refutation it must give; then validity: the bound never above a proven
optimum (the bundled goals, generated 10- to 14-unit satellites, random small
models with hypothesis), and the windows narrowed under a plan's makespan
keep that plan (checked by the independent checker) inside them.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from test_bounds import GENERATED_OPTIMA, MODELS, OPTIMA
from test_properties import Drawn, models

from rplanes import Goal, Plan, SolveOptions, Status, check_plan, model_from_text, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.bounds.destructive import destructive_bound, narrowed
from rplanes.bounds.shaving import (
    Jobs,
    Problem,
    Refuted,
    Resource,
    Windows,
    build,
    initial,
    propagate,
)
from rplanes.check.checker import format_violations
from rplanes.decode.replay import plan_starts
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, default_start
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import list_plan
from rplanes.search.solve import solve_goals


def toy(
    durations: list[int],
    places: str,
    resources: Sequence[tuple[int, ...]] = (),
    setup: int = 0,
    prec: Sequence[tuple[int, int]] = (),
    unsaved: list[int] | None = None,
    arms: int = 2,
    heads: list[int] | None = None,
    after: list[int] | None = None,
) -> Problem:
    """Return a problem of jobs 0.. with these durations and places (one letter each)."""
    jobs = list(range(len(durations)))
    preds: dict[int, list[tuple[int, int]]] = {j: [] for j in jobs}
    for a, b in prec:
        preds[b].append((a, 0))
    table = Jobs(
        jobs,  # the tests number jobs in a precedence order
        dict(enumerate(durations)),
        dict(enumerate(places)),
        dict(enumerate(heads or [0] * len(jobs))),
        dict(enumerate(after or [0] * len(jobs))),
        dict(enumerate(unsaved or [0] * len(jobs))),
        preds,
    )
    resources_of = [Resource(f"r{n}", r, setup) for n, r in enumerate(resources)]
    return build(table, resources_of, arms, arms, 1)


def windows(prob: Problem, makespan: int, energy: bool = True) -> Windows:
    return propagate(prob, initial(prob, makespan), energy=energy)


def test_an_overloaded_set_refutes_the_makespan() -> None:
    prob = toy([3, 3], "ab", [(0, 1)])
    with pytest.raises(Refuted):
        windows(prob, 5)
    assert windows(prob, 6).est == {0: 0, 1: 0}


def test_moves_between_places_count_on_a_timeline() -> None:
    prob = toy([1, 1, 1], "abc", [(0, 1, 2)], setup=1)
    with pytest.raises(Refuted):
        windows(prob, 4)  # 3 ticks of work and 2 moves
    windows(prob, 5)
    same = toy([1, 1, 1], "aaa", [(0, 1, 2)], setup=1)
    windows(same, 3)  # no move at one place


def test_edge_finding_puts_a_job_after_a_set_that_must_end_first() -> None:
    # Jobs 0 and 1 end by tick 4 (job 3 follows them); job 2 cannot come first or
    # between them, so it starts once both are done: at 4.
    prob = toy([2, 2, 2, 1], "abcd", [(0, 1, 2)], prec=[(0, 3), (1, 3)])
    found = windows(prob, 6, energy=False)
    assert found.est[2] == 4
    assert found.lct[0] == found.lct[1] == 4


def test_edge_finding_puts_a_job_after_the_subset_that_cannot_fit_with_it() -> None:
    # Job 1 runs in [5, 10]; job 2 (4 ticks, from 4) cannot come before it, so it
    # starts at 8, when job 1 ends at the soonest; job 0, in [0, 10], may come
    # first, so it pushes job 2 no further.
    prob = toy([1, 3, 4], "abc", [(0, 1, 2)], heads=[0, 5, 4], after=[10, 10, 0])
    found = windows(prob, 20, energy=False)
    assert found.est[2] == 8
    assert found.est[0] == 0


def test_edge_finding_narrows_latest_ends_on_the_mirror_side() -> None:
    # Jobs 1 and 2 start at 2 or later (job 0 precedes them) and end by 6: job 3,
    # of the same set, must end before both start.
    prob = toy([2, 2, 2, 2], "abcd", [(1, 2, 3)], prec=[(0, 1), (0, 2)])
    found = windows(prob, 6, energy=False)
    assert found.est[1] == found.est[2] == 2
    assert found.lct[3] == 2


def test_precedence_energy_shares_the_ancestors_work_between_the_arms() -> None:
    prob = toy([1, 1, 1, 1, 1], "abcde", prec=[(0, 4), (1, 4), (2, 4), (3, 4)])
    assert windows(prob, 10, energy=False).est[4] == 2
    serial = toy([1, 1, 1, 1, 1], "abcde", prec=[(0, 4), (1, 4), (2, 4), (3, 4)], arms=1)
    assert windows(serial, 10, energy=False).est[4] == 4
    # unsaved moves count too, but for one per arm that may come before tick 0's
    # ancestors: 4 durations + (5 moves - 2) = 7 ticks of work on two arms
    moved = toy([1] * 5, "abcde", prec=[(0, 4), (1, 4), (2, 4), (3, 4)], unsaved=[1] * 5)
    assert windows(moved, 20, energy=False).est[4] == 4


def test_the_arms_energy_in_an_interval_refutes_an_overload() -> None:
    prob = toy([2, 2, 2, 2, 2], "abcde")
    with pytest.raises(Refuted):
        windows(prob, 4)  # 10 ticks of work, 8 arm ticks
    windows(prob, 5)
    moved = toy([1, 1, 1, 1], "abcd", unsaved=[1, 1, 1, 1])
    with pytest.raises(Refuted):
        windows(moved, 3)  # from tick 0 every move is inside: 8 ticks in 6
    windows(moved, 4)


def test_a_carry_on_an_arm_timeline_leaves_no_room_between_its_take_and_put() -> None:
    # job 2 must run at tick 1, between the take (0) and the put (1): as three
    # jobs on one timeline they fit, as a block and a job they do not
    def arm(blocks: tuple[tuple[int, int], ...]) -> Problem:
        line = Resource("arm a", (2,) if blocks else (0, 1, 2), 0, blocks)
        heads, after = {0: 0, 1: 2, 2: 1}, {0: 2, 1: 0, 2: 1}
        places = dict(enumerate("aab"))
        preds: dict[int, list[tuple[int, int]]] = {0: [], 1: [(0, 0)], 2: []}
        ones = {j: 1 for j in range(3)}
        return build(Jobs([0, 1, 2], ones, places, heads, after, ones, preds), [line], 2, 2, 1)

    windows(arm(()), 3, energy=False)
    with pytest.raises(Refuted):
        windows(arm(((0, 1),)), 3, energy=False)


def test_an_arm_timeline_counts_a_tool_change_and_the_way_to_the_rack() -> None:
    # two jobs at one place with two tools: a release and an acquire (2 ticks)
    # at the rack, one more place (the rule counts the move there, 1 tick, not
    # the way back): 1 + 1 + 2 + 1 ticks
    line = Resource("arm a", (0, 1), 1, (), ((0, "driver"), (1, "bare")), 2, "rack")
    zero = {0: 0, 1: 0}
    jobs = Jobs([0, 1], {0: 1, 1: 1}, {0: "a", 1: "a"}, zero, zero, zero, {})
    prob = build(jobs, [line], 2, 2, 1)
    with pytest.raises(Refuted):
        windows(prob, 4, energy=False)
    windows(prob, 5, energy=False)


def test_the_arm_split_raises_the_bound_of_swap_blanket() -> None:
    # the door closes at 19 at the soonest by the heads; 25 is the optimum
    graph, bounds = task(MODELS["laser-station"], [Goal("swap", "blanket")])
    assert destructive_bound(graph, bounds, arms=False).lower == 19
    assert 19 < destructive_bound(graph, bounds).lower <= 25


def test_a_serial_plan_may_switch_arms_without_a_move() -> None:
    # serially, the left arm's fix at u0 follows the right arm's pull at u1 at
    # once (the left arm waits at u0): 4 jobs and 3 moves, optimal at 7
    path = Path(__file__).parent / "data" / "serial-turns.yaml"
    model = model_from_text(path.read_text(encoding="utf-8"), str(path))
    goals = [Goal("stow", "u1")]
    graph, bounds = task(model, goals, True)
    assert destructive_bound(graph, bounds, serial=True).lower <= 7
    options = SolveOptions(serial=True, formulation="incremental", time_limit=60)
    result = solve_goals(model, resolve_goals(model, goals), options)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert result.plan.makespan == 7


def task(model: Model, goals: list[Goal], serial: bool = False) -> tuple[TaskGraph, Bounds]:
    start = default_start(model)
    graph = build_task_graph(build_facts(model, resolve_goals(model, goals), start))
    return graph, compute_bounds(graph, start, serial)


@pytest.mark.parametrize(("name", "script", "target", "optimum", "_"), OPTIMA, ids=str)
def test_the_destructive_bound_is_never_above_the_optimum(
    name: str, script: str, target: str, optimum: int, _: bool
) -> None:
    graph, bounds = task(MODELS[name], [Goal(script, target)])
    found = destructive_bound(graph, bounds)
    assert bounds.lower <= found.lower <= optimum
    assert found.tried >= 1


def test_the_serial_destructive_bound_is_never_above_the_serial_optimum() -> None:
    graph, bounds = task(MODELS["laser-station"], [Goal("stow", "radar-rt-cable")], True)
    assert destructive_bound(graph, bounds, serial=True).lower <= 37


@pytest.mark.parametrize(("units", "seed", "script"), sorted(GENERATED_OPTIMA), ids=str)
def test_the_destructive_bound_is_never_above_a_generated_optimum(
    units: int, seed: int, script: str
) -> None:
    generated = generate_model(units, seed)
    graph, bounds = task(generated.model, [Goal(script, generated.target)])
    assert destructive_bound(graph, bounds).lower <= GENERATED_OPTIMA[(units, seed, script)]


def _inside(
    model: Model, graph: TaskGraph, bounds: Bounds, plan: Plan, serial: bool, first: bool = False
) -> None:
    """Assert that `plan` checks and that the windows narrowed under its makespan hold it."""
    found = check_plan(model, plan, serial=serial, first_choice=first)
    assert not found, format_violations(found)
    shaved = narrowed(graph, bounds, plan.makespan, serial)
    for atom in plan_starts(plan, graph):
        job, t = atom.arguments[1], atom.arguments[2].number
        if job in graph.jobs:
            assert bounds.earliest[job] <= shaved.earliest[job] <= t, job
            assert t <= plan.makespan - shaved.tail[job], job
            assert shaved.tail[job] >= bounds.tail[job], job


@pytest.mark.parametrize(
    ("name", "script", "target"), [(n, s, t) for n, s, t, _, _ in OPTIMA][::2], ids=str
)
def test_narrowed_windows_keep_the_quick_plans(name: str, script: str, target: str) -> None:
    model = MODELS[name]
    goals = resolve_goals(model, [Goal(script, target)])
    graph, bounds = task(model, [Goal(script, target)])
    start = default_start(model)
    for steps in (greedy_plan(model, graph, bounds, start), list_plan(model, graph, bounds, start)):
        _inside(model, graph, bounds, Plan(model.name, goals, steps), False)


@pytest.mark.parametrize(("units", "seed"), [(10, 1), (10, 2), (25, 1)], ids=str)
def test_narrowed_windows_keep_generated_list_plans(units: int, seed: int) -> None:
    generated = generate_model(units, seed)
    model = generated.model
    goals = resolve_goals(model, generated.goals()[:1])
    graph, bounds = task(model, generated.goals()[:1])
    steps = list_plan(model, graph, bounds, default_start(model), tries=2)
    _inside(model, graph, bounds, Plan(model.name, goals, steps), False)


def test_narrowed_windows_keep_the_optimal_plan_of_a_deep_goal() -> None:
    model = MODELS["laser-station"]
    goals = resolve_goals(model, [Goal("swap", "blanket")])
    options = SolveOptions(formulation="incremental", time_limit=60)
    result = solve_goals(model, goals, options)
    assert result.status is Status.OPTIMAL and result.plan is not None
    graph, bounds = task(model, [Goal("swap", "blanket")])
    _inside(model, graph, bounds, result.plan, False)


@pytest.mark.parametrize(
    ("name", "script", "target"),
    [("laser-station", "swap", "blanket"), ("simple-satellite", "stow", "power-distribution-unit")],
    ids=str,
)
def test_solving_inside_narrowed_windows_keeps_the_optimum(
    name: str, script: str, target: str
) -> None:
    model = MODELS[name]
    goals = resolve_goals(model, [Goal(script, target)])
    results = []
    for narrow in (False, True):
        options = SolveOptions(formulation="fixed", narrow=narrow, time_limit=60)
        result = solve_goals(model, goals, options)
        assert result.status is Status.OPTIMAL and result.plan is not None
        assert not check_plan(model, result.plan)
        results.append((result.plan.makespan, result.costs))
    assert results[0] == results[1]


@settings(
    max_examples=20, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(models())
def test_random_models_never_bound_above_their_optimum(drawn: Drawn) -> None:
    # The optimum comes from the incremental formulation, which grounds today's
    # windows (not the narrowed ones): the proof does not lean on what it tests.
    model = model_from_text(drawn.text, "<drawn>")
    goals = resolve_goals(model, list(drawn.goals))
    for serial in (False, True):
        options = SolveOptions(
            serial=serial, first_choice=drawn.first_choice, formulation="incremental", time_limit=60
        )
        result = solve_goals(model, goals, options)
        assert result.plan is not None
        start = default_start(model)
        graph = build_task_graph(build_facts(model, goals, start), drawn.first_choice)
        bounds = compute_bounds(graph, start, serial)
        found = destructive_bound(graph, bounds, serial)
        if result.status is Status.OPTIMAL:
            assert found.lower <= result.plan.makespan
        if graph.jobs:
            _inside(model, graph, bounds, result.plan, serial, drawn.first_choice)
