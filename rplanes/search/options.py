"""What a solve is asked (modes, formulation, limits) and what it returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum

from rplanes.model import StartState
from rplanes.plan import Plan
from rplanes.search.strategy import GROUND_LIMIT, Strategy

Progress = Callable[[str], None]


class Status(Enum):
    """How a solve that found a plan ended; no plan at all raises NoPlanError."""

    OPTIMAL = "optimal"  # every objective level proven optimal
    FEASIBLE = "feasible"  # a plan, not proven optimal (time limit)


@dataclass(frozen=True)
class SolveOptions:
    """How to solve: modes of docs/reference.md, formulation and limits."""

    serial: bool = False
    first_choice: bool = False
    time_limit: float | None = None  # seconds for the whole solve
    formulation: str = "auto"  # or one of FORMULATIONS
    threads: int = 1
    start: StartState | None = None  # default: docs/reference.md, The start state
    # asp/nogap.lp (no tick with every arm idle): None = in serial mode only, where
    # it decides (docs/benchmarks.md); in parallel mode it measured slower
    nogap: bool | None = None
    # the most start atoms the schedule may ground (memory); None: no limit
    ground_limit: int | None = GROUND_LIMIT
    # seconds per neighbourhood of the large-neighbourhood search that shortens the
    # quick plan before the fixed or bisecting search (rplanes.search.lns), and over
    # the ground limit searches bands around it (rplanes.search.banded); 0: off;
    # None: as rplanes.search.strategy decides (docs/lns.md)
    lns: float | None = None
    clingo_args: tuple[str, ...] = ()  # more options for clingo, e.g. "--opt-strategy=usc"


@dataclass
class SolveResult:
    """A plan with what was proven and what it cost; no plan is a NoPlanError instead."""

    status: Status
    plan: Plan
    lower_bound: int
    quick_makespan: int
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0
    atoms: int = 0
    rules: int = 0
    reason: str = ""
    costs: list[int] = field(default_factory=list)  # objective levels 2 and 3 (docs/reference.md)
    stopped: bool = False  # the caller's stop ended the search before its proof
    strategy: Strategy | None = None  # what the search ran; None: nothing to search (no jobs)
