"""A quick serial plan: one primitive at a time, each job as soon as it may go.

It is valid in every mode (serial plans are valid parallel plans), so its
makespan is the horizon of the fixed-horizon formulation and the plan shown
when the solver finds nothing better in time.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from clingo import Symbol

from rplanes.bounds.compute import Bounds
from rplanes.decode.steps import HandOver, Move, ToolChange, step_of
from rplanes.errors import NoPlanError
from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import PUTS, Model, StartState
from rplanes.plan import Step
from rplanes.quick.storage import storage_safe


@dataclass
class _World:
    model: Model
    graph: TaskGraph
    place: dict[str, str]
    tool: dict[str, str | None]
    clock: int = 0
    steps: list[Step] = field(default_factory=list)

    def _emit(self, arm: str, what: Job | Move | ToolChange, ticks: int) -> None:
        self.steps.append(step_of(what, arm, self.clock, self.clock + ticks))
        self.clock += ticks

    def go(self, arm: str, place: str) -> None:
        if self.place[arm] != place:
            self._emit(arm, Move(place), self.graph.move_length(self.place[arm], place))
            self.place[arm] = place

    def change(self, arm: str, tool: str) -> None:
        rack = self.graph.rack
        self.go(arm, rack)
        held = self.tool[arm]
        if held is not None:
            self._emit(arm, ToolChange("release", held, rack), self.graph.release_ticks)
        self._emit(arm, ToolChange("acquire", tool, rack), self.graph.acquire_ticks)
        self.tool[arm] = tool

    def do(self, arm: str, job: Job) -> None:
        need = job.tools[arm]
        if self.tool[arm] != need:
            holders = [a for a, held in self.tool.items() if a != arm and held == need]
            if len(holders) >= self.graph.copies.get(need, 1):  # no copy left in the rack
                other = holders[0]  # it must give one back first
                self.change(other, self.model.robot.bare_of(other))
            self.change(arm, need)
        self.go(arm, job.place)
        self._emit(arm, job, job.duration)

    def hand_over(self, giver: str, taker: str, part: str, put: Job) -> None:
        """Pass `part` from `giver` to `taker` where the giver is, the taker holding the
        put's tool (R12); the giver, carrying, changes no tool."""
        need = put.tools[taker]
        if self.tool[taker] != need:
            copies = self.graph.copies.get(need, 1)
            holders = [a for a, held in self.tool.items() if a != taker and held == need]
            if giver in holders and copies < 2:
                raise NoPlanError(
                    f"the quick plan cannot hand {part} over: {giver} holds its {need}",
                    proven=False,
                )
            for other in holders:
                if other != giver and len(holders) >= copies:
                    self.change(other, self.model.robot.bare_of(other))
            self.change(taker, need)
        place = self.place[giver]
        self.go(taker, place)
        what = HandOver(part, place, taker)
        self.steps.append(step_of(what, giver, self.clock, self.clock + self.graph.hand_ticks))
        self.clock += self.graph.hand_ticks
        self.place[taker] = place


def greedy_plan(model: Model, graph: TaskGraph, bounds: Bounds, start: StartState) -> list[Step]:
    """Return a valid serial plan for the jobs of `graph`.

    A part an arm carries at a mid-work start is set down by that arm, which does
    nothing else first (R7): until then every other job goes to another arm, which
    may not take the tool the carrying arm holds. When none may, NoPlanError.
    """
    graph = storage_safe(model, graph, start)  # R13 as precedences
    world = _World(model, graph, dict(start.arm_place), dict(start.arm_tool))
    preds = graph.preds()
    puts = set(graph.carry.values())
    done: set[Symbol] = set()
    rank = {j: i for i, j in enumerate(bounds.order)}
    # arm -> the put that sets down what it carries at the start
    pending = {
        arm: put
        for arm, part in sorted(start.carrying.items())
        if (put := _first_put(graph, part)) is not None
    }

    def arm_for(j: Symbol) -> str | None:
        """Return the arm to do job `j`: its best-ranked arm that carries nothing and
        needs no tool a carrying arm holds, or None; for a take, one that may also do
        its put with the same tool (it cannot change tools carrying) if any."""
        job = graph.jobs[j]
        held = {world.tool[a] for a in pending}
        free = [
            a
            for a in job.ranks
            if a not in pending and (world.tool[a] == job.tools[a] or job.tools[a] not in held)
        ]
        put = graph.carry.get(j)
        both = [a for a in free if put is None or _carries_to(graph, j, put, a)]
        return min(both or free, key=lambda a: job.ranks[a]) if free else None

    def ready(j: Symbol) -> bool:
        if j in done or j in puts or j in pending.values():
            return False
        if not all(p in done for p in preds.get(j, [])):
            return False
        put = graph.carry.get(j)
        return put is None or all(p in done or p == j for p in preds.get(put, []))

    def cost(j: Symbol) -> tuple[int, int, int, int]:
        job = graph.jobs[j]
        arm = arm_for(j)
        assert arm is not None
        return (
            int(world.tool[arm] != job.tools[arm]),
            int(world.place[arm] != job.place),
            bounds.earliest[j],
            rank[j],
        )

    while len(done) < len(graph.jobs):
        # a part already in an arm's hand is set down first, by that arm, once it may go
        down = [
            (arm, put)
            for arm, put in pending.items()
            if all(p in done for p in preds.get(put, []))
            and arm in graph.jobs[put].ranks
            and world.tool[arm] == graph.jobs[put].tools[arm]  # no tool change carrying
        ]
        if down:
            arm, put = down[0]
            world.do(arm, graph.jobs[put])
            done.add(put)
            del pending[arm]
            continue
        handed = [  # a part its arm cannot set down: handed over first (R12)
            (arm, put)
            for arm, put in pending.items()
            if graph.hand_over and all(p in done for p in preds.get(put, []))
        ]
        if handed:
            _hand_down(world, graph, *handed[0], done, pending)
            continue
        candidates = [j for j in graph.jobs if ready(j) and arm_for(j) is not None]
        if not candidates:
            raise NoPlanError("the quick plan found no job it could start next", proven=False)
        j = min(candidates, key=cost)
        job = graph.jobs[j]
        doer = arm_for(j)
        assert doer is not None
        world.do(doer, job)
        done.add(j)
        put = graph.carry.get(j)
        if put is not None:
            world.do(_carrier(world, graph, j, put, doer), graph.jobs[put])
            done.add(put)
    for arm, held in sorted(world.tool.items()):  # every working arm ends holding a tool (R2)
        if held is None and arm not in start.lost:
            world.change(arm, model.robot.bare_of(arm))
    return world.steps


def _hand_down(
    world: _World,
    graph: TaskGraph,
    arm: str,
    put: Symbol,
    done: set[Symbol],
    pending: dict[str, Symbol],
) -> None:
    """Hand the part `arm` carries over to another arm, which sets it down with `put`."""
    taker = _taker(graph, put, arm)
    world.hand_over(arm, taker, graph.jobs[put].part, graph.jobs[put])
    world.do(taker, graph.jobs[put])
    done.add(put)
    del pending[arm]


def _carrier(world: _World, graph: TaskGraph, take: Symbol, put: Symbol, doer: str) -> str:
    """Return the arm that does `put` after `doer` did `take`: `doer`, or the arm it hands
    the part over to when it may not set it down with the tool it holds (R7, R12)."""
    if _carries_to(graph, take, put, doer):
        return doer
    part = graph.jobs[take].part
    if not graph.hand_over or not [a for a in graph.jobs[put].ranks if a != doer]:
        raise NoPlanError(
            f"no arm may both take {part} and set it down with the tool it "
            "holds, and the robot does not hand over (R7)",
            proven=False,
        )
    taker = _taker(graph, put, doer)
    world.hand_over(doer, taker, part, graph.jobs[put])
    return taker


def _carries_to(graph: TaskGraph, take: Symbol, put: Symbol, arm: str) -> bool:
    """Return whether `arm` may do the take and its put with one tool (none changes carrying)."""
    return arm in graph.jobs[put].ranks and (
        graph.jobs[take].tools.get(arm) == graph.jobs[put].tools.get(arm)
    )


def _taker(graph: TaskGraph, put: Symbol, giver: str) -> str:
    """Return the arm a part is handed to for `put`: its best-ranked other arm."""
    ranks = graph.jobs[put].ranks
    others = [a for a in ranks if a != giver]
    if not others:
        raise NoPlanError("no other arm may set the part down", proven=False)
    return min(others, key=lambda a: ranks[a])


def _first_put(graph: TaskGraph, part: str) -> Symbol | None:
    """Return the first act still to do on `part` when it sets the part down, else None."""
    acts = [j for j, job in graph.jobs.items() if job.part == part and job.kind == "act"]
    if not acts:
        return None
    first = min(acts, key=lambda j: j.arguments[1].number)
    return first if graph.jobs[first].action in PUTS else None
