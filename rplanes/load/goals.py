"""Read a goal string, `SCRIPT TARGET [SPARE]`: the one goal syntax of every surface.

The command line (`solve --goal`, `explain`, `facts`, `pddl`) and the batch file
take goals as one string each. The words are split as a POSIX shell splits
them (`shlex`), so that a name the loader accepts but that holds spaces or
quotes can be written quoted: `adjust-in 'x :- y.'`.
"""

from __future__ import annotations

import shlex

from rplanes.errors import RplanesError
from rplanes.model import Goal

__all__ = ["GOAL_FORM", "GOAL_QUOTING", "GoalSyntaxError", "parse_goal"]

GOAL_FORM = '"SCRIPT TARGET [SPARE]", e.g. "swap door1 new-door"'
GOAL_QUOTING = "quote a name that holds spaces or quotes, e.g. \"adjust-in 'x :- y.'\""


class GoalSyntaxError(RplanesError, ValueError):
    """A goal string that is not `SCRIPT TARGET [SPARE]`; `reason` says what is wrong."""

    def __init__(self, text: str, reason: str) -> None:
        self.text = text
        self.reason = reason
        super().__init__(f"bad goal {text!r}: {reason}")


def parse_goal(text: str) -> Goal:
    """Return the goal that `text` (`SCRIPT TARGET [SPARE]`, shell-quoted) writes.

    Raises GoalSyntaxError for an unclosed quote, an empty quoted name, or other
    than 2 or 3 words. Whether the names exist is `resolve_goals`' to check.
    """
    try:
        words = shlex.split(text)
    except ValueError as error:  # shlex says "No closing quotation" or "No escaped character"
        raise GoalSyntaxError(text, f"{str(error).lower()}; {GOAL_QUOTING}") from error
    if len(words) not in (2, 3):
        found = f"found {len(words)}: {' '.join(map(repr, words))}" if words else "found none"
        raise GoalSyntaxError(text, f"a goal is one string of 2 or 3 words, {found}")
    if not all(words):
        raise GoalSyntaxError(text, "a goal names an empty word ''; write a name")
    return Goal(words[0], words[1], words[2] if len(words) == 3 else None)
