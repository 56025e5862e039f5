"""One exception root for everything rplanes reports to a user."""

from __future__ import annotations

from dataclasses import dataclass

from rplanes.outcome import Outcome


class RplanesError(Exception):
    """Root of every error rplanes raises on purpose."""

    @property
    def outcome(self) -> Outcome:
        """Return how the request ended: bad input, unless a subclass says otherwise."""
        return Outcome.BAD_INPUT


@dataclass(frozen=True)
class Problem:
    """One conflict in a model file or in the goals: where, what, and how to fix it."""

    file: str
    key: str  # a key path such as "units.door1.comes-before[0]", or "" for the whole file
    message: str
    fix: str = ""
    line: int | None = None
    column: int | None = None

    def __str__(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        text = f"{where}: {self.key}: {self.message}" if self.key else f"{where}: {self.message}"
        return f"{text} ({self.fix})" if self.fix else text


class ModelError(RplanesError):
    """A model or a set of goals that cannot be planned, with every problem found."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class PlanFileError(RplanesError):
    """A plan file that cannot be read as the plan file of docs/reference.md."""


class PictureLimitError(RplanesError):
    """A plan or model too large to draw as a readable picture within seconds."""


class NoPlanError(RplanesError):
    """The solver proved there is no plan, or found none within its limits."""

    def __init__(self, reason: str, proven: bool) -> None:
        self.reason = reason
        self.proven = proven
        super().__init__(reason)

    @property
    def outcome(self) -> Outcome:
        """Return infeasible when proven, else no plan within the limit."""
        return Outcome.INFEASIBLE if self.proven else Outcome.NO_PLAN


class DeadlineError(NoPlanError):
    """No plan ends by the deadline; `lower` and `best` say what the shortest plan takes.

    `lower` is the best lower bound on the makespan, `best` the makespan of the
    best plan known (None if none); they are equal when the optimum is proven.
    """

    def __init__(
        self, reason: str, proven: bool, deadline: int, lower: int, best: int | None
    ) -> None:
        super().__init__(reason, proven)
        self.deadline = deadline
        self.lower = lower
        self.best = best


class InternalError(RplanesError):
    """A defect, not a user's mistake: an answer failed rplanes' own checks (exit 3).

    Its message begins "internal error:" and says what failed.
    """

    @property
    def outcome(self) -> Outcome:
        """Return internal error."""
        return Outcome.INTERNAL_ERROR
