"""Tool changes or idle time that every two-arm plan spends in windows of one tool.

A *window* of a tool T is a pair of T's jobs `a` and `b`, `b` below `a`, with
no job between them that any arm can do with T. The arm X that holds T when
`a` ends either keeps it until `b` (and then can do nothing between them but
T's other jobs that may fall there: it waits) or puts it back, and then X
releases T and acquires a tool of its own and some arm releases its tool and
acquires T again before `b`: four tool-change primitives, and X's move to the
rack. Either way the window holds arm time that the arms' work (the
durations, the moves of rplanes.bounds.moves and the tool changes that
`compute` sums) does not count; windows one after another along the
precedences do not overlap in time, so their shares add up. docs/bounds.md,
"Tool windows", gives the proof.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rplanes.bounds.graph import JobGraph, bits

BOUNDARY = 4  # moves a window's keeping arm may count besides its jobs' (b's, and idle claims)


@dataclass(frozen=True)
class Masks:
    """The jobs as bits (`compute._Between`): above and below each job, who uses a tool."""

    bit: dict[int, int]
    above: dict[int, int]
    below: dict[int, int]
    users: Callable[[str], int]  # the jobs some arm does with a tool
    work: Callable[[int, int], int]  # arm work between the end of a and the start of b
    carry: dict[int, int]  # take -> the ticks of its move and its put
    inside_work: Callable[[int], int]  # the least arm work of a set of jobs, by one arm


@dataclass(frozen=True)
class Clear:
    """Edge windows the chosen windows must stay out of (rplanes.bounds.edges):
    the first `h` ticks and the last `q`, by the earliest end and the tail of
    each job. A window (a, b) lies after a ends and before b starts."""

    ends: dict[int, int]
    tails: dict[int, int]
    h: int
    q: int

    def keeps(self, a: int, b: int) -> bool:
        """Return whether the window from the end of a to the start of b is clear."""
        return self.ends[a] >= self.h and self.tails[b] >= self.q


def change_ticks(
    graph: JobGraph,
    tool: str,
    jobs: list[int],
    order: list[int],
    masks: Masks,
    lag: Callable[[int, int], int],
    clear: Clear | None = None,
) -> int:
    """Return the uncounted arm time in the heaviest chain of `tool`'s windows
    (only windows that `clear` keeps, when given).

    The windows (a1, b1), (a2, b2), ... of a chain follow each other: each b
    is a2 or above it, so each window ends before the next one begins.
    """
    position = {j: n for n, j in enumerate(order)}
    mine = sorted(jobs, key=position.__getitem__)
    users = masks.users(tool)
    member = 0
    for j in mine:
        member |= masks.bit[j]
    by_bit = {masks.bit[j]: j for j in mine}
    weights: dict[int, int] = {}  # a user's duration and move -> the users with it
    for j, bit in masks.bit.items():
        if users & bit:
            w = graph.jobs[j].duration + graph.move_ticks
            weights[w] = weights.get(w, 0) | bit
    take_of = {p: t for t, p in graph.carry.items()}
    ending: dict[int, int] = {}  # b -> the heaviest chain whose last window ends with b
    before: dict[int, int] = {}  # a -> the heaviest chain that ends by the start of a
    for b in mine:
        chain = 0
        for bit in bits(masks.above[b] & member):
            a = by_bit[bit]
            own = masks.bit[graph.carry.get(a, a)] | masks.bit[take_of.get(b, b)]
            if masks.below[a] & masks.above[b] & users & ~own:
                continue  # a job between them may be done with the tool: no window
            if clear is not None and not clear.keeps(a, b):
                continue
            if a not in before:
                earlier = (ending[by_bit[x]] for x in bits(masks.above[a] & member))
                before[a] = max([ending[a], *earlier])
            extra = _extra(graph, tool, a, b, masks, lag, weights, clear is not None)
            chain = max(chain, before[a] + extra)
        ending[b] = chain
    return max(ending.values(), default=0)


def cut_ticks(
    graph: JobGraph,
    tool: str,
    jobs: list[int],
    order: list[int],
    masks: Masks,
    clear: Clear | None = None,
) -> int:
    """Return the uncounted arm time in the phase changes of `tool`, summed
    (only the cuts whose interval `clear` keeps, when given: the interval
    lies after every job of A ends and before every job of B starts).

    A *cut* splits the tool's jobs, in topological order, into the first ones
    (A) and the rest (B) where every job of B must follow every job of A. In
    every plan the interval from the last end of an A job to the first start
    of a B job holds none of the tool's jobs, and the intervals of two cuts do
    not overlap (the jobs between the cuts lie between them). The work that
    lies in it is that of the jobs below all of A and above all of B; the arm
    holding the tool when the interval begins keeps it (and the other arm does
    that work alone) or gives it back (two releases, two acquires, a move).
    """
    position = {j: n for n, j in enumerate(order)}
    mine = sorted(jobs, key=position.__getitem__)
    users = masks.users(tool)
    move = graph.move_ticks
    every = (1 << len(masks.bit)) - 1
    after = [every] * (len(mine) + 1)  # jobs above every job from n on
    for n in range(len(mine) - 1, -1, -1):
        after[n] = after[n + 1] & masks.above[mine[n]]
    rest = 0
    for j in mine:
        rest |= masks.bit[j]
    # jobs that some arm, not every one, does with the tool: the keeping arm may do them
    loose = sum(
        graph.jobs[j].duration + move for j, bit in masks.bit.items() if users & ~rest & bit
    )
    first = every  # jobs below every job so far
    at_rack = False
    total = 0
    latest = _latest_tails(mine, clear)
    ended = 0  # the latest earliest end so far
    for n, a in enumerate(mine[:-1]):
        first &= masks.below[a]
        rest &= ~masks.bit[a]
        at_rack = at_rack or graph.jobs[graph.carry.get(a, a)].place == graph.rack
        inside = first & after[n + 1]
        if clear is not None:
            ended = max(ended, clear.ends[a])
            if ended < clear.h or latest[n + 1] < clear.q:
                continue  # the interval may reach into an edge window
        if rest & ~first or inside & users:
            continue  # not every later job follows, or a job between may use the tool
        # keeping the tool, its arm does at most a move and those jobs in the
        # interval and may hold three moves' worth of waits the move count charged
        kept = max(0, masks.inside_work(inside) - loose - 4 * move)
        change = _change(graph, clear is not None) + (0 if at_rack else move)
        total += min(kept, change)
    return total


def _latest_tails(mine: list[int], clear: Clear | None) -> list[int]:
    """Return, per position in `mine`, the largest tail of `clear` from it on (0 without)."""
    latest = [0] * len(mine)
    for n in range(len(mine) - 1, -1, -1):
        tails = clear.tails[mine[n]] if clear is not None else 0
        latest[n] = max(tails, latest[n + 1] if n + 1 < len(mine) else 0)
    return latest


def _extra(
    graph: JobGraph,
    tool: str,
    a: int,
    b: int,
    masks: Masks,
    lag: Callable[[int, int], int],
    weights: dict[int, int],
    inside: bool = False,
) -> int:
    """Return the arm time in the window (a, b) that the arms' work does not count
    (`inside`: only what surely lies between the end of a and the start of b).

    Keeping the tool, its arm X can do in the window only a's carried put, the
    move before b and the tool's jobs that may fall there (neither above a nor
    below b); the other arm does all the work in between, so the window lasts
    at least that long (and the lag between them, `lag`); X waits the rest, less a few
    moves' worth of idle that the move count may already hold (BOUNDARY).
    Putting it back costs two releases, two acquires and X's move to the rack.
    """
    move = graph.move_ticks
    carried = masks.carry.get(a, 0)
    last = graph.carry.get(a, a)
    free = masks.users(tool) & ~(masks.above[a] | masks.below[b])
    free &= ~(masks.bit[a] | masks.bit[b] | masks.bit[last])
    loose = sum(w * (free & m).bit_count() for w, m in weights.items())
    length = max(lag(a, b), masks.work(a, b) - carried - 2 * move)
    keep = max(0, length - carried - loose - BOUNDARY * move)
    change = _change(graph, inside)
    change += move if graph.jobs[last].place != graph.rack else 0
    return min(keep, change)


def _change(graph: JobGraph, inside: bool) -> int:
    """Return the tool-change ticks of giving a tool back in a window and taking it
    up again: two releases and two acquires; `inside`, only those that surely
    lie between the window's two jobs: the holder's release of the tool and the
    acquire of the arm that brings it back (the holder's next acquire may come
    after the window, and that arm's release of its own tool before it)."""
    if inside:
        return graph.release_ticks + graph.acquire_ticks
    return 2 * (graph.release_ticks + graph.acquire_ticks)
