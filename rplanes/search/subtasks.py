"""Sub-task bounds: the goal with only part of its dismantle set, refuted horizon by horizon.

A *sub-task* keeps the goal, its target and the units of its dismantle set
that come before some of the target's direct blockers (each kept unit with
every unit that comes before it), and deletes the other units of the
dismantle set from the facts: their own facts, and the `comes_before` and
`holds_down` facts that name them (those only forbid). Every plan of the
whole task, with the deleted units' jobs left out (their ticks idle), is a
plan of the sub-task no longer: each arm is where it was and holds what it
held at every tick, keeps every kept job's start, and works at a place or on
a part only when it did. What could change is a move: an arm that went from
a kept job at p through deleted jobs to a kept job at r now moves from p to r
at once, in the ticks just before the job at r, which is no longer when the
move lengths keep the triangle inequality (checked here on the task's
places). Tool changes kept are tool changes still (or, at a tool-change
job the sub-task's encoding does not allow, a change left out with the
moves around it, no longer by the same inequality). In serial mode moves
share the robot's one primitive at a time, and with `nogap` idle ticks are
forbidden: neither is tried. The kept jobs also keep the whole task's
windows (each starts when it did), so the search runs inside the sub-task's
windows narrowed by the whole's (`within`). So a horizon the incremental
search refutes there is refuted on the whole task: the shared bound rises by
it, past the sub-task's own optimum when the whole's windows bind.

The sub-tasks tried are the unions of the closures of the first BLOCKERS
direct blockers, all but the whole, the ones of highest static bound first.
"""

from __future__ import annotations

import functools
import itertools
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

from clingo import Number, Symbol, SymbolType

from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.errors import NoPlanError
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import StartState
from rplanes.search.options import SolveOptions
from rplanes.search.session import (
    Run,
    bound_facts,
    control,
    makespan_of_starts,
    opt_mode,
    query,
)
from rplanes.search.strategy import INCREMENTAL, Strategy
from rplanes.search.task import Clock
from rplanes.stopping import Stopped

# The facts that only forbid: a deleted unit in them makes them go, whatever the other.
FORBIDDING = frozenset({"comes_before", "holds_down"})
BLOCKERS = 4  # the most direct blockers whose closures are combined (2^k - 2 sub-tasks)


@dataclass(frozen=True)
class SubTask:
    """The goal with only `kept` of its dismantle set, its facts, job graph and bounds."""

    kept: frozenset[str]
    facts: list[Symbol]
    graph: TaskGraph
    bounds: Bounds


def _name(symbol: Symbol) -> str | None:
    return symbol.string if symbol.type == SymbolType.String else None


def restricted_facts(facts: list[Symbol], deleted: frozenset[str]) -> list[Symbol] | None:
    """Return `facts` without the `deleted` units (their own facts and the forbidding
    facts that name them); None when some other fact names one (a place, a
    connection of a kept unit): then leaving the unit out is not a plain relaxation."""
    out: list[Symbol] = []
    for fact in facts:
        names = [_name(a) for a in fact.arguments]
        if not any(n in deleted for n in names):
            out.append(fact)
        elif fact.name in FORBIDDING or (names and names[0] in deleted):
            continue
        else:
            return None
    return out


def _comes_before(facts: list[Symbol]) -> dict[str, set[str]]:
    """Return each unit's direct blockers (the units that come before it)."""
    blockers: dict[str, set[str]] = {}
    for fact in facts:
        if fact.name == "comes_before" and len(fact.arguments) == 2:
            y, x = (_name(a) for a in fact.arguments)
            if x is not None and y is not None:
                blockers.setdefault(x, set()).add(y)
    return blockers


def _closure(unit: str, blockers: dict[str, set[str]]) -> frozenset[str]:
    """Return `unit` with every unit that comes before it."""
    seen, todo = {unit}, [unit]
    while todo:
        for y in blockers.get(todo.pop(), ()):
            if y not in seen:
                seen.add(y)
                todo.append(y)
    return frozenset(seen)


def _metric(graph: TaskGraph, start: StartState) -> bool:
    """Say whether the task's move lengths keep the triangle inequality."""
    if not graph.sites and not graph.gaps and graph.travel_ticks is None:
        return True  # every move lasts move_ticks
    places = {job.place for job in graph.jobs.values()} | {graph.rack}
    places |= set(start.arm_place.values())
    d = graph.move_length
    return all(
        d(p, r) <= d(p, q) + d(q, r) for p, q, r in itertools.permutations(sorted(places), 3)
    )


def applies(graph: TaskGraph, start: StartState, options: SolveOptions, mid_work: bool) -> bool:
    """Say whether sub-task bounds hold here: one goal, a plain start, parallel mode
    without `nogap`, and move lengths that keep the triangle inequality."""
    return (
        len(graph.needed) == 1
        and not mid_work
        and not options.serial
        and not options.nogap
        and _metric(graph, start)
    )


def subtasks(
    facts: list[Symbol],
    graph: TaskGraph,
    start: StartState,
    options: SolveOptions,
    until: float = float("inf"),
) -> Iterator[SubTask]:
    """Yield the sub-tasks of the task's one goal, the highest static bound first
    (of those whose job graphs were built by `until`)."""
    (needed,) = graph.needed.values()
    dismantle = frozenset(needed)
    targets = [t for f in facts if f.name == "target" and (t := _name(f.arguments[1])) is not None]
    if len(targets) != 1:
        return
    blockers = _comes_before(facts)
    direct = sorted(b for b in blockers.get(targets[0], ()) if b in dismantle)[:BLOCKERS]
    closures = [_closure(b, blockers) & dismantle for b in direct]
    kept_sets = {
        frozenset().union(*chosen)
        for k in range(1, len(closures) + 1)
        for chosen in itertools.combinations(closures, k)
    }
    made = []
    for kept in sorted(kept_sets - {dismantle}, key=lambda k: (-len(k), sorted(k))):
        if time.perf_counter() >= until:
            break
        sub_facts = restricted_facts(facts, dismantle - kept)
        if sub_facts is None:
            continue
        sub_graph = build_task_graph(sub_facts, options.first_choice)
        try:
            bounds = compute_bounds(sub_graph, start)
        except NoPlanError:
            continue
        made.append(SubTask(kept, sub_facts, sub_graph, bounds))
    made.sort(key=lambda s: (-s.bounds.lower, -len(s.kept), sorted(s.kept)))
    yield from made


def within(sub: SubTask, whole: Bounds) -> Bounds:
    """Return the sub-task's windows narrowed by the whole task's: every plan of the
    whole, its deleted jobs left out, keeps both, so a horizon refuted inside them
    is still refuted for the whole (not for the sub-task alone)."""
    earliest = {j: max(e, whole.earliest.get(j, 0)) for j, e in sub.bounds.earliest.items()}
    tail = {j: max(t, whole.tail.get(j, 0)) for j, t in sub.bounds.tail.items()}
    return replace(sub.bounds, earliest=earliest, tail=tail)


def refute_subtasks(
    facts: list[Symbol],
    graph: TaskGraph,
    start: StartState,
    options: SolveOptions,
    strategy: Strategy,
    lower: Callable[[], int],
    raise_lower: Callable[[int], None],
    until: float,
    stop: threading.Event,
    halted: Callable[[], bool],
    whole: Bounds | None = None,
) -> int:
    """Refute horizons from `lower()` up on each sub-task in turn until `until`; each
    refuted horizon h raises the bound by `raise_lower(h + 1)`. Return the sub-tasks
    searched."""
    settings = replace(strategy, formulation=INCREMENTAL, lns_seconds=0.0, lns_rounds=None)
    one = replace(options, threads=1)
    tried = 0
    for sub in subtasks(facts, graph, start, options, until):
        if halted() or time.perf_counter() >= until:
            break
        tried += 1
        try:
            refute(sub, one, settings, lower, raise_lower, until, stop, halted, whole)
        except Stopped:
            break
    return tried


def refute(
    sub: SubTask,
    options: SolveOptions,
    settings: Strategy,
    lower: Callable[[], int],
    raise_lower: Callable[[int], None],
    until: float,
    stop: threading.Event,
    halted: Callable[[], bool],
    whole: Bounds | None = None,
) -> bool:
    """Refute the sub-task's horizons from the bound up, until one fits or time is up
    (its own bound first: a lower bound of the sub-task is one of the whole); return
    whether one fits (then the last bound raised is the sub-task's optimum)."""
    raise_lower(sub.bounds.lower)
    known = [*sub.facts, *bound_facts(sub.bounds if whole is None else within(sub, whole))]
    ctl = control(options, settings, known)
    measure = functools.partial(makespan_of_starts, sub.graph)
    run = Run(ctl, Clock(time.perf_counter(), lambda _m: None, stop), until, measure)
    run.ground([("base", [])])
    h = max(lower(), sub.bounds.lower)
    run.ground([("step", [Number(t)]) for t in range(h + 1)])
    opt_mode(ctl, "ignore")
    while not halted():
        ctl.assign_external(query(h), True)
        sat, _ = run.solve()
        if sat is not False:  # a plan of the sub-task fits h, or the time is up
            return bool(sat)
        raise_lower(h + 1)
        ctl.release_external(query(h))
        goal = max(h + 1, lower())
        run.ground([("step", [Number(t)]) for t in range(h + 1, goal + 1)])
        h = goal
    return False
