"""How a request ended: one vocabulary for the API, the exit codes, the plan file,
batch lines and the web page (docs/reference.md, Outcomes).

The first three come with a plan, the rest without one. A time limit and a
stop are both limits: without a plan either is `NO_PLAN`, whose reason names
which came first.
"""

from __future__ import annotations

from enum import Enum


class Outcome(Enum):
    """How a solve (or any command's request) ended; `exit_code` is the command's status."""

    OPTIMAL = "optimal"  # a plan, every objective level proven optimal
    FEASIBLE = "feasible"  # a plan and a lower bound, the time limit came before the proof
    STOPPED = "stopped"  # a plan and a lower bound, the caller's stop came before the proof
    INFEASIBLE = "infeasible"  # no plan: proven that none exists (or none ends by the deadline)
    NO_PLAN = "no-plan"  # no plan found within the limit (time or stop), none proven impossible
    BAD_INPUT = "bad-input"  # a model, goal, file or option that cannot be used
    INTERNAL_ERROR = "internal-error"  # a defect: an answer failed rplanes' own checks

    @property
    def exit_code(self) -> int:
        """Return the exit status of a command that ends so."""
        return EXIT_CODES[self]

    @property
    def has_plan(self) -> bool:
        """Return whether a request that ends so has a plan to show."""
        return self in PLAN_OUTCOMES


EXIT_CODES: dict[Outcome, int] = {
    Outcome.OPTIMAL: 0,
    Outcome.FEASIBLE: 0,
    Outcome.STOPPED: 0,
    Outcome.INFEASIBLE: 1,
    Outcome.NO_PLAN: 1,
    Outcome.BAD_INPUT: 2,
    Outcome.INTERNAL_ERROR: 3,
}
PLAN_OUTCOMES = frozenset({Outcome.OPTIMAL, Outcome.FEASIBLE, Outcome.STOPPED})


def plan_outcome(optimal: bool, stopped: bool) -> Outcome:
    """Return the outcome of a plan: optimal when proven, else why the search ended early."""
    if optimal:
        return Outcome.OPTIMAL
    return Outcome.STOPPED if stopped else Outcome.FEASIBLE
