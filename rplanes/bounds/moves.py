"""The moves of `rplanes.bounds.compute`: how many moves (or idle gaps as long) every plan has.

A job needs a move right before it on its arm unless the primitive its arm did
just before is a job at the same place with the same tool (a tool change
happens at the rack). Counted per place: the arrivals no plan avoids, the
unsaved moves, and the jobs left over by a matching of the pairs that may
follow each other without a move. In parallel mode the count also stands for
arm time spent idle: a pair that makes its arm wait at least a move (for a
chain of jobs between them, or for the other arm's work while the arm is tied
by the carries around the pair) saves no arm time, so it is left out of the
matching. docs/bounds.md, "The arms' work", gives the proofs.
"""

from __future__ import annotations

from collections.abc import Callable

import networkx as nx

from rplanes.bounds.graph import JobGraph
from rplanes.model import StartState


def place_arrivals(
    graph: JobGraph, below: dict[int, set[int]], start: StartState | None = None
) -> dict[str, int]:
    """Return, per place, how many moves every plan makes at least to arrive there.

    An arm carrying a part to another place must arrive there for the put, so
    a place needs one arrival per carried put. Any other job at the place can
    ride on such an arrival only if it may come after that put; a job that
    must precede every carried put at its place needs an arrival of its own.
    Each place with work needs one arrival in any case, but for a place where
    an arm starts (`start`): there only the carried puts need arrivals.
    """
    homes = set(start.arm_place.values()) if start is not None else set()
    carried_in = {
        put for take, put in graph.carry.items() if graph.jobs[take].place != graph.jobs[put].place
    }
    out: dict[str, int] = {}
    for place, jobs in _by_place(graph, set(graph.jobs)).items():
        puts = [j for j in jobs if j in carried_in]
        others = [j for j in jobs if j not in carried_in]
        if place in homes:
            out[place] = len(puts)
            continue
        alone = any(all(p in below[j] for p in puts) for j in others)
        out[place] = max(1, len(puts) + int(alone))
    return out


def _by_place(graph: JobGraph, jobs: set[int]) -> dict[str, list[int]]:
    out: dict[str, list[int]] = {}
    for j in sorted(jobs):
        out.setdefault(graph.jobs[j].place, []).append(j)
    return out


class MoveCount:
    """The moves (or idle gaps as long) before jobs that every plan has, place by place.

    `window(a, b)` is the arm work that lies between the end of `a` and the
    start of `b` below it (`compute._Between.work`), `unsaved` the move ticks
    before each job that no plan saves; without them the count is the plain
    matching of the pairs that may save a move.
    """

    TIED = 4  # moves of idle (`_tied_idle`) that rule out a pair tying its arm

    def __init__(
        self,
        graph: JobGraph,
        below: dict[int, set[int]],
        start: StartState,
        order: list[int],
        serial: bool,
        unsaved: dict[int, int] | None = None,
        window: Callable[[int, int], int] | None = None,
        arms: int = 2,
        inside: Callable[[int, int], int] | None = None,
    ) -> None:
        self.graph = graph
        self.below = below
        self.serial = serial
        self.unsaved = unsaved or {}
        self.window = window
        self.arms = arms
        self.inside = inside  # the jobs below i and above j, as bits
        self.shortest = min((job.duration for job in graph.jobs.values()), default=0)
        self.take_of = {put: take for take, put in graph.carry.items()}
        self.succs = graph.succs()
        self.position = {j: n for n, j in enumerate(order)}
        free = {graph.rack, *start.arm_place.values()}
        arrivals = place_arrivals(graph, below, start)
        move = max(1, graph.move_ticks)
        self.per_place: dict[str, int] = {}
        for place, group in _by_place(graph, set(graph.jobs)).items():
            floor = arrivals[place]
            if unsaved is not None:
                floor = max(floor, sum(unsaved[j] for j in group) // move)
            if place not in free:  # jobs at a free place need no move: not matched
                pairs = [(i, j) for i in group for j in group if self._saves(i, j)]
                floor = max(floor, len(group) - _matching(pairs))
            self.per_place[place] = floor

    def moves(self) -> int:
        """Return the moves and idle gaps of a move's length before jobs in every plan."""
        return sum(self.per_place.values())

    def _saves(self, i: int, j: int) -> bool:
        """Return whether some plan may do i right before j on one arm with no move and
        no wait as long as a move in between."""
        graph, below = self.graph, self.below
        if i == j or i in below[j]:  # j must come before i
            return False
        if i in graph.carry and graph.carry[i] != j:  # a take's next job is its put
            return False
        if j in self.take_of and self.take_of[j] != i:  # a carried put's last is its take
            return False
        a, b = graph.jobs[i], graph.jobs[j]
        if not any(arm in b.ranks and a.tools[arm] == b.tools[arm] for arm in a.ranks):
            return False
        if self.serial:  # one primitive at a time: a wait costs nothing
            return True
        move = graph.move_ticks
        if self._tied_idle(i, j) >= self.TIED * move:
            return False
        return j not in below[i] or self._chain(i, j) < move

    def _chain(self, i: int, j: int) -> int:
        """Return the longest chain of job durations that must run after i and before j."""
        if self.inside is not None and self.shortest >= self.graph.move_ticks:
            # every job lasts a move or more: any job between them is such a chain
            return self.shortest if self.inside(i, j) else 0
        return _chain_between(self.graph, self.succs, self.below, self.position, i, j)

    def _tied_idle(self, i: int, j: int) -> int:
        """Return the ticks at least that an arm doing i right before j with no move
        spends idle from the end of `s` (i's take, or i) to the start of `f` (j's
        put, or j), 0 when nothing is known.

        That arm does no other job from the start of s to the end of f (it only
        carries, moves or waits, R7), so when f must follow s the other arms
        alone do the work that lies between the end of s and the start of f
        (`window`), but for the tied arm's share of it: at most i, j and a move
        before each of i, j and f. The tied arm itself does at most i, j and two
        moves in that gap.
        """
        graph = self.graph
        s = self.take_of.get(i, i)
        f = graph.carry.get(j, j)
        if self.window is None or self.arms < 2 or f not in self.below[s]:
            return 0
        move = graph.move_ticks
        own = graph.jobs[i].duration + graph.jobs[j].duration + 2 * move
        others = max(0, self.window(s, f) - own - move)
        gap = -(-others // (self.arms - 1))
        return max(0, gap - own)


def _matching(edges: list[tuple[int, int]]) -> int:
    """Return the size of a largest matching of "before" ends to "after" ends of `edges`."""
    if not edges:
        return 0
    pairs: nx.Graph[tuple[int, int]] = nx.Graph()
    tops = {(0, i) for i, _ in edges}
    pairs.add_edges_from(((0, i), (1, j)) for i, j in edges)
    matching = nx.bipartite.hopcroft_karp_matching(pairs, top_nodes=tops)
    return sum(1 for node in tops if node in matching)


def _chain_between(
    graph: JobGraph,
    succs: dict[int, list[int]],
    below: dict[int, set[int]],
    position: dict[int, int],
    i: int,
    j: int,
) -> int:
    """Return the longest chain of job durations that must run after i ends and before j starts."""
    between = sorted((x for x in below[i] if j in below[x]), key=position.__getitem__)
    # longest path to the start of j from the start of each job between, latest first
    longest: dict[int, int] = {}
    for x in reversed(between):
        rest = max((longest[y] for y in succs.get(x, []) if y in longest), default=0)
        longest[x] = graph.jobs[x].duration + rest
    return max((longest[x] for x in succs.get(i, []) if x in longest), default=0)
