"""Time windows under a proposed makespan, narrowed by propagation alone (no search).

A window is `[est, lct]`: no plan that ends by the makespan `T` starts the job
before `est` or ends it after `lct`. It starts as the heads and tails of
`rplanes.bounds.compute` allow and is narrowed to a fixpoint through

- the precedences (with the carried move between a take and its put),
- the *one-at-a-time sets*: jobs that never overlap in time, with a move
  between two of them at different places where one timeline carries both
  (a tool's jobs, the jobs at one place (R4), the jobs only one arm may do,
  every job in serial mode, with no move where two arms may take turns), by
  overload checking and edge finding,
- and the arms' energy in intervals (two arms share every interval's work).

A window that empties (or an overloaded set, or an interval with more work
than the arms have) *refutes* `T`: no plan ends by it. Each rule holds for
every plan that ends by `T`, so narrowed windows keep every such plan, and a
refutation is a proof. docs/bounds.md, "Windows under a proposed makespan",
gives the proofs.
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy

from rplanes.bounds.graph import JobGraph
from rplanes.bounds.tools import tool_jobs

ROUNDS = 30  # the most rounds of propagation per makespan: fewer rules, still sound
INTERVALS = 48  # the most interval ends per side that the energy test tries
ENDS = 64  # the most latest ends per set that edge finding tries


class Refuted(Exception):
    """No plan ends by the makespan proposed."""


@dataclass(frozen=True)
class Resource:
    """Jobs that never overlap in time; `setup` ticks between two at different places.

    A block `(take, put)` is a carry on one arm's timeline: from the take's
    start to the put's end the arm does nothing else (R7), so the timeline
    holds it as one job of both durations at both places. `tools`, on an
    arm's timeline, names the tool the arm holds for each job: between two
    tools it changes at the tool rack `rack`, `change` ticks (R2).
    """

    name: str
    jobs: tuple[int, ...]
    setup: int
    blocks: tuple[tuple[int, int], ...] = ()
    tools: tuple[tuple[int, str], ...] = ()
    change: int = 0
    rack: str = ""


@dataclass
class Windows:
    """Each job's earliest start and latest end under a makespan, by job number."""

    est: dict[int, int]
    lct: dict[int, int]


@dataclass(frozen=True)
class Problem:
    """What the propagation reads: durations, heads, tails, precedences, resources."""

    jobs: tuple[int, ...]
    order: tuple[int, ...]  # every precedence forward
    duration: dict[int, int]
    place: dict[int, str]
    head: dict[int, int]  # earliest start (rplanes.bounds.compute)
    after: dict[int, int]  # ticks every plan runs after the job ends
    unsaved: dict[int, int]  # the move before the job that no plan saves
    preds: dict[int, list[tuple[int, int]]]  # job -> (predecessor, least gap after its end)
    succs: dict[int, list[tuple[int, int]]]
    resources: tuple[Resource, ...]
    arms: int  # the primitives at once: 1 in serial mode
    movers: int  # the arms (each may move early and wait, in serial mode too)
    move: int
    above: dict[int, numpy.ndarray]  # job -> the positions (in `jobs`) of its ancestors
    below: dict[int, numpy.ndarray]  # job -> the positions of its descendants
    duration_array: numpy.ndarray  # by position
    unsaved_array: numpy.ndarray


@dataclass(frozen=True)
class Jobs:
    """The jobs as `build` reads them, by job number."""

    order: list[int]  # every job, every precedence forward
    duration: dict[int, int]
    place: dict[int, str]
    head: dict[int, int]  # earliest start (rplanes.bounds.compute)
    after: dict[int, int]  # ticks every plan runs after the job ends
    unsaved: dict[int, int]  # the move before the job that no plan saves
    preds: dict[int, list[tuple[int, int]]]  # job -> (predecessor, least gap after its end)


def problem(
    graph: JobGraph,
    order: list[int],
    earliest: dict[int, int],
    tail: dict[int, int],
    unsaved: dict[int, int],
    serial: bool,
) -> Problem:
    """Return the propagation's view of the numbered task `graph`."""
    jobs = graph.jobs
    duration = {j: job.duration for j, job in jobs.items()}
    preds: dict[int, list[tuple[int, int]]] = {j: [] for j in jobs}
    for a, b in graph.prec:
        gap = 0
        if graph.carry.get(a) == b and jobs[a].place != jobs[b].place:
            gap = graph.move_ticks
        preds[b].append((a, gap))
    for t, p in graph.carry.items():  # the put follows its take (also a precedence)
        gap = graph.move_ticks if jobs[t].place != jobs[p].place else 0
        if all(a != t for a, _ in preds[p]):
            preds[p].append((t, gap))
    resources: list[Resource] = []
    move = graph.move_ticks
    for tool, members in sorted(tool_jobs(graph).items()):
        resources.append(Resource(f"tool {tool}", tuple(sorted(members)), move))
    by_place: dict[str, list[int]] = {}
    for j, job in jobs.items():
        by_place.setdefault(job.place, []).append(j)
    for place, members in sorted(by_place.items()):
        if len(members) > 1:
            resources.append(Resource(f"place {place}", tuple(sorted(members)), 0))
    arms = sorted({a for job in jobs.values() for a in job.ranks})
    for arm in arms:
        members = [j for j, job in jobs.items() if set(job.ranks) == {arm}]
        if len(members) > 1:
            resources.append(Resource(f"arm {arm}", tuple(sorted(members)), move))
    if serial:
        # one job after another, but two arms: the next arm may be at its place already
        resources.append(Resource("serial", tuple(sorted(jobs)), move if len(arms) < 2 else 0))
    after = {j: tail[j] - duration[j] for j in jobs}
    places = {j: job.place for j, job in jobs.items()}
    return build(
        Jobs(order, duration, places, earliest, after, unsaved, preds),
        resources,
        1 if serial else max(1, len(arms)),
        max(1, len(arms)),
        move,
    )


def build(jobs_of: Jobs, resources: list[Resource], arms: int, movers: int, move: int) -> Problem:
    """Return a Problem of the jobs on `resources`; `arms` primitives at once (1 in
    serial mode), `movers` arms that may move early and wait, `move` ticks a move."""
    order, duration, place, preds = jobs_of.order, jobs_of.duration, jobs_of.place, jobs_of.preds
    jobs = sorted(order)
    succs: dict[int, list[tuple[int, int]]] = {j: [] for j in jobs}
    for b in jobs:
        for a, gap in preds.get(b, []):
            succs[a].append((b, gap))
    position = {j: n for n, j in enumerate(jobs)}
    above: dict[int, set[int]] = {}
    for j in order:
        above[j] = set()
        for a, _ in preds.get(j, []):
            above[j] |= above[a] | {a}
    below: dict[int, set[int]] = {}
    for j in reversed(order):
        below[j] = set()
        for b, _ in succs[j]:
            below[j] |= below[b] | {b}

    def positions(members: set[int]) -> numpy.ndarray:
        return numpy.array(sorted(position[x] for x in members), dtype=numpy.int64)

    return Problem(
        jobs=tuple(jobs),
        order=tuple(order),
        duration=dict(duration),
        place=dict(place),
        head=dict(jobs_of.head),
        after=dict(jobs_of.after),
        unsaved=dict(jobs_of.unsaved),
        preds={j: list(preds.get(j, [])) for j in jobs},
        succs=succs,
        resources=tuple(resources),
        arms=arms,
        movers=movers,
        move=move,
        above={j: positions(above[j]) for j in jobs},
        below={j: positions(below[j]) for j in jobs},
        duration_array=numpy.array([duration[j] for j in jobs], dtype=numpy.int64),
        unsaved_array=numpy.array([jobs_of.unsaved[j] for j in jobs], dtype=numpy.int64),
    )


def initial(prob: Problem, makespan: int) -> Windows:
    """Return the windows the heads and tails give under `makespan`."""
    return Windows(
        {j: prob.head[j] for j in prob.jobs},
        {j: makespan - prob.after[j] for j in prob.jobs},
    )


def propagate(
    prob: Problem,
    windows: Windows,
    energy: bool = True,
    stop: Callable[[], bool] | None = None,
    rounds: int = ROUNDS,
) -> Windows:
    """Narrow `windows` to a fixpoint (or `rounds` rounds); raise Refuted if one empties."""
    for _ in range(rounds):
        changed = _precedences(prob, windows)
        changed |= _precedence_energy(prob, windows)
        for resource in prob.resources:
            changed |= _edge_find(prob, resource, windows)
        if not changed:
            break
        if stop is not None and stop():
            break
    _check(prob, windows)
    if energy:
        _energy(prob, windows)
    return windows


def _check(prob: Problem, w: Windows) -> None:
    for j in prob.jobs:
        if w.est[j] + prob.duration[j] > w.lct[j]:
            raise Refuted(j)


def _precedences(prob: Problem, w: Windows) -> bool:
    """Push earliest starts forward and latest ends back along the precedences."""
    changed = False
    est, lct, d = w.est, w.lct, prob.duration
    for j in prob.order:
        for a, gap in prob.preds[j]:
            e = est[a] + d[a] + gap
            if e > est[j]:
                est[j] = e
                changed = True
    for j in reversed(prob.order):
        for b, gap in prob.succs[j]:
            f = lct[b] - d[b] - gap
            if f < lct[j]:
                lct[j] = f
                changed = True
        if est[j] + d[j] > lct[j]:
            raise Refuted(j)
    return changed


def _precedence_energy(prob: Problem, w: Windows) -> bool:
    """Narrow windows by the work of each job's ancestors and descendants (Laborie 2003).

    The ancestors of `j` that start at `h` or later all run in `[h, start of j)`,
    with their unsaved moves and `j`'s own, but for one move per arm (an arm's
    later moves follow one of them): the arms share that work. Likewise the
    descendants that end by `d` run in `(end of j, d]` with their moves, but
    for one per arm other than `j`'s (every later primitive of `j`'s arm
    starts after `j` ends).
    """
    jobs = prob.jobs
    est = numpy.array([w.est[j] for j in jobs], dtype=numpy.int64)
    lct = numpy.array([w.lct[j] for j in jobs], dtype=numpy.int64)
    d = prob.duration_array
    u = prob.unsaved_array
    k, m, movers = prob.arms, prob.move, prob.movers
    changed = False
    for n, j in enumerate(jobs):
        anc = prob.above[j]
        if len(anc):
            by = anc[numpy.argsort(-est[anc], kind="stable")]
            work = numpy.cumsum(d[by]) + numpy.maximum(0, numpy.cumsum(u[by]) + u[n] - movers * m)
            best = int((est[by] + -(-work // k)).max())
            if best > w.est[j]:
                w.est[j] = best
                changed = True
        desc = prob.below[j]
        if len(desc):
            by = desc[numpy.argsort(lct[desc], kind="stable")]
            work = numpy.cumsum(d[by]) + numpy.maximum(0, numpy.cumsum(u[by]) - (movers - 1) * m)
            least = int((lct[by] - -(-work // k)).min())
            if least < w.lct[j]:
                w.lct[j] = least
                changed = True
        if w.est[j] + prob.duration[j] > w.lct[j]:
            raise Refuted(j)
    return changed


@dataclass(frozen=True)
class Span:
    """The places and tools of a timeline's members, and what changing between them costs."""

    places: dict[int, set[str]]
    tools: dict[int, set[str]]  # empty: the timeline's jobs need no one tool of an arm
    setup: int
    change: int
    rack: str

    def between(self, places: set[str], tools: set[str]) -> int:
        """Return the least ticks between the jobs of a set at `places` needing `tools`.

        Every transition from one job to the next that changes place takes a
        move (`setup`) and every one that changes tool takes a change at the
        rack, so the timeline visits the rack too; each place but the first
        and each tool but the first brings one.
        """
        if len(tools) < 2:
            return self.setup * (len(places) - 1)
        seen = len(places | {self.rack})
        return self.setup * (seen - 1) + self.change * (len(tools) - 1)


def _edge_find(prob: Problem, res: Resource, w: Windows) -> bool:
    """Overload checking and edge finding on one set of jobs that never overlap.

    The span of a set is at least its durations and a setup for each key
    but the first. For a latest end `b` let Omega be the jobs that end by it:
    for every earliest start `a`, those of them that start at `a` or later
    fit in `[a, b]` (else no plan), and a job outside Omega that cannot come
    before all of them (nor among them) comes after them all: it starts no
    earlier than the least end of Omega's best subset of that kind. The same
    on the mirror image narrows latest ends. A block starts with its take and
    ends with its put.
    """
    est, lct = w.est, w.lct
    ends = {j: j for j in res.jobs} | {t: p for t, p in res.blocks}  # member -> its last job
    members = list(ends)
    d = {j: prob.duration[j] for j in res.jobs} | {
        t: prob.duration[t] + prob.duration[p] for t, p in res.blocks
    }
    tool = dict(res.tools)
    span = Span(
        {j: {prob.place[j], prob.place[e]} for j, e in ends.items()},
        {j: {tool[j], tool[e]} for j, e in ends.items()} if tool else {},
        res.setup,
        res.change,
        res.rack,
    )
    first = {j: est[j] for j in members}
    last = {j: lct[ends[j]] for j in members}
    before = _after_sets(d, span, members, first, last)
    mirror = {j: -last[j] for j in members}
    after = _after_sets(d, span, members, mirror, {j: -first[j] for j in members})
    changed = False
    for j, e in before.items():
        if e > est[j]:
            est[j] = e
            changed = True
    for j, e in after.items():
        if -e < lct[ends[j]]:
            lct[ends[j]] = -e
            changed = True
    return changed


def _after_sets(
    d: dict[int, int],
    span_of: Span,
    members: list[int],
    est: dict[int, int],
    lct: dict[int, int],
) -> dict[int, int]:
    """Return the earliest starts that edge finding implies on one side (see _edge_find).

    Omega is the jobs that end by `b`, Omega_a those of them that start at `a`
    or later. A job `i` outside Omega that is not last of Omega_a and `i` makes
    them all run in `[min(est_i, a), b]`; when they do not fit, `i` comes after
    all of Omega_a, so after the least end of each of its subsets Omega_a'
    (`a' >= a`): `a' + span(Omega_a')`. The largest Omega_a that fails gives
    the most.
    """
    jobs = sorted(members, key=lambda j: est[j])
    out: dict[int, int] = {}
    for b in _spread(sorted({lct[j] for j in jobs}), ENDS):
        omega = [j for j in jobs if lct[j] <= b]
        if not omega:
            continue
        total = 0
        places: set[str] = set()
        tools: set[str] = set()
        starts: list[int] = []  # a, descending
        spans: list[int] = []  # span of Omega_a
        for j in reversed(omega):
            total += d[j]
            places |= span_of.places[j]
            if span_of.tools:
                tools |= span_of.tools[j]
            span = total + span_of.between(places, tools)
            if est[j] + span > b:
                raise Refuted(j)
            starts.append(est[j])
            spans.append(span)
        starts.reverse()
        spans.reverse()
        ends = [a + s for a, s in zip(starts, spans, strict=True)]  # Omega_a's least end
        prefix = list(itertools.accumulate(ends, max))
        # after all of Omega_a, a job is after its subsets Omega_a' (a' >= a) too
        finish = list(itertools.accumulate(reversed(ends), max))[::-1]
        for i in jobs:
            if lct[i] <= b or est[i] >= finish[0]:
                continue
            need = b - d[i]  # Omega_a and i do not fit when min(est_i, a) + span exceeds it
            k = bisect.bisect_right(starts, est[i])  # the sets with a <= est_i come first
            first = bisect.bisect_right(prefix, need, hi=k)  # the largest such set that fails
            if first == k and not (k < len(starts) and est[i] + spans[k] > need):
                continue  # spans shrink as a grows: past est_i only the first may fail
            if finish[first] > est[i]:
                out[i] = max(out.get(i, finish[first]), finish[first])
    return out


def _energy(prob: Problem, w: Windows) -> None:
    """Raise Refuted when some interval holds more arm work than the arms have.

    A job's part that surely lies in `[t1, t2]` is its least overlap with it
    (started as early or as late as its window allows). A job whose window
    lies inside the interval brings its unsaved move too, but for one per
    arm: an arm's later moves follow one of its jobs inside, so lie inside
    (from tick 0 on, all of them do).
    """
    jobs = prob.jobs
    est = numpy.array([w.est[j] for j in jobs])
    lct = numpy.array([w.lct[j] for j in jobs])
    d = numpy.array([prob.duration[j] for j in jobs])
    u = numpy.array([prob.unsaved[j] for j in jobs])
    starts = _spread(sorted(set(est.tolist())), INTERVALS)
    ends = numpy.array(_spread(sorted(set(lct.tolist())), INTERVALS))[:, None]
    escape = prob.movers * prob.move
    for t1 in starts:
        width = ends - t1  # one row per t2
        inside = (est >= t1) & (lct <= ends)
        overlap = numpy.minimum(numpy.minimum(d, width), est + d - t1)
        overlap = numpy.maximum(0, numpy.minimum(overlap, ends - (lct - d)))
        work = overlap.sum(axis=1)
        moves = (u * inside).sum(axis=1)
        # from tick 0 on every move lies inside: none escapes
        need = work + numpy.maximum(0, moves - (escape if t1 > 0 else 0))
        if bool(((need > prob.arms * width[:, 0]) & (width[:, 0] > 0)).any()):
            raise Refuted(t1)


def _spread(values: list[int], most: int) -> list[int]:
    """Return at most `most` of `values`, spread evenly (fewer tests, still sound)."""
    if len(values) <= most:
        return values
    step = len(values) / most
    return sorted({values[int(i * step)] for i in range(most)} | {values[-1]})
