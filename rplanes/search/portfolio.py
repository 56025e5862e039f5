"""Both sides at once: a plan worker and a bound worker sharing the incumbent and the bound.

With two threads or more and the `auto` formulation, rplanes.search.solve
hands a task here once its quick plan and bounds are known:

- the **plan worker** improves the incumbent: list scheduling first (as long
  as `auto` would give it), then, when the schedule can be grounded whole,
  the adaptive neighbourhoods of rplanes.search.neighbourhoods on one grounding
  of every tick up to the incumbent's end;
- the **bound worker** raises the bound: the destructive bound
  (rplanes.bounds.destructive) for tasks too big for the solve's own short
  run of it, then the ``incremental`` formulation, refuting horizons from the
  bound up; the first horizon that fits is the optimum, and the same call
  optimises the lower objective levels. It gets the threads past the first two
  (clingo's own parallel portfolio, ``--parallel-mode``).

They share one `Shared`: each better plan and each higher bound is reported
(the usual progress lines) and seen by the other at once. The plan worker
stops when the incumbent meets the bound; the bound worker's search at that
horizon is then the proof. The workers are threads: clingo releases the GIL
while it grounds and solves, so two controls solve in parallel (measured:
two threads in one process took as much CPU as two processes side by side),
and the stop event, the incumbent and the bound are shared without copying.
The pure-Python phases (list scheduling, the destructive bound) do share
the GIL, so the bound worker's destructive phase is kept short.
"""

from __future__ import annotations

import functools
import os
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import clingo
from clingo import Number, Symbol

from rplanes.bounds.compute import Bounds
from rplanes.bounds.destructive import SECONDS as DESTRUCTIVE_SECONDS
from rplanes.bounds.destructive import SOLVE_JOBS, destructive_bound
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Goal, Model, StartState
from rplanes.plan import Plan, Step, gap_ratio
from rplanes.quick.list_search import Budget, improve_list_plan
from rplanes.quick.list_search import Task as ListTask
from rplanes.search.banded import band, job_starts, radius_for
from rplanes.search.formulations import FORMULATIONS
from rplanes.search.neighbourhoods import Neighbourhoods
from rplanes.search.options import Progress, SolveOptions, SolveResult, Status
from rplanes.search.session import (
    Run,
    ask,
    ask_assuming,
    bound_facts,
    ceiling,
    control,
    makespan_of_starts,
)
from rplanes.search.strategy import (
    AUTO,
    BISECT,
    INCREMENTAL,
    LIST,
    LNS_SECONDS,
    Strategy,
)
from rplanes.search.task import Clock
from rplanes.stopping import Stopped, interruptible, watching

# The most of the time limit the bound worker's destructive bound takes.
DESTRUCTIVE_SHARE = 0.1
# The most seconds the neighbourhoods search one band before it is laid again
# around the incumbent of the moment (over the ground limit).
BAND_SECONDS = 10.0
# Seconds between the main thread's looks at the caller's stop and the workers.
POLL_SECONDS = 0.05


def cores() -> int:
    """Return the cores this process may run on (`rplanes solve`'s default threads)."""
    return max(1, len(os.sched_getaffinity(0)))


def _silent(_message: str) -> None:
    """A worker's own session says nothing: `Shared` says what the workers find."""


def applies(options: SolveOptions) -> bool:
    """Say whether a solve runs as a portfolio: `auto`, two threads or more, no deadline."""
    return (
        options.formulation == AUTO
        and options.threads > 1
        and options.deadline is None
        and not options.optional
    )


@dataclass(frozen=True)
class Task:
    """What both workers read: the task as rplanes.search.solve prepared it."""

    model: Model
    goals: list[Goal]
    facts: list[Symbol]
    graph: TaskGraph
    bounds: Bounds
    start: StartState
    quick: Plan
    options: SolveOptions
    strategy: Strategy  # what `auto` would run on one thread
    size: int  # start atoms of the whole schedule up to the quick plan's end
    began: float
    listing: bool = True  # list-scheduled plans may be used (not from a mid-work start)

    def groundable(self) -> bool:
        return self.strategy.formulation != LIST

    def deadline(self) -> float | None:
        limit = self.options.time_limit
        return None if limit is None else self.began + limit


@dataclass(frozen=True)
class Proof:
    """The bound worker's answer at the first horizon that fits."""

    atoms: list[Symbol]
    costs: list[int]
    exhausted: bool  # every objective level proven


@dataclass
class Shared:
    """The incumbent and the bound, as the workers change them."""

    steps: list[Step]
    makespan: int
    lower: int
    began: float
    report: Progress
    lock: threading.Lock = field(default_factory=threading.Lock)
    proof: Proof | None = None
    announced: int | None = None  # the best makespan said so far, steps or not
    statistics: dict[str, int] = field(default_factory=dict)

    def _ratio(self, makespan: int, lower: int) -> str:
        return f"makespan / lower bound = {gap_ratio(makespan, lower):.2f}"

    def announce(self, makespan: int) -> None:
        """Say that a plan of `makespan` was found (its steps are offered later), once."""
        with self.lock:
            if makespan >= min(self.makespan, self.announced or makespan + 1):
                return
            self.announced = makespan
            elapsed = time.perf_counter() - self.began
            self.report(
                f"makespan {makespan} at {elapsed:.2f} s ({self._ratio(makespan, self.lower)})"
            )

    def offer(self, steps: list[Step], makespan: int) -> None:
        """Keep a plan if it is better than the incumbent, and say so unless announced."""
        self.announce(makespan)
        with self.lock:
            if makespan < self.makespan:
                self.steps, self.makespan = steps, makespan

    def raise_lower(self, bound: int) -> None:
        """Keep a higher bound, and say so."""
        with self.lock:
            if bound <= self.lower:
                return
            self.lower = bound
            elapsed = time.perf_counter() - self.began
            self.report(
                f"lower bound {bound} at {elapsed:.2f} s (horizon {bound - 1} refuted; "
                f"best makespan {self.makespan}, {self._ratio(self.makespan, bound)})"
            )

    def prove(self, proof: Proof, makespan: int) -> None:
        """Keep the first proof in: a plan of the least `makespan`, its levels optimised."""
        with self.lock:
            if self.proof is None:
                self.proof = proof
                self.lower = max(self.lower, makespan)

    def met(self) -> bool:
        """Whether the incumbent is proven of least makespan (or the proof is in)."""
        return self.proof is not None or self.lower >= self.makespan


class _BoundRun(Run):
    """A session whose refutations raise the shared bound."""

    shared: Shared

    def raise_lower(self, bound: int) -> None:
        self.lower = max(self.lower, bound)
        self.shared.raise_lower(bound)

    def on_model(self, model: clingo.Model) -> None:
        self.best_atoms = list(model.symbols(shown=True))
        self.best_cost = list(model.cost)


def _control(
    options: SolveOptions, strategy: Strategy, known: list[Symbol], stop: threading.Event
) -> clingo.Control | None:
    """Return a control with the encodings loaded and `known` added; None on a stop (the
    loading, thousands of facts on a big task, cannot be interrupted: rplanes.stopping)."""
    try:
        return interruptible(lambda: control(options, strategy, known), stop)
    except Stopped:
        return None


def _ground_to(
    task: Task,
    settings: Strategy,
    known: list[Symbol],
    makespan: int,
    deadline: float | None,
    measure: Callable[[list[Symbol]], int],
    stop: threading.Event,
) -> tuple[Run, list[Symbol]] | None:
    """Return a one-thread run of the schedule encoding grounded on `known` up to
    `makespan`, with the start atoms it grounded; None when stopped first."""
    ctl = _control(replace(task.options, threads=1), settings, known, stop)
    if ctl is None:
        return None
    run = Run(ctl, Clock(task.began, _silent, stop), deadline, measure)
    try:
        run.ground([("base", [])])
        run.ground([("step", [Number(t)]) for t in range(makespan + 1)])
    except Stopped:
        return None
    run.horizon = makespan
    return run, [a.symbol for a in run.ctl.symbolic_atoms.by_signature("start", 3)]


def _plan_worker(task: Task, shared: Shared, stop: threading.Event) -> None:
    """Improve the incumbent until it meets the bound, the time is up or `stop`."""
    deadline = task.deadline()
    halted: Callable[[], bool] = lambda: stop.is_set() or shared.met()  # noqa: E731
    strategy = task.strategy
    listed = strategy.list_seconds
    if strategy.formulation == LIST and not task.options.serial:
        listed = strategy.list_share(0.0)  # nothing to ground: the list scheduler's time
    if listed > 0 and task.listing:
        left = listed - (time.perf_counter() - task.began)
        steps, passes = improve_list_plan(
            ListTask(task.model, task.graph, task.bounds, task.start),
            shared.steps,
            Budget(max(0.0, left), stop=halted),
            progress=shared.announce,  # said as it comes; offered below, with its steps
        )
        shared.statistics["list.passes"] = passes
        shared.offer(steps, max((s.end for s in steps), default=0))
    if not task.groundable() or halted():
        return
    _neighbourhood_phase(task, shared, stop, deadline, halted)


def _neighbourhood_phase(
    task: Task,
    shared: Shared,
    stop: threading.Event,
    deadline: float | None,
    halted: Callable[[], bool],
) -> None:
    """Shorten the incumbent by adaptive neighbourhoods on one grounding up to its end."""
    with shared.lock:
        steps, makespan = shared.steps, shared.makespan
    graph = task.graph
    settings = replace(task.strategy, formulation=BISECT)  # one grounding, many horizons
    known = [*task.facts, *bound_facts(task.bounds), ceiling(makespan)]
    measure = functools.partial(makespan_of_starts, graph)
    grounding = _ground_to(task, settings, known, makespan, deadline, measure, stop)
    if grounding is None:
        return
    run, grounded = grounding
    search = Neighbourhoods(task.model, graph, grounded)
    starts = plan_starts(Plan(task.model.name, task.goals, steps), graph)
    call = task.options.lns if task.options.lns else LNS_SECONDS

    def better(atoms: list[Symbol], found: int) -> None:
        shared.offer(decode_starts(atoms, graph, task.start), found)

    try:
        starts, makespan = search.search(
            starts,
            makespan,
            lambda: shared.lower,
            functools.partial(ask_assuming, run),
            measure,
            float("inf") if deadline is None else deadline,
            call,
            halted,
            better,
            shared.raise_lower,  # the proof of the lower levels stays the bound worker's
        )
    finally:
        shared.statistics.update(search.tally.counts())
        if any(search.tally.tried.values()):
            shared.report(f"neighbourhoods: {search.tally.describe()}")
    if shared.lower >= makespan and task.strategy.formulation != INCREMENTAL:
        # The makespan is proven; where `auto` on one thread searches from the top down,
        # the lower levels are optimised here too, as `fixed` would (where it picks
        # `incremental`, the bound worker's proof is the one it gives).
        _optimise_levels(run, makespan, shared, stop)


def _optimise_levels(run: Run, makespan: int, shared: Shared, stop: threading.Event) -> None:
    """Optimise the lower levels at the proven `makespan`; the first proof in is kept."""
    if stop.is_set() or shared.proof is not None:
        return
    run.best_atoms = None
    sat, exhausted = ask(run, makespan, "opt")
    if sat and run.best_atoms is not None and run.measure(run.best_atoms) == makespan:
        shared.prove(Proof(run.best_atoms, run.best_cost, exhausted), makespan)
        shared.statistics["neighbourhoods.ground_ms"] = int(1000 * run.ground_seconds)


def _bound_worker(task: Task, shared: Shared, stop: threading.Event) -> None:
    """Raise the bound until it meets the incumbent (then prove it), the time or `stop`."""
    graph, options = task.graph, task.options
    if len(graph.jobs) > SOLVE_JOBS or not task.groundable():
        # the solve's own short run of it skipped these; with no grounding to refute
        # horizons on, it is all this worker can do: it ends when its bisection does
        limit = options.time_limit
        seconds = DESTRUCTIVE_SECONDS if limit is None else DESTRUCTIVE_SHARE * limit
        if not task.groundable():
            seconds = float("inf") if limit is None else limit
        found = destructive_bound(
            graph, task.bounds, options.serial, seconds, lambda: stop.is_set() or shared.met()
        )
        shared.raise_lower(found.lower)
    if not task.groundable():
        if task.options.lns:  # asked for: the second core searches bands around the plan
            _banded_phase(task, shared, stop)
        return
    # even at the incumbent's makespan: the search there optimises the lower levels
    if stop.is_set():
        return
    settings = replace(task.strategy, formulation=INCREMENTAL, lns_seconds=0.0, lns_rounds=None)
    threads = max(1, options.threads - 1)
    known = [*task.facts, *bound_facts(task.bounds)]
    ctl = _control(replace(options, threads=threads), settings, known, stop)
    if ctl is None:
        return
    measure = functools.partial(makespan_of_starts, graph)
    run = _BoundRun(ctl, Clock(task.began, _silent, stop), task.deadline(), measure)
    run.shared = shared
    run.lower = shared.lower
    try:
        run.ground([("base", [])])
        makespan, exhausted, _ = FORMULATIONS[INCREMENTAL](run, shared.lower, task.quick.makespan)
    except Stopped:
        return
    if run.best_atoms is not None and measure(run.best_atoms) == makespan:
        shared.prove(Proof(run.best_atoms, run.best_cost, exhausted), makespan)


def _banded_phase(task: Task, shared: Shared, stop: threading.Event) -> None:
    """Shorten the incumbent by the neighbourhoods inside bands around it, for a task
    too big to ground whole (rplanes.search.banded); each band is laid around the
    incumbent of the moment and searched for at most BAND_SECONDS. A refutation in a
    band proves nothing, so the bound stays as it is."""
    options, graph = task.options, task.graph
    if options.ground_limit is None or options.serial:
        return
    deadline = task.deadline()
    radius = radius_for(graph, options.ground_limit)
    measure = functools.partial(makespan_of_starts, graph)
    settings = replace(task.strategy, formulation=BISECT)
    call = options.lns if options.lns else LNS_SECONDS
    halted: Callable[[], bool] = lambda: stop.is_set() or shared.met()  # noqa: E731
    shared.statistics["bands"] = 0
    while not halted() and (deadline is None or time.perf_counter() < deadline):
        shared.statistics["bands"] += 1  # laid, searched or not
        with shared.lock:
            steps, makespan = shared.steps, shared.makespan
        starts = plan_starts(Plan(task.model.name, task.goals, steps), graph)
        narrowed = band(task.bounds, job_starts(starts), makespan, radius)
        known = [*task.facts, *bound_facts(narrowed), ceiling(makespan)]
        grounding = _ground_to(task, settings, known, makespan, deadline, measure, stop)
        if grounding is None:
            return
        run, grounded = grounding
        search = Neighbourhoods(task.model, graph, grounded, seed=shared.statistics["bands"])
        until = time.perf_counter() + BAND_SECONDS
        if deadline is not None:
            until = min(until, deadline)

        def better(atoms: list[Symbol], found: int) -> None:
            shared.offer(decode_starts(atoms, graph, task.start), found)

        search.search(
            starts,
            makespan,
            lambda: shared.lower,
            functools.partial(ask_assuming, run),
            measure,
            until,
            call,
            halted,
            better,
        )
        for key, n in search.tally.counts().items():
            shared.statistics[f"bands.{key}"] = shared.statistics.get(f"bands.{key}", 0) + n


def solve_portfolio(task: Task, report: Progress, stop: threading.Event | None) -> SolveResult:
    """Run both workers until they meet, the time is up or `stop`; return the best plan."""
    shared = Shared(task.quick.steps, task.quick.makespan, task.bounds.lower, task.began, report)
    quiet = threading.Event()  # the workers' own stop: the caller's, or the proof
    lines = threading.Lock()

    def say(message: str) -> None:
        with lines:
            report(message)

    shared.report = say
    side = "list scheduling" if task.strategy.list_seconds > 0 and task.listing else ""
    plan_side = ", then ".join(
        x for x in (side, "adaptive neighbourhoods" if task.groundable() else "") if x
    )
    bound_side = "raising the bound (incremental)"
    if not task.groundable():
        bound_side = "raising the bound (the destructive bound)"
        if task.options.lns:
            bound_side += ", then neighbourhoods in bands"
    say(
        f"strategy: portfolio of {task.options.threads} threads: improving the plan "
        f"({plan_side or 'the quick plan'}) and {bound_side}, about {task.size} start atoms"
    )
    failures: list[BaseException] = []

    def worker(body: Callable[[Task, Shared, threading.Event], None]) -> Callable[[], None]:
        def run() -> None:
            try:
                with watching(quiet):
                    body(task, shared, quiet)
            except BaseException as error:  # handed to the main thread below
                failures.append(error)
                quiet.set()

        return run

    threads = [
        threading.Thread(target=worker(_plan_worker), name="rplanes-plan"),
        threading.Thread(target=worker(_bound_worker), name="rplanes-bound"),
    ]
    for thread in threads:
        thread.start()
    stopped, deadline = False, task.deadline()
    while any(t.is_alive() for t in threads):
        for thread in threads:
            thread.join(POLL_SECONDS)
        if stop is not None and stop.is_set() and not quiet.is_set():
            stopped = True
            quiet.set()
        if shared.proof is not None:
            quiet.set()  # the proof is in: the plan worker has nothing left to do
        if deadline is not None and time.perf_counter() > deadline:
            quiet.set()  # a grounding still running would overrun the time limit
    if failures and not isinstance(failures[0], Stopped):
        raise failures[0]
    return _result(task, shared, stopped)


def _result(task: Task, shared: Shared, stopped: bool) -> SolveResult:
    """Return the plan both workers reached, with what was proven."""
    model, goals, strategy = task.model, task.goals, task.strategy
    proof = shared.proof
    if proof is not None:
        steps = decode_starts(proof.atoms, task.graph, task.start)
        plan = Plan(model.name, list(goals), steps, optimal=proof.exhausted)
        return SolveResult(
            Status.OPTIMAL if proof.exhausted else Status.FEASIBLE,
            plan,
            max(shared.lower, plan.makespan) if proof.exhausted else shared.lower,
            task.quick.makespan,
            costs=proof.costs,
            strategy=strategy,
            stopped=stopped and not proof.exhausted,
            statistics=dict(shared.statistics),
        )
    plan = Plan(model.name, list(goals), shared.steps)
    why = "before the stop" if stopped else "within the time limit"
    return SolveResult(
        Status.FEASIBLE,
        plan,
        shared.lower,
        task.quick.makespan,
        reason=f"the portfolio's best plan {why} is returned, its lower objective levels "
        "not optimised",
        strategy=strategy,
        stopped=stopped,
        statistics=dict(shared.statistics),
    )
