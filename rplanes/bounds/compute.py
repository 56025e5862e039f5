"""Bounds on the makespan from the task graph: earliest starts, tails, a lower bound.

`earliest` and `tail` also narrow the ticks at which the schedule encoding may
start each job. Every number here is a relaxation: it never exceeds what a
valid plan can achieve, so the windows cut no plan.

A job's earliest start (`_heads`) is the largest of its *precedences*, the
*energy of all ancestors*, the *energy between an ancestor and the job* (the
arm work that must lie between them, `_Between`, shared by the arms: `_lag`)
and *a tool's timeline* over its ancestors (rplanes.bounds.tools); its tail
(`_tails`) mirrors them. The lower bound is the largest of the *critical
path*, *one arm's own jobs*, the tools' timelines and the orders of their jobs
(`sequence`), the *energy in windows* (`_window_energy`) and *the arms' work*
(`_arms_work`): every duration, the moves no plan saves (rplanes.bounds.moves),
the first takes of the tools no arm holds, and with two arms the *tool
windows* (rplanes.bounds.changes) or the *idle at the start and at the end*
(rplanes.bounds.edges), or in place of those tool ticks the *tool changes
along a chain* (rplanes.bounds.cache). docs/bounds.md proves each part, under these names.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from graphlib import CycleError, TopologicalSorter

from clingo import Symbol

from rplanes.bounds.cache import chain_change_ticks
from rplanes.bounds.changes import Clear, Masks, change_ticks, cut_ticks
from rplanes.bounds.edges import edge_idle, edges_total
from rplanes.bounds.graph import JobGraph, bits, number_jobs, relaxed_start
from rplanes.bounds.moves import MoveCount
from rplanes.bounds.tools import ToolLine, sequence, tool_jobs, tool_precedences
from rplanes.bounds.travel import travel_bounds, travel_varies
from rplanes.errors import NoPlanError
from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import StartState


@dataclass(frozen=True)
class Bounds:
    """Earliest start and tail (ticks from start to the end of the plan) of every job.

    Each number holds for every valid plan from the start state: no plan
    starts job `j` before `earliest[j]`, every plan runs at least `tail[j]`
    ticks from `j`'s start to its own end, and none ends before `lower`.
    """

    earliest: dict[Symbol, int]
    tail: dict[Symbol, int]
    work: dict[Symbol, int]  # duration plus the move no arm can save before the job
    lower: int  # no plan ends before this tick
    order: list[Symbol]  # the jobs in an order that respects every precedence


def _setup(job: Job, graph: JobGraph, start: StartState) -> int:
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
    """Return earliest starts, tails and a lower bound on the makespan.

    What it reads of the task: each job's duration, place, allowed arms and
    the tool each arm needs for it (`Job`), the precedences, the carried
    pairs (a take and its put, one arm, nothing but moves between), the move,
    release and acquire ticks, the tool rack, and where each arm starts with
    which tool (`start`). A rule that lets a plan do better than these
    assume (a job that needs no move before it, a tool held by two arms) must
    be reflected here, or the bounds would cut valid plans. `serial`: one
    primitive at a time in the whole robot. Raises NoPlanError (proven) when
    the jobs wait for each other in a cycle.
    """
    start = relaxed_start(graph, start)
    numbered, names = number_jobs(graph)
    preds = numbered.preds()
    try:
        TopologicalSorter({j: preds.get(j, []) for j in numbered.jobs}).prepare()
    except CycleError as exc:
        cycle = " -> ".join(str(names[j]) for j in exc.args[1])
        raise NoPlanError("the jobs wait for each other in a cycle: " + cycle, proven=True) from exc
    numbered = tool_precedences(numbered)
    preds = numbered.preds()
    order = list(TopologicalSorter({j: preds.get(j, []) for j in numbered.jobs}).static_order())
    earliest, tail, work, lower = _bounds(numbered, order, start, serial)
    if travel_varies(graph):  # moves last by site: the travel no plan avoids (R11)
        far = travel_bounds(graph, numbered, names, order, start, earliest, tail, serial)
        earliest, tail, lower = far.earliest, far.tail, max(lower, far.lower)

    def named(values: dict[int, int]) -> dict[Symbol, int]:
        return {names[j]: v for j, v in values.items()}

    return Bounds(named(earliest), named(tail), named(work), lower, [names[j] for j in order])


@dataclass(frozen=True)
class _Tables:
    """What every part of the bound reads of the numbered jobs, computed once.

    Only `memo` fills, a cache of `finished`.
    """

    graph: JobGraph
    order: list[int]  # every job after its predecessors
    start: StartState
    serial: bool
    k: int  # the arms that share the work: 1 in serial mode
    arms: set[str]  # every arm some job may use
    gap: dict[tuple[int, int], int]  # the carried move from a take to its put
    above: dict[int, set[int]]  # the jobs that end before each job starts
    below: dict[int, set[int]]  # the jobs that start after each job ends
    work: dict[int, int]  # each job's duration and its unsaved move
    unsaved: dict[int, int]  # each job's unsaved move
    lines: list[ToolLine]  # each tool's timeline
    masks: list[int]  # the jobs of each line, as bits of `between`
    between: _Between
    lag: Callable[[int, int], int]  # least ticks from the end of a to the start of b below it
    rank: dict[int, int]  # each job's place in `order`
    memo: dict[tuple[int, bool], int] = field(default_factory=dict)

    @classmethod
    def of(cls, graph: JobGraph, order: list[int], start: StartState, serial: bool) -> _Tables:
        """Return the tables of the numbered jobs in topological `order`."""
        gap = {
            (a, b): graph.move_ticks if graph.jobs[a].place != graph.jobs[b].place else 0
            for a, b in graph.carry.items()
        }
        arms = {a for job in graph.jobs.values() for a in job.ranks}
        k = 1 if serial else max(1, len(arms))
        below = _descendants(graph, order)
        unsaved = {j: _unsaved_move(j, graph, below, start) for j in graph.jobs}
        work = {j: job.duration + unsaved[j] for j, job in graph.jobs.items()}
        above = _ancestors(graph, order)
        lines = [ToolLine(graph, t, jobs) for t, jobs in sorted(tool_jobs(graph).items())]
        between = _Between(graph, order, above, below, len(arms), unsaved)
        tool_of = {j: line.tool for line in lines for j in line.jobs}
        lag = functools.partial(_lag, graph, between, below, k, tool_of)
        masks = [between.mask(set(line.jobs)) for line in lines]
        rank = {j: i for i, j in enumerate(order)}
        return cls(
            graph=graph,
            order=order,
            start=start,
            serial=serial,
            k=k,
            arms=arms,
            gap=gap,
            above=above,
            below=below,
            work=work,
            unsaved=unsaved,
            lines=lines,
            masks=masks,
            between=between,
            lag=lag,
            rank=rank,
        )

    def finished(self, line: ToolLine, mask: int, heads: dict[int, int], reverse: bool) -> int:
        """Return when `line`'s jobs of `mask` end at the earliest, from `heads`
        (`reverse`: how long every plan runs after they start, from the tails)."""
        # The same set of a tool's jobs lies above (below) many jobs: once each.
        if (mask, reverse) not in self.memo:
            chosen = {self.between.member[b] for b in bits(mask)}
            self.memo[(mask, reverse)] = line.finish(chosen, heads, reverse)
        return self.memo[(mask, reverse)]


def _bounds(
    graph: JobGraph, order: list[int], start: StartState, serial: bool
) -> tuple[dict[int, int], dict[int, int], dict[int, int], int]:
    """Return earliest starts, tails, work and the lower bound of the numbered jobs."""
    tables = _Tables.of(graph, order, start, serial)
    earliest = _heads(tables)
    tail, after_end = _tails(tables)
    lower = _paths_and_timelines(tables, earliest, tail, after_end)
    return earliest, tail, tables.work, max(lower, _arms_work(tables, earliest, tail, lower))


def _heads(t: _Tables) -> dict[int, int]:
    """Return each job's earliest start: the largest of the bounds below, in topological order."""
    graph, preds = t.graph, t.graph.preds()
    earliest: dict[int, int] = {}
    for j in t.order:
        job = graph.jobs[j]
        # Precedences: after every predecessor (and the carried move from its take),
        # and no earlier than an arm can get there with the tool.
        e = _setup(job, graph, t.start)
        for p in preds.get(j, []):
            e = max(e, earliest[p] + graph.jobs[p].duration + t.gap.get((p, j), 0))
        # Energy of all ancestors: every job above j ends before j starts, and so
        # does each one's unsaved move and j's own; the arms share that work.
        before = sum(t.work[a] for a in t.above[j]) + t.unsaved[j]
        e = max(e, -(-before // t.k))
        # Energy between an ancestor and j: the jobs between them run after it ends.
        for a in _nearest(t.above[j], earliest, graph, True, t.rank):
            e = max(e, earliest[a] + graph.jobs[a].duration + t.lag(a, j))
        # A tool's timeline: its jobs above j all end before j starts.
        for line, mask in zip(t.lines, t.masks, strict=True):
            if t.between.above[j] & mask:
                e = max(e, t.finished(line, t.between.above[j] & mask, earliest, False))
        earliest[j] = e
    return earliest


def _tails(t: _Tables) -> tuple[dict[int, int], dict[int, int]]:
    """Return each job's tail (its start to the plan's end) and the ticks every plan
    runs after it ends, the mirror of `_heads`, in reverse topological order."""
    graph, succs = t.graph, t.graph.succs()
    tail: dict[int, int] = {}
    after_end: dict[int, int] = {}
    for j in reversed(t.order):
        # Precedences: every successor's tail, after the carried move to it.
        rest = 0
        for s in succs.get(j, []):
            rest = max(rest, tail[s] + t.gap.get((j, s), 0))
        # Energy of all descendants: every job below j starts after j ends (their
        # moves may not).
        after = sum(graph.jobs[b].duration for b in t.below[j])
        rest = max(rest, -(-after // t.k))
        # Energy between j and a descendant.
        for b in _nearest(t.below[j], tail, graph, False, t.rank):
            rest = max(rest, t.lag(j, b) + tail[b])
        # A tool's timeline: its jobs below j all start after j ends.
        for line, mask in zip(t.lines, t.masks, strict=True):
            if t.between.below[j] & mask:
                rest = max(rest, t.finished(line, t.between.below[j] & mask, after_end, True))
        tail[j] = graph.jobs[j].duration + rest
        after_end[j] = rest
    return tail, after_end


def _paths_and_timelines(
    t: _Tables, earliest: dict[int, int], tail: dict[int, int], after_end: dict[int, int]
) -> int:
    """Return the largest makespan bound of the critical path, one arm's own jobs, the
    tools' timelines and the energy in windows."""
    jobs = t.graph.jobs
    critical = max((earliest[j] + tail[j] for j in jobs), default=0)
    own = max(
        (sum(job.duration for job in jobs.values() if set(job.ranks) == {a}) for a in t.arms),
        default=0,
    )
    tools = max((line.line(earliest, tail) for line in t.lines), default=0)
    for line in t.lines:
        tools = max(tools, sequence(line, earliest, after_end, t.above, t.lag))
    windows = _window_energy(t.graph, earliest, tail, t.work, t.k, len(t.arms))
    return max(critical, own, tools, windows)


def _arms_work(t: _Tables, earliest: dict[int, int], tail: dict[int, int], lower: int) -> int:
    """Return the makespan bound of the arms' work shared by the arms.

    The work is every job's duration, the moves no plan saves
    (rplanes.bounds.moves) and the first take of each tool no arm holds; with
    two arms also the tool changes or waits in the tools' windows
    (`_tool_windows`), where some arm does none of that work; or, if more, the
    tool changes along a chain (rplanes.bounds.cache) in place of those.
    """
    graph = t.graph
    count = MoveCount(
        graph,
        t.below,
        t.start,
        t.order,
        t.serial,
        unsaved=t.unsaved,
        window=t.between.work,
        arms=len(t.arms),
        inside=t.between.inside,
    )
    total = sum(job.duration for job in graph.jobs.values())
    forced = _forced_tool_ticks(graph, t.start)
    total += graph.move_ticks * count.moves()
    busy = total  # the jobs and the moves before them; the rest is tool ticks and waits
    total += forced
    if t.k == 2:
        total += _tool_windows(t, earliest, tail, lower, total, forced)
    # The tool changes along a chain (rplanes.bounds.cache) are tool ticks, as the
    # forced ones are and the tool windows' may be: the larger of the two counts.
    total = max(total, busy + chain_change_ticks(graph, t.start, t.order))
    return -(-total // t.k)


def _tool_windows(
    t: _Tables, earliest: dict[int, int], tail: dict[int, int], lower: int, total: int, forced: int
) -> int:
    """Return the arm ticks of two arms that the arms' work does not count: the tool
    changes or waits in one tool's windows, or the idle at the start and at the end of
    the plan, or windows clear of those edges with the edges' idle beside them."""
    graph = t.graph
    changes = _window_changes(t)
    horizon = max(lower, -(-(total + changes) // t.k))
    starts, ends = _edge_idle(t, earliest, tail, horizon, forced)
    # The tool windows' ticks may lie in the edge windows: count the larger of the
    # two, or the tool windows clear of some edge windows plus those edges' idle.
    extra = max(changes, edges_total(starts, ends, horizon))
    ended = {j: earliest[j] + graph.jobs[j].duration for j in graph.jobs}
    for h in [0, *_best(starts)]:
        for q in [0, *_best(ends)]:
            most = changes + starts.get(h, 0) + ends.get(q, 0)  # clear windows count less
            if (h or q) and h + q <= horizon and most > extra:
                clear = Clear(ended, tail, h, q)
                kept = _window_changes(t, clear)
                extra = max(extra, kept + starts.get(h, 0) + ends.get(q, 0))
    return extra


def _edge_idle(
    tables: _Tables, earliest: dict[int, int], tail: dict[int, int], horizon: int, forced: int
) -> tuple[dict[int, int], dict[int, int]]:
    """Return, per width, the idle arm time of start windows and of end windows
    that the arms' work does not count (rplanes.bounds.edges).

    The first takes of the tools (`forced` ticks) may lie in a start window;
    in an end window of width `w` only when some forced tool has no job that
    must start before the last `w` ticks (every job of a tool starts after
    its first take). Each window takes its best tool.
    """
    graph, lines, above, below = tables.graph, tables.lines, tables.above, tables.below
    latest = {line.tool: max(tail[j] for j in line.jobs) for line in lines if line.jobs}
    tools = _forced_tools(graph, tables.start)

    def mine(tool: str, _width: int) -> int:
        # the acquire of the window's own tool: that arm holds it (R2), not the other
        return forced - (graph.acquire_ticks if tool in tools else 0)

    def at_end(w: int) -> int:
        return forced if any(latest.get(t, 0) < w for t in tools) else 0

    starts: dict[int, int] = {}
    ends: dict[int, int] = {}
    for line in lines:
        own = functools.partial(mine, line.tool)
        for w, idle in edge_idle(graph, line, earliest, tail, above, horizon, own, False).items():
            starts[w] = max(starts.get(w, 0), idle)
        for w, idle in edge_idle(graph, line, earliest, tail, below, horizon, at_end, True).items():
            ends[w] = max(ends.get(w, 0), idle)
    return starts, ends


EDGE_WIDTHS = 3  # the most start (end) windows tried beside the tool windows clear of them


def _best(idle: dict[int, int]) -> list[int]:
    """Return the widths of the EDGE_WIDTHS most idle windows (the narrowest on a tie)."""
    return sorted(sorted(idle, key=lambda w: (-idle[w], w))[:EDGE_WIDTHS])


def _window_changes(tables: _Tables, clear: Clear | None = None) -> int:
    """Return the tool changes or waits of the heaviest chain of one tool's windows
    (rplanes.bounds.changes), less the first takes of the other tools that
    `_forced_tool_ticks` counts: the arm giving the tool back may take one of
    those up in a window. With `clear`, only windows clear of its edges."""
    graph, order, between = tables.graph, tables.order, tables.between
    masks = Masks(
        between.bit,
        between.above,
        between.below,
        between.tool_users,
        between.work,
        between.carry,
        between.alone,
    )
    forced = _forced_tools(graph, tables.start)
    change = graph.release_ticks + graph.acquire_ticks
    best = 0
    for line in tables.lines:
        chain = max(
            change_ticks(graph, line.tool, line.jobs, order, masks, tables.lag, clear),
            cut_ticks(graph, line.tool, line.jobs, order, masks, clear),
        )
        best = max(best, chain - change * sum(1 for t in forced if t != line.tool))
    return best


def _lag(
    graph: JobGraph,
    between: _Between,
    below: dict[int, set[int]],
    k: int,
    tool_of: dict[int, str],
    a: int,
    b: int,
) -> int:
    """Return the least ticks from the end of `a` to the start of `b` below it.

    The work between them is shared by the arms. When both are jobs of one
    tool, two arms share the work and no job between them can be done with
    that tool, the arm holding the tool at the end of `a` does none of that
    work unless the tool goes back to the rack before `b` starts (whose arm
    holds it then): then there are a release of the tool and an acquire of
    the arm's own tool, a release of a tool and the acquire of this one, and
    a move to the rack unless `a` is there (for a carried take: its put,
    whose move the work already counts). So either one arm does all the
    work, or two arms do it and that tool change too.
    """
    if b not in below[a]:
        return 0
    work = between.work(a, b)
    plain = -(-work // k)
    tool = tool_of.get(a)
    if k != 2 or tool is None or tool_of.get(b) != tool:
        return plain
    own = between.bit[graph.carry.get(a, a)] | between.bit[between.take_of.get(b, b)]
    if between.tool_users(tool) & between.inside(a, b) & ~own:
        return plain
    change = 2 * (graph.release_ticks + graph.acquire_ticks)
    last = graph.jobs[graph.carry.get(a, a)]
    change += graph.move_ticks if last.place != graph.rack else 0
    # keeping the tool, its arm does at most a's carry, b's take and the moves
    # before them and b; the other arm does the rest
    keeper = between.carry.get(a, 0) + 2 * graph.move_ticks
    if b in between.take_of:
        keeper += graph.jobs[between.take_of[b]].duration
    return max(plain, min(work - keeper, -(-(work + change) // 2)))


def _window_energy(
    graph: JobGraph,
    earliest: dict[int, int],
    tail: dict[int, int],
    work: dict[int, int],
    k: int,
    arms: int,
) -> int:
    """Return a makespan no plan beats by the arms' energy inside windows.

    For thresholds h and q, every job with earliest start at least h and at
    least q ticks after its end runs inside [h, makespan - q]. So do the
    unsaved moves right before them, but for the first such job of each arm
    (an arm may move early and wait): each later one follows a job of the
    set on its arm. The arms share that work.
    """
    jobs = graph.jobs
    escape = arms * graph.move_ticks
    best = 0
    for h in sorted(set(earliest.values())):
        late = [j for j in jobs if earliest[j] >= h]
        late.sort(key=lambda j: tail[j] - jobs[j].duration, reverse=True)
        durations = moves = 0
        for j in late:
            durations += jobs[j].duration
            moves += work[j] - jobs[j].duration
            q = tail[j] - jobs[j].duration
            energy = durations + max(0, moves - escape)
            best = max(best, h + q + -(-energy // k))
    return best


PAIRS = 60  # the most ancestors (descendants) per job whose energy between is counted


def _nearest(
    jobs: set[int],
    bound: dict[int, int],
    graph: JobGraph,
    heads: bool,
    rank: dict[int, int],
) -> list[int]:
    """Return `jobs`, or when there are more than PAIRS of them, the PAIRS with
    the latest ends (`heads`) or the longest tails: the likeliest to bind.
    A subset only leaves constraints out, so the bound stays valid."""
    if len(jobs) <= PAIRS:
        return list(jobs)
    if heads:
        return sorted(jobs, key=lambda a: (-(bound[a] + graph.jobs[a].duration), rank[a]))[:PAIRS]
    return sorted(jobs, key=lambda b: (-bound[b], rank[b]))[:PAIRS]


class _Between:
    """The work that runs between the end of a job `a` and the start of a job `b` below it.

    Every job below `a` and above `b` (*inside*) starts after `a` ends and
    ends before `b` starts. A carried take inside (or `a` itself) is followed
    by its move and its put on the same arm; the put ends before `b` starts
    unless it is `b` (then only the move counts) or an arm other than `b`'s is
    still carrying it when `b` starts: at most one such carry per other arm,
    each allowed the largest carry of the task. A put inside whose take is
    not counts its take and move too: the take ends after `a` ends unless
    an arm other than `a`'s was carrying the part when `a` ended (one per
    other arm, allowed the largest). The unsaved move right before each job
    inside (and before `b`) follows the arm's previous primitive, so it starts
    after `a` ends unless it is the first move after `a` ends of an arm other
    than `a`'s: all are counted, less one move per other arm (a carried put's
    move is counted with its take).

    Jobs are bits of an int; a carried put's bit is the one above its take's.
    """

    def __init__(
        self,
        graph: JobGraph,
        order: list[int],
        above: dict[int, set[int]],
        below: dict[int, set[int]],
        arms: int,
        unsaved: dict[int, int],
    ) -> None:
        jobs = graph.jobs
        self.take_of = {p: t for t, p in graph.carry.items()}
        self.bit = _job_bits(graph, order, self.take_of)
        self.member = {b: j for j, b in self.bit.items()}
        self.above = {j: self.mask(above[j]) for j in order}
        self.below = {j: self.mask(below[j]) for j in order}
        # the carried move of each take: none when its put is at the same place
        moved = {
            t: graph.move_ticks if jobs[t].place != jobs[p].place else 0
            for t, p in graph.carry.items()
        }
        self.carry = {t: jobs[p].duration + moved[t] for t, p in graph.carry.items()}  # move, put
        self.put_after = dict(graph.carry)
        self.puts = self.mask(set(graph.carry.values()))
        self.takes = self.mask(
            {t for t, p in graph.carry.items() if self.bit[p] == self.bit[t] << 1}
        )
        # Each job's work inside: a take brings its move and put; a put whose take is
        # not inside (weighed apart) brings that take and the move too.
        alone = {j: job.duration + self.carry.get(j, 0) for j, job in jobs.items()}
        puts_alone = {
            p: jobs[t].duration + moved[t] + jobs[p].duration for t, p in graph.carry.items()
        }
        self.weights = [(w, m) for w, m in self._grouped(alone, skip=puts_alone) if w]
        self.put_weights = self._grouped(puts_alone)
        others = max(0, arms - 1)  # the arms besides the one that did `a` (or does `b`)
        self.pending = others * max(self.carry.values(), default=0)
        # A put inside whose take is not: the take ends after `a` does, but for
        # at most one carry per arm already under way when `a` ends (not on
        # the arm that did `a`: it was acting, not carrying): a take and its move.
        self.entering = others * max((jobs[t].duration + moved[t] for t in graph.carry), default=0)
        self.durations = {j: job.duration for j, job in jobs.items()}
        self.by_duration = self._grouped(self.durations)
        self.move = graph.move_ticks
        self.unsaved = unsaved
        self.moves = [(u, m) for u, m in self._grouped(unsaved) if u]
        self.escape = others * graph.move_ticks
        self.users: dict[str, int] = {}
        for j, job in jobs.items():
            for tool in set(job.tools.values()):
                self.users[tool] = self.users.get(tool, 0) | self.bit[j]

    def _grouped(
        self, values: dict[int, int], skip: dict[int, int] | None = None
    ) -> list[tuple[int, int]]:
        """Return the jobs of each value (but those in `skip`) as bit masks, by value;
        `work` then counts a set's total by one popcount per value."""
        masks: dict[int, int] = {}
        for j, v in values.items():
            if skip is None or j not in skip:
                masks[v] = masks.get(v, 0) | self.bit[j]
        return sorted(masks.items())

    def mask(self, jobs: set[int]) -> int:
        """Return `jobs` as a bit mask."""
        out = 0
        for j in jobs:
            out |= self.bit[j]
        return out

    def inside(self, a: int, b: int) -> int:
        """Return the jobs below `a` and above `b`, as a bit mask."""
        return self.below[a] & self.above[b]

    def alone(self, jobs: int) -> int:
        """Return the least work of the jobs `jobs` (a bit mask) that all lie in one
        interval, when one arm does them: their durations and unsaved moves, but
        for that arm's first move and a carried move under way when it begins."""
        durations = sum(d * (jobs & m).bit_count() for d, m in self.by_duration)
        moves = sum(u * (jobs & m).bit_count() for u, m in self.moves)
        return durations + max(0, moves - 2 * self.move)

    def tool_users(self, tool: str) -> int:
        """Return the jobs some arm does with `tool`, as a bit mask."""
        return self.users.get(tool, 0)

    def work(self, a: int, b: int) -> int:
        """Return the ticks of arm work that lie between the end of `a` and the start of `b`."""
        inside = self.below[a] & self.above[b]
        total = sum(w * (inside & m).bit_count() for w, m in self.weights)
        total += self.carry.get(a, 0)
        carried = (inside & self.takes) << 1  # the puts of takes inside
        if a in self.carry:
            carried |= self.bit[self.graph_put(a)]
        alone = inside & ~carried  # puts inside whose take is not
        total += sum(d * (alone & m).bit_count() for d, m in self.put_weights)
        puts_alone = alone & self.puts
        if puts_alone:
            total -= self.entering
        take = self.take_of.get(b)
        if take is not None and (take == a or inside & self.bit[take]):
            total -= self.durations[b]  # b's own take: only the move before b counts
        if (inside & self.takes) or a in self.carry:
            total -= self.pending
        free = inside & ~carried & ~self.puts
        moves = sum(u * (free & m).bit_count() for u, m in self.moves)
        if take is None or not (take == a or inside & self.bit[take]):
            moves += self.unsaved[b]
        return max(0, total + max(0, moves - self.escape))

    def graph_put(self, take: int) -> int:
        """Return the put carried after `take`."""
        return self.put_after[take]


def _job_bits(graph: JobGraph, order: list[int], take_of: dict[int, int]) -> dict[int, int]:
    """Return a bit per job, in `order`; a carried put's bit is the one above its take's."""
    bit: dict[int, int] = {}
    for j in order:
        if j in bit or j in take_of:
            continue
        bit[j] = 1 << len(bit)
        if j in graph.carry:
            bit[graph.carry[j]] = 1 << len(bit)
    for j in order:  # a put whose take is no job (not expected)
        bit.setdefault(j, 1 << len(bit))
    return bit


def _reach(order: Iterable[int], edges: dict[int, list[int]]) -> dict[int, set[int]]:
    """Return every job reachable from each job along `edges`, visited in `order`
    (each job after every job its edges lead to)."""
    reach: dict[int, set[int]] = {}
    for j in order:
        mine: set[int] = set()
        for x in edges.get(j, []):
            mine.add(x)
            mine |= reach[x]
        reach[j] = mine
    return reach


def _ancestors(graph: JobGraph, order: list[int]) -> dict[int, set[int]]:
    return _reach(order, graph.preds())


def _descendants(graph: JobGraph, order: list[int]) -> dict[int, set[int]]:
    return _reach(reversed(order), graph.succs())


def _unsaved_move(j: int, graph: JobGraph, below: dict[int, set[int]], start: StartState) -> int:
    """Return the move ticks before job `j` that no plan saves.

    An arm saves the move only by doing, right before `j`, another job at the
    same place with the same tool; that job cannot be one that must follow
    `j`, nor a take whose carried put is elsewhere. A carried put whose take
    is elsewhere always follows its take. Jobs at the rack may follow a tool
    change there, and jobs where an arm starts may come first on that arm.
    """
    job = graph.jobs[j]
    if job.place == graph.rack:
        return 0
    takes = {put: take for take, put in graph.carry.items()}
    if job.place in start.arm_place.values() and j not in takes:
        return 0
    if j in takes:
        return graph.move_ticks if graph.jobs[takes[j]].place != job.place else 0
    for i, other in graph.jobs.items():
        if i == j or other.place != job.place or i in below[j]:
            continue
        if i in graph.carry and graph.carry[i] != j:
            continue
        if any(a in job.ranks and other.tools[a] == job.tools[a] for a in other.ranks):
            return 0
    return graph.move_ticks


def _forced_tools(graph: JobGraph, start: StartState) -> list[str]:
    """Return the tools some job needs whichever allowed arm does it and no arm holds."""
    held = set(start.arm_tool.values())
    out = []
    for tool in sorted({t for job in graph.jobs.values() for t in job.tools.values()}):
        needed = any(
            job.ranks and all(job.tools[a] == tool for a in job.ranks)
            for job in graph.jobs.values()
        )
        if needed and tool not in held:
            out.append(tool)
    return out


def _forced_tool_ticks(graph: JobGraph, start: StartState) -> int:
    """Return the tool-change ticks no plan avoids: taking each needed tool no arm holds.

    A tool is needed when some job needs it whichever allowed arm does it; the
    arm that takes it must first give back what it holds, at the rack.
    """
    empty_handed = None in start.arm_tool.values()
    each = graph.acquire_ticks + (0 if empty_handed else graph.release_ticks)
    ticks = each * len(_forced_tools(graph, start))
    at_rack = any(job.place == graph.rack for job in graph.jobs.values())
    at_rack = at_rack or graph.rack in start.arm_place.values()
    return ticks + (graph.move_ticks if ticks and not at_rack else 0)
