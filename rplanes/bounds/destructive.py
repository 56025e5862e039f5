"""A destructive lower bound: propose a makespan, refute it by propagation, bisect.

`rplanes.bounds.shaving` refutes a proposed makespan `T` when narrowing the
windows under `T` empties one (no search). Every refuted `T` is a proof that
no plan ends by `T` (so is one that `rplanes.bounds.arms` refutes in every
case of its split on the arms), so the largest refuted `T` plus one is a
lower bound, whatever the order the makespans are tried in. The makespans are tried from
`rplanes.bounds.compute`'s bound upward by doubling steps, then bisected.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace

from clingo import Symbol

from rplanes.bounds.arms import ArmSplit, arm_split, split_refutes
from rplanes.bounds.compute import Bounds
from rplanes.bounds.graph import number_jobs
from rplanes.bounds.shaving import Problem, Refuted, Windows, initial, problem, propagate
from rplanes.bounds.tools import tool_precedences
from rplanes.ground.tasks import TaskGraph

SECONDS = 2.0  # the most seconds the bisection spends; less only leaves the bound lower


@dataclass(frozen=True)
class Destructive:
    """The bound found and what it took."""

    lower: int
    tried: int  # makespans proposed
    seconds: float


def setup(graph: TaskGraph, bounds: Bounds, serial: bool) -> tuple[Problem, list[Symbol], ArmSplit]:
    """Return the propagation problem of `graph` under `bounds`, the job of each number, and
    the case split on its arms."""
    numbered, names = number_jobs(graph)
    numbered = tool_precedences(numbered)
    index = {s: n for n, s in enumerate(names)}
    order = [index[s] for s in bounds.order]
    earliest = {index[s]: e for s, e in bounds.earliest.items()}
    tail = {index[s]: t for s, t in bounds.tail.items()}
    unsaved = {index[s]: bounds.work[s] - graph.jobs[s].duration for s in graph.jobs}
    prob = problem(numbered, order, earliest, tail, unsaved, serial)
    through = {j: earliest[j] + tail[j] for j in numbered.jobs}  # tails hold the durations
    return prob, names, arm_split(numbered, through)


def _refuted(
    prob: Problem, split: ArmSplit | None, makespan: int, stop: Callable[[], bool]
) -> bool:
    try:
        propagate(prob, initial(prob, makespan), stop=stop)
    except Refuted:
        return True
    return split is not None and split_refutes(prob, split, makespan, stop)


def destructive_bound(
    graph: TaskGraph,
    bounds: Bounds,
    serial: bool = False,
    seconds: float = SECONDS,
    stop: Callable[[], bool] | None = None,
    arms: bool = True,
) -> Destructive:
    """Return the largest makespan propagation refutes, plus one (at least `bounds.lower`).

    With `arms`, a makespan that propagation leaves is tried again under the
    case split on the arms (`rplanes.bounds.arms`).
    """
    began = time.perf_counter()
    if not graph.jobs:
        return Destructive(bounds.lower, 0, 0.0)
    prob, _, split = setup(graph, bounds, serial)
    deadline = began + seconds

    def late() -> bool:
        return time.perf_counter() > deadline or (stop is not None and stop())

    # Every makespan below `lower` is refuted; `upper`, when set, is not.
    lower, upper, tried, step = bounds.lower, None, 0, 1
    while not late():
        if upper is None:
            t = lower + step - 1
        elif lower < upper:
            t = (lower + upper) // 2
        else:
            break
        tried += 1
        if _refuted(prob, split if arms else None, t, late):
            lower, step = t + 1, step * 2
        else:
            upper = t
    return Destructive(lower, tried, time.perf_counter() - began)


SOLVE_SECONDS = 0.5  # the most the solve spends on it: a twentieth of its limit, if less
SOLVE_SHARE = 0.05
SOLVE_JOBS = 120  # above, building the propagation's view alone takes seconds (gen 200/1: 2 s)


def raised(graph: TaskGraph, bounds: Bounds, serial: bool, time_limit: float | None) -> Bounds:
    """Return `bounds` with `lower` raised to the destructive bound, within the solve's share.

    Tasks of more than SOLVE_JOBS jobs keep their bound.
    """
    if len(graph.jobs) > SOLVE_JOBS:
        return bounds
    seconds = SOLVE_SECONDS if time_limit is None else min(SOLVE_SECONDS, SOLVE_SHARE * time_limit)
    found = destructive_bound(graph, bounds, serial, seconds)
    return replace(bounds, lower=found.lower) if found.lower > bounds.lower else bounds


NARROW_ROUNDS = 8  # rounds of propagation in narrowed(): a count, so the same windows


def narrowed(
    graph: TaskGraph,
    bounds: Bounds,
    makespan: int,
    serial: bool = False,
    stop: Callable[[], bool] | None = None,
) -> Bounds:
    """Return `bounds` with every window narrowed under `makespan`.

    The windows hold every plan that ends by `makespan` (not longer ones):
    they are for a search that only looks for such plans. Tails are given
    against `makespan`: a job's latest start is `makespan - tail`. At most
    NARROW_ROUNDS rounds of propagation run, fewer once `stop` says so (each
    round's windows already hold every such plan); a count of rounds, not a
    clock, so that a loaded machine grounds the same windows. Were
    `makespan` refuted, the bounds are returned as they were (the caller has
    a plan of that makespan, so only a wrong plan does that).
    """
    if not graph.jobs:
        return bounds
    prob, names, _ = setup(graph, bounds, serial)
    try:
        windows: Windows = propagate(
            prob, initial(prob, makespan), energy=False, stop=stop, rounds=NARROW_ROUNDS
        )
    except Refuted:
        return bounds
    earliest = {names[j]: e for j, e in windows.est.items()}
    tail = {names[j]: makespan - windows.lct[j] + prob.duration[j] for j in windows.est}
    return replace(bounds, earliest=earliest, tail=tail)
