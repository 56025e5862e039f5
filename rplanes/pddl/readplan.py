"""A temporal planner's plan read back into the plan file of docs/reference.md.

The plan is the usual timed listing, one action a line:

    0.000: (move arm-right-arm pl-home pl-toolbox) [1.000]
    1.001: (release arm-right-arm tl-null-tool-1) [1.000]

(`;` starts a comment; lines without a `TIME:` head, such as a planner's own
chatter, are skipped; letter case does not matter). Each action becomes the
step rplanes' own decoder would write for it, text included, and nothing is
repaired: a plan that breaks a rule reads back as it is, and `check_plan`
reports it.

Times. PDDL 2.1 keeps an effect and a condition that reads it apart by an
epsilon, where rplanes' ticks let the two touch. The export makes a tick
`S = task.time_scale` time units (100 by default); a start time `t` is read as
the tick `floor(t / S + 1e-6)` and a duration `d` as `round(d / S)` ticks, so
the epsilons vanish as long as their sum along a chain of actions stays under
one tick (Aries' 0.1: a thousand actions). A plan whose times are off the
grid in any other way reads as the ticks this gives, and the checker judges
those.
"""

from __future__ import annotations

import math
import re

from clingo import Symbol

from rplanes.decode.steps import Move, ToolChange, step_of
from rplanes.model import Model
from rplanes.pddl.export import PddlTask
from rplanes.pddl.names import PddlError, decode
from rplanes.plan import Plan, Step

_LINE = re.compile(
    r"^\s*(?P<time>\d+(?:\.\d*)?|\.\d+)\s*:\s*\(\s*(?P<body>[^()]*?)\s*\)\s*"
    r"(?:\[\s*(?P<dur>\d+(?:\.\d*)?|\.\d+)\s*\])?[\s)]*$"  # LPG writes `[1.0000])`
)
_TIMED = re.compile(r"^\s*(\d+(\.\d*)?|\.\d+)\s*:")


def tick_of(time: float, scale: int = 1) -> int:
    """Return the tick at which a primitive starting at planner time `time` starts."""
    return math.floor(time / scale + 1e-6)


def read_timed_plan(task: PddlTask, text: str, source: str = "plan") -> Plan:
    """Return the rplanes plan of a planner's timed plan `text` for the exported `task`."""
    jobs = task.job_of_action()
    steps: list[Step] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0]
        if not _TIMED.match(line):
            continue
        where = f"{source}:{number}"
        match = _LINE.match(line)
        if match is None:
            raise PddlError(f"{where}: not `TIME: (ACTION ARGS...) [DURATION]`: {raw.strip()!r}")
        words = match.group("body").lower().split()
        if not words:
            raise PddlError(f"{where}: an action with no name: {raw.strip()!r}")
        name, *args = words
        start = tick_of(float(match.group("time")), task.time_scale)
        dur = match.group("dur")
        ticks = None if dur is None else round(float(dur) / task.time_scale)
        steps.append(_step(task, jobs, where, name, args, start, ticks))
    return Plan(object=task.model.name, goals=list(task.goals), steps=steps, optimal=False)


def _arity(where: str, name: str, args: list[str], n: int) -> None:
    if len(args) != n:
        raise PddlError(f"{where}: ({name} ...) takes {n} arguments, not {len(args)}")


def _name(where: str, prefix: str, ident: str, known: set[str] | tuple[str, ...]) -> str:
    try:
        value = decode(prefix, ident)
    except PddlError as exc:
        raise PddlError(f"{where}: {exc}") from exc
    if value not in known:
        kind = {"pl": "place", "tl": "tool"}.get(prefix, prefix)
        raise PddlError(f"{where}: {ident!r} names no {kind} of this task")
    return value


def _step(
    task: PddlTask,
    jobs: dict[str, Symbol],
    where: str,
    name: str,
    args: list[str],
    start: int,
    ticks: int | None,
) -> Step:
    model: Model = task.model
    g = task.graph
    arms = model.robot.arms
    if name == "move":
        _arity(where, name, args, 3)
        arm = _name(where, "arm", args[0], arms)
        _name(where, "pl", args[1], task.places)
        to = _name(where, "pl", args[2], task.places)
        end = start + (g.move_ticks if ticks is None else ticks)
        return step_of(Move(to), arm, start, end)
    if name in ("release", "acquire"):
        _arity(where, name, args, 2)
        arm = _name(where, "arm", args[0], arms)
        tool = _name(where, "tl", args[1], task.tools)
        if name == "release":
            end = start + (g.release_ticks if ticks is None else ticks)
            return step_of(ToolChange("release", tool, g.rack), arm, start, end)
        end = start + (g.acquire_ticks if ticks is None else ticks)
        return step_of(ToolChange("acquire", tool, g.rack), arm, start, end)
    if name not in jobs:
        raise PddlError(f"{where}: ({name} ...) is no action of this task's domain")
    job = g.jobs[jobs[name]]
    _arity(where, name, args, 2)
    arm = _name(where, "arm", args[0], arms)
    _name(where, "tl", args[1], task.tools)
    end = start + (job.duration if ticks is None else ticks)
    return step_of(job, arm, start, end)
