"""What one solve works on, each built once and never changed after: `Task`, `Clock`, `Search`.

A `Task` is the goals on a model from a start state, ground into facts and
a job graph, with the options asked; a `Clock` is when the solve began, the
caller's stop and where its progress lines go; a `Search` is both, with the
bounds, the best plan known before the schedule's search and the `Strategy`
that search runs. A stage that learns more (narrower windows, a shorter
list-scheduled plan, a strategy without a plan to shorten) makes a new
`Search` with `dataclasses.replace`. What does change while a search runs,
its best answer so far and the bound it has proven, is the job of
rplanes.search.session.Run.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

from clingo import Symbol

from rplanes.bounds.compute import Bounds
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Goal, Model, StartState
from rplanes.plan import Plan, Step
from rplanes.search.options import Progress, SolveOptions
from rplanes.search.strategy import Strategy


@dataclass(frozen=True)
class Task:
    """The goals (resolved against `model`) from `start`, as ASP facts and a job graph."""

    model: Model
    goals: tuple[Goal, ...]
    options: SolveOptions  # the modes and limits asked (`options.start` is `start` or None)
    start: StartState
    facts: tuple[Symbol, ...]  # rplanes.ground.facts.build_facts
    graph: TaskGraph  # the facts grounded once by the task encodings

    def plan(self, steps: list[Step], optimal: bool = False) -> Plan:
        """Return `steps` as a plan of the goals (sorted, with its makespan)."""
        return Plan(self.model.name, list(self.goals), steps, optimal=optimal)


@dataclass(frozen=True)
class Clock:
    """When the solve began (`time.perf_counter`), the caller's stop, and where progress goes."""

    began: float
    report: Progress
    stop: threading.Event | None = None  # set by the caller: end now, keep the best plan

    @classmethod
    def now(cls, report: Progress | None, stop: threading.Event | None) -> Clock:
        """Return a clock begun now; no `report`: progress goes nowhere."""
        return cls(time.perf_counter(), report or (lambda _message: None), stop)

    def elapsed(self) -> float:
        """Return the seconds since the solve began."""
        return time.perf_counter() - self.began

    def at(self, seconds: float | None) -> float | None:
        """Return the `time.perf_counter` reading `seconds` after the solve began (None: never)."""
        return None if seconds is None else self.began + seconds

    def stopped(self) -> bool:
        """Say whether the caller asked the solve to stop."""
        return self.stop is not None and self.stop.is_set()


@dataclass(frozen=True)
class Search:
    """A task's search, once decided: what it searches, from what, and how."""

    task: Task
    clock: Clock
    bounds: Bounds
    # the best plan known before the schedule's search: the quick plan, or after list
    # scheduling the list scheduler's better one
    plan: Plan
    quick_makespan: int  # the quick plan's, whatever list scheduling found since
    strategy: Strategy
