"""A task as a PDDL 2.1 temporal domain and problem (durative actions).

The PDDL world is the primitives' world of docs/reference.md, with the jobs of
`rplanes.ground.tasks` (the task encodings' own reading of the goals) compiled in:

- one durative action per job (an act, unplug or plug), with the arm and its
  tool as parameters; `(may-do ARM JOB TOOL)` in the problem lists the arms
  allowed (R9) and the tool each needs (R2). Its conditions, all `at start`
  (the tick semantics checks conditions at the start tick): the arm is idle
  (R1), holds the tool (R2), stands at the job's place (R3), no other arm
  works there (R4, `place-free`), no other primitive runs on the part (R6,
  `part-free`), the job is still to do (R10, each job once) and every job that
  must end before it is `done`: the part's action list in order (R6), access
  (R5: a touch starts after its guards' takes end and ends before their puts
  start), connections (R8). `done` is added `at end`, so these are the
  precedences `end <= start` of the task graph.
- carrying (R7): a take whose put follows it in its own list ends with
  `(carrying ARM PART)` and no `hand-free`; the put needs that `carrying`;
  every other job and every tool change needs `hand-free`. Moves need neither.
- `move`, `release` and `acquire` with the tool rack's rules (R2): a release
  puts the tool back in the rack and leaves the arm `empty`, an acquire needs
  an empty arm, the rack and the tool in it (a bare tool only for its own
  arm), and an empty arm neither moves nor works. During a move the arm is
  at no place (R3).
- in serial mode every primitive, moves included, takes the one `robot-free`.
- real jobs: parts that stay off, a part's own durations, inspections and
  spares held down (R14) are in the job graph (jobs, durations, precedences);
  a model with `storage` (R13, occupation over time) is refused.

The goal: every job done (R10: the end state of docs/reference.md follows from the
jobs) and every arm holding a tool; the metric: the least `total-time`, the
makespan (rplanes' lower objective levels are not stated). Durations are the model's (`durations`).
Every model name goes through `rplanes.pddl.names`, so it cannot break the
PDDL and reads back exactly; the job actions' names are numbered and looked
up in the same `PddlTask` on reading back, never parsed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from clingo import Symbol

from rplanes.errors import ModelError, Problem
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import Job, TaskGraph, build_task_graph
from rplanes.load.loader import resolve_goals
from rplanes.model import TRAVEL, Goal, Model, default_start
from rplanes.pddl.names import body, encode

ROBOT = "rb"  # the one object of type robot (serial mode); no encoded name lacks a hyphen
# PDDL time units per tick: a planner's epsilon separations (Aries: 0.1, Tamer: 0.01)
# then add up to a small part of a tick; see readplan.py
TIME_SCALE = 100


@dataclass(frozen=True)
class PddlTask:
    """A task with the PDDL name of everything in it, both ways."""

    model: Model
    goals: tuple[Goal, ...]
    graph: TaskGraph
    serial: bool
    first_choice: bool
    jobs: tuple[Symbol, ...]  # in a fixed order: job i is jobs[i]
    places: tuple[str, ...]
    parts: tuple[str, ...]
    tools: tuple[str, ...]
    time_scale: int = TIME_SCALE  # PDDL time units per tick

    def job_object(self, i: int) -> str:
        """Return the PDDL object of job number `i`."""
        return f"job-{i}"

    def action_name(self, i: int) -> str:
        """Return the PDDL action of job number `i`: `KINDi-VERB-PART`, readable, unique."""
        job = self.graph.jobs[self.jobs[i]]
        return f"{job.kind}{i}-{body(job.verb)}-{body(job.part)}"

    def job_of_action(self) -> dict[str, Symbol]:
        """Return each job action's name (lower case) -> its job."""
        return {self.action_name(i): s for i, s in enumerate(self.jobs)}


def _no_storage(model: Model) -> Problem:
    return Problem(
        model.path,
        "storage",
        "the PDDL export cannot say storage capacities (R13): occupation over time is no "
        "precedence of the task",
        "plan this model with rplanes solve, or export it without its storage key",
    )


def pddl_task(
    model: Model,
    goals: Sequence[Goal],
    *,
    serial: bool = False,
    first_choice: bool = False,
    time_scale: int = TIME_SCALE,
) -> PddlTask:
    """Resolve `goals` on `model` and derive their jobs (from the default start state).

    A primitive of `d` ticks lasts `d * time_scale` in the PDDL.
    """
    if time_scale < 1:
        raise ValueError("time_scale must be a positive integer")
    refuse_unexpressed(model)
    resolved = resolve_goals(model, goals)
    graph = build_task_graph(build_facts(model, resolved), first_choice)
    start = default_start(model)
    places = {*start.arm_place.values(), graph.rack, *(j.place for j in graph.jobs.values())}
    tools = {*model.robot.tools, *model.robot.bare.values()}
    return PddlTask(
        model=model,
        goals=tuple(resolved),
        graph=graph,
        serial=serial,
        first_choice=first_choice,
        jobs=tuple(sorted(graph.jobs)),
        places=tuple(sorted(places)),
        parts=tuple(sorted({j.part for j in graph.jobs.values()})),
        tools=tuple(sorted(tools)),
        time_scale=time_scale,
    )


def _and(parts: Iterable[str], indent: str) -> str:
    items = list(parts)
    if not items:
        return "()"
    sep = "\n" + indent + "     "
    return "(and " + sep.join(items) + ")"


def _serial(task: PddlTask) -> tuple[list[str], list[str]]:
    """Return the condition and effects that make a primitive the robot's only one."""
    if not task.serial:
        return [], []
    return [f"(at start (robot-free {ROBOT}))"], [
        f"(at start (not (robot-free {ROBOT})))",
        f"(at end (robot-free {ROBOT}))",
    ]


def _action(
    task: PddlTask, name: str, params: str, ticks: int, cond: list[str], eff: list[str]
) -> str:
    ind = "    "
    return (
        f"  (:durative-action {name}\n"
        f"   :parameters ({params})\n"
        f"   :duration (= ?duration {ticks * task.time_scale})\n"
        f"   :condition {_and(cond, ind)}\n"
        f"   :effect {_and(eff, ind)})\n"
    )


def _job_action(task: PddlTask, i: int) -> str:
    s = task.jobs[i]
    job: Job = task.graph.jobs[s]
    me, place, part = task.job_object(i), encode("pl", job.place), encode("pt", job.part)
    index = {t: n for n, t in enumerate(task.jobs)}
    puts = set(task.graph.carry.values())
    sc, se = _serial(task)
    cond = [
        f"(at start (may-do ?a {me} ?t))",
        f"(at start (todo {me}))",
        "(at start (idle ?a))",
        "(at start (holds ?a ?t))",
        f"(at start (at ?a {place}))",
        f"(at start (place-free {place}))",
        f"(at start (part-free {part}))",
        f"(at start (carrying ?a {part}))" if s in puts else "(at start (hand-free ?a))",
        *sc,
    ]
    before = sorted(index[a] for a, b in task.graph.prec if b == s)
    cond += [f"(at start (done {task.job_object(n)}))" for n in before]
    eff = [
        f"(at start (not (todo {me})))",
        "(at start (not (idle ?a)))",
        f"(at start (not (place-free {place})))",
        f"(at start (not (part-free {part})))",
        *se,
        f"(at end (done {me}))",
        "(at end (idle ?a))",
        f"(at end (place-free {place}))",
        f"(at end (part-free {part}))",
    ]
    if s in task.graph.carry:
        eff += ["(at end (not (hand-free ?a)))", f"(at end (carrying ?a {part}))"]
    if s in puts:
        eff += [f"(at end (not (carrying ?a {part})))", "(at end (hand-free ?a))"]
    return _action(task, task.action_name(i), "?a - arm ?t - tool", job.duration, cond, eff)


def refuse_unexpressed(model: Model) -> None:
    """Raise ModelError naming each feature of `model` the PDDL export does not express.

    A tool per action is expressed (each job names the tool each arm needs); the
    domain has one move duration, a tool is one object, and no action hands over.
    """
    found = [_no_storage(model)] if model.storage else []  # every one at once, not the first
    robot = model.robot
    if robot.hand_over:
        found.append(_unexpressed(model, "robot.hand-over", "hand-over", "hand-over: false"))
    if robot.copies:
        found.append(_unexpressed(model, "robot.tools", "tool copies", "one copy of each tool"))
    move = model.durations.get("move", 1)
    if any(t != move for t in model.travel.values()) or (model.durations.get(TRAVEL, move) != move):
        found.append(
            _unexpressed(model, "travel", "sites and travel", "the same ticks for every move")
        )
    if found:
        raise ModelError(found)


def _unexpressed(model: Model, key: str, feature: str, instead: str) -> Problem:
    return Problem(
        model.path,
        key,
        f"the PDDL export does not express {feature} (its domain has one move duration, "
        "one object per tool and no hand-over action)",
        f"solve with rplanes, or export a copy of the model with {instead}",
    )


def domain_text(task: PddlTask) -> str:
    """Return the PDDL 2.1 domain of `task`: its places, parts and jobs are constants."""
    g = task.graph
    rack = encode("pl", g.rack)
    sc, se = _serial(task)
    move = _action(
        task,
        "move",
        "?a - arm ?from - place ?to - place",
        g.move_ticks,
        ["(at start (idle ?a))", "(at start (armed ?a))", "(at start (at ?a ?from))", *sc],
        [
            "(at start (not (idle ?a)))",
            "(at start (not (at ?a ?from)))",
            *se,
            "(at end (at ?a ?to))",
            "(at end (idle ?a))",
        ],
    )
    release = _action(
        task,
        "release",
        "?a - arm ?t - tool",
        g.release_ticks,
        [
            "(at start (idle ?a))",
            "(at start (holds ?a ?t))",
            "(at start (hand-free ?a))",
            f"(at start (at ?a {rack}))",
            f"(at start (place-free {rack}))",
            *sc,
        ],
        [
            "(at start (not (idle ?a)))",
            f"(at start (not (place-free {rack})))",
            *se,
            "(at end (not (holds ?a ?t)))",
            "(at end (not (armed ?a)))",
            "(at end (empty ?a))",
            "(at end (in-rack ?t))",
            "(at end (idle ?a))",
            f"(at end (place-free {rack}))",
        ],
    )
    acquire = _action(
        task,
        "acquire",
        "?a - arm ?t - tool",
        g.acquire_ticks,
        [
            "(at start (idle ?a))",
            "(at start (empty ?a))",
            "(at start (may-hold ?a ?t))",
            "(at start (in-rack ?t))",
            f"(at start (at ?a {rack}))",
            f"(at start (place-free {rack}))",
            *sc,
        ],
        [
            "(at start (not (idle ?a)))",
            "(at start (not (in-rack ?t)))",
            f"(at start (not (place-free {rack})))",
            *se,
            "(at end (not (empty ?a)))",
            "(at end (holds ?a ?t))",
            "(at end (armed ?a))",
            "(at end (idle ?a))",
            f"(at end (place-free {rack}))",
        ],
    )
    places = " ".join(encode("pl", p) for p in task.places)
    parts = " ".join(encode("pt", p) for p in task.parts)
    jobs = " ".join(task.job_object(i) for i in range(len(task.jobs)))
    robot = f"\n    {ROBOT} - robot" if task.serial else ""
    predicates = (
        "(at ?a - arm ?p - place) (idle ?a - arm) (armed ?a - arm) (empty ?a - arm)\n"
        "    (holds ?a - arm ?t - tool) (in-rack ?t - tool) (may-hold ?a - arm ?t - tool)\n"
        "    (hand-free ?a - arm) (carrying ?a - arm ?x - part)\n"
        "    (place-free ?p - place) (part-free ?x - part)\n"
        "    (todo ?j - job) (done ?j - job) (may-do ?a - arm ?j - job ?t - tool)"
        + ("\n    (robot-free ?r - robot)" if task.serial else "")
    )
    head = _header(task)
    types = "arm place tool part job" + (" robot" if task.serial else "")
    text = (
        f"{head}(define (domain {_domain_name(task)})\n"
        "  (:requirements :strips :typing :durative-actions)\n"
        f"  (:types {types})\n"
        f"  (:constants\n    {places} - place\n    {parts} - part\n    {jobs} - job{robot})\n"
        f"  (:predicates\n    {predicates})\n"
        f"{move}{release}{acquire}"
        + "".join(_job_action(task, i) for i in range(len(task.jobs)))
        + ")\n"
    )
    return text


def problem_text(task: PddlTask) -> str:
    """Return the PDDL problem of `task`: the default start state and the end state."""
    model, g = task.model, task.graph
    start = default_start(model)
    arms = [encode("arm", a) for a in model.robot.arms]
    init: list[str] = []
    for arm in model.robot.arms:
        a = encode("arm", arm)
        init += [
            f"(at {a} {encode('pl', start.arm_place[arm])})",
            f"(idle {a})",
            f"(hand-free {a})",
        ]
        held = start.arm_tool[arm]
        if held is None:
            init.append(f"(empty {a})")
        else:
            init += [f"(armed {a})", f"(holds {a} {encode('tl', held)})"]
        for tool in task.tools:
            owner = model.robot.owner_of_bare(tool)
            if owner is None or owner == arm:
                init.append(f"(may-hold {a} {encode('tl', tool)})")
    held_tools = {t for t in start.arm_tool.values() if t is not None}
    init += [f"(in-rack {encode('tl', t)})" for t in task.tools if t not in held_tools]
    init += [f"(place-free {encode('pl', p)})" for p in task.places]
    init += [f"(part-free {encode('pt', p)})" for p in task.parts]
    for i, s in enumerate(task.jobs):
        job = g.jobs[s]
        init.append(f"(todo {task.job_object(i)})")
        for arm in sorted(job.ranks, key=lambda a: job.ranks[a]):
            init.append(
                f"(may-do {encode('arm', arm)} {task.job_object(i)} {encode('tl', job.tools[arm])})"
            )
    if task.serial:
        init.append(f"(robot-free {ROBOT})")
    goal = [f"(done {task.job_object(i)})" for i in range(len(task.jobs))]
    goal += [f"(armed {a})" for a in arms]
    tools = " ".join(encode("tl", t) for t in task.tools)
    sep = "\n    "
    return (
        f"{_header(task)}(define (problem {_domain_name(task)}-task)\n"
        f"  (:domain {_domain_name(task)})\n"
        f"  (:objects\n    {' '.join(arms)} - arm\n    {tools} - tool)\n"
        f"  (:init\n    {sep.join(init)})\n"
        f"  (:goal (and\n    {sep.join(goal)}))\n"
        "  (:metric minimize (total-time)))\n"
    )


def _domain_name(task: PddlTask) -> str:
    return encode("rplanes", task.model.name)


def _header(task: PddlTask) -> str:
    goals = "; ".join(
        " ".join(w for w in (g.script, g.target, g.replacement) if w) for g in task.goals
    )
    modes = [m for m, on in (("serial", task.serial), ("first-choice", task.first_choice)) if on]
    lines = [
        f"model {task.model.name!a}, goals: {goals!a}",
        f"modes: {', '.join(modes) or 'parallel'}; {len(task.jobs)} jobs; "
        f"{task.time_scale} time units a tick",
        "written by `rplanes pddl`; read a plan back with `rplanes pddl-plan`",
    ]
    # ascii(): a name can bring neither a line break nor a non-ASCII byte into a comment
    return "".join(f"; {line}\n" for line in lines)


def write_pddl(task: PddlTask, out: str | Path) -> tuple[Path, Path]:
    """Write `domain.pddl` and `problem.pddl` of `task` into folder `out`; return their paths."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    domain.write_text(domain_text(task), encoding="utf-8")
    problem.write_text(problem_text(task), encoding="utf-8")
    return domain, problem
