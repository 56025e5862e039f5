"""The task graph as `rplanes.bounds.compute` reads it: jobs numbered 0, 1, ...

A clingo `Symbol` computes its hash and equality in the C library on every
dict or set lookup, and the bounds make millions of them on big tasks (most
of the time on a 200-unit satellite went there); small ints are looked up at
once. Only the numbering changes: the jobs, precedences and costs are the
task graph's.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from clingo import Symbol

from rplanes.ground.tasks import Job, TaskGraph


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


def number_jobs(graph: TaskGraph) -> tuple[JobGraph, list[Symbol]]:
    """Return `graph` with its jobs numbered, and the job of each number."""
    names = list(graph.jobs)
    index = {s: n for n, s in enumerate(names)}
    numbered = JobGraph(
        jobs={index[s]: job for s, job in graph.jobs.items()},
        prec=[(index[a], index[b]) for a, b in graph.prec],
        carry={index[t]: index[p] for t, p in graph.carry.items()},
        move_ticks=graph.move_ticks,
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
