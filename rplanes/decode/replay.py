"""Turn an answer set's `start/3` atoms into plan steps, replaying each arm, and back.

Moves are implicit in the encoding; the replay puts one in front of every job
whose place differs from the arm's last one, and checks on the way that each
arm holds the tool a job needs, so a wrong answer set cannot slip through.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable

from clingo import Function, Number, String, Symbol, SymbolType

from rplanes.decode.steps import HandOver, Move, ToolChange, step_of
from rplanes.errors import RplanesError
from rplanes.ground.tasks import TaskGraph
from rplanes.model import StartState
from rplanes.plan import Plan, Step


class DecodeError(RplanesError):
    """An answer set that does not replay: a bug in the encodings, never the user's."""


def _text(symbol: Symbol) -> str:
    return symbol.string if symbol.type == SymbolType.String else str(symbol)


def decode_starts(atoms: Iterable[Symbol], graph: TaskGraph, start: StartState) -> list[Step]:
    """Return the steps of the plan whose `start(A,J,T)` atoms are `atoms`."""
    per_arm: dict[str, list[tuple[int, Symbol]]] = defaultdict(list)
    for atom in atoms:
        if atom.name == "start" and len(atom.arguments) == 3:
            who, job, when = atom.arguments
            per_arm[_text(who)].append((when.number, job))
    takers = {
        (when, job.arguments[0], job.arguments[1]): arm
        for arm, jobs in per_arm.items()
        for when, job in jobs
        if job.name == "recv"
    }
    steps: list[Step] = []
    for arm, jobs in per_arm.items():
        place, tool = start.arm_place[arm], start.arm_tool[arm]
        for tick, job in sorted(jobs, key=lambda x: x[0]):
            if job.name in ("hand", "recv"):
                job_place = _text(job.arguments[1])
                if job_place != place:
                    ticks = graph.move_length(place, job_place)
                    steps.append(step_of(Move(job_place), arm, tick - ticks, tick))
                    place = job_place
                if job.name == "hand":
                    steps.append(_hand_over(graph, arm, tick, job, takers))
                continue
            if job.name in ("rel", "acq"):
                job_place, kind = graph.rack, "release" if job.name == "rel" else "acquire"
            else:
                job_place, kind = graph.jobs[job].place, graph.jobs[job].kind
            if job_place != place:
                ticks = graph.move_length(place, job_place)
                steps.append(step_of(Move(job_place), arm, tick - ticks, tick))
                place = job_place
            if job.name in ("rel", "acq"):
                name = _text(job.arguments[0])
                if job.name == "rel":
                    if tool != name:
                        raise DecodeError(f"{arm} releases {name} at {tick} holding {tool}")
                    ticks, tool = graph.release_ticks, None
                else:
                    if tool is not None:
                        raise DecodeError(f"{arm} acquires {name} at {tick} holding {tool}")
                    ticks, tool = graph.acquire_ticks, name
                steps.append(step_of(ToolChange(kind, name, place), arm, tick, tick + ticks))
                continue
            info = graph.jobs[job]
            if info.tools.get(arm) != tool:
                raise DecodeError(f"{arm} does {job} at {tick} holding {tool}")
            steps.append(step_of(info, arm, tick, tick + info.duration))
    return steps


def _hand_over(
    graph: TaskGraph,
    arm: str,
    tick: int,
    job: Symbol,
    takers: dict[tuple[int, Symbol, Symbol], str],
) -> Step:
    """Return the hand-over step of `hand(S2,P)` started by `arm` at `tick`, with its taker."""
    put, where = job.arguments
    taker = takers.get((tick, put, where))
    if taker is None:
        raise DecodeError(f"{arm} hands over at {tick} to no arm")
    what = HandOver(graph.jobs[put].part, _text(where), taker)
    return step_of(what, arm, tick, tick + graph.hand_ticks)


def info_part(graph: TaskGraph, job: Symbol) -> str:
    """Return the part job `job` works on."""
    return graph.jobs[job].part


class UnmatchedStep(ValueError):
    """A plan step that is no job of the task graph, so no start atom can state it."""

    def __init__(self, step: Step) -> None:
        super().__init__(f"no job for {step.text} at {step.start} ({step.arm})")
        self.step = step


def plan_starts(plan: Plan, graph: TaskGraph) -> list[Symbol]:
    """Return the `start(A,J,T)` atoms of `plan`'s steps, moves dropped (they are implicit).

    A release of K is job `rel(K)`, an acquire `acq(K)`. An act is matched to
    the jobs `act(X,N)` of its part and abstract action: the k-th such step in
    time order is the k-th such job by N (a part may do one action twice). An
    unplug or plug is matched by part and place. A hand-over is the pair
    `hand(S2,P)` of its arm and `recv(S2,P)` of its `to`, S2 the put of the
    part's last take. A step that matches no job raises `UnmatchedStep`.
    """
    acts: dict[tuple[str, str], list[Symbol]] = defaultdict(list)
    wires: dict[tuple[str, str, str], Symbol] = {}
    for term, info in graph.jobs.items():
        if info.kind == "act":
            assert info.action is not None
            acts[(info.part, info.action)].append(term)
        else:
            wires[(info.kind, info.part, info.place)] = term
    for terms in acts.values():
        terms.sort(key=lambda s: s.arguments[1].number)
    used: dict[tuple[str, str], int] = defaultdict(int)
    carried: dict[str, Symbol] = {}  # part -> the put of its last take
    out: list[Symbol] = []
    for step in sorted(plan.steps, key=lambda s: (s.start, s.arm)):
        if step.kind == "move":
            continue
        if step.kind == "hand-over":
            put = carried.get(step.unit or "")
            if put is None or (put, step.place) not in graph.hand_places:
                raise UnmatchedStep(step)
            args = [put, String(step.place)]
            tick = Number(step.start)
            out.append(Function("start", [String(step.arm), Function("hand", args), tick]))
            out.append(Function("start", [String(step.to or ""), Function("recv", args), tick]))
            continue
        if step.kind in ("release", "acquire"):
            assert step.tool is not None
            job = Function("rel" if step.kind == "release" else "acq", [String(step.tool)])
        elif step.kind == "act":
            key = (step.unit or "", step.action or "")
            if used[key] >= len(acts[key]):
                raise UnmatchedStep(step)
            job = acts[key][used[key]]
            used[key] += 1
            if job in graph.carry:
                carried[info_part(graph, job)] = graph.carry[job]
        else:
            found = wires.get((step.kind, step.unit or "", step.place))
            if found is None:
                raise UnmatchedStep(step)
            job = found
        out.append(Function("start", [String(step.arm), job, Number(step.start)]))
    return out
