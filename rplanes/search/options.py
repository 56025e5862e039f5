"""What a solve is asked (modes, formulation, limits) and what it returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from rplanes.errors import InternalError
from rplanes.model import Goal, StartState
from rplanes.outcome import Outcome
from rplanes.plan import Dropped, Plan
from rplanes.search.strategy import GROUND_LIMIT, Strategy

Progress = Callable[[str], None]

# The outcome of a solve that found a plan (optimal, feasible or stopped); no plan at
# all raises NoPlanError, whose `outcome` says infeasible or no plan within the limit.
# `Status` is the name the API gave it before the one vocabulary.
Status = Outcome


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
    # ground the fixed and bisecting formulations inside the windows narrowed under the
    # quick plan's makespan (rplanes.bounds.destructive); measured no gain (docs/bounds.md)
    narrow: bool = False
    # the most start atoms the schedule may ground (memory); None: no limit
    ground_limit: int | None = GROUND_LIMIT
    # seconds per neighbourhood of the large-neighbourhood search that shortens the
    # quick plan before the fixed or bisecting search (rplanes.search.lns), and over
    # the ground limit searches bands around it (rplanes.search.banded); 0: off;
    # None: as rplanes.search.strategy decides (docs/lns.md)
    lns: float | None = None
    clingo_args: tuple[str, ...] = ()  # more options for clingo, e.g. "--opt-strategy=usc"
    # the plan must end by this tick, counted from its start (rplanes.search.deadline)
    deadline: int | None = None
    # goals done only if they fit by the deadline, first one first (resolved like the
    # goals); with no deadline every goal fits, so all are done (rplanes.search.deadline)
    optional: tuple[Goal, ...] = ()


@dataclass
class SolveResult:
    """A plan with what was proven and what it cost; no plan is a NoPlanError instead."""

    status: Outcome  # optimal, feasible or stopped: see __post_init__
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
    done: list[Goal] = field(default_factory=list)  # the optional goals the plan does
    dropped: list[Dropped] = field(default_factory=list)  # the optional goals it does not

    def __post_init__(self) -> None:
        """A plan not proven optimal because the caller's stop came first is `stopped`."""
        if self.stopped and self.status is Outcome.FEASIBLE:
            self.status = Outcome.STOPPED

    def certify(self) -> SolveResult:
        """Write the proven lower bound into the plan file, and return the result.

        The bound is the largest horizon the search refuted plus one (or the
        bounds' own), the makespan itself when that is proven optimal; one above
        a plan's makespan would be an invalid bound, a defect, not a user error.
        """
        plan = self.plan
        if plan.optimal:
            self.lower_bound = max(self.lower_bound, plan.makespan)
        if self.lower_bound > plan.makespan:
            raise InternalError(
                f"internal error: the lower bound {self.lower_bound} is above the makespan "
                f"{plan.makespan} of a plan found; the plan is not returned (please report it, "
                "with the model and the command)"
            )
        plan.lower_bound = plan.makespan if plan.optimal else self.lower_bound
        plan.stopped = self.status is Outcome.STOPPED
        return self
