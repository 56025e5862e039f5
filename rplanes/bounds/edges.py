"""Idle arm time at the start and at the end of every two-arm plan.

At each tick at most one arm holds a tool T (R2), so in any interval of `w`
ticks the two arms spend at least `w` ticks not holding T. An arm that does
not hold T does none of T's jobs (the jobs that need T whichever arm does
them), nor the moves right before them, nor the waits between two of them on
one arm (it holds T then). In the first `w` ticks of a plan only jobs that
may start before `w` run, and in the last `w` ticks only those that may end
there; when those are few, the arm without T has little to do and waits:
arm time that the arms' work (the durations, the moves of
rplanes.bounds.moves and the tool changes that `compute` sums) does not count.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Callable

from rplanes.bounds.graph import JobGraph
from rplanes.bounds.tools import ToolLine

UNIONS = 400  # the most sets of the tool's jobs edge_idle() tries for one window side


def edge_idle(
    graph: JobGraph,
    line: ToolLine,
    heads: dict[int, int],
    tail: dict[int, int],
    near: dict[int, set[int]],
    horizon: int,
    tool_ticks: Callable[[int], int],
    end: bool,
) -> dict[int, int]:
    """Return, per window width `w` up to `horizon`, arm ticks in the first `w`
    ticks of every plan (`end`: the last `w`) that the arms' work does not
    count; only widths with some are given. `near` is the jobs above each job
    (`end`: below it).

    Of the ticks in the window when an arm does not hold the tool of `line`,
    the arms' work counts at most: the durations of the other jobs, each cut
    to the part of it that may lie in the window; a move per other job whose
    move or charged wait (the move count of rplanes.bounds.moves charges each
    to one job, on that job's arm, before the job's start or before its
    carried put's start, after the end of the job before it on the arm) may
    reach into the window, at the start also one per other job that may end
    inside (a wait charged to the pair it begins); and `tool_ticks(w)`, the
    tool changes the arms' work counts that may lie there. A job in the window
    brings the tool's jobs above it (`end`: below it) into the window too, and
    those fit in it only if the tool's timeline over them
    (rplanes.bounds.tools) is short enough: so only the other jobs of one set
    of the tool's jobs that fits count together.
    """
    move = graph.move_ticks
    items = _items(graph, line, heads, tail, near, end)
    unions = _unions(line, {m for m, _, _ in items}, horizon + move)
    widths = sorted({o + d for _, o, d in items if d} | {o + move for _, o, d in items})
    widths = [w for w in widths if 0 < w <= horizon] + [horizon]
    out: dict[int, int] = {}
    for w in widths:
        fits = w + (0 if end else move)
        most = 0
        for union, span in unions:
            if span > fits:
                continue
            work = 0
            for m, o, d in items:
                if o < w and not m & ~union:
                    work += min(d, w - o) if d else move
            most = max(most, work)
        idle = w - most - tool_ticks(w)
        if idle > 0:
            out[w] = idle
        elif most > 2 * w:
            break  # wider windows are not tried (fewer constraints: still a bound)
    return out


def _items(
    graph: JobGraph,
    line: ToolLine,
    heads: dict[int, int],
    tail: dict[int, int],
    near: dict[int, set[int]],
    end: bool,
) -> list[tuple[int, int, int]]:
    """Return the arm work of the jobs not of `line` that may reach into an edge window.

    Per such job: its duration, and its move (or wait), and at the start the
    wait of the pair it begins, each as (the tool's jobs that must come with
    it into the window, as a bit mask; the tick it may enter the window from,
    counted from the window's plan edge; its duration, 0 for a move).
    """
    jobs = graph.jobs
    move = graph.move_ticks
    members = set(line.jobs)
    take_of = {p: t for t, p in graph.carry.items()}
    bit = {j: 1 << n for n, j in enumerate(sorted(members))}
    at: dict[str, list[int]] = {}
    for j, job in jobs.items():
        at.setdefault(job.place, []).append(j)

    def paired(i: int) -> bool:
        # the move count charges a wait only to a pair of jobs at one place with one tool
        here = jobs[i]
        return any(
            x != i and any(here.tools.get(a) == jobs[x].tools.get(a) for a in here.ranks)
            for x in at[here.place]
        )

    def mask(j: int) -> int:
        return sum(bit[x] for x in near[j] & members)

    items: list[tuple[int, int, int]] = []
    for j in sorted(j for j in jobs if j not in members):
        d = jobs[j].duration
        if end:
            items.append((mask(j), tail[j] - d, d))
            f = graph.carry.get(j, j)
            items.append((mask(f), tail[f], 0))
        else:
            items.append((mask(j), heads[j], d))
            items.append((mask(j), heads[j] - move, 0))
            if paired(j):
                s = take_of.get(j, j)
                items.append((mask(s), heads[s] + jobs[s].duration, 0))
    return items


def _unions(line: ToolLine, masks: set[int], limit: int) -> list[tuple[int, int]]:
    """Return the unions of `masks` (sets of the tool's jobs, as bits) whose
    timeline spans at most `limit`, each with its span; when there are more
    than UNIONS, only every set of all of them (no set rules a job out: still
    a bound)."""
    members = sorted(line.members)

    def span(union: int) -> int:
        chosen = {j for n, j in enumerate(members) if union >> n & 1}
        return line.span(line.units(chosen, False, False))

    spans = {0: 0}
    frontier = [0]
    while frontier:
        grown = []
        for union in frontier:
            for m in masks:
                new = union | m
                if new in spans:
                    continue
                length = span(new)
                spans[new] = length
                if length <= limit:
                    grown.append(new)
                if len(spans) > UNIONS:
                    return [((1 << len(members)) - 1, 0)]
        frontier = grown
    return [(u, s) for u, s in spans.items() if s <= limit]


def edges_total(starts: dict[int, int], ends: dict[int, int], horizon: int) -> int:
    """Return the most idle of a start window and an end window that do not
    overlap in a plan of `horizon` ticks or more (widths adding up to at most it)."""
    best = max([0, *starts.values(), *ends.values()])
    ordered = sorted(ends.items())
    keys = [w for w, _ in ordered]
    running: list[int] = []
    for _, idle in ordered:
        running.append(max(idle, running[-1]) if running else idle)
    for w, idle in starts.items():
        n = bisect_left(keys, horizon - w + 1)
        if n:
            best = max(best, idle + running[n - 1])
    return best
