"""Large-neighbourhood search: shorten a valid plan one time window at a time.

A plan is its `start(A,J,T)` atoms (moves are implicit). To save a tick, the
jobs that start inside a window [a, a+w) are set free, the jobs before it keep
their starts, and the jobs after it keep theirs one tick earlier; the solver,
on the one grounding of every tick up to the quick plan's makespan, is asked
whether the freed jobs fit so that the whole plan ends one tick sooner. The
subproblem is small (a window's worth of jobs), so it is decided fast where
the whole horizon is not; every answer is a whole plan of the encoding, as
valid as any other. Windows of growing widths sweep the plan (`shorten`)
until rounds of them stop saving or the time is up; what is left is the
proof's job (the bisecting search's, or the fixed formulation's branch and
bound on small tasks): a horizon refuted proves the plan optimal.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from clingo import Function, Number, Symbol

# ask(horizon, fixed start atoms, seconds) -> the answer's atoms; False when no
# plan keeps those starts; None when the seconds ran out before either was known
Ask = Callable[[int, Sequence[Symbol], float], list[Symbol] | bool | None]


# The narrowest window on long plans, and how many times wider the widest is.
NARROWEST = 24
WIDEST = 8
# A call's seconds double after a round whose calls ran out of time, up to this
# many times the first; rounds of refuted windows only, this many in a row, end it.
LONGEST = 8
REFUTED_ROUNDS = 3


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


def _narrowest(makespan: int) -> int:
    """Return the first width of the windows: an eighth of the plan, but on long plans
    a few dozen ticks, whose subproblems are still decided within the seconds of a call."""
    return max(4, min(makespan // 8, NARROWEST))


def shorten(
    starts: list[Symbol],
    makespan: int,
    lower: int,
    ask: Ask,
    measure: Callable[[list[Symbol]], int],
    deadline: float,
    call_seconds: float,
    exists: Callable[[Symbol], bool] = lambda _atom: True,
    rounds: int | None = None,
    stopped: Callable[[], bool] = lambda: False,
) -> Found:
    """Save ticks window by window until the lower bound, the time or the windows run out.

    A round sweeps windows of one width, then of twice that width, and so on
    below the whole plan (and below WIDEST times the first width); each round
    offsets its windows by a third of a width from the last (a shorter plan
    has new windows worth trying). After a round that saved nothing: if some
    call ran out of time, calls get twice the seconds (up to LONGEST times
    the first; past that the search ends); if every window was refuted,
    REFUTED_ROUNDS such rounds in a row end the search. `rounds` caps the
    rounds (a caller that can afford the whole refutation takes one sweep).
    """
    asked, phase, refuted, swept = 0, 0, 0, 0
    narrowest = _narrowest(makespan)
    seconds = call_seconds
    while makespan > lower:
        saved = timed_out = False
        width = narrowest
        while width < min(makespan, WIDEST * narrowest) and makespan > lower:
            begin = (phase * width) // 3
            while begin < makespan and makespan > lower:
                left = deadline - time.perf_counter()
                if left <= 0 or stopped():  # the time is up, or the caller's stop
                    return Found(starts, makespan, asked)
                fixed = fixed_around(starts, begin, width, 1, exists)
                answer = ask(makespan - 1, fixed, min(seconds, left))
                asked += 1
                if isinstance(answer, list):
                    starts, makespan, saved = starts_of(answer), measure(answer), True
                    continue  # the same window again, a tick shorter
                timed_out = timed_out or answer is None
                begin += max(1, width // 2)
            width *= 2
        phase = (phase + 1) % 3
        swept += 1
        if rounds is not None and swept >= rounds:
            break
        if saved:
            refuted = 0
        elif timed_out:
            if seconds >= LONGEST * call_seconds:
                break
            seconds *= 2
        else:
            refuted += 1
            if refuted >= REFUTED_ROUNDS:
                break
    return Found(starts, makespan, asked)
