"""How a task is searched: one pure decision from its size and gap to a `Strategy`.

`plan_strategy` is the one place that decides the search; rplanes.search.solve
measures its inputs (the start atoms the schedule would ground up to the quick
plan's makespan, and that makespan less the lower bound) and runs what it says.
Every threshold it uses is a named constant of this module.

What `auto` takes, by the size of the grounding and the gap:

- over the ground limit (memory): no grounding of the whole schedule; list
  scheduling gets the time (two-arm plans only), or with `lns` a fifth of it,
  the rest going to large-neighbourhood search in bands around the best plan
  (rplanes.search.banded; measured no better, so off by default: docs/lns.md);
- small (up to a third of the limit) and within TOP_DOWN_GAP ticks of the
  bound: ``incremental``, whose few refutations from the bound up are cheap;
- small and farther: ``fixed`` after one sweep of large-neighbourhood windows
  from the quick plan, so that one branch-and-bound call refutes the horizon
  below the shortened plan and optimises the lower levels;
- big: a fifth of the time on list scheduling, then ``bisect`` after
  large-neighbourhood search until its rounds stop saving: no proof comes
  within a minute, and the search finds the better plans.

A formulation named by the caller is searched as named, with no
neighbourhood search unless `lns` asks for one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Protocol

AUTO = "auto"
INCREMENTAL = "incremental"
FIXED = "fixed"
BISECT = "bisect"
# Over the ground limit: the best list-scheduled plan (and bands, when asked).
LIST = "list"

# The most start atoms the schedule may ground by default (about 400 MB).
GROUND_LIMIT = 30_000
# A grounding over the limit divided by this is big: no proof comes within a
# minute, so the search looks for better plans rather than a proof.
BIG_DIVISOR = 3
# Ticks between the quick plan and the lower bound from which a small task is
# searched from the top down: the incremental chain refutes every horizon from
# the bound up, each dearer than the last; after a neighbourhood search only
# the one below its plan is left to refute (docs/lns.md).
TOP_DOWN_GAP = 10
# Seconds per neighbourhood of the large-neighbourhood search when `auto` runs it.
LNS_SECONDS = 1.0
# Rounds of windows on a small grounding, where the whole refutation is
# affordable and more windows at the same horizon only fail again.
SMALL_LNS_ROUNDS = 1
# A big grounding's list scheduling takes 1/BIG_LIST_PART of the time limit,
# or of LIST_SECONDS when no limit is set: the search rarely improves on the
# list scheduler's plan there within a minute (docs/benchmarks.md).
BIG_LIST_PART = 5
LIST_SECONDS = 10.0
# Over the ground limit: seconds in all when no time limit is set; list
# scheduling alone ends at LIST_ONLY_SHARE of them (the rest is the margin to
# decode and check); with bands, list scheduling takes 1/BANDED_LIST_PART of
# them and the bands end at BANDS_SHARE.
UNGROUNDED_SECONDS = 60.0
LIST_ONLY_SHARE = 0.9
BANDED_LIST_PART = 5
BANDS_SHARE = 0.95


class Asked(Protocol):
    """What `plan_strategy` reads of rplanes.search.options.SolveOptions.

    A protocol, so that the options module can take GROUND_LIMIT and
    Strategy from here without an import cycle.
    """

    @property
    def serial(self) -> bool: ...
    @property
    def time_limit(self) -> float | None: ...
    @property
    def formulation(self) -> str: ...
    @property
    def nogap(self) -> bool | None: ...
    @property
    def ground_limit(self) -> int | None: ...
    @property
    def lns(self) -> float | None: ...


@dataclass(frozen=True)
class Strategy:
    """What one solve runs, in order: list scheduling, neighbourhoods, a formulation.

    `search_until` is seconds after the solve began (rplanes.search.solve's clock).
    """

    formulation: str  # INCREMENTAL, FIXED, BISECT, or LIST (no grounding of the whole)
    lns_seconds: float = 0.0  # per neighbourhood (rplanes.search.lns); 0: none
    lns_rounds: int | None = None  # rounds of windows at most; None: until they stop saving
    list_seconds: float = 0.0  # list-scheduling passes first, never past search_until
    bands: bool = False  # LIST: neighbourhoods in bands around the list-scheduled plan
    search_until: float | None = None  # the search ends then; None: when it is done
    nogap: bool = False  # load the no-idle-tick dominance, asp/nogap.lp

    def list_share(self, elapsed: float) -> float:
        """Return the seconds of list scheduling left when `elapsed` seconds have gone."""
        if self.search_until is None:
            return self.list_seconds
        return max(0.0, min(self.list_seconds, self.search_until - elapsed))

    @property
    def top_down(self) -> bool:
        """Whether every tick up to the quick plan's makespan is grounded at once."""
        return self.formulation in (FIXED, BISECT)

    @property
    def many_horizons(self) -> bool:
        """Whether one grounding is asked several horizons (asp/deadline.lp)."""
        return self.formulation == BISECT or (self.formulation == FIXED and self.lns_seconds > 0)

    def without_a_plan(self) -> Strategy:
        """Return this strategy for a horizon below every plan known (a deadline
        under the quick plan): no plan to shorten, so no neighbourhood search."""
        return replace(self, lns_seconds=0.0, lns_rounds=None)

    def describe(self) -> str:
        """Say what runs, e.g. ``fixed after LNS 1 s windows (1 round)``."""
        parts: list[str] = []
        if self.list_seconds > 0:
            parts.append(f"list scheduling {self.list_seconds:g} s")
        lns = f"LNS {self.lns_seconds:g} s windows"
        if self.lns_rounds is not None:
            lns += f" ({self.lns_rounds} round{'s' if self.lns_rounds != 1 else ''})"
        if self.formulation == LIST:
            if self.bands:
                parts.append(f"{lns} in bands until {self.search_until:g} s")
            text = ", then ".join(parts) or "the quick plan"
            return f"{text}, no grounding of the whole schedule"
        search = self.formulation
        if self.lns_seconds > 0:
            search += f" after {lns}"
        if self.search_until is not None:
            search += f", stopping at {self.search_until:g} s"
        parts.append(search)
        text = ", then ".join(parts)
        return text + (", no idle ticks" if self.nogap else "")


def is_big(size: int, ground_limit: int | None) -> bool:
    """Return whether a grounding of `size` start atoms is big (no proof expected)."""
    return ground_limit is not None and size > ground_limit // BIG_DIVISOR


def plan_strategy(size: int, gap: int, options: Asked) -> Strategy:
    """Return how to search a task whose schedule grounds about `size` start atoms
    up to the quick plan's makespan, `gap` ticks above the lower bound."""
    # asp/nogap.lp decides in serial mode; in parallel mode it measured slower
    # (docs/benchmarks.md), so by default it is loaded in serial mode only
    nogap = options.serial if options.nogap is None else options.nogap
    limit = options.ground_limit
    if limit is not None and size > limit:
        return _over_the_limit(options, nogap)
    big = is_big(size, limit)
    listed = 0.0
    if big and not options.serial:  # list-scheduled plans are two-arm plans
        whole = LIST_SECONDS if options.time_limit is None else options.time_limit
        listed = whole / BIG_LIST_PART
    rounds = None if big else SMALL_LNS_ROUNDS
    if options.formulation != AUTO:
        formulation = options.formulation
        # only the top-down formulations start from a plan to shorten
        lns = (options.lns or 0.0) if formulation != INCREMENTAL else 0.0
    elif not big and gap < TOP_DOWN_GAP:
        formulation, lns = INCREMENTAL, 0.0
    else:
        formulation = BISECT if big else FIXED
        lns = LNS_SECONDS if options.lns is None else options.lns
    return Strategy(
        formulation,
        lns_seconds=lns,
        lns_rounds=rounds if lns > 0 else None,
        list_seconds=listed,
        search_until=options.time_limit,
        nogap=nogap,
    )


def _over_the_limit(options: Asked, nogap: bool) -> Strategy:
    """Return the strategy of a task too big to ground whole."""
    whole = UNGROUNDED_SECONDS if options.time_limit is None else options.time_limit
    # Only when asked: since the list scheduler searches its placement orders, it
    # alone beats a fifth of its time plus bands at 50-200 units (docs/lns.md).
    bands = bool(options.lns)
    listed = whole / BANDED_LIST_PART if bands else LIST_ONLY_SHARE * whole
    return Strategy(
        LIST,
        lns_seconds=options.lns or 0.0,
        list_seconds=0.0 if options.serial else listed,  # list-scheduled plans are two-arm
        bands=bands,
        search_until=BANDS_SHARE * whole if bands else listed,
        nogap=nogap,
    )
