"""Neighbourhoods built from the task's structure, chosen by what has paid off.

The windows of rplanes.search.lns free the jobs that start inside a time
window and hold every other start exactly, the later ones one tick earlier.
On generated satellites of 25 units and more they save nothing: measured on
the 25-unit satellite (106 jobs), 40 windows in 16 s, 30 refuted and 10 out of
time, none shorter. A list-scheduled plan has no slack that a one-tick shift
of everything after a window can use, so the window's jobs alone must absorb
the whole tick.

Here a neighbourhood frees a set of jobs picked by one of four kinds:

- ``window``: the jobs that start nearest a random tick;
- ``arm``: one arm's jobs nearest a random tick (its sequence there);
- ``bay``: the jobs of one bay, the units behind the same outermost units
  (through `comes-before`), nearest a random tick;
- ``tool``: the jobs one tool does, nearest a random tick;
- ``whole``: every job, nothing held: the bisecting search's question, which
  a small task answers at once; refuted, it proves the incumbent's makespan
  the least (`proven` hears it);

and the rest of the incumbent is held *elastically*: each job keeps its arm
and may start up to SLACK ticks earlier than it does (never later), so that
the work after the freed jobs can follow them down by a tick. The solver is
asked for a plan one tick shorter on the one grounding of every tick up to the
incumbent's end (asp/deadline.lp keeps the ticks past the horizon empty);
every answer is a whole plan of the encoding, as valid as any other.

Which kind is tried next is a bandit's choice: each kind is drawn with a
probability proportional to its smoothed rate of success per unit of time
(improved + 1 over the seconds it took, counted in questions of `call_seconds`,
+ 2), so the kinds that pay off on this task get the time, and cheap
refutations cost a kind little. Each
kind sizes its sets on its own: a set refuted grows (more freedom), one out
of time shrinks (a smaller subproblem). `Tally` keeps the counts, for the
progress line and the benchmark.
"""

from __future__ import annotations

import random
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from clingo import Symbol, SymbolType

from rplanes.ground.tasks import TaskGraph
from rplanes.model import Model

KINDS = ("window", "arm", "bay", "tool", "whole")
# The seconds of a `whole` question double after each one out of time, up to this many times.
WHOLE_DOUBLINGS = 2
# Ticks earlier than its incumbent start that a held job may start.
SLACK = 3
# Jobs freed: first, and the range each kind's size stays in.
FIRST_SIZE = 20
SMALLEST, LARGEST = 4, 60
GROW, SHRINK = 1.3, 0.7
SEED = 0

# ask(horizon, assumptions as (atom, truth), seconds) -> the answer's atoms;
# False when no plan keeps them; None when the seconds ran out first
AskFree = Callable[[int, Sequence[tuple[Symbol, bool]], float], list[Symbol] | bool | None]


@dataclass
class Tally:
    """How often each kind of neighbourhood was tried and how it ended."""

    tried: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    improved: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    refuted: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    timed_out: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    seconds: dict[str, float] = field(default_factory=lambda: dict.fromkeys(KINDS, 0.0))

    def describe(self) -> str:
        """Say the counts, e.g. ``window 12 tried, 3 improved, 8 refuted, 1 out of time; ...``."""
        return "; ".join(
            f"{k} {self.tried[k]} tried, {self.improved[k]} improved, "
            f"{self.refuted[k]} refuted, {self.timed_out[k]} out of time"
            for k in KINDS
            if self.tried[k]
        )

    def counts(self) -> dict[str, int]:
        """Return the counts flat, e.g. ``{"window.tried": 12, ...}``."""
        out: dict[str, int] = {}
        for name in ("tried", "improved", "refuted", "timed_out"):
            for kind, n in getattr(self, name).items():
                out[f"{kind}.{name}"] = n
        for kind, seconds in self.seconds.items():
            out[f"{kind}.ms"] = int(1000 * seconds)
        return out


def bays(model: Model) -> dict[str, frozenset[str]]:
    """Return each unit's bay: the outermost units (none comes before them) that come
    before it, through `comes-before` (a unit nothing comes before is its own)."""
    before: dict[str, set[str]] = defaultdict(set)
    for name, unit in model.units.items():
        for later in unit.comes_before:
            before[later].add(name)
    roots: dict[str, frozenset[str]] = {}

    def reach(name: str, path: frozenset[str]) -> frozenset[str]:
        if name not in roots:
            above = [u for u in sorted(before[name]) if u not in path]
            found: frozenset[str] = frozenset({name})
            if above:
                found = frozenset().union(*(reach(u, path | {name}) for u in above))
            roots[name] = found
        return roots[name]

    for name in model.units:
        reach(name, frozenset())
    return roots


def _text(symbol: Symbol) -> str:
    return symbol.string if symbol.type == SymbolType.String else str(symbol)


@dataclass(frozen=True)
class Held:
    """One start atom of the incumbent, with what the neighbourhoods group it by."""

    atom: Symbol
    job: Symbol
    arm: Symbol
    tick: int
    bay: frozenset[str] | None  # None: a tool's release or acquire, no part
    tool: str | None


class Neighbourhoods:
    """The adaptive search over the four kinds, on one grounding."""

    def __init__(
        self, model: Model, graph: TaskGraph, grounded: Sequence[Symbol], seed: int = SEED
    ) -> None:
        """`grounded` is every `start/3` atom of the grounding (the atoms a held job
        may not take are assumed false)."""
        self.graph = graph
        self.rng = random.Random(seed)
        self.bay_of = bays(model)
        self.by_job: dict[Symbol, list[Symbol]] = defaultdict(list)
        for atom in grounded:
            self.by_job[atom.arguments[1]].append(atom)
        self.size = dict.fromkeys(KINDS, float(FIRST_SIZE))
        self.tally = Tally()

    def _held(self, starts: Sequence[Symbol]) -> list[Held]:
        out: list[Held] = []
        for atom in starts:
            arm, job, tick = atom.arguments
            info = self.graph.jobs.get(job)
            bay = None if info is None else self.bay_of.get(info.part)
            tool = None if info is None else info.tools.get(_text(arm))
            out.append(Held(atom, job, arm, tick.number, bay, tool))
        return out

    def choose(self, call_seconds: float) -> str:
        """Draw a kind with probability proportional to its smoothed rate of success per
        question's worth of time: improved + 1 over the seconds spent (in questions) + 2."""
        t = self.tally
        weights = [(t.improved[k] + 1) / (t.seconds[k] / call_seconds + 2) for k in KINDS]
        return self.rng.choices(KINDS, weights)[0]

    def freed(self, kind: str, held: list[Held], makespan: int) -> set[Symbol]:
        """Return the jobs a neighbourhood of `kind` frees around a random tick."""
        if kind == "whole":
            return {h.job for h in held}
        key: Callable[[Held], object] = {
            "window": lambda _h: None,
            "arm": lambda h: h.arm,
            "bay": lambda h: h.bay,
            "tool": lambda h: h.tool,
        }[kind]
        groups: dict[object, list[Held]] = defaultdict(list)
        for h in held:
            if h.job not in self.graph.jobs:
                continue
            if kind == "window" or key(h) is not None:
                groups[key(h)].append(h)
        if not groups:
            groups[None] = held
        members = groups[self.rng.choice(sorted(groups, key=str))]
        centre = self.rng.randrange(max(1, makespan))
        size = int(self.size[kind])
        nearest = sorted(members, key=lambda h: (abs(h.tick - centre), h.tick))[:size]
        return {h.job for h in nearest}

    def assumptions(self, held: list[Held], free: set[Symbol]) -> list[tuple[Symbol, bool]]:
        """Return the atoms ruled out: each held job off its arm, later than its start,
        or more than SLACK ticks earlier."""
        out: list[tuple[Symbol, bool]] = []
        for h in held:
            # a tool's release or acquire is no job of the graph: one term may be done
            # several times, so it is never held (the freed jobs' tools follow them)
            if h.job in free or h.job not in self.graph.jobs:
                continue
            for atom in self.by_job[h.job]:
                arm, _, tick = atom.arguments
                t = tick.number
                if arm != h.arm or t > h.tick or t < h.tick - SLACK:
                    out.append((atom, False))
        return out

    def search(
        self,
        starts: list[Symbol],
        makespan: int,
        lower: Callable[[], int],
        ask: AskFree,
        measure: Callable[[list[Symbol]], int],
        deadline: float,
        call_seconds: float,
        stopped: Callable[[], bool],
        better: Callable[[list[Symbol], int], None],
        proven: Callable[[int], None] = lambda _makespan: None,
    ) -> tuple[list[Symbol], int]:
        """Shorten `starts` a tick at a time until the bound (`lower()`, read each
        round), the deadline or `stopped()`; `better` hears each shorter plan, `proven`
        each makespan a refuted `whole` question proves the least."""
        while makespan > lower():
            left = deadline - time.perf_counter()
            if left <= 0 or stopped():
                break
            kind = self.choose(call_seconds)
            held = self._held(starts)
            free = self.freed(kind, held, makespan)
            seconds = call_seconds
            if kind == "whole":
                seconds *= 2 ** min(WHOLE_DOUBLINGS, self.tally.timed_out[kind])
            began = time.perf_counter()
            answer = ask(makespan - 1, self.assumptions(held, free), min(seconds, left))
            self.tally.tried[kind] += 1
            self.tally.seconds[kind] += time.perf_counter() - began
            if isinstance(answer, list):
                self.tally.improved[kind] += 1
                starts = [a for a in answer if a.name == "start" and len(a.arguments) == 3]
                makespan = measure(starts)
                better(starts, makespan)
            elif answer is False:
                self.tally.refuted[kind] += 1
                if kind == "whole":  # nothing held: no plan within makespan - 1 at all
                    proven(makespan)
                    break
                self.size[kind] = min(LARGEST, self.size[kind] * GROW)
            else:
                self.tally.timed_out[kind] += 1
                self.size[kind] = max(SMALLEST, self.size[kind] * SHRINK)
        return starts, makespan
