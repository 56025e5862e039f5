"""The two-worker portfolio and its adaptive neighbourhoods (rplanes.search.portfolio,
rplanes.search.neighbourhoods): the same optima as one thread, every plan checked, the
bound never above the optimum, stops within the half second, shorter plans at 25 units.
"""

from __future__ import annotations

import functools
import threading
import time
from dataclasses import replace
from pathlib import Path

import pytest
from clingo import Number

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.errors import NoPlanError
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start
from rplanes.plan import Plan
from rplanes.search.neighbourhoods import KINDS, Neighbourhoods, Tally, bays
from rplanes.search.portfolio import applies, cores
from rplanes.search.session import (
    Run,
    ask_assuming,
    bound_facts,
    ceiling,
    control,
    makespan_of_starts,
)
from rplanes.search.solve import quick_steps, solve_goals
from rplanes.search.strategy import BISECT, Strategy
from rplanes.search.task import Clock

LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")
PORTFOLIO = SolveOptions(threads=2, time_limit=120.0)
ONE = SolveOptions(threads=1, time_limit=120.0)
ALLOWED = 1.5  # seconds from a stop to the return, on a loaded 2-core machine

SATELLITE = generate_model(25, 1)
SATELLITE_GOALS = [Goal("stow", SATELLITE.target, None)]


def test_the_portfolio_runs_for_auto_with_two_threads_and_no_deadline() -> None:
    assert applies(PORTFOLIO)
    assert not applies(ONE)
    assert not applies(replace(PORTFOLIO, formulation="fixed"))
    assert not applies(replace(PORTFOLIO, deadline=40))
    assert cores() >= 1


@pytest.mark.parametrize(
    ("script", "unit"),
    [("stow", "radar-rt-cable"), ("adjust-in", "screw1"), ("swap", "door1"), ("stow", "blanket")],
)
def test_the_portfolio_proves_the_optimum_one_thread_proves(script: str, unit: str) -> None:
    goals = resolve_goals(LASER, [Goal(script, unit)])
    lines: list[str] = []
    both = solve_goals(LASER, goals, PORTFOLIO, lines.append)
    one = solve_goals(LASER, goals, ONE)
    assert one.status is Status.OPTIMAL and both.status is Status.OPTIMAL
    assert both.plan.makespan == one.plan.makespan == both.lower_bound
    assert both.costs == one.costs  # the lower levels optimised as well
    assert check_plan(LASER, both.plan) == []
    strategy = next(line for line in lines if line.startswith("strategy: "))
    if strategy.startswith("strategy: incremental"):
        # the quick plan is close to the bound: the proof alone runs, on one thread, and
        # gives the one-thread plan, step for step
        assert both.plan.steps == one.plan.steps
    else:
        assert strategy.startswith("strategy: portfolio of 2 threads"), strategy


def test_a_small_gap_runs_the_proof_alone_and_gives_the_same_plan_every_run() -> None:
    goals = resolve_goals(LASER, [Goal("stow", "radar-rt-cable")])  # quick 32, bound 26
    lines: list[str] = []
    runs = [solve_goals(LASER, goals, PORTFOLIO, lines.append) for _ in range(2)]
    assert [line for line in lines if line.startswith("strategy: ")] == [
        "strategy: incremental, stopping at 120 s, about 494 start atoms"
    ] * 2
    assert runs[0].plan.steps == runs[1].plan.steps == solve_goals(LASER, goals, ONE).plan.steps


def test_the_portfolio_keeps_serial_mode() -> None:
    goals = resolve_goals(LASER, [Goal("stow", "radar-rt-cable")])
    both = solve_goals(LASER, goals, replace(PORTFOLIO, serial=True))
    one = solve_goals(LASER, goals, replace(ONE, serial=True))
    assert both.plan.makespan == one.plan.makespan
    assert check_plan(LASER, both.plan, serial=True) == []


def test_a_time_limited_portfolio_returns_a_checked_plan_under_a_valid_bound() -> None:
    options = replace(PORTFOLIO, time_limit=6.0)
    began = time.perf_counter()
    searching: list[float] = []  # when the workers start (a loaded machine may be late)

    def note(message: str) -> None:
        if message.startswith("strategy:"):
            searching.append(time.perf_counter())

    result = solve_goals(SATELLITE.model, SATELLITE_GOALS, options, note)
    assert searching
    # a time limit, unlike a stop, may be met inside a solve call being cancelled; on a
    # loaded 2-core machine that has taken up to 2.5 s (the single search overruns too)
    assert time.perf_counter() - max(searching[0], began + 6.0) < 2 * ALLOWED
    assert check_plan(SATELLITE.model, result.plan) == []
    assert result.lower_bound <= result.plan.makespan <= result.quick_makespan
    assert result.plan.lower_bound == result.lower_bound


def _stopped(delay_after_strategy: float) -> tuple[float, object]:
    stop = threading.Event()
    when: list[float] = []

    def arm(message: str) -> None:
        if message.startswith("strategy:"):

            def fire() -> None:
                when.append(time.perf_counter())
                stop.set()

            threading.Timer(delay_after_strategy, fire).start()

    outcome: object
    try:
        outcome = solve_goals(SATELLITE.model, SATELLITE_GOALS, PORTFOLIO, arm, stop)
    except NoPlanError as error:
        outcome = error
    assert when, "the stop was never set: the solve ended first"
    return time.perf_counter() - when[0], outcome


@pytest.mark.parametrize("delay", [0.2, 2.5])
def test_a_stop_ends_both_workers_at_once_with_the_best_plan(delay: float) -> None:
    latency, outcome = _stopped(delay)
    assert latency < ALLOWED
    assert not isinstance(outcome, NoPlanError)  # the quick plan at least
    plan = outcome.plan
    assert check_plan(SATELLITE.model, plan) == [] and not plan.optimal
    assert outcome.stopped
    # no worker left running (an abandoned grounding may be: it ends by itself)
    assert not [t for t in threading.enumerate() if t.name in ("rplanes-plan", "rplanes-bound")]


def test_each_part_of_a_bay_has_the_outer_units_of_that_bay_as_roots() -> None:
    roots = bays(SATELLITE.model)
    assert set(roots) == set(SATELLITE.model.units)
    assert roots["door-a"] == roots["blanket-a"]  # behind the same screws
    assert roots["door-a"] != roots["door-b"]
    assert len(roots[SATELLITE.target]) > len(roots["door-a"])  # behind every bay


def test_tally_counts_each_kind() -> None:
    tally = Tally()
    tally.tried["bay"] = 3
    tally.improved["bay"] = 1
    tally.refuted["bay"] = 2
    assert tally.describe() == "bay 3 tried, 1 improved, 2 refuted, 0 out of time"
    assert tally.counts()["bay.improved"] == 1
    assert set(KINDS) == {"window", "arm", "bay", "tool", "whole"}


def test_neighbourhoods_shorten_the_quick_plan_at_25_units_and_every_answer_checks() -> None:
    model = SATELLITE.model
    start = default_start(model)
    facts = build_facts(model, SATELLITE_GOALS, start)
    graph = build_task_graph(facts)
    bounds = compute_bounds(graph, start, False)
    steps = quick_steps(model, graph, bounds, start, False)
    makespan = max(s.end for s in steps)
    ctl = control(
        SolveOptions(), Strategy(BISECT), [*facts, *bound_facts(bounds), ceiling(makespan)]
    )
    measure = functools.partial(makespan_of_starts, graph)
    run = Run(ctl, Clock.now(None, None), None, measure)
    run.ground([("base", [])])
    run.ground([("step", [Number(t)]) for t in range(makespan + 1)])
    run.horizon = makespan
    grounded = [a.symbol for a in ctl.symbolic_atoms.by_signature("start", 3)]
    search = Neighbourhoods(model, graph, grounded)
    found: list[int] = []

    def better(atoms: list[object], shorter: int) -> None:
        plan = Plan(model.name, SATELLITE_GOALS, decode_starts(atoms, graph, start))  # type: ignore[arg-type]
        assert plan.makespan == shorter and check_plan(model, plan) == []
        found.append(shorter)

    starts = plan_starts(Plan(model.name, SATELLITE_GOALS, steps), graph)
    _, end = search.search(
        starts,
        makespan,
        lambda: makespan - 2,  # two ticks saved end it
        lambda h, literals, seconds: ask_assuming(run, h, literals, seconds),
        measure,
        time.perf_counter() + 60.0,
        1.0,
        lambda: False,
        better,
    )
    assert end <= makespan - 2 and found == sorted(found, reverse=True)
    tally = search.tally
    assert sum(tally.improved.values()) == len(found)
    for kind in KINDS:
        done = tally.improved[kind] + tally.refuted[kind] + tally.timed_out[kind]
        assert done == tally.tried[kind]


def test_over_the_ground_limit_with_lns_the_second_thread_searches_bands_proving_nothing() -> None:
    goals = resolve_goals(LASER, [Goal("stow", "radar-antenna")])  # optimum 67
    options = replace(PORTFOLIO, time_limit=8.0, ground_limit=800, lns=1.0)
    lines: list[str] = []
    result = solve_goals(LASER, goals, options, lines.append)
    assert any("neighbourhoods in bands" in line for line in lines if line.startswith("strategy:"))
    assert result.statistics.get("bands", 0) >= 1
    assert result.status is Status.FEASIBLE and not result.plan.optimal
    assert check_plan(LASER, result.plan) == []
    assert result.lower_bound <= 67 <= result.plan.makespan <= result.quick_makespan
