"""Which goals a replan keeps, which it drops and why, and whether a safe end exists.

From the state at the replan tick, each goal's remaining jobs are derived
(the task encodings, grounded once per goal) and held against the faults: an
act on a stuck unit, a step that only a lost arm may do, a tool that a lost
arm holds, a part that a lost arm carries. A goal with such a job is dropped.
The jobs that put back what is out of place (asp/restore.lp) belong to no
goal: when one of those is blocked there is no safe end (docs/replan.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from clingo import Symbol

from rplanes.errors import NoPlanError
from rplanes.explain.words import goal_words
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import Job, TaskGraph, build_task_graph
from rplanes.model import PUTS, Goal, Model, StartState
from rplanes.plan import Dropped


@dataclass(frozen=True)
class Triage:
    """The goals a replan keeps, and those it drops with their reasons."""

    kept: list[Goal]
    dropped: list[Dropped]


def _doing(job: Job) -> str:
    return f"{job.verb} {job.part}" if job.kind == "act" else f"{job.kind} {job.part}"


def _blocked(
    job: Job, term: Symbol, state: StartState, first_puts: dict[str, Symbol], graph: TaskGraph
) -> str:
    """Return why the faults keep `job` from being done, or the empty string."""
    if job.kind == "act" and job.part in state.stuck:
        return f"{_doing(job)} is an act on {job.part}, which is stuck"
    for arm, part in sorted(state.carrying.items()):
        if first_puts.get(part) != term:
            continue
        if arm in state.lost:
            return f"{arm} is lost carrying {part}, which no other arm may set down (R7)"
        if graph.hand_over and any(a != arm and a not in state.lost for a in job.ranks):
            continue  # another working arm may take it over and set it down (R12)
        if term not in graph.jobs or arm not in job.ranks:
            return f"{arm} carries {part}, but may not {_doing(job)}"
        first = _only_by(graph, term, arm, state)
        if first is not None:
            return (
                f"{arm} carries {part} and must set it down before anything else (R7), "
                f"but {_doing(first)} must come first and no other working arm may do it"
            )
    held = {
        tool: arm for arm in sorted(state.lost) if (tool := state.arm_tool.get(arm)) is not None
    }
    arms = [a for a in job.ranks if a not in state.lost]
    if not arms:
        return f"only a lost arm may {_doing(job)}"
    if all(job.tools[a] in held for a in arms):
        tool = job.tools[arms[0]]
        return f"{_doing(job)} needs {tool}, which lost {held[tool]} holds"
    return ""


def _only_by(graph: TaskGraph, put: Symbol, arm: str, state: StartState) -> Job | None:
    """Return a job that must come before `put` (R5, R6 order) and that no arm but `arm`
    (or a lost one) may do, or None: while `arm` carries a part it only moves (R7)."""
    preds = graph.preds()
    seen: set[Symbol] = set()
    todo = list(preds.get(put, []))
    while todo:
        term = todo.pop()
        if term in seen:
            continue
        seen.add(term)
        job = graph.jobs[term]
        if not [a for a in job.ranks if a != arm and a not in state.lost]:
            return job
        todo += preds.get(term, [])
    return None


def _first_puts(graph: TaskGraph) -> dict[str, Symbol]:
    """Return, per part, its first remaining act when that act sets the part down."""
    first: dict[str, Symbol] = {}
    for term, job in graph.jobs.items():
        if job.kind != "act":
            continue
        known = first.get(job.part)
        if known is None or term.arguments[1].number < known.arguments[1].number:
            first[job.part] = term
    return {p: t for p, t in first.items() if graph.jobs[t].action in PUTS}


def _graph(model: Model, goals: Sequence[Goal], state: StartState, first_choice: bool) -> TaskGraph:
    """Ground the jobs of `goals` from `state` as if no fault had happened."""
    free = replace(state, lost=frozenset(), stuck=frozenset())
    return build_task_graph(build_facts(model, goals, free), first_choice)


def _first_blocked(graph: TaskGraph, state: StartState) -> tuple[Job, str] | None:
    """Return the first job (in term order) the faults keep from being done, with why."""
    first_puts = _first_puts(graph)
    for term in sorted(graph.jobs):
        why = _blocked(graph.jobs[term], term, state, first_puts, graph)
        if why:
            return graph.jobs[term], why
    return None


def _owners(graph: TaskGraph, goals: Sequence[Goal], part: str) -> list[int]:
    """Return the indices of the goals whose script or dismantle set holds `part`."""
    return [
        i
        for i, goal in enumerate(goals)
        if part in (goal.target, goal.replacement) or part in graph.needed.get(i + 1, ())
    ]


def triage(
    model: Model, goals: Sequence[Goal], state: StartState, first_choice: bool = False
) -> Triage:
    """Split `goals` into those that can still be done from `state` and those dropped.

    A job the faults block drops every goal whose script or dismantle set holds
    its part; one that belongs to no goal puts back what is out of place, and
    then there is no safe end: NoPlanError.
    """
    kept = list(goals)
    dropped: list[Dropped] = []
    if not (state.lost or state.stuck or state.carrying):  # nothing can block a job
        _spares_back(model, kept, state)
        return Triage(kept, dropped)
    last: tuple[Job, str] | None = None
    while True:
        try:
            graph = _graph(model, kept, state, first_choice)
        except NoPlanError as error:
            raise _dead_end(error, last, state) from error
        found = _first_blocked(graph, state)
        if found is None:
            _spares_back(model, kept, state)
            return Triage(kept, dropped)
        job, why = found
        last = found
        owners = _owners(graph, kept, job.part)
        if not owners:
            raise NoPlanError(f"no safe end: {why}, so {job.part} cannot be put back", proven=True)
        for i in owners:
            dropped.append(Dropped(kept[i], f"goal {goal_words(kept[i])} is dropped: {why}"))
        kept = [g for i, g in enumerate(kept) if i not in owners]


def _dead_end(error: NoPlanError, last: tuple[Job, str] | None, state: StartState) -> NoPlanError:
    """Return why no safe end exists when the work left after dropping goals has no plan.

    The part of the blocked job that made the goals drop is out of place (carried, or
    not in its usual status): putting it back needs that job too, so it names the reason.
    """
    if last is None:
        return error
    job, why = last
    out = job.part in state.carrying.values() or state.status.get(job.part) != "attached"
    if out:
        return NoPlanError(f"no safe end: {why}, so {job.part} cannot be put back", proven=True)
    return NoPlanError(
        f"no safe end: {why}; without the goals it drops, what is out of place cannot be "
        f"put back ({error.reason})",
        proven=True,
    )


def _spares_back(model: Model, kept: Sequence[Goal], state: StartState) -> None:
    """Raise NoPlanError for a spare out of storage that no goal kept puts in: no list of
    a spare puts it back in storage, so the object has no safe end (docs/replan.md)."""
    used = {goal.replacement for goal in kept}
    for name in model.spares:
        if state.status.get(name, "stowed") != "stowed" and name not in used:
            raise NoPlanError(
                f"no safe end: spare {name} is out of storage ({state.status[name]}) and no "
                "goal left puts it in place, and a spare has no list that stows it back",
                proven=True,
            )
