"""The two-arm unit-time bound: the arms as two identical processors, every tick a unit job.

Relaxation: each job of duration d becomes a chain of d unit jobs; the move
no plan saves before a job (rplanes.bounds.moves' reading, `_unsaved_move`)
a chain of its own right before it, after the take for a carried put (the
carried move follows the take on the same arm); precedences are kept with no
lag; the first take of each tool no arm holds is a unit job of its own per
tick; arms allowed, tools, places and carries otherwise ignored. A plan puts
each of those ticks on one arm, one at a time per arm, in an order that keeps
the precedences: a schedule of the relaxation on two processors, no longer
than the plan. So the least length of such a schedule is a lower bound, and
for unit jobs on two processors Coffman-Graham's labelling and list
scheduling by label find it (Coffman and Graham, 1972), in O(e log n) here.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from graphlib import TopologicalSorter

from rplanes.bounds.graph import JobGraph


def two_processor_optimum(lengths: Sequence[int], edges: Sequence[tuple[int, int]]) -> int:
    """Return the least makespan of blocks `lengths` (chains of unit jobs) on two
    processors, each block of `edges` (a, b) ending before b's first unit starts."""
    preds = _reduced(lengths, edges)
    first: list[int] = []
    last: list[int] = []
    succs: list[list[int]] = []
    for length in lengths:
        first.append(len(succs))
        for _ in range(length):
            succs.append([len(succs) + 1])
        if length:
            succs[-1] = []
        last.append(len(succs) - 1)
    for b, above in preds.items():
        for a in above:
            succs[last[a]].append(first[b])
    return _list_schedule(succs, _labels(succs))


def _reduced(lengths: Sequence[int], edges: Sequence[tuple[int, int]]) -> dict[int, set[int]]:
    """Return the transitive reduction of `edges` (each block's direct predecessors)
    once every empty block is bridged (its predecessors joined to its successors):
    Coffman-Graham's optimality is proven on a reduced graph."""
    preds: dict[int, set[int]] = {b: set() for b in range(len(lengths))}
    for a, b in edges:
        preds[b].add(a)
    order = list(TopologicalSorter(preds).static_order())
    # bridge empty blocks, in order: an empty block's predecessors are bridged already
    for b in order:
        kept: set[int] = set()
        for a in preds[b]:
            kept |= preds[a] if lengths[a] == 0 else {a}
        preds[b] = kept
    for b in range(len(lengths)):
        if lengths[b] == 0:
            preds[b] = set()
    ancestors: dict[int, int] = {}
    for b in order:
        if lengths[b] == 0:
            continue
        seen = 0
        for a in preds[b]:
            seen |= ancestors[a]
        preds[b] = {a for a in preds[b] if not seen >> a & 1}
        mine = seen
        for a in preds[b]:
            mine |= 1 << a
        ancestors[b] = mine
    return {b: above for b, above in preds.items() if above}


def _labels(succs: list[list[int]]) -> list[int]:
    """Return Coffman-Graham's labels: 1, 2, ... from the sinks up, each next to the
    job whose successors' labels, in decreasing order, are lexicographically least.

    A job's key is fixed once its successors are labelled, and every label
    given later is larger, so a heap of the ready jobs picks the least key."""
    n = len(succs)
    waiting = [len(s) for s in succs]
    preds: list[list[int]] = [[] for _ in range(n)]
    for a, out in enumerate(succs):
        for b in out:
            preds[b].append(a)
    label = [0] * n
    ready: list[tuple[tuple[int, ...], int]] = [((), j) for j in range(n) if not waiting[j]]
    heapq.heapify(ready)
    given = 0
    while ready:
        _, j = heapq.heappop(ready)
        given += 1
        label[j] = given
        for p in preds[j]:
            waiting[p] -= 1
            if not waiting[p]:
                key = tuple(sorted((label[s] for s in succs[p]), reverse=True))
                heapq.heappush(ready, (key, p))
    return label


def _list_schedule(succs: list[list[int]], label: list[int]) -> int:
    """Return the length of the two-processor list schedule that runs, at each tick,
    the (at most two) ready jobs of the highest labels."""
    n = len(succs)
    waiting = [0] * n
    for out in succs:
        for b in out:
            waiting[b] += 1
    ready = [(-label[j], j) for j in range(n) if not waiting[j]]
    heapq.heapify(ready)
    ticks = done = 0
    while done < n:
        ran = [heapq.heappop(ready)[1] for _ in range(min(2, len(ready)))]
        ticks += 1
        done += len(ran)
        for j in ran:
            for b in succs[j]:
                waiting[b] -= 1
                if not waiting[b]:
                    heapq.heappush(ready, (-label[b], b))
    return ticks


def two_arm_bound(graph: JobGraph, unsaved: dict[int, int], free_ticks: int) -> int:
    """Return the two-processor optimum of `graph`'s jobs, each job's unsaved move
    (`unsaved`) right before it and `free_ticks` of arm work bound to nothing."""
    takes = {p: t for t, p in graph.carry.items()}
    index = {j: n for n, j in enumerate(graph.jobs)}
    lengths = [job.duration for job in graph.jobs.values()]
    edges = [(index[a], index[b]) for a, b in graph.prec]
    for j, move in unsaved.items():
        if move:
            lengths.append(move)
            edges.append((len(lengths) - 1, index[j]))
            if j in takes:  # the carried move: after the take, on its arm
                edges.append((index[takes[j]], len(lengths) - 1))
    lengths += [1] * free_ticks
    return two_processor_optimum(lengths, edges)
