"""Bounds on the makespan from the task graph: earliest starts, tails, a lower bound.

`earliest` and `tail` also narrow the ticks at which the schedule encoding may
start each job. Every number here is a relaxation: it never exceeds what a
valid plan can achieve, so the windows cut no plan.
"""

from __future__ import annotations

from dataclasses import dataclass
from graphlib import CycleError, TopologicalSorter

from clingo import Symbol

from rplanes.errors import NoPlanError
from rplanes.model import StartState
from rplanes.tasks import Job, TaskGraph


@dataclass(frozen=True)
class Bounds:
    """Earliest start and tail (ticks from start to the end of the plan) of every job."""

    earliest: dict[Symbol, int]
    tail: dict[Symbol, int]
    lower: int  # no plan ends before this tick
    order: list[Symbol]  # the jobs in an order that respects every precedence


def _setup(job: Job, graph: TaskGraph, start: StartState) -> int:
    """Return the fewest ticks any allowed arm needs before it can start `job`."""
    best: int | None = None
    for arm in job.ranks:
        place, tool = start.arm_place[arm], start.arm_tool[arm]
        if tool == job.tools[arm]:
            ticks = graph.move_ticks if place != job.place else 0
        else:
            ticks = graph.move_ticks if place != graph.rack else 0
            ticks += (graph.release_ticks if tool is not None else 0) + graph.acquire_ticks
            ticks += graph.move_ticks if graph.rack != job.place else 0
        best = ticks if best is None else min(best, ticks)
    return best or 0


def compute_bounds(graph: TaskGraph, start: StartState, serial: bool = False) -> Bounds:
    """Return earliest starts, tails and a lower bound on the makespan."""
    preds = graph.preds()
    try:
        order = list(TopologicalSorter({j: preds.get(j, []) for j in graph.jobs}).static_order())
    except CycleError as exc:
        raise NoPlanError(
            "the jobs wait for each other in a cycle: " + " -> ".join(map(str, exc.args[1])),
            proven=True,
        ) from exc
    gap = {
        (a, b): graph.move_ticks if graph.jobs[a].place != graph.jobs[b].place else 0
        for a, b in graph.carry.items()
    }
    earliest: dict[Symbol, int] = {}
    for j in order:
        e = _setup(graph.jobs[j], graph, start)
        for p in preds.get(j, []):
            e = max(e, earliest[p] + graph.jobs[p].duration + gap.get((p, j), 0))
        earliest[j] = e
    succs = graph.succs()
    tail: dict[Symbol, int] = {}
    for j in reversed(order):
        rest = 0
        for s in succs.get(j, []):
            rest = max(rest, tail[s] + gap.get((j, s), 0))
        tail[j] = graph.jobs[j].duration + rest
    critical = max((earliest[j] + tail[j] for j in graph.jobs), default=0)
    total = sum(job.duration for job in graph.jobs.values())
    arms = {a for job in graph.jobs.values() for a in job.ranks}
    work = total if serial else -(-total // max(1, len(arms)))
    own = max(
        (sum(job.duration for job in graph.jobs.values() if set(job.ranks) == {a}) for a in arms),
        default=0,
    )
    return Bounds(earliest, tail, max(critical, work, own), order)
