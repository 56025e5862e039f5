"""The one-tool timelines of `rplanes.bounds.compute`: a tool's jobs run one after another.

A tool is one object: at most one arm holds it, and an arm runs one primitive
at a time, so the jobs that need the tool whichever allowed arm does them (a
*tool's jobs*) never overlap in time. Between two of them at different places
the tool travels, which takes at least one move (in the holding arm's hand, or
back to the rack and out again, which costs more). A carried take and its put
are done by one arm with nothing but moves in between, so they are next to
each other on the tool's timeline. docs/bounds.md gives the proofs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from graphlib import CycleError, TopologicalSorter

from rplanes.bounds.graph import JobGraph
from rplanes.stopping import checkpoint

OPEN_EXACT = 8  # open pairs up to which span() tries every cut


def tool_jobs(graph: JobGraph) -> dict[str, list[int]]:
    """Return, per tool, the jobs that need it whichever allowed arm does them."""
    out: dict[str, list[int]] = {}
    for j, job in graph.jobs.items():
        tools = {job.tools.get(arm) for arm in job.ranks}
        if len(tools) == 1 and None not in tools:
            (tool,) = tools
            assert tool is not None
            out.setdefault(tool, []).append(j)
    return out


ROUNDS = 4  # the most rounds tool_precedences() adds precedences in


def tool_precedences(graph: JobGraph) -> JobGraph:
    """Return `graph` with the precedences that a tool's carried pairs imply.

    The arm carrying a part from a take of tool T to its put holds T all the
    while and only moves or waits, so no other job of T runs from the start of
    the take to the end of the put: a job of T that must follow the take
    follows the put, and one that must precede the put precedes the take.
    Every plan keeps these, so the bounds may use them; were they to close a
    cycle (no plan at all), the graph is returned as it was.
    """
    pairs = []
    for jobs in tool_jobs(graph).values():
        members = set(jobs)
        pairs += [(t, p, jobs) for t, p in graph.carry.items() if t in members and p in members]
    current = graph
    for _ in range(ROUNDS):
        above = _above(current)
        if above is None:
            return graph
        new = set()
        for t, p, jobs in pairs:
            for a in jobs:
                if a not in (t, p) and t in above[a] and p not in above[a]:
                    new.add((p, a))
                if a not in (t, p) and a in above[p] and a not in above[t]:
                    new.add((a, t))
        if not new:
            return current
        current = replace(current, prec=sorted(set(current.prec) | new))
    return current if _above(current) is not None else graph


def _above(graph: JobGraph) -> dict[int, set[int]] | None:
    """Return the jobs that must end before each job starts, None for a cycle."""
    preds = graph.preds()
    try:
        order = list(TopologicalSorter({j: preds.get(j, []) for j in graph.jobs}).static_order())
    except CycleError:
        return None
    above: dict[int, set[int]] = {}
    for j in order:
        mine: set[int] = set()
        for x in preds.get(j, []):
            mine.add(x)
            mine |= above[x]
        above[j] = mine
    return above


@dataclass
class _Unit:
    """Jobs that are next to each other on a tool's timeline: one job or a carried pair."""

    first: str  # place of its first job
    last: str  # place of its last job
    ticks: int  # durations plus the move inside a carried pair
    spare: int  # ticks of a put that may still be to come (an open pair), else 0


def _trails(units: Iterable[tuple[str, str]]) -> int:
    """Return the fewest runs without a jump that cover every unit once.

    Units are edges first -> last of a directed multigraph on places; a
    sequence of units is a walk except at a jump (one unit's last place is not
    the next one's first). The fewest walks covering every edge once are, per
    weakly connected component, the larger of 1 and the surplus of out- over
    in-degrees (Euler).
    """
    parent: dict[str, str] = {}

    def find(x: str) -> str:
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    surplus: dict[str, int] = {}
    for a, b in units:
        parent[find(a)] = find(b)
        surplus[a] = surplus.get(a, 0) + 1
        surplus[b] = surplus.get(b, 0) - 1
    per: dict[str, int] = {}
    for place, s in surplus.items():
        root = find(place)
        per[root] = per.get(root, 0) + max(0, s)
    return sum(max(1, s) for s in per.values())


class ToolLine:
    """Lower bounds on how long a set of one tool's jobs keeps the tool's timeline busy."""

    def __init__(self, graph: JobGraph, tool: str, jobs: list[int]) -> None:
        self.graph = graph
        self.tool = tool
        self.jobs = jobs
        self.members = set(jobs)
        self.put_of = {t: p for t, p in graph.carry.items() if t in self.members}
        self.take_of = {p: t for t, p in self.put_of.items()}

    def _gap(self, a: int, b: int) -> int:
        jobs = self.graph.jobs
        return self.graph.move_ticks if jobs[a].place != jobs[b].place else 0

    def units(self, chosen: set[int], reverse: bool, open_pairs: bool) -> list[_Unit]:
        """Return `chosen` glued into units, in the timeline's direction (`reverse`:
        from the end back); with `open_pairs` a take (a put when `reverse`) whose
        partner is not chosen brings the partner along, as a pair whose second
        half may lie past the set's end."""
        jobs = self.graph.jobs
        ahead, behind = (self.take_of, self.put_of) if reverse else (self.put_of, self.take_of)
        out: list[_Unit] = []
        for j in chosen:
            if j in behind and behind[j] in chosen:
                continue  # counted with its partner
            partner = ahead.get(j)
            if partner is None or (partner not in chosen and not open_pairs):
                out.append(_Unit(jobs[j].place, jobs[j].place, jobs[j].duration, 0))
                continue
            gap = self._gap(j, partner)
            ticks = jobs[j].duration + gap + jobs[partner].duration
            spare = 0 if partner in chosen else gap + jobs[partner].duration
            out.append(_Unit(jobs[j].place, jobs[partner].place, ticks, spare))
        return out

    def span(self, units: list[_Unit]) -> int:
        """Return the fewest ticks from the first unit's start to the last one's end.

        Only the last unit may be an open pair cut short (its second half past
        the end); the bound takes the best such choice, or, with many open
        pairs, the largest cut with one jump less (a cut changes an edge into
        a loop, which lowers the count of walks by at most one).
        """
        if not units:
            return 0
        total = sum(u.ticks for u in units)
        move = self.graph.move_ticks
        edges = [(u.first, u.last) for u in units]
        walks = _trails(edges)
        best = total + move * (walks - 1)
        opened = [i for i, u in enumerate(units) if u.spare]
        if len(opened) > OPEN_EXACT:
            cut = max(units[i].spare for i in opened)
            return min(best, total - cut + move * max(0, walks - 2))
        for i in opened:
            cut_edges = [*edges[:i], (units[i].first, units[i].first), *edges[i + 1 :]]
            best = min(best, total - units[i].spare + move * (_trails(cut_edges) - 1))
        return best

    def finish(self, chosen: set[int], heads: dict[int, int], reverse: bool = False) -> int:
        """Return a tick no plan ends every job of `chosen` before, given earliest
        starts `heads`; with `reverse`, the same on the timeline read from the
        end (heads are then tails less durations).

        Jackson's rule: for every head h, the jobs with heads at least h all
        run after h, one after another.
        """
        best = 0
        for h in _some(sorted({heads[j] for j in chosen})):
            rest = {j for j in chosen if heads[j] >= h}
            best = max(best, h + self.span(self.units(rest, reverse, True)))
        return best

    def line(self, heads: dict[int, int], tails: dict[int, int]) -> int:
        """Return a makespan no plan beats: for thresholds h and q, the jobs with head
        at least h and tail at least q run inside [h, makespan - q], one by one."""
        best = 0
        jobs = self.jobs
        for h in _some(sorted({heads[j] for j in jobs})):
            late = [j for j in jobs if heads[j] >= h]
            for q in _some(sorted({tails[j] - self.graph.jobs[j].duration for j in late})):
                rest = {j for j in late if tails[j] - self.graph.jobs[j].duration >= q}
                best = max(best, h + self.span(self.units(rest, False, False)) + q)
        return best


THRESHOLDS = 8  # the most heads (tails) tried as thresholds per set of a tool's jobs


def _some(values: list[int]) -> list[int]:
    """Return at most THRESHOLDS of the sorted `values`, spread evenly, the first
    one always (fewer thresholds leave constraints out: still a bound)."""
    if len(values) <= THRESHOLDS:
        return values
    step = len(values) / THRESHOLDS
    return sorted({values[int(i * step)] for i in range(THRESHOLDS)})


LABELS = 20_000  # the most labels sequence() builds before giving up

UNITS = 24  # the most units of one tool sequence() orders
STATE_LABELS = 64  # the most labels sequence() keeps for one set of units and last unit


def sequence(
    line: ToolLine,
    heads: dict[int, int],
    after_end: dict[int, int],
    above: dict[int, set[int]],
    lag: Callable[[int, int], int],
) -> int:
    """Return the least makespan of any order of the tool's jobs, or 0 when the
    tool has more than UNITS units or the search passes LABELS.

    The tool's jobs run one by one in an order that keeps every precedence
    among them, a carried pair next to each other, a move between jobs at
    different places, no job before its head, and a job `b` no earlier than
    `lag(a, b)` after the end of each job `a` above it. Every plan's makespan is at
    least the end of some job plus its `after_end`. The search goes through
    the sets of units done, by size; for each set and last unit it keeps the
    labels (end, makespan so far, the end of each job done that still has a
    job of the tool below it to come) that no other label beats on all.
    """
    units: list[tuple[int, ...]] = []
    for j in line.jobs:
        if j in line.take_of and line.take_of[j] in line.members:
            continue
        units.append((j, line.put_of[j]) if j in line.put_of else (j,))
    if len(units) > UNITS:
        return 0
    return _Orders(line, units, heads, after_end, above, lag).least()


# A partial order of units: (end of its last job, makespan so far, the end of each
# job done that still has a unit below it to come, 0 for the others).
_Label = tuple[int, int, tuple[int, ...]]


class _Orders:
    """The search of `sequence` over the orders of one tool's units (a carried pair
    is one unit)."""

    def __init__(
        self,
        line: ToolLine,
        units: list[tuple[int, ...]],
        heads: dict[int, int],
        after_end: dict[int, int],
        above: dict[int, set[int]],
        lag: Callable[[int, int], int],
    ) -> None:
        self.jobs, self.move = line.graph.jobs, line.graph.move_ticks
        self.units, self.heads, self.after_end = units, heads, after_end
        order = [j for unit in units for j in unit]
        self.size = len(order)
        self.position = {j: n for n, j in enumerate(order)}
        index = {j: i for i, unit in enumerate(units) for j in unit}
        self.need = [0] * len(units)  # units that must come first, as a bit mask
        self.later = [0] * len(order)  # per job: the units with a job below it
        for i, unit in enumerate(units):
            for j in unit:
                for a in above[j]:
                    if a in index and index[a] != i:
                        self.need[i] |= 1 << index[a]
                        self.later[self.position[a]] |= 1 << i
        self.ancestors = {j: [a for a in above[j] if a in self.position] for j in order}
        self.lags = {(a, j): lag(a, j) for j in order for a in self.ancestors[j]}

    def extend(self, label: _Label, last: int | None, unit: tuple[int, ...]) -> _Label:
        """Return `label` with `unit` done next, after the unit `last` (None: first)."""
        jobs, position = self.jobs, self.position
        end, span, ends = label
        mine = list(ends)
        previous = None if last is None else self.units[last][-1]
        for n, j in enumerate(unit):
            before = unit[n - 1] if n else previous
            gap = self.move if before is not None and jobs[before].place != jobs[j].place else 0
            start = max(end + gap, self.heads[j])
            for a in self.ancestors[j]:
                if mine[position[a]] and a not in unit:
                    start = max(start, mine[position[a]] + self.lags[(a, j)])
            end = start + jobs[j].duration
            span = max(span, end + self.after_end[j])
            mine[position[j]] = end
        return end, span, tuple(mine)

    def trim(self, label: _Label, done: int) -> _Label:
        """Return `label` keeping only the ends that a unit not `done` still waits for."""
        end, span, ends = label
        kept = tuple(e if self.later[n] & ~done else 0 for n, e in enumerate(ends))
        return end, span, kept

    def least(self) -> int:
        """Return the least makespan over every order, or 0 past LABELS (no constraint)."""
        units, need = self.units, self.need
        full = (1 << len(units)) - 1
        states: dict[tuple[int, int], list[_Label]] = {}
        by_size: dict[int, list[tuple[int, int]]] = {}
        empty: _Label = (0, 0, (0,) * self.size)
        for i, unit in enumerate(units):
            if not need[i]:
                states[(1 << i, i)] = [self.trim(self.extend(empty, None, unit), 1 << i)]
                by_size.setdefault(1, []).append((1 << i, i))
        built = len(states)
        best: int | None = None
        for size in range(1, len(units) + 1):
            for key in by_size.get(size, []):
                checkpoint()  # a caller's stop (rplanes.stopping): this search can take seconds
                done, last = key
                labels = states.pop(key)
                if done == full:
                    value = min(span for _, span, _ in labels)
                    best = value if best is None else min(best, value)
                    continue
                for i, unit in enumerate(units):
                    bit = 1 << i
                    if done & bit or need[i] & ~done:
                        continue
                    new = [self.trim(self.extend(lb, last, unit), done | bit) for lb in labels]
                    target = (done | bit, i)
                    if target not in states:
                        by_size.setdefault(size + 1, []).append(target)
                    states[target] = _pareto(states.get(target, []) + new)
                    built += len(new)
                    # the Pareto sets grow (and filtering them costs their square): give
                    # up (no constraint, still a bound) rather than spend seconds
                    if built > LABELS or len(states[target]) > STATE_LABELS:
                        return 0
        return best or 0


def _pareto(
    labels: list[tuple[int, int, tuple[int, ...]]],
) -> list[tuple[int, int, tuple[int, ...]]]:
    """Return the labels that no other label beats or equals on every number."""
    out: list[tuple[int, int, tuple[int, ...]]] = []
    for label in sorted(set(labels)):
        end, span, ends = label
        if not any(
            o[0] <= end and o[1] <= span and all(x <= y for x, y in zip(o[2], ends, strict=True))
            for o in out
        ):
            out.append(label)
    return out
