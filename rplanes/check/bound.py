"""What the checker can say of a plan file's claimed lower bound: only that it is false.

A bound is a claim about every plan: none has a smaller makespan. The plan
file's own plan can never contradict it (the reader refuses a bound above the
plan's makespan, and an optimal plan whose bound is not its makespan). What
can contradict it is another plan, for the same goals, from the same start, in
the same modes, that the checker finds valid and that ends before the bound:
then the bound, and any claim of optimality, is false. No such plan found
proves nothing: only a search over every plan (`rplanes solve`) proves a bound.

The modes matter: a bound proven in serial or first-choice mode holds for
those plans only, so a shorter two-arm plan does not disprove it. The caller
names the modes the plan was solved in, and the witness must be valid in them.
"""

from __future__ import annotations

from dataclasses import dataclass

from rplanes.check.checker import check_plan
from rplanes.model import Model, StartState
from rplanes.plan import Plan


@dataclass(frozen=True)
class Disproof:
    """A valid plan that ends before a plan file's claimed lower bound."""

    claimed: int  # the plan file's lower_bound
    witness: int  # the makespan of a plan the checker found valid
    optimal: bool  # the plan file also claimed to be optimal
    how: str  # where the witness came from
    modes: str  # the modes both were checked in, in words

    def __str__(self) -> str:
        claim = "lower bound (and its claim of optimality)" if self.optimal else "lower bound"
        return (
            f"the claimed {claim} {self.claimed} does not hold for {self.modes}: "
            f"{self.how}, of makespan {self.witness}, passes the checker (a bound holds only "
            "in the modes it was proven in: check a plan with the modes it was solved in)"
        )


def modes_text(serial: bool, first_choice: bool) -> str:
    """Return the modes in words: which plans a bound speaks of."""
    robot = "serial plans" if serial else "two-arm plans"
    return robot + (", each unit's first-choice arm only" if first_choice else "")


def disprove_bound(
    model: Model,
    plan: Plan,
    witness: Plan,
    *,
    serial: bool = False,
    first_choice: bool = False,
    start: StartState | None = None,
    how: str = "another plan for the same goals",
) -> Disproof | None:
    """Return the disproof of `plan`'s claimed lower bound by `witness`, or None.

    None when the plan claims no bound, when the witness serves other goals,
    is invalid in the modes given, or is not shorter than the bound: none of
    these says anything about the bound.
    """
    claimed = plan.lower_bound
    if claimed is None or witness.makespan >= claimed:
        return None
    if sorted(witness.goals, key=repr) != sorted(plan.goals, key=repr):
        return None
    if check_plan(model, witness, serial=serial, first_choice=first_choice, start=start):
        return None
    modes = modes_text(serial, first_choice)
    return Disproof(claimed, witness.makespan, plan.optimal, how, modes)
