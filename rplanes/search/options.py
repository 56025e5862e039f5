"""What a solve is asked (modes, formulation, limits) and what it returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum

from rplanes.model import StartState
from rplanes.plan import Plan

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
    leftshift: bool = False  # add the semi-active dominance of asp/leftshift.lp
    # the most start atoms the schedule may ground (memory); None: no limit
    ground_limit: int | None = 30_000
    # start the search from the quick plan (domain heuristic; the bisecting formulation)
    # "sign": try the quick plan's starts first when deciding them; "level":
    # decide them before anything else (finds better plans on big goals, slows
    # proofs); "none" (docs/benchmarks.md)
    hint: str = "sign"
    # seconds per neighbourhood of the large-neighbourhood search that shortens the
    # quick plan before the bisecting search (rplanes.search.lns), and over the ground
    # limit searches bands around it (rplanes.search.banded); 0: off; None: as `auto`
    # picks (on for big groundings, off over the limit; docs/lns.md)
    lns: float | None = None
    clingo_args: tuple[str, ...] = ()  # more options for clingo, e.g. "--opt-strategy=usc"


@dataclass
class SolveResult:
    """A plan (or why there is none) with what was proven and what it cost."""

    status: Status
    plan: Plan | None
    lower_bound: int
    quick_makespan: int
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0
    atoms: int = 0
    rules: int = 0
    reason: str = ""
    costs: list[int] = field(default_factory=list)  # objective levels 2 and 3 (docs/reference.md)
    stopped: bool = False  # the caller's stop ended the search before its proof
