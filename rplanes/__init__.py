"""rplanes: optimal two-arm robotic servicing plans, after NASA's RPLANES (1988).

The Python API the CLI is built on::

    from rplanes import Goal, load_model, plan, check_plan

    model = load_model("facts/laser-station.yaml")
    result = plan(model, [Goal("stow", "radar-rt-cable")])
    assert check_plan(model, result.plan) == []
    print(result.plan.makespan, result.plan.optimal)

    # after the unexpected: continue from tick 5 with the left arm lost (docs/replan.md)
    from rplanes import Faults, replan
    again = replan(model, result.plan, 5, Faults(lost_arms=("left-arm",)))
    assert check_plan(model, again.plan) == []
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import replace

from rplanes.check.checker import Violation, check_plan
from rplanes.errors import (
    DeadlineError,
    InternalError,
    ModelError,
    NoPlanError,
    PlanFileError,
    Problem,
    RplanesError,
)
from rplanes.load.loader import load_model, model_from_text, resolve_goals
from rplanes.model import Faults, Goal, Model, StartState, default_start
from rplanes.outcome import Outcome
from rplanes.plan import Dropped, Plan, Step, load_plan
from rplanes.replan.core import replan
from rplanes.replan.state import state_at
from rplanes.search.solve import Progress, SolveOptions, SolveResult, Status, solve_goals

__all__ = [
    "DeadlineError",
    "Dropped",
    "Faults",
    "Goal",
    "InternalError",
    "Model",
    "ModelError",
    "NoPlanError",
    "Outcome",
    "Plan",
    "PlanFileError",
    "Problem",
    "RplanesError",
    "SolveOptions",
    "SolveResult",
    "StartState",
    "Status",
    "Step",
    "Violation",
    "check_plan",
    "default_start",
    "load_model",
    "load_plan",
    "model_from_text",
    "plan",
    "replan",
    "resolve_goals",
    "state_at",
]


def plan(
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions | None = None,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> SolveResult:
    """Check `goals` against `model`, then return the best plan the solver finds.

    The result's `status` is its Outcome: optimal, feasible or stopped. Raises
    ModelError for goals that conflict with the model and NoPlanError when no plan
    exists (or none is found in time; DeadlineError when none ends by
    `options.deadline`); every RplanesError's `outcome` says which outcome it is.
    The optional goals of `options` are checked with the goals. Setting `stop` from
    another thread ends the search early with the best plan so far.
    """
    options = options or SolveOptions()
    resolved = resolve_goals(model, [*goals, *options.optional])
    options = replace(options, optional=tuple(resolved[len(goals) :]))
    return solve_goals(model, resolved[: len(goals)], options, progress, stop)
