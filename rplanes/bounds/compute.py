"""Bounds on the makespan from the task graph: earliest starts, tails, a lower bound.

`earliest` and `tail` also narrow the ticks at which the schedule encoding may
start each job. Every number here is a relaxation: it never exceeds what a
valid plan can achieve, so the windows cut no plan.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from graphlib import CycleError, TopologicalSorter

from clingo import Symbol

from rplanes.bounds.changes import Clear, Masks, change_ticks, cut_ticks
from rplanes.bounds.edges import edge_idle, edges_total
from rplanes.bounds.graph import JobGraph, bits, number_jobs, relaxed_start
from rplanes.bounds.moves import MoveCount
from rplanes.bounds.tools import ToolLine, sequence, tool_jobs, tool_precedences
from rplanes.errors import NoPlanError
from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import StartState


@dataclass(frozen=True)
class Bounds:
    """Earliest start and tail (ticks from start to the end of the plan) of every job."""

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
    """Return earliest starts, tails and a lower bound on the makespan."""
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

    def named(values: dict[int, int]) -> dict[Symbol, int]:
        return {names[j]: v for j, v in values.items()}

    return Bounds(named(earliest), named(tail), named(work), lower, [names[j] for j in order])


def _bounds(
    graph: JobGraph, order: list[int], start: StartState, serial: bool
) -> tuple[dict[int, int], dict[int, int], dict[int, int], int]:
    """Return earliest starts, tails, work and the lower bound of the numbered jobs."""
    preds = graph.preds()
    gap = {
        (a, b): graph.move_ticks if graph.jobs[a].place != graph.jobs[b].place else 0
        for a, b in graph.carry.items()
    }
    arms = {a for job in graph.jobs.values() for a in job.ranks}
    k = 1 if serial else max(1, len(arms))
    below = _descendants(graph, order)
    work = {
        j: job.duration + _unsaved_move(j, graph, below, start) for j, job in graph.jobs.items()
    }
    above = _ancestors(graph, order)
    lines = [ToolLine(graph, t, jobs) for t, jobs in sorted(tool_jobs(graph).items())]
    unsaved_of = {j: work[j] - job.duration for j, job in graph.jobs.items()}
    between = _Between(graph, order, above, below, len(arms), unsaved_of)
    masks = [between.mask(set(line.jobs)) for line in lines]
    memo: dict[tuple[int, bool], int] = {}
    members = {bit: j for j, bit in between.bit.items()}
    tool_of = {j: line.tool for line in lines for j in line.jobs}
    lag = functools.partial(_lag, graph, between, below, k, tool_of)

    def finished(line: ToolLine, mask: int, heads: dict[int, int], reverse: bool) -> int:
        # The same set of a tool's jobs lies above (below) many jobs: once each.
        if (mask, reverse) not in memo:
            chosen = {members[b] for b in bits(mask)}
            memo[(mask, reverse)] = line.finish(chosen, heads, reverse)
        return memo[(mask, reverse)]

    rank = {j: i for i, j in enumerate(order)}
    earliest: dict[int, int] = {}
    for j in order:
        job = graph.jobs[j]
        e = _setup(job, graph, start)
        for p in preds.get(j, []):
            e = max(e, earliest[p] + graph.jobs[p].duration + gap.get((p, j), 0))
        # Energy: every job above j ends before j starts, and so does each one's
        # unsaved move and j's own; the arms share that work.
        before = sum(work[a] for a in above[j]) + work[j] - job.duration
        e = max(e, -(-before // k))
        # Energy after an ancestor: the jobs between it and j run after it ends.
        for a in _nearest(above[j], earliest, graph, True, rank):
            e = max(e, earliest[a] + graph.jobs[a].duration + lag(a, j))
        # A tool's timeline: its jobs above j all end before j starts.
        for line, mask in zip(lines, masks, strict=True):
            if between.above[j] & mask:
                e = max(e, finished(line, between.above[j] & mask, earliest, False))
        earliest[j] = e
    succs = graph.succs()
    tail: dict[int, int] = {}
    after_end: dict[int, int] = {}  # ticks every plan runs after a job ends
    for j in reversed(order):
        rest = 0
        for s in succs.get(j, []):
            rest = max(rest, tail[s] + gap.get((j, s), 0))
        # Energy: every job below j starts after j ends (their moves may not).
        after = sum(graph.jobs[b].duration for b in below[j])
        rest = max(rest, -(-after // k))
        for b in _nearest(below[j], tail, graph, False, rank):
            rest = max(rest, lag(j, b) + tail[b])
        for line, mask in zip(lines, masks, strict=True):
            if between.below[j] & mask:
                rest = max(rest, finished(line, between.below[j] & mask, after_end, True))
        tail[j] = graph.jobs[j].duration + rest
        after_end[j] = rest
    critical = max((earliest[j] + tail[j] for j in graph.jobs), default=0)
    own = max(
        (sum(job.duration for job in graph.jobs.values() if set(job.ranks) == {a}) for a in arms),
        default=0,
    )
    tools = max((line.line(earliest, tail) for line in lines), default=0)

    for line in lines:
        tools = max(tools, sequence(line, earliest, after_end, above, lag))
    windows = _window_energy(graph, earliest, tail, work, k, len(arms))
    lower = max(critical, own, tools, windows)
    count = MoveCount(
        graph, below, start, order, serial, unsaved_of, between.work, len(arms), between.inside
    )
    total = sum(job.duration for job in graph.jobs.values())
    forced = _forced_tool_ticks(graph, start)
    total += graph.move_ticks * count.moves() + forced
    if k == 2:
        changes = _window_changes(graph, start, order, lines, between, lag)
        horizon = max(lower, -(-(total + changes) // k))
        starts, ends = _edge_idle(
            graph, start, lines, earliest, tail, above, below, horizon, forced
        )
        # part 7's ticks may lie in the edge windows: the larger of the two, or
        # part 7's windows clear of the edge windows beside their idle
        extra = max(changes, edges_total(starts, ends, horizon))
        ended = {j: earliest[j] + graph.jobs[j].duration for j in graph.jobs}
        for h in [0, *_best(starts)]:
            for q in [0, *_best(ends)]:
                most = changes + starts.get(h, 0) + ends.get(q, 0)  # clear windows count less
                if (h or q) and h + q <= horizon and most > extra:
                    clear = Clear(ended, tail, h, q)
                    kept = _window_changes(graph, start, order, lines, between, lag, clear)
                    extra = max(extra, kept + starts.get(h, 0) + ends.get(q, 0))
        total += extra
    return earliest, tail, work, max(lower, -(-total // k))


def _edge_idle(
    graph: JobGraph,
    start: StartState,
    lines: list[ToolLine],
    earliest: dict[int, int],
    tail: dict[int, int],
    above: dict[int, set[int]],
    below: dict[int, set[int]],
    horizon: int,
    forced: int,
) -> tuple[dict[int, int], dict[int, int]]:
    """Return, per width, the idle arm time of start windows and of end windows
    that the arms' work does not count (rplanes.bounds.edges; part 8 of docs/bounds.md).

    The first takes of the tools (`forced` ticks) may lie in a start window;
    in an end window of width `w` only when some forced tool has no job that
    must start before the last `w` ticks (every job of a tool starts after
    its first take). Each window takes its best tool.
    """
    latest = {line.tool: max(tail[j] for j in line.jobs) for line in lines if line.jobs}
    tools = _forced_tools(graph, start)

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


EDGE_WIDTHS = 3  # the most start (end) windows tried beside part 7's clear windows


def _best(idle: dict[int, int]) -> list[int]:
    """Return the widths of the EDGE_WIDTHS most idle windows (the narrowest on a tie)."""
    return sorted(sorted(idle, key=lambda w: (-idle[w], w))[:EDGE_WIDTHS])


def _window_changes(
    graph: JobGraph,
    start: StartState,
    order: list[int],
    lines: list[ToolLine],
    between: _Between,
    lag: Callable[[int, int], int],
    clear: Clear | None = None,
) -> int:
    """Return the tool changes or waits of the heaviest chain of one tool's windows
    (rplanes.bounds.changes), less the first takes of the other tools that
    `_forced_tool_ticks` counts: the arm giving the tool back may take one of
    those up in a window. With `clear`, only windows clear of its edges."""
    masks = Masks(
        between.bit,
        between.above,
        between.below,
        between.tool_users,
        between.work,
        between.carry,
        between.alone,
    )
    forced = _forced_tools(graph, start)
    change = graph.release_ticks + graph.acquire_ticks
    best = 0
    for line in lines:
        chain = max(
            change_ticks(graph, line.tool, line.jobs, order, masks, lag, clear),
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
        take_of = {p: t for t, p in graph.carry.items()}
        self.bit: dict[int, int] = {}
        for j in order:
            if j in self.bit or j in take_of:
                continue
            self.bit[j] = 1 << len(self.bit)
            if j in graph.carry:
                self.bit[graph.carry[j]] = 1 << len(self.bit)
        for j in order:  # a put whose take is no job (not expected)
            self.bit.setdefault(j, 1 << len(self.bit))
        self.above = {j: self.mask(above[j]) for j in order}
        self.below = {j: self.mask(below[j]) for j in order}
        self.carry: dict[int, int] = {}  # take -> its move and its put
        for t, p in graph.carry.items():
            self.carry[t] = jobs[p].duration + (
                graph.move_ticks if jobs[t].place != jobs[p].place else 0
            )
        self.take_of = take_of
        self.put_after = dict(graph.carry)
        self.puts = self.mask(set(graph.carry.values()))
        self.takes = self.mask(
            {t for t, p in graph.carry.items() if self.bit[p] == self.bit[t] << 1}
        )
        puts = set(graph.carry.values())
        weights: dict[int, int] = {}
        put_weights: dict[int, int] = {}
        for j, job in jobs.items():
            if j in puts:
                t = take_of[j]
                w = job.duration + jobs[t].duration + self.carry[t] - job.duration
                put_weights[w] = put_weights.get(w, 0) | self.bit[j]
            else:
                w = job.duration + self.carry.get(j, 0)
                weights[w] = weights.get(w, 0) | self.bit[j]
        self.weights = [(w, m) for w, m in sorted(weights.items()) if w]
        self.put_weights = sorted(put_weights.items())
        self.pending = max(0, arms - 1) * max(self.carry.values(), default=0)
        # A put inside whose take is not: the take ends after `a` does, but for
        # at most one carry per arm already under way when `a` ends (not on
        # the arm that did `a`: it was acting, not carrying).
        self.entering = max(0, arms - 1) * max(
            (jobs[t].duration + self.carry[t] - jobs[p].duration for t, p in graph.carry.items()),
            default=0,
        )
        self.durations = {j: job.duration for j, job in jobs.items()}
        by_duration: dict[int, int] = {}
        for j, job in jobs.items():
            by_duration[job.duration] = by_duration.get(job.duration, 0) | self.bit[j]
        self.by_duration = sorted(by_duration.items())
        self.move = graph.move_ticks
        moves: dict[int, int] = {}
        self.unsaved = unsaved
        for j, u in unsaved.items():
            moves[u] = moves.get(u, 0) | self.bit[j]
        self.moves = [(u, m) for u, m in sorted(moves.items()) if u]
        self.escape = max(0, arms - 1) * graph.move_ticks
        self.users: dict[str, int] = {}
        for j, job in jobs.items():
            for tool in set(job.tools.values()):
                self.users[tool] = self.users.get(tool, 0) | self.bit[j]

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
