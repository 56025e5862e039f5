"""The three ways to search the makespan on the schedule encoding (rplanes.search.solve).

Each takes a session whose `base` part is grounded, the lower bound and the
quick plan's makespan or a deadline below it, and returns (makespan found, every
level proven, the highest horizon proven out of reach or the optimum); a lower end
above the upper one says that no plan fits within it, which happens only when the
upper end is a deadline with no plan known there (rplanes.search.deadline).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

from clingo import Number

from rplanes.search import lns
from rplanes.search.session import Run, Shortening, ask, ask_fixed, grounded, opt_mode, query


def _fixed(run: Run, lower: int, upper: int) -> tuple[int, bool, int]:
    """Branch and bound on one grounding of every tick up to `upper`.

    With the large-neighbourhood search on, it first shortens the quick plan,
    and the branch and bound starts at the shorter plan's makespan: one call
    then refutes the horizon below it and optimises the lower levels, sharing
    what it learns between the two.
    """
    run.ground([("step", [Number(t)]) for t in range(upper + 1)])
    run.horizon = upper
    hi = _shorten(run, lower, upper)
    # At the lower bound nothing is left to refute: the lower levels only.
    minimised = hi > lower
    if minimised:
        run.ground([("horizon", [Number(hi)])])
    # optimising, with the one horizon hi assumed (the neighbourhoods asked others)
    sat, exhausted = ask(run, hi, "opt")
    if sat is False:  # nothing within hi, so hi was a deadline (the quick plan fits otherwise)
        return upper, True, upper + 1
    best = run.best_makespan or upper  # the neighbourhoods' plan if this call found none
    if sat and minimised:  # report the levels below the makespan, as the others do
        run.best_cost = run.best_cost[1:]
    if sat and exhausted:
        return best, True, best
    return best, False, lower


def _incremental(run: Run, lower: int, upper: int) -> tuple[int, bool, int]:
    """Ground one more tick per shot from `lower` until every job fits."""
    run.ground([("step", [Number(t)]) for t in range(lower + 1)])
    h = lower
    while True:
        run.horizon = h
        run.ctl.assign_external(query(h), True)
        # Is there a plan within h ticks? Satisfiability only: optimising the
        # lower levels matters only at the first horizon that has a plan.
        opt_mode(run.ctl, "ignore")
        sat, exhausted = run.solve()
        if sat:
            opt_mode(run.ctl, "opt")
            sat, exhausted = run.solve()
            return h, bool(exhausted and sat), h
        if sat is None or run.stopped():  # out of time (or stopped) at this horizon
            return upper, False, h
        if h >= upper:  # proven: nothing fits within upper
            return upper, True, upper + 1
        run.ctl.release_external(query(h))
        h += 1
        run.raise_lower(h)
        run.ground([("step", [Number(h)])])


def neighbourhoods(run: Run, shortening: Shortening, makespan: int, lower: int) -> lns.Found:
    """Run the large-neighbourhood search (`lns`) from `shortening.starts` on `run`'s grounding."""
    end = run.deadline if run.deadline is not None else float("inf")
    return lns.shorten(
        shortening.starts,
        makespan,
        lower,
        functools.partial(ask_fixed, run),
        run.measure,
        end,
        shortening.seconds,
        functools.partial(grounded, run),
        shortening.rounds,
        run.stopped,
    )


def _shorten(run: Run, lower: int, upper: int) -> int:
    """Shorten the quick plan by large-neighbourhood search; return its makespan."""
    wanted = run.shortening
    if wanted is None or wanted.seconds <= 0 or not wanted.starts:
        return upper
    return neighbourhoods(run, wanted, upper, lower).makespan


def _bisect(run: Run, lower: int, upper: int) -> tuple[int, bool, int]:
    """Ground every tick up to the quick plan's makespan once, then search the horizon.

    The quick plan is valid, so `upper` has a plan. Each horizon asked below
    it either has a plan (whose makespan is the new upper end) or is refuted
    (the lower end moves past it). The horizons asked step down from the upper
    end by 1, 2, 4, ... ticks while plans come (each a better plan at once,
    useful when the time runs out), and once one is refuted, bisect what is
    left. The lower objective levels are optimised once, at the makespan found.
    """
    run.ground([("step", [Number(t)]) for t in range(upper + 1)])
    run.horizon = upper
    upper = _shorten(run, lower, upper)
    lo, hi, stride, refuted = lower, upper, 1, False
    while lo < hi:
        mid = (lo + hi) // 2 if refuted else max(lo, hi - stride)
        sat, _ = ask(run, mid, "ignore")
        if sat is None or run.stopped():
            return hi, False, lo
        if sat:
            assert run.best_atoms is not None
            hi = run.measure(run.best_atoms)
            stride *= 2
        else:
            lo, refuted = mid + 1, True
            run.raise_lower(lo)
    sat, exhausted = ask(run, hi, "opt")
    if sat is False:  # refuted: hi was a deadline with no plan known there
        return hi, True, hi + 1
    return hi, bool(sat and exhausted), hi


FORMULATIONS: dict[str, Callable[[Run, int, int], tuple[int, bool, int]]] = {
    "incremental": _incremental,
    "fixed": _fixed,
    "bisect": _bisect,
}
