"""Storage capacity for the quick plan: precedences that keep every slot within its capacity.

The list schedulers know precedences, not occupation over time (R13). For each
storage place with a capacity that its parts could overfill, `storage_safe`
adds precedences: every part kept there at the start and taken out leaves
before any other part is stowed there; the parts stowed there and taken out
again follow one another; the parts stowed there for good come last (each
waiting with the take that picks it up, since a carried part cannot wait). A plan
that obeys them never has more parts in the place than the parts that stay
there for good plus one, so it keeps the capacity whenever any plan can. The
added precedences are the quick plan's only; bounds and the search keep the
task's own.
"""

from __future__ import annotations

from dataclasses import replace
from itertools import pairwise

from clingo import Symbol

from rplanes.errors import NoPlanError
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Model, StartState

__all__ = ["StorageOrderError", "storage_safe"]


class StorageOrderError(NoPlanError):
    """The task's own precedences contradict every order that keeps a capacity for sure."""

    def __init__(self) -> None:
        super().__init__(
            "the quick plan cannot keep the storage capacities: the task's own order "
            "contradicts taking the parts in and out of a place one by one",
            proven=False,
        )


def storage_safe(model: Model, graph: TaskGraph, start: StartState) -> TaskGraph:
    """Return `graph` with the precedences that keep the model's storage capacities.

    Raises StorageOrderError when they would make a cycle with the task's own.
    """
    if not model.storage:
        return graph
    extra: list[tuple[Symbol, Symbol]] = []
    for place, capacity in model.storage.items():
        extra += _place_order(graph, start, place, capacity)
    if not extra:
        return graph
    safe = replace(graph, prec=sorted({*graph.prec, *extra}))
    if not _acyclic(safe):
        raise StorageOrderError()
    return safe


def _acyclic(graph: TaskGraph) -> bool:
    succs = graph.succs()
    indegree = {j: 0 for j in graph.jobs}
    for _, b in graph.prec:
        indegree[b] = indegree.get(b, 0) + 1
    ready = [j for j, n in indegree.items() if n == 0]
    seen = 0
    while ready:
        job = ready.pop()
        seen += 1
        for nxt in succs.get(job, ()):
            indegree[nxt] -= 1
            if indegree[nxt] == 0:
                ready.append(nxt)
    return seen == len(indegree)


def _place_order(
    graph: TaskGraph, start: StartState, place: str, capacity: int
) -> list[tuple[Symbol, Symbol]]:
    stows = {j.part: s for s, j in graph.jobs.items() if j.action == "stow" and j.place == place}
    unstows = {
        j.part: s for s, j in graph.jobs.items() if j.action == "unstow" and j.place == place
    }
    kept = [
        p
        for p, where in start.stored_at.items()
        if where == place and start.status.get(p) == "stowed"
    ]
    leaving = [unstows[p] for p in kept if p in unstows]
    visits = sorted(p for p in stows if p in unstows)  # stowed, then taken out again
    settling = sorted(p for p in stows if p not in unstows)  # stowed for good
    if len(kept) + len(stows) <= capacity:
        return []  # the place can hold everything at once
    staying = sum(1 for p in kept if p not in unstows) + len(settling)
    if staying + (1 if visits else 0) > capacity:
        raise StorageOrderError()  # the parts there for good leave no room for the rest
    # a stow waits with the take that picks its part up: an arm carrying the part
    # could not wait for the slot to empty (R7)
    taken = {put: take for take, put in graph.carry.items()}

    def arrival(part: str) -> Symbol:
        return taken.get(stows[part], stows[part])

    order: list[tuple[Symbol, Symbol]] = []
    order += [(out, arrival(p)) for out in leaving for p in [*visits, *settling]]
    for before, after in pairwise(visits):
        order.append((unstows[before], arrival(after)))
    if visits:
        order += [(unstows[visits[-1]], arrival(p)) for p in settling]
    return order
