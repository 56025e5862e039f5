"""The task graph as `rplanes.bounds.compute` reads it: jobs numbered 0, 1, ...

A clingo `Symbol` computes its hash and equality in the C library on every
dict or set lookup, and the bounds make millions of them on big tasks (most
of the time on a 200-unit satellite went there); small ints are looked up at
once. Only the numbering changes: the jobs, precedences and costs are the
task graph's.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, replace

from clingo import Symbol

from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import StartState


@dataclass(frozen=True)
class JobGraph:
    """Every job of a task by number, with precedences, carried pairs and costs."""

    jobs: dict[int, Job]
    prec: list[tuple[int, int]]
    carry: dict[int, int]  # take -> its put, by the same arm
    move_ticks: int
    release_ticks: int
    acquire_ticks: int
    rack: str

    def preds(self) -> dict[int, list[int]]:
        """Return each job's direct predecessors."""
        out: dict[int, list[int]] = defaultdict(list)
        for a, b in self.prec:
            out[b].append(a)
        return out

    def succs(self) -> dict[int, list[int]]:
        """Return each job's direct successors."""
        out: dict[int, list[int]] = defaultdict(list)
        for a, b in self.prec:
            out[a].append(b)
        return out


def copy_name(tool: str, arm: str) -> str:
    """Return the name the bounds give `arm`'s own copy of a tool with copies."""
    return f"{tool}\x00{arm}"


def relaxed_job(job: Job, copies: dict[str, int]) -> Job:
    """Return `job` with every tool that has copies made a copy of each arm's own.

    The bounds treat a tool as held by one arm at a time; a tool with k > 1
    copies is not, so each arm gets a copy of its own: fewer conflicts than k
    copies have, so every bound stays a lower bound.
    """
    if not copies or not any(t in copies for t in job.tools.values()):
        return job
    tools = {a: copy_name(t, a) if t in copies else t for a, t in job.tools.items()}
    return replace(job, tools=tools)


def relaxed_start(graph: TaskGraph, start: StartState) -> StartState:
    """Return `start` with the tools held named as `relaxed_job` names them."""
    if not graph.copies or not any(t in graph.copies for t in start.arm_tool.values()):
        return start
    held = {
        a: copy_name(t, a) if t is not None and t in graph.copies else t
        for a, t in start.arm_tool.items()
    }
    return replace(start, arm_tool=held)


def number_jobs(graph: TaskGraph) -> tuple[JobGraph, list[Symbol]]:
    """Return `graph` with its jobs numbered, and the job of each number.

    What the bounds read is relaxed where real jobs make a job graph richer, so
    that they stay lower bounds: a move lasts the shortest any move may last
    (sites and travel), a tool with copies is each arm's own (`relaxed_job`),
    and with hand-over a carried part may change arms, so no carry binds a
    put to its take's arm.
    """
    names = list(graph.jobs)
    index = {s: n for n, s in enumerate(names)}
    numbered = JobGraph(
        jobs={index[s]: relaxed_job(job, graph.copies) for s, job in graph.jobs.items()},
        prec=[(index[a], index[b]) for a, b in graph.prec],
        carry={} if graph.hand_over else {index[t]: index[p] for t, p in graph.carry.items()},
        move_ticks=graph.move_ticks if graph.shortest_move is None else graph.shortest_move,
        release_ticks=graph.release_ticks,
        acquire_ticks=graph.acquire_ticks,
        rack=graph.rack,
    )
    return numbered, names


def bits(mask: int) -> list[int]:
    """Return the one-bit parts of `mask` (a set of numbered jobs)."""
    out = []
    while mask:
        low = mask & -mask
        out.append(low)
        mask ^= low
    return out
