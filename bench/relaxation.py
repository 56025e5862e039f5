"""What the two relaxations of bench/refute.py share: the setups, and which jobs need a shared tool.

bench/dl_relaxation.lp (clingo-dl) and bench/cpsat_relaxation.py (CP-SAT)
are one relaxation of the schedule in two solvers' terms; both read these
numbers, so they relax the same rules by the same amounts.
"""

from __future__ import annotations

from dataclasses import dataclass

from clingo import Symbol

from rplanes.ground.tasks import TaskGraph
from rplanes.model import StartState


@dataclass(frozen=True)
class Ticks:
    """What moves and tool changes cost (rplanes.ground.tasks.TaskGraph's)."""

    move: int
    release: int
    acquire: int
    rack: str

    @classmethod
    def of(cls, graph: TaskGraph) -> Ticks:
        return cls(graph.move_ticks, graph.release_ticks, graph.acquire_ticks, graph.rack)

    def between(self, place: str, tool: str | None, then_place: str, then_tool: str) -> int:
        """Idle ticks an arm needs from work at `place` with `tool` to work at `then_place`."""
        if tool == then_tool:
            return self.move if place != then_place else 0
        # an arm holding nothing (between a release and an acquire) only acquires
        return self.hand(place, then_place) - (self.release if tool is None else 0)

    def hand(self, place: str, then_place: str) -> int:
        """Ticks from work at `place` to work at `then_place` with a tool changed between:
        a move to the rack, a release, an acquire, a move back (by one arm or two)."""
        to_rack = self.move if place != self.rack else 0
        from_rack = self.move if then_place != self.rack else 0
        return to_rack + self.release + self.acquire + from_rack


def shared_tools(graph: TaskGraph, start: StartState) -> dict[Symbol, str]:
    """Return the jobs that need one tool whichever arm does them, not a bare one, and it."""
    bare = {tool for tool in start.arm_tool.values() if tool is not None}
    out: dict[Symbol, str] = {}
    for j, job in graph.jobs.items():
        tools = set(job.tools.values())
        if len(tools) == 1 and not tools & bare:
            out[j] = tools.pop()
    return out
