"""Explain a task: why each part is in its plan, or which statements of the model conflict.

`why` follows comes-before from each part the goals involve to the goal's
target, by the shortest chain. `conflicts` decides whether any plan exists and,
if none does, asks clingo which statements of the model cannot hold together:
each statement (a goal, a comes-before, a part's tool, its arms, a missing
action-table entry, ...; see `rplanes.explain.words`) becomes an external atom
`hold(I)` that guards its facts (`asp/assumptions.lp`); the encodings are
solved under the assumption that every `hold(I)` is true (the task encodings
first, and the schedule encodings, at a horizon no plan needs to exceed, only
if those leave the question open); an unsatisfiable answer comes with a core
of assumptions, which is shrunk to a minimal one by deletion (drop one, solve
again, keep it dropped while the rest stays unsatisfiable) and read back as
sentences in the model's own names. docs/explain.md has the whole design.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import clingo
from clingo import Function, Number, Symbol

from rplanes.bounds.compute import compute_bounds
from rplanes.check.checker import check_plan
from rplanes.errors import NoPlanError, RplanesError
from rplanes.explain.relaxed import Origins, resolve_relaxed
from rplanes.explain.words import Conflict, Statement, statements
from rplanes.ground.encodings import EXPLAIN_FILES, SCHEDULE_FILES, TASK_FILES, encoding_paths
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph, read_task_graph
from rplanes.load.validate import dismantle_set
from rplanes.model import DEFAULT_DISMANTLE, DEFAULT_REASSEMBLE, Goal, Model, default_start
from rplanes.plan import Plan
from rplanes.quick.greedy import greedy_plan

__all__ = ["Conflict", "Reason", "UndecidedError", "conflicts", "reasons", "why"]


class UndecidedError(RplanesError):
    """The solver could not decide within the time limit whether a plan exists."""


@dataclass(frozen=True)
class Reason:
    """Why a part is in the plan: its chain of comes-before to the target of goal `goal`."""

    part: str
    chain: tuple[str, ...]  # part, ..., target; a replacement: (spare, target)
    goal: int  # the index, in the goals, of the goal the chain ends at
    also: tuple[int, ...] = ()  # the other goals that need the part


# ---------------------------------------------------------------- why


def reasons(model: Model, goals: Sequence[Goal]) -> list[Reason]:
    """Return why each part the goals involve is in the plan: units in file order, then spares.

    A unit several goals need gets its shortest chain (the first goal's, on a
    tie) and names the others in `also`. Raises ModelError for goals that do not
    name a script, a unit and a spare of `model`.
    """
    goals = resolve_relaxed(model, goals)
    found: dict[str, list[tuple[int, int, tuple[str, ...]]]] = {}
    for index, goal in enumerate(goals):
        for part, chain in _chains_to(model, goal.target).items():
            found.setdefault(part, []).append((len(chain), index, chain))
        if goal.replacement is not None:
            pair = (goal.replacement, goal.target)
            found.setdefault(goal.replacement, []).append((2, index, pair))
    out: list[Reason] = []
    for part in [*model.units, *model.spares]:
        if part in found:
            _, index, chain = min(found[part])
            others = tuple(sorted({i for _, i, _ in found[part]} - {index}))
            out.append(Reason(part, chain, index, others))
    return out


def why(model: Model, goals: Sequence[Goal]) -> dict[str, list[str]]:
    """Return, for each part the goals involve, its chain of part names ending at the target."""
    return {r.part: list(r.chain) for r in reasons(model, goals)}


def _chains_to(model: Model, target: str) -> dict[str, tuple[str, ...]]:
    """Return the shortest comes-before chain from each unit before `target` (and itself) to it."""
    before: dict[str, list[str]] = {name: [] for name in model.units}
    for first, then in model.edges():
        before[then].append(first)
    chains: dict[str, tuple[str, ...]] = {target: (target,)}
    todo = deque([target])
    while todo:
        unit = todo.popleft()
        for first in before[unit]:
            if first not in chains:
                chains[first] = (first, *chains[unit])
                todo.append(first)
    return chains


# ---------------------------------------------------------------- conflicts


def conflicts(
    model: Model,
    goals: Sequence[Goal],
    time_limit: float | None = None,
    *,
    first_choice: bool = False,
    serial: bool = False,
) -> list[Conflict]:
    """Return the statements of `model` that together rule out every plan, or [] if one exists.

    The statements returned form a minimal conflict: without any one of them,
    the rest could hold in some plan. `first_choice` and `serial` are the modes
    of docs/reference.md, Objectives. Raises UndecidedError when `time_limit` seconds run
    out first, ModelError for goals that do not name a script, a unit and a
    spare of `model`.
    """
    goals = resolve_relaxed(model, goals)
    if not goals or _quick_plan(model, goals, first_choice, serial):
        return []
    deadline = None if time_limit is None else time.perf_counter() + time_limit
    said = statements(model, goals, Origins(model), first_choice)
    oracle = _Oracle(model, goals, said, serial, deadline)
    sat, core = oracle.solve(range(len(said)))
    if sat is None:
        raise UndecidedError(f"could not decide within {time_limit} s whether a plan exists")
    if sat:
        return []
    keep = _shrink(oracle, sorted(core))
    if not keep:
        return [
            Conflict(
                "no plan exists even with every statement of the model relaxed "
                "(a conflict that explain does not cover)",
                "model",
            )
        ]
    return [said[i].conflict for i in keep]


def _quick_plan(model: Model, goals: Sequence[Goal], first_choice: bool, serial: bool) -> bool:
    """Return whether the quick serial plan (rplanes.quick.greedy) exists and is valid."""
    start = default_start(model)
    try:
        graph = build_task_graph(build_facts(model, goals, start), first_choice)
        bounds = compute_bounds(graph, start, serial)
        steps = greedy_plan(model, graph, bounds, start)
    except NoPlanError:
        return False
    plan = Plan(model.name, list(goals), steps)
    return not check_plan(model, plan, serial=serial, first_choice=first_choice)


def horizon(model: Model, goals: Sequence[Goal]) -> int:
    """Return a number of ticks that any plan of the goals, however relaxed, fits in.

    One arm alone can do every job one at a time, going to the rack, changing
    tools and going to the job before each, after the other arm has gone to the
    rack to give the tool back and taken another: the jobs are at most every
    action of the goals' scripts, the dismantle and reassemble lists of every
    unit before a target (a relaxed list is the default one), and an unplug and
    a plug per connection, and the lists of the units that hold a goal's spare down.
    """
    change = model.duration("release") + model.duration("acquire")
    # the longest move; and a hand-over where a take and its put need two arms' tools
    move = max([model.duration("move"), model.duration("travel"), *model.travel.values()])
    own = [
        t
        for part in [*model.units.values(), *model.spares.values()]
        for t in part.durations.values()
    ]
    per_job = 3 * move + 2 * change + max([1, *model.durations.values(), *own])
    parts = [*model.units.values(), *model.spares.values()]
    if any(e.tool is not None for p in parts for e in p.actions.values()):
        per_job += model.duration("hand-over")
    jobs = 0
    units = {u for goal in goals for u in dismantle_set(model, goal.target)}
    # and the restraints of each goal's spare, with what comes before them (R14)
    units |= {u for goal in goals if goal.replacement for u in model.holders(goal.replacement)}
    for name in units:
        unit = model.units[name]
        jobs += max(len(unit.dismantle), len(DEFAULT_DISMANTLE))
        jobs += max(len(unit.reassemble), len(DEFAULT_REASSEMBLE))
        jobs += 2 * len(unit.connects)
    for goal in goals:
        target = model.units[goal.target]
        jobs += len(model.scripts[goal.script]) + 4 * len(target.connects)
        jobs += len(target.dismantle) + len(target.reassemble)
    return jobs * per_job


def _hold(index: int) -> Symbol:
    return Function("hold", [Number(index)])


class _Oracle:
    """Decide whether a plan exists while the statements asked about hold (the others may not).

    Two groundings of the same facts: the task encodings alone, small, whose
    constraints find most conflicts; and, only when those leave the question
    open, the task and schedule encodings up to a horizon that is surely
    enough (`horizon`). A task whose jobs the quick serial plan can schedule
    needs no schedule solve.
    """

    def __init__(
        self,
        model: Model,
        goals: Sequence[Goal],
        said: Sequence[Statement],
        serial: bool,
        deadline: float | None,
    ) -> None:
        self.model, self.goals, self.said = model, goals, said
        self.serial, self.deadline = serial, deadline
        self.tasks = self._control(schedule=False)
        self.schedule: _Grounded | None = None

    def solve(self, asked: Iterable[int]) -> tuple[bool | None, set[int]]:
        """Return (a plan exists, or None if undecided in time; if none, a core of `asked`)."""
        asked = list(asked)
        sat, core, atoms = self.tasks.solve(asked, self.deadline)
        if sat is not True:
            return sat, core
        if self._quick(atoms):
            return True, set()
        if self.schedule is None:
            self.schedule = self._control(schedule=True)
        sat, core, _ = self.schedule.solve(asked, self.deadline)
        return sat, core

    def _quick(self, atoms: Sequence[Symbol]) -> bool:
        """Return whether the quick serial plan schedules the jobs of a task-encodings answer.

        Not for a task where an arm needs another arm's bare tool (a dropped
        statement lets it): the quick plan cannot hand a bare tool over.
        """
        start = default_start(self.model)
        robot = self.model.robot
        try:
            graph = read_task_graph(list(atoms))
            for job in graph.jobs.values():
                if any(robot.owner_of_bare(job.tools[arm]) not in (None, arm) for arm in job.ranks):
                    return False
            bounds = compute_bounds(graph, start, self.serial)
            greedy_plan(self.model, graph, bounds, start)
        except (NoPlanError, KeyError, IndexError):  # a relaxed task the quick plan cannot read
            return False
        return True

    def _control(self, schedule: bool) -> _Grounded:
        """Ground the task (and schedule) encodings with the assumptions' facts."""
        ctl = clingo.Control(
            [
                "--warn=none",
                "--opt-mode=ignore",
                f"-c serial={int(self.serial)}",
                "-c first_choice=0",  # first-choice mode is a statement per part (assumptions.lp)
                "-c horizon_is_makespan=1",
            ]
        )
        files = TASK_FILES + (SCHEDULE_FILES if schedule else ()) + EXPLAIN_FILES
        for path in encoding_paths(files):
            ctl.load(path)
        guarded = {fact for s in self.said for fact in s.stated}
        facts = [f for f in build_facts(self.model, self.goals) if f not in guarded]
        for index, statement in enumerate(self.said):
            i = Number(index)
            facts.append(Function("statement", [i]))
            facts += [Function("stated", [i, fact]) for fact in statement.stated]
            facts += [Function("unless", [i, fact]) for fact in statement.unless]
        with ctl.backend() as backend:
            for symbol in facts:
                backend.add_rule([backend.add_atom(symbol)])
        parts: list[tuple[str, Sequence[Symbol]]] = [("base", [])]
        if schedule:
            h = horizon(self.model, self.goals)
            parts += [("step", [Number(t)]) for t in range(h + 1)]
        ctl.ground(parts)
        if schedule:
            ctl.assign_external(Function("query", [Number(h)]), True)
        literals = []
        for index in range(len(self.said)):
            ctl.assign_external(_hold(index), None)  # free: a statement not assumed may go
            atom = ctl.symbolic_atoms[_hold(index)]
            if atom is None:
                raise AssertionError(f"statement {index} has no external hold({index})")
            literals.append(atom.literal)
        return _Grounded(ctl, literals)


@dataclass
class _Grounded:
    """A grounded control and the literal of each statement's hold(I)."""

    ctl: clingo.Control
    literals: list[int]

    def solve(
        self, asked: Sequence[int], deadline: float | None
    ) -> tuple[bool | None, set[int], list[Symbol]]:
        """Solve assuming the statements `asked`; return (satisfiable, core, an answer's atoms)."""
        atoms: list[Symbol] = []
        if deadline is not None and time.perf_counter() >= deadline:
            return None, set(), atoms

        def on_model(answer: clingo.Model) -> bool:
            atoms.extend(answer.symbols(atoms=True))
            return False  # one answer is enough

        with self.ctl.solve(
            assumptions=[self.literals[i] for i in asked], on_model=on_model, async_=True
        ) as handle:
            if deadline is None:
                handle.wait()
            elif not handle.wait(max(0.0, deadline - time.perf_counter())):
                handle.cancel()
            result = handle.get()
            if result.unsatisfiable:
                # a core also holds clingo's own assumptions (the externals query/1): keep ours
                index_of = {lit: i for i, lit in enumerate(self.literals)}
                return False, {index_of[lit] for lit in handle.core() if lit in index_of}, []
        return (True if result.satisfiable else None), set(), atoms


def _shrink(oracle: _Oracle, core: list[int]) -> list[int]:
    """Return a minimal unsatisfiable subset of the statements `core`, by deletion.

    Drop one statement and solve again: still unsatisfiable, it stays dropped
    (with whatever else the new core leaves out); else it is kept. A statement
    is kept, too, when time runs out before the solver decides.
    """
    keep = list(core)
    i = 0
    while i < len(keep):
        trial = keep[:i] + keep[i + 1 :]
        sat, inside = oracle.solve(trial)
        if sat is False:
            i = sum(1 for s in keep[:i] if s in inside)
            keep = [s for s in trial if s in inside]
        else:
            i += 1
    return keep
