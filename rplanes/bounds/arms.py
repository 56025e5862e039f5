"""A case split on the arms: refute a makespan only when every choice of arm is refuted.

`rplanes.bounds.shaving` sees two interchangeable arms: an arm's timeline
holds only the jobs no other arm may do. Here a few carries (a take and its
put, R7) that either arm may do are given an arm, every way; in each case
each arm's timeline holds the jobs it must do and every carry it does as one
block (from the take's start to the put's end it does nothing else), with
the tool it holds for each (two jobs of other tools have a tool change at
the rack between them, R2).
A makespan is refuted when propagation refutes every case: every plan does
each chosen carry on one of its arms, so it lies in some case.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, replace

from rplanes.bounds.graph import JobGraph
from rplanes.bounds.shaving import Problem, Refuted, Resource, Windows, initial, propagate

DEPTH = 6  # the most carries given an arm: 2**DEPTH cases per makespan at most
NODES = 200  # the most cases propagated per makespan


@dataclass(frozen=True)
class ArmSplit:
    """What the case split reads besides the problem: arms, carries, tools."""

    arms: tuple[str, ...]
    only: dict[str, tuple[int, ...]]  # arm -> the jobs no other arm may do
    carries: tuple[tuple[int, int], ...]  # (take, put), both arms allowed: the ones to split on
    fixed: dict[str, tuple[tuple[int, int], ...]]  # arm -> the carries only it may do
    tools: dict[str, tuple[tuple[int, str], ...]]  # arm -> job -> the tool it holds for it
    move: int
    change: int  # a release and an acquire
    rack: str


def arm_split(graph: JobGraph, through: dict[int, int], depth: int = DEPTH) -> ArmSplit:
    """Return the arms' timelines of `graph` and the `depth` carries to split on.

    `through` gives each job the length of the longest chain through it (head,
    duration, tail): the carries on the longest chains leave a plan the
    least slack, so the split takes them first.
    """
    jobs = graph.jobs
    arms = tuple(sorted({a for job in jobs.values() for a in job.ranks}))
    only = {a: [j for j, job in jobs.items() if set(job.ranks) == {a}] for a in arms}
    fixed: dict[str, list[tuple[int, int]]] = {a: [] for a in arms}
    free: list[tuple[int, int]] = []
    for t, p in sorted(graph.carry.items()):
        allowed = set(jobs[t].ranks) & set(jobs[p].ranks)  # the same arm does both
        if len(allowed) == 1:
            fixed[allowed.pop()].append((t, p))
        elif len(allowed) > 1:
            free.append((t, p))
    free.sort(key=lambda c: (-max(through[c[0]], through[c[1]]), c))
    tools = {a: tuple((j, job.tools.get(a, "")) for j, job in sorted(jobs.items())) for a in arms}
    return ArmSplit(
        arms,
        {a: tuple(js) for a, js in only.items()},
        tuple(free[:depth]),
        {a: tuple(cs) for a, cs in fixed.items()},
        tools,
        graph.move_ticks,
        graph.release_ticks + graph.acquire_ticks,
        graph.rack,
    )


def timelines(split: ArmSplit, chosen: dict[tuple[int, int], str]) -> list[Resource]:
    """Return each arm's timeline when each carry in `chosen` is done by its arm."""
    out = []
    for arm in split.arms:
        blocks = list(split.fixed[arm]) + [c for c, a in chosen.items() if a == arm]
        inside = {j for c in blocks for j in c}
        jobs = tuple(j for j in split.only[arm] if j not in inside)
        if len(jobs) + len(blocks) > 1:
            timeline = Resource(
                f"arm {arm}",
                jobs,
                split.move,
                tuple(blocks),
                split.tools[arm],
                split.change,
                split.rack,
            )
            out.append(timeline)
    return out


def _between(split: ArmSplit, prob: Problem, arm: str, a: int, b: int) -> int:
    """Return the least ticks arm `arm` spends between ending job `a` and starting job `b`."""
    tool = dict(split.tools[arm])
    if tool[a] != tool[b]:  # to the rack, release, acquire, and on (R2)
        away = (prob.place[a] != split.rack) + (prob.place[b] != split.rack)
        return split.change + split.move * away
    return split.move if prob.place[a] != prob.place[b] else 0


def ordered(
    prob: Problem, split: ArmSplit, lines: list[Resource]
) -> dict[int, list[tuple[int, int]]]:
    """Return the precedences each timeline adds: a member that a precedence puts after
    another starts after that one's last job ends, and the arm's moves and changes."""
    anc = {j: {prob.jobs[n] for n in prob.above[j].tolist()} for j in prob.jobs}
    out: dict[int, list[tuple[int, int]]] = {}
    for line in lines:
        arm = line.name.removeprefix("arm ")
        spans = [(j, j) for j in line.jobs] + list(line.blocks)
        for x, y in itertools.permutations(spans, 2):
            if any(a in anc[b] for a in set(x) for b in set(y)):
                out.setdefault(y[0], []).append((x[1], _between(split, prob, arm, x[1], y[0])))
    return out


def _with_order(prob: Problem, extra: dict[int, list[tuple[int, int]]]) -> Problem:
    preds = {j: prob.preds[j] + extra.get(j, []) for j in prob.jobs}
    succs: dict[int, list[tuple[int, int]]] = {j: list(prob.succs[j]) for j in prob.jobs}
    for b, pairs in extra.items():
        for a, gap in pairs:
            succs[a].append((b, gap))
    return replace(prob, preds=preds, succs=succs)


def split_refutes(
    prob: Problem,
    split: ArmSplit,
    makespan: int,
    stop: Callable[[], bool] | None = None,
    nodes: int = NODES,
) -> bool:
    """Say whether propagation refutes `makespan` in every case of the split.

    The carries are given arms one at a time, depth first, each case
    propagated from its parent's windows (a case holds fewer plans than its
    parent); a case refuted before all carries have an arm closes its
    subtree. Past `nodes` propagations (or once `stop` says so) the answer is
    no: an unexplored case may hold a plan.
    """
    if len(split.arms) < 2:
        return False
    shared = tuple(r for r in prob.resources if not r.name.startswith("arm "))
    left = [nodes]

    def refuted(chosen: dict[tuple[int, int], str], windows: Windows) -> bool:
        if left[0] <= 0 or (stop is not None and stop()):
            raise _OutOfTime
        left[0] -= 1
        lines = timelines(split, chosen)
        case = _with_order(
            replace(prob, resources=shared + tuple(lines)), ordered(prob, split, lines)
        )
        try:
            windows = propagate(case, windows, stop=stop)
        except Refuted:
            return True
        if len(chosen) == len(split.carries):
            return False
        carry = split.carries[len(chosen)]
        return all(
            refuted(chosen | {carry: arm}, Windows(dict(windows.est), dict(windows.lct)))
            for arm in split.arms
        )

    try:
        return refuted({}, initial(prob, makespan))
    except _OutOfTime:
        return False


class _OutOfTime(Exception):
    """The split's budget is spent."""
