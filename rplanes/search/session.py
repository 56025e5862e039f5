"""One clingo session of the schedule encoding: the control, its clock, its questions.

`Run` holds the control, the deadline and the best answer so far; the
functions below ask it one horizon at a time (`ask`), or one horizon with
some starts fixed (`ask_fixed`, for the large-neighbourhood search).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import clingo
from clingo import Function, Number, Symbol

from rplanes.bounds.compute import Bounds
from rplanes.ground.encodings import (
    DEADLINE_FILES,
    DOMINANCE_FILES,
    HORIZON_FILES,
    SCHEDULE_FILES,
    TASK_FILES,
    encoding_paths,
)
from rplanes.ground.tasks import TaskGraph
from rplanes.plan import gap_ratio
from rplanes.search.options import SolveOptions
from rplanes.search.strategy import INCREMENTAL, Strategy
from rplanes.search.task import Clock
from rplanes.stopping import interruptible


@dataclass(frozen=True)
class Shortening:
    """The large-neighbourhood search a session runs before its formulation (rplanes.search.lns)."""

    starts: list[Symbol]  # the plan to shorten, as start atoms
    seconds: float  # per neighbourhood
    rounds: int | None = None  # rounds of windows at most; None: until they stop saving


@dataclass
class Run:
    """One session of the schedule encoding: its control and what its search has found so far.

    Changing is its job: each answer, refutation, grounding and solve call
    updates the best answer, the lower bound proven, the horizon assumed and
    the seconds spent. What it is given (control, clock, deadline, the
    neighbourhood search to run) is given when it is built.
    """

    ctl: clingo.Control
    clock: Clock
    deadline: float | None  # of the call under way (`ask_fixed` narrows it for one call)
    measure: Callable[[list[Symbol]], int]  # the makespan of an answer's starts
    shortening: Shortening | None = None  # None: no neighbourhood search before the formulation
    upper: int | None = None  # the makespan of the plan the search started from
    lower: int = 0  # the largest makespan proven a lower bound so far
    best_makespan: int | None = None
    best_atoms: list[Symbol] | None = None
    best_cost: list[int] = field(default_factory=list)
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0
    horizon: int = 0  # the horizon whose query/1 is assumed
    statistics: dict[str, int] = field(default_factory=dict)  # e.g. the windows' outcomes

    def ratio(self, makespan: int) -> str:
        return f"makespan / lower bound = {gap_ratio(makespan, self.lower):.2f}"

    def raise_lower(self, bound: int) -> None:
        """Record that every horizon below `bound` is refuted, and say so when that is news."""
        if bound <= self.lower:
            return
        self.lower = bound
        elapsed = self.clock.elapsed()
        best = self.best_makespan if self.best_makespan is not None else self.upper
        rest = "" if best is None else f"; best makespan {best}, {self.ratio(best)}"
        self.clock.report(
            f"lower bound {bound} at {elapsed:.2f} s (horizon {bound - 1} refuted{rest})"
        )

    def remaining(self) -> float | None:
        return None if self.deadline is None else max(0.0, self.deadline - time.perf_counter())

    def ground(self, parts: Sequence[tuple[str, Sequence[Symbol]]]) -> None:
        began = time.perf_counter()
        interruptible(lambda: self.ctl.ground(parts), self.clock.stop)  # Stopped on a stop
        self.ground_seconds += time.perf_counter() - began

    def on_model(self, model: clingo.Model) -> None:
        self.best_atoms = list(model.symbols(shown=True))
        self.best_cost = list(model.cost)
        makespan = self.measure(self.best_atoms)
        if self.best_makespan is None or makespan < self.best_makespan:
            self.best_makespan = makespan
            elapsed = self.clock.elapsed()
            self.clock.report(f"makespan {makespan} at {elapsed:.2f} s ({self.ratio(makespan)})")

    def stopped(self) -> bool:
        return self.clock.stopped()

    def _wait(self, handle: clingo.SolveHandle) -> bool:
        """Wait for the search to end, the deadline or the caller's stop; True if it ended."""
        while True:
            if self.stopped():  # also before the first poll: a stop set before this call
                return bool(handle.wait(0))
            limit = self.remaining()
            # Poll so that a stop from another thread (or a signal handler, which runs
            # between polls) ends the wait within a tenth; short waits also keep a huge
            # time limit from overflowing clingo's timer.
            if handle.wait(0.1 if limit is None else min(0.1, limit)):
                return True
            if self.stopped() or (limit is not None and limit <= 0.1):
                return bool(handle.wait(0))

    def solve(
        self, assumptions: Sequence[Symbol] = (), literals: Sequence[tuple[Symbol, bool]] = ()
    ) -> tuple[bool | None, bool]:
        """Solve once with `assumptions` true (and each of `literals` as it says); return
        (satisfiable or None if unknown, search exhausted)."""
        began = time.perf_counter()
        fixed = [(atom, True) for atom in assumptions] + list(literals)
        with self.ctl.solve(on_model=self.on_model, async_=True, assumptions=fixed) as handle:
            finished = self._wait(handle)
            if not finished:
                handle.cancel()
            result = handle.get()
        self.solve_seconds += time.perf_counter() - began
        if result.satisfiable:
            return True, bool(result.exhausted)
        if result.unsatisfiable:
            return False, True
        return None, False


def makespan_of_starts(graph: TaskGraph, atoms: list[Symbol]) -> int:
    """Return the tick the last primitive of an answer's `start/3` atoms ends."""
    ticks = {"rel": graph.release_ticks, "acq": graph.acquire_ticks}
    ticks.update(hand=graph.hand_ticks, recv=graph.hand_ticks)
    end = 0
    for atom in atoms:
        if atom.name != "start" or len(atom.arguments) != 3:
            continue
        job, t = atom.arguments[1], atom.arguments[2].number
        d = graph.jobs[job].duration if job in graph.jobs else ticks[job.name]
        end = max(end, t + d)
    return end


def bound_facts(bounds: Bounds) -> list[Symbol]:
    out = [Function("earliest", [j, Number(e)]) for j, e in bounds.earliest.items()]
    out += [Function("tail", [j, Number(t)]) for j, t in bounds.tail.items()]
    return out


def control(options: SolveOptions, strategy: Strategy, facts: list[Symbol]) -> clingo.Control:
    """Return a control with the encodings `strategy` runs loaded and `facts` added."""
    args = [
        "--warn=none",
        "--opt-mode=opt",
        f"-c serial={int(options.serial)}",
        f"-c first_choice={int(options.first_choice)}",
        f"-c horizon_is_makespan={int(strategy.formulation == INCREMENTAL)}",
    ]
    if options.threads > 1:
        args.append(f"--parallel-mode={options.threads}")
    args.extend(options.clingo_args)
    ctl = clingo.Control(args)
    files: tuple[str, ...] = TASK_FILES + SCHEDULE_FILES + HORIZON_FILES
    files += DEADLINE_FILES if strategy.many_horizons else ()
    files += DOMINANCE_FILES if strategy.nogap else ()
    for path in encoding_paths(files):
        ctl.load(path)
    with ctl.backend() as backend:
        for symbol in facts:
            backend.add_rule([backend.add_atom(symbol)])
    return ctl


def grounded(run: Run, atom: Symbol) -> bool:
    """Say whether `atom` is in the grounding (a start its job's window allows)."""
    return run.ctl.symbolic_atoms[atom] is not None


def ceiling(h: int) -> Symbol:
    """Return the fact that every tick up to `h` is grounded at once (asp/schedule.lp)."""
    return Function("ceiling", [Number(h)])


def query(t: int) -> Symbol:
    return Function("query", [Number(t)])


def opt_mode(ctl: clingo.Control, mode: str) -> None:
    """Switch clingo between optimising ("opt") and plain satisfiability ("ignore")."""
    solve = ctl.configuration.solve
    assert isinstance(solve, clingo.Configuration)
    solve.opt_mode = mode


def ask(run: Run, h: int, mode: str) -> tuple[bool | None, bool]:
    """Solve with `query(h)` the one horizon assumed (plain satisfiability or optimising)."""
    if run.horizon != h:
        run.ctl.assign_external(query(run.horizon), False)
    run.ctl.assign_external(query(h), True)
    run.horizon = h
    opt_mode(run.ctl, mode)
    return run.solve()


def ask_fixed(
    run: Run, h: int, fixed: Sequence[Symbol], seconds: float
) -> list[Symbol] | bool | None:
    """Return a plan within `h` ticks keeping the `fixed` starts; False when there is
    none, None when `seconds` ran out first (rplanes.search.lns.Ask)."""
    atoms = run.ctl.symbolic_atoms
    if any(atoms[atom] is None for atom in fixed):  # a start the windows rule out
        return False
    return ask_assuming(run, h, [(atom, True) for atom in fixed], seconds)


def ask_assuming(
    run: Run, h: int, literals: Sequence[tuple[Symbol, bool]], seconds: float
) -> list[Symbol] | bool | None:
    """Return a plan within `h` ticks with each of `literals` as it says; False when
    there is none, None when `seconds` ran out first (rplanes.search.neighbourhoods)."""
    whole = run.deadline
    run.deadline = time.perf_counter() + seconds
    if whole is not None:
        run.deadline = min(run.deadline, whole)
    if run.horizon != h:
        run.ctl.assign_external(query(run.horizon), False)
    run.ctl.assign_external(query(h), True)
    run.horizon = h
    opt_mode(run.ctl, "ignore")
    try:
        sat, _ = run.solve(literals=literals)
    finally:
        run.deadline = whole
    return run.best_atoms if sat else sat
