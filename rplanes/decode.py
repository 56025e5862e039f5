"""Turn an answer set's `start/3` atoms into plan steps, replaying each arm.

Moves are implicit in the encoding; the replay puts one in front of every job
whose place differs from the arm's last one, and checks on the way that each
arm holds the tool a job needs, so a wrong answer set cannot slip through.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable

from clingo import Symbol, SymbolType

from rplanes.errors import RplanesError
from rplanes.model import StartState
from rplanes.plan import Step
from rplanes.primitives import acquire_text, act_text, move_text, release_text, wire_text
from rplanes.tasks import TaskGraph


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
    steps: list[Step] = []
    for arm, jobs in per_arm.items():
        place, tool = start.arm_place[arm], start.arm_tool[arm]
        for tick, job in sorted(jobs, key=lambda x: x[0]):
            if job.name in ("rel", "acq"):
                job_place, kind = graph.rack, "release" if job.name == "rel" else "acquire"
            else:
                job_place, kind = graph.jobs[job].place, graph.jobs[job].kind
            if job_place != place:
                steps.append(
                    Step(
                        tick - graph.move_ticks,
                        tick,
                        arm,
                        "move",
                        job_place,
                        move_text(arm, job_place),
                    )
                )
                place = job_place
            if job.name in ("rel", "acq"):
                name = _text(job.arguments[0])
                if job.name == "rel":
                    if tool != name:
                        raise DecodeError(f"{arm} releases {name} at {tick} holding {tool}")
                    ticks, text, tool = graph.release_ticks, release_text(name), None
                else:
                    if tool is not None:
                        raise DecodeError(f"{arm} acquires {name} at {tick} holding {tool}")
                    ticks, text, tool = graph.acquire_ticks, acquire_text(name), name
                steps.append(Step(tick, tick + ticks, arm, kind, place, text, tool=name))
                continue
            info = graph.jobs[job]
            if info.tools.get(arm) != tool:
                raise DecodeError(f"{arm} does {job} at {tick} holding {tool}")
            if info.kind == "act":
                assert info.action is not None and info.where is not None
                steps.append(
                    Step(
                        tick,
                        tick + info.duration,
                        arm,
                        "act",
                        place,
                        act_text(info.verb, info.part, info.action, info.where),
                        unit=info.part,
                        action=info.action,
                        verb=info.verb,
                    )
                )
            else:
                steps.append(
                    Step(
                        tick,
                        tick + info.duration,
                        arm,
                        info.kind,
                        place,
                        wire_text(info.verb, info.part),
                        unit=info.part,
                        verb=info.verb,
                    )
                )
    return steps
