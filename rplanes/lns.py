"""Large-neighbourhood search: shorten a valid plan one time window at a time.

A plan is its `start(A,J,T)` atoms (moves are implicit). To save a tick, the
jobs that start inside a window [a, a+w) are set free, the jobs before it keep
their starts, and the jobs after it keep theirs one tick earlier; the solver,
on the one grounding of every tick up to the quick plan's makespan, is asked
whether the freed jobs fit so that the whole plan ends one tick sooner. The
subproblem is small (a window's worth of jobs), so it is decided fast where
the whole horizon is not; every answer is a whole plan of the encoding, as
valid as any other. Windows of growing widths sweep the plan (`shorten`)
until a whole round of them saves nothing or the time is up; what is left is
the bisecting search's job: a horizon refuted proves the plan optimal.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from clingo import Function, Number, Symbol

# ask(horizon, fixed start atoms, seconds) -> the answer's start atoms, or None
# when there is no plan with those starts (or none was found in the seconds)
Ask = Callable[[int, Sequence[Symbol], float], list[Symbol] | None]


# The narrowest window on long plans, and how many times wider the widest is.
NARROWEST = 24
WIDEST = 8


@dataclass(frozen=True)
class Found:
    """The shortest plan the search reached and how many subproblems it asked."""

    starts: list[Symbol]
    makespan: int
    asked: int


def starts_of(atoms: Sequence[Symbol]) -> list[Symbol]:
    """Return the `start/3` atoms among an answer's shown atoms."""
    return [a for a in atoms if a.name == "start" and len(a.arguments) == 3]


def fixed_around(
    starts: Sequence[Symbol],
    begin: int,
    width: int,
    shift: int,
    exists: Callable[[Symbol], bool] = lambda _atom: True,
) -> list[Symbol]:
    """Return the starts outside the window [begin, begin+width), the later ones `shift` earlier.

    A later start that cannot be earlier (its atom does not `exist`: the job's
    earliest start rules it out) stays where it is; the others move around it.
    """
    kept: list[Symbol] = []
    for atom in starts:
        arm, job, tick = atom.arguments
        t = tick.number
        if t < begin:
            kept.append(atom)
        elif t >= begin + width:
            earlier = Function("start", [arm, job, Number(t - shift)])
            kept.append(earlier if exists(earlier) else atom)
    return kept


def shorten(
    starts: list[Symbol],
    makespan: int,
    lower: int,
    ask: Ask,
    measure: Callable[[list[Symbol]], int],
    deadline: float,
    call_seconds: float,
    exists: Callable[[Symbol], bool] = lambda _atom: True,
) -> Found:
    """Save ticks window by window until the lower bound, the time or the windows run out.

    A round sweeps windows of one width, then of twice that width, and so on
    below the whole plan (and below WIDEST times the first width). A round
    that saved a tick starts again from the narrowest width, its windows
    offset by a third of a width (a shorter plan has new windows worth
    trying); a round that saved nothing ends the search.
    """
    asked, phase = 0, 0
    # an eighth of the plan, but on long plans windows of a few dozen ticks,
    # whose subproblems are still decided within the seconds of a call
    narrowest = max(4, min(makespan // 8, NARROWEST))
    while makespan > lower:
        saved = False
        width = narrowest
        while width < min(makespan, WIDEST * narrowest) and makespan > lower:
            begin = (phase * width) // 3
            while begin < makespan and makespan > lower:
                left = deadline - time.perf_counter()
                if left <= 0:
                    return Found(starts, makespan, asked)
                answer = ask(
                    makespan - 1,
                    fixed_around(starts, begin, width, 1, exists),
                    min(call_seconds, left),
                )
                asked += 1
                if answer is None:
                    begin += max(1, width // 2)
                    continue
                starts, makespan, saved = starts_of(answer), measure(answer), True
            width *= 2
        if not saved:
            break
        phase = (phase + 1) % 3
    return Found(starts, makespan, asked)
