"""The last gate before a plan leaves rplanes: the independent checker judges it first.

Every plan or timeline that `plan()`, `replan()` (and so the CLI, batch and the web
page) return has passed `check_plan` from the start it was asked from. One that
breaks a rule is a bug of rplanes, never an answer: it is not returned, and
InvalidPlanError names the first rule broken (the CLI exits 3, docs/reference.md).
"""

from __future__ import annotations

from collections.abc import Sequence

from rplanes.check.checker import Violation, check_plan
from rplanes.errors import InternalError
from rplanes.model import Model, StartState
from rplanes.plan import Plan


class InvalidPlanError(InternalError):
    """A plan the solver produced breaks a rule: an internal error, not a plan."""

    def __init__(self, violations: Sequence[Violation]) -> None:
        self.violations = list(violations)
        first = self.violations[0]
        more = len(self.violations) - 1
        others = f" (and {more} more violation{'s' * (more != 1)})" if more else ""
        self.rule = first.rule
        super().__init__(
            f"internal error: the plan found breaks rule {first.rule}: {first}{others}; "
            "it is not returned (please report it, with the model and the command)"
        )


def gate(
    model: Model,
    plan: Plan,
    *,
    serial: bool = False,
    first_choice: bool = False,
    start: StartState | None = None,
) -> Plan:
    """Return `plan` if the checker finds it valid from `start`; else raise InvalidPlanError."""
    found = check_plan(model, plan, serial=serial, first_choice=first_choice, start=start)
    if found:
        raise InvalidPlanError(found)
    return plan
