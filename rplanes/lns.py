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


@dataclass(frozen=True)
class Found:
    """The shortest plan the search reached and how many subproblems it asked."""

    starts: list[Symbol]
    makespan: int
    asked: int


def starts_of(atoms: Sequence[Symbol]) -> list[Symbol]:
    """Return the `start/3` atoms among an answer's shown atoms."""
    return [a for a in atoms if a.name == "start" and len(a.arguments) == 3]


def fixed_around(starts: Sequence[Symbol], begin: int, width: int, shift: int) -> list[Symbol]:
    """Return the starts outside the window [begin, begin+width), the later ones `shift` earlier."""
    kept: list[Symbol] = []
    for atom in starts:
        arm, job, tick = atom.arguments
        t = tick.number
        if t < begin:
            kept.append(atom)
        elif t >= begin + width:
            kept.append(Function("start", [arm, job, Number(t - shift)]))
    return kept


def shorten(
    starts: list[Symbol],
    makespan: int,
    lower: int,
    ask: Ask,
    measure: Callable[[list[Symbol]], int],
    deadline: float,
    call_seconds: float,
) -> Found:
    """Save ticks window by window until the lower bound, the time or the windows run out.

    A round sweeps windows of one width, then of twice that width, and so on
    below the whole plan. A round that saved a tick starts again from the
    narrowest width, its windows offset by a third of a width (a shorter plan
    has new windows worth trying); a round that saved nothing ends the search.
    """
    asked, phase = 0, 0
    narrowest = max(4, makespan // 8)
    while makespan > lower:
        saved = False
        width = narrowest
        while width < makespan and makespan > lower:
            begin = (phase * width) // 3
            while begin < makespan and makespan > lower:
                left = deadline - time.perf_counter()
                if left <= 0:
                    return Found(starts, makespan, asked)
                answer = ask(
                    makespan - 1, fixed_around(starts, begin, width, 1), min(call_seconds, left)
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
