"""Tool changes along a chain of jobs: the arms' tools as a cache of one slot per arm.

The jobs of a precedence chain start one after another, and each needs its
arm to hold the job's tool at its start tick (R2). So the tools the arms hold
at those ticks are a sequence of states (one tool, or nothing, per arm), each
state serving its job's request (some allowed arm holding the tool it needs
there), and between two states each arm whose tool differs has done a release
of what it held and an acquire of what it holds next. The fewest ticks of
those over every sequence of states (`ChainCache.changes`, a shortest path
over the states: Belady's paging optimum, with per-arm slots and costs) is at
most the release and acquire ticks of any plan. docs/bounds.md, *Tool
changes along a chain*, gives the proof and what it adds to.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Iterable
from dataclasses import dataclass

from rplanes.bounds.graph import JobGraph
from rplanes.model import StartState

CHAINS = 8  # the most chains whose changes are counted exactly

Request = frozenset[tuple[str, str]]  # (arm, tool) pairs, any of which serves the job
State = tuple[str | None, ...]  # per arm (in `ChainCache.arms` order), the tool held


def request(graph: JobGraph, j: int) -> Request | None:
    """Return the (arm, tool) pairs that may do job `j` (None: some arm needs no tool)."""
    job = graph.jobs[j]
    if any(arm not in job.tools for arm in job.ranks):
        return None
    return frozenset((arm, job.tools[arm]) for arm in job.ranks)


@dataclass(frozen=True)
class ChainCache:
    """The arms, their tools at the start and the ticks of a release and an acquire."""

    arms: tuple[str, ...]
    start: State
    release: int
    acquire: int

    def step(self, held: str | None, then: str | None) -> int:
        """Return the fewest ticks of one arm going from holding `held` to `then`."""
        if held == then:
            return 0
        return (self.release if held is not None else 0) + (self.acquire if then is not None else 0)

    def changes(self, requests: Iterable[Request]) -> int:
        """Return the fewest release and acquire ticks that serve `requests` in order.

        The states are, per arm, nothing, its start tool or a tool some request
        wants of it: a plan's arm holding any other tool is read as holding
        nothing, which only makes each of its steps cheaper (no acquire into it,
        no release out of it), so the least over these states stays a bound.
        """
        wanted = list(requests)
        options = [
            sorted(
                {None, held} | {t for r in wanted for a, t in r if a == arm},
                key=lambda t: (t is not None, t or ""),
            )
            for arm, held in zip(self.arms, self.start, strict=True)
        ]
        # A tool is out of the rack in at most one arm's hand (R2).
        states = [
            s
            for s in itertools.product(*options)
            if len([t for t in s if t is not None]) == len({t for t in s if t is not None})
        ]
        cost: dict[State, int] = {self.start: 0}
        index = {arm: i for i, arm in enumerate(self.arms)}
        for wants in wanted:
            serving = [s for s in states if any(s[index[a]] == t for a, t in wants)]
            cost = {
                s: min(
                    c + sum(self.step(x, y) for x, y in zip(p, s, strict=True))
                    for p, c in cost.items()
                )
                for s in serving
            }
        return min(cost.values(), default=0)


def _requests(graph: JobGraph, chain: list[int]) -> list[Request]:
    """Return the requests of a chain's jobs, leaving out those that need no tool."""
    return [r for r in map(functools.partial(request, graph), chain) if r is not None]


def chains(graph: JobGraph, order: list[int], most: int = CHAINS) -> list[list[int]]:
    """Return up to `most` maximal chains of direct precedences, most tool switches first.

    Any chain is a bound; a longer one only adds requests (and a sequence's
    fewest changes never drop when requests are added), so each job's chain
    runs through its predecessor with the most switches of request to it.
    """
    preds = graph.preds()
    wants = {j: request(graph, j) for j in graph.jobs}
    score: dict[int, int] = {}
    back: dict[int, int] = {}
    for j in order:
        score[j] = 0
        for p in preds.get(j, []):
            switches = score[p] + (wants[p] != wants[j])
            if j not in back or switches > score[j]:
                score[j], back[j] = switches, p
    has_succ = {a for a, _ in graph.prec}
    ends = sorted((j for j in graph.jobs if j not in has_succ), key=lambda j: -score[j])
    out = []
    for end in ends[:most]:
        chain = [end]
        while chain[-1] in back:
            chain.append(back[chain[-1]])
        out.append(chain[::-1])
    return out


def chain_change_ticks(graph: JobGraph, start: StartState, order: list[int]) -> int:
    """Return release and acquire ticks (and a move to the rack) no plan avoids.

    0 when the count would not be sound: primitives under way at the start (a
    change half done), or an arm that the start state names but no job may
    use (its changes would be arm time the arms' work does not share), or a
    job no arm may do.
    """
    arms = tuple(sorted(start.arm_tool))
    if start.under_way or not arms:
        return 0
    used = {a for job in graph.jobs.values() for a in job.ranks}
    if used != set(arms) or any(not job.ranks for job in graph.jobs.values()):
        return 0
    cache = ChainCache(
        arms, tuple(start.arm_tool[a] for a in arms), graph.release_ticks, graph.acquire_ticks
    )
    best = max(
        (cache.changes(_requests(graph, chain)) for chain in chains(graph, order)),
        default=0,
    )
    # A change is at the rack: some arm goes there unless a job or an arm is there.
    at_rack = any(job.place == graph.rack for job in graph.jobs.values())
    at_rack = at_rack or graph.rack in start.arm_place.values()
    return best + (graph.move_ticks if best and not at_rack else 0)
