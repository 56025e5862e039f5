"""A quick two-arm plan by list scheduling: the upper bound and the first plan shown.

The jobs go out one at a time, each to the arm that can start it soonest, and
each arm's timeline only grows at its end (no primitive is slid in before one
already placed on that arm). Around each job the arm gets what it needs: a
tool change at the rack (if the other arm holds the tool, that arm gives it
back first), the move to the job's place, and for a take its carried put right
after. Every rule a plan obeys is kept while placing: a primitive waits until
its place is free of the other arm's work (R4), its part is not being worked
on, its tool is in the rack and its predecessors have ended.

Several priority rules are tried and the shortest plan kept; the result is a
valid plan (the tests run it through the independent checker), so its makespan
bounds the optimum from above.

A schedule is also a *sequence*: the (job, arm) pairs in the order they were
placed. Replaying a sequence (each pair placed as soon as its job may go)
rebuilds the same plan; rplanes.quick.list_search searches over sequences.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

from clingo import Symbol

from rplanes.bounds.compute import Bounds
from rplanes.decode.steps import Move, ToolChange, step_of
from rplanes.errors import NoPlanError
from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import Model, StartState
from rplanes.plan import Step
from rplanes.quick.storage import storage_safe
from rplanes.stopping import checkpoint


@dataclass
class _Arm:
    """Where an arm's timeline ends: the tick it is free from, its place and tool."""

    free: int
    place: str
    tool: str | None

    def copy(self) -> _Arm:
        return _Arm(self.free, self.place, self.tool)


class _Prim(NamedTuple):
    """A primitive placed or tried; turned into a Step only for the plan returned.

    `what` is the job number of an act, unplug or plug, the tool of a release
    or acquire, and None for a move.
    """

    start: int
    end: int
    arm: str
    kind: str
    place: str
    what: int | str | None


@dataclass
class _State:
    """Everything placed so far."""

    arms: dict[str, _Arm]
    prims: list[_Prim] = field(default_factory=list)
    place_busy: dict[str, set[int]] = field(default_factory=dict)  # R4: someone acts there
    part_busy: dict[str, set[int]] = field(default_factory=dict)  # a part's one-by-one rule
    tool_back: dict[str, int] = field(default_factory=dict)  # tick a tool is back in the rack
    end: dict[int, int] = field(default_factory=dict)  # job number -> tick it ends


@dataclass
class _Trial:
    """The primitives one choice would add, not yet placed."""

    prims: list[_Prim]
    arms: dict[str, _Arm]
    act_start: int
    finish: int
    ends: dict[int, int]
    tools_back: dict[str, int]


# A rule ranks the choices (arm, job, trial) that could go next; the least goes.
# Its first key is never less than the trial's act start (`_place_one` skips
# the trials that could not start soon enough to win).
Rule = Callable[["Choice"], tuple[int, ...]]

# One placed decision: a job (a take stands for its carried put too) and its arm.
Item = tuple[int, str]


@dataclass(frozen=True)
class Choice:
    arm: str
    job: int  # the job's number: its place in the bounds' topological order
    trial: _Trial
    tail: int
    rank: int
    order: int


def _by_start(c: Choice) -> tuple[int, ...]:
    return (c.trial.act_start, -c.tail, c.rank, c.order)


def _by_finish(c: Choice) -> tuple[int, ...]:
    return (c.trial.finish, -c.tail, c.rank, c.order)


def _by_start_then_finish(c: Choice) -> tuple[int, ...]:
    # of the jobs that start as soon, the one done soonest: no tool change, a near put
    return (c.trial.act_start, c.trial.finish, -c.tail, c.rank, c.order)


RULES: dict[str, Rule] = {
    "start": _by_start,
    "finish": _by_finish,
    "start-finish": _by_start_then_finish,
}


class _Placer:
    """Find the earliest ticks for primitives against the placed plan plus a trial's own."""

    def __init__(self, state: _State) -> None:
        self.state = state
        self.extra_place: dict[str, set[int]] = {}
        self.extra_part: dict[str, set[int]] = {}

    def slot(self, at: int, ticks: int, place: str, part: str | None) -> int:
        """Return the first tick from `at` with `place` (and `part`) free for `ticks`."""
        empty: set[int] = set()
        busy = [
            self.state.place_busy.get(place, empty),
            self.extra_place.get(place, empty),
        ]
        if part is not None:
            busy += [self.state.part_busy.get(part, empty), self.extra_part.get(part, empty)]
        busy = [b for b in busy if b]
        t = at
        while busy and any(u in b for u in range(t, t + ticks) for b in busy):
            t += 1
        return t

    def take(self, start: int, ticks: int, place: str, part: str | None) -> None:
        span = range(start, start + ticks)
        self.extra_place.setdefault(place, set()).update(span)
        if part is not None:
            self.extra_part.setdefault(part, set()).update(span)


@dataclass(frozen=True)
class Numbered:
    """A task's jobs by number (their place in the bounds' topological order).

    Clingo symbols hash slowly, and the scheduler looks jobs up a great many
    times; the search builds many schedulers of one task, so this is made once.
    """

    symbols: list[Symbol]
    number: dict[Symbol, int]
    jobs: list[Job]
    preds: list[list[int]]
    succs: list[list[int]]
    carry: dict[int, int]  # take -> its put
    puts: frozenset[int]
    tail: list[int]

    @classmethod
    def of(cls, graph: TaskGraph, bounds: Bounds) -> Numbered:
        symbols = list(bounds.order)
        number = {j: n for n, j in enumerate(symbols)}
        preds, succs = graph.preds(), graph.succs()
        carry = {number[a]: number[b] for a, b in graph.carry.items()}
        return cls(
            symbols,
            number,
            [graph.jobs[j] for j in symbols],
            [[number[p] for p in preds.get(j, [])] for j in symbols],
            [[number[x] for x in succs.get(j, [])] for j in symbols],
            carry,
            frozenset(carry.values()),
            [bounds.tail[j] for j in symbols],
        )


class ListScheduler:
    """Build one plan with one priority rule, or by replaying a sequence."""

    def __init__(
        self,
        model: Model,
        graph: TaskGraph,
        bounds: Bounds,
        start: StartState,
        rule: Rule,
        numbered: Numbered | None = None,
    ) -> None:
        self.model = model
        self.graph = graph
        self.bounds = bounds
        self.rule = rule
        self.numbered = numbered or Numbered.of(graph, bounds)
        self.number = self.numbered.number
        self.jobs = self.numbered.jobs
        self.preds = self.numbered.preds
        self.succs = self.numbered.succs
        self.carry = self.numbered.carry
        self.puts = self.numbered.puts
        self.tail = self.numbered.tail
        self.waiting = [len(p) for p in self.preds]  # predecessors not yet placed
        self.ready = {n for n, w in enumerate(self.waiting) if w == 0 and n not in self.puts}
        arms = {a: _Arm(0, start.arm_place[a], start.arm_tool[a]) for a in start.arm_place}
        self.state = _State(arms)
        self.holder: dict[str, str] = {t: a for a, t in start.arm_tool.items() if t is not None}
        # tools with a copy for every arm: no arm waits for one, nor gives one up (R2)
        self.plenty = {t for t, k in graph.copies.items() if k >= len(start.arm_place)}
        self.sequence: list[Item] = []  # what was placed, in order
        self.placed: list[_Trial] = []  # and how, so a prefix can be placed again at once

    # -- building a trial -------------------------------------------------

    def _change(
        self,
        trial: _Trial,
        placer: _Placer,
        arm: str,
        tool: str,
        holder: dict[str, str],
    ) -> None:
        """Append to `trial` what `arm` does to hold `tool`: to the rack, release, acquire."""
        g = self.graph
        me = trial.arms[arm]
        t = me.free
        if me.place != g.rack:
            move = g.move_length(me.place, g.rack)
            trial.prims.append(_Prim(t, t + move, arm, "move", g.rack, None))
            t += move
            me.place = g.rack
        if me.tool is not None:
            held = me.tool
            s = placer.slot(t, g.release_ticks, g.rack, None)
            trial.prims.append(_Prim(s, s + g.release_ticks, arm, "release", g.rack, held))
            placer.take(s, g.release_ticks, g.rack, None)
            t = s + g.release_ticks
            trial.tools_back[held] = t
            holder.pop(held, None)
            me.tool = None
        back = (
            0
            if tool in self.plenty
            else trial.tools_back.get(tool, self.state.tool_back.get(tool, 0))
        )
        s = placer.slot(max(t, back), g.acquire_ticks, g.rack, None)
        trial.prims.append(_Prim(s, s + g.acquire_ticks, arm, "acquire", g.rack, tool))
        placer.take(s, g.acquire_ticks, g.rack, None)
        me.free = s + g.acquire_ticks
        me.tool = tool
        holder[tool] = arm

    def _act(self, trial: _Trial, placer: _Placer, arm: str, j: int, ready: int) -> int:
        """Append the move (if any) and job `j` itself; return the job's start."""
        job = self.jobs[j]
        me = trial.arms[arm]
        move = self.graph.move_length(me.place, job.place) if me.place != job.place else 0
        s = placer.slot(max(me.free + move, ready), job.duration, job.place, job.part)
        if move:
            trial.prims.append(_Prim(s - move, s, arm, "move", job.place, None))
        trial.prims.append(_Prim(s, s + job.duration, arm, job.kind, job.place, j))
        placer.take(s, job.duration, job.place, job.part)
        me.free = s + job.duration
        me.place = job.place
        return s

    def _ready(self, j: int, trial: _Trial) -> int:
        end = self.state.end
        return max((trial.ends[p] if p in trial.ends else end[p] for p in self.preds[j]), default=0)

    def trial(self, arm: str, j: int) -> _Trial | None:
        """Return what doing job `j` (and its carried put) with `arm` adds, or None."""
        jobs = self.jobs
        job = jobs[j]
        if arm not in job.ranks:
            return None
        arms = {a: s.copy() for a, s in self.state.arms.items()}
        trial = _Trial([], arms, 0, 0, {}, {})
        placer = _Placer(self.state)
        holder = dict(self.holder)
        for current in [j] + ([self.carry[j]] if j in self.carry else []):
            need = jobs[current].tools[arm]
            if arms[arm].tool != need:
                if current != j:  # an arm carrying a part cannot change tools
                    return None
                other = None if need in self.plenty else holder.get(need)
                if other is not None and other != arm:
                    bare = self.model.robot.bare_of(other)
                    if bare == need:
                        return None
                    self._change(trial, placer, other, bare, holder)
                self._change(trial, placer, arm, need, holder)
            s = self._act(trial, placer, arm, current, self._ready(current, trial))
            if current == j:
                trial.act_start = s
            trial.ends[current] = s + jobs[current].duration
        trial.finish = arms[arm].free
        return trial

    def _occupy(self, trial: _Trial) -> None:
        """Add a trial's primitives, and the ticks their places and parts are busy."""
        st, jobs = self.state, self.jobs
        for prim in trial.prims:
            st.prims.append(prim)
            if prim.kind == "move":
                continue
            span = range(prim.start, prim.end)
            st.place_busy.setdefault(prim.place, set()).update(span)
            if isinstance(prim.what, int):
                st.part_busy.setdefault(jobs[prim.what].part, set()).update(span)

    def commit(self, trial: _Trial, item: Item) -> None:
        st = self.state
        self._occupy(trial)
        st.arms = trial.arms
        st.end.update(trial.ends)
        for j in trial.ends:
            self.ready.discard(j)
            for x in self.succs[j]:
                self.waiting[x] -= 1
                if self.waiting[x] == 0 and x not in self.puts:
                    self.ready.add(x)
        st.tool_back.update(trial.tools_back)
        self.holder = {a.tool: name for name, a in st.arms.items() if a.tool is not None}
        self.sequence.append(item)
        self.placed.append(trial)

    def repeat(self, other: ListScheduler, count: int) -> None:
        """Place the first `count` choices of `other`, a scheduler of the same task.

        From the same start the same choices give the same primitives, so the
        trials are committed again without being worked out.
        """
        assert not self.sequence, "a prefix is repeated only into an empty schedule"
        if count == 0:
            return
        st = self.state
        succs, waiting = self.succs, self.waiting
        for trial in other.placed[:count]:  # commit's work, the ready set and holders once
            self._occupy(trial)
            st.end.update(trial.ends)
            st.tool_back.update(trial.tools_back)
            for j in trial.ends:
                for x in succs[j]:
                    waiting[x] -= 1
        st.arms = other.placed[count - 1].arms
        end = st.end
        self.ready = {
            n for n, w in enumerate(waiting) if w == 0 and n not in self.puts and n not in end
        }
        self.holder = {a.tool: name for name, a in st.arms.items() if a.tool is not None}
        self.sequence.extend(other.sequence[:count])
        self.placed.extend(other.placed[:count])

    # -- the loops ----------------------------------------------------------

    def _may_go(self, j: int) -> bool:
        """A ready take goes only when its put may follow at once: the put waits for it alone."""
        if j not in self.ready:
            return False
        put = self.carry.get(j)
        return put is None or self.waiting[put] == 1

    def _candidates(self) -> Iterable[int]:
        return (j for j in sorted(self.ready) if self._may_go(j))

    def _place_one(self, rule: Rule, among: set[int] | None) -> None:
        """Place the best choice by `rule` (of the jobs `among`, if given)."""
        best: Choice | None = None
        best_key: tuple[int, ...] = ()
        arms = self.state.arms
        move = self.graph.move_length
        for j in self._candidates():
            if among is not None and j not in among:
                continue
            job = self.jobs[j]
            ready = max((self.state.end[p] for p in self.preds[j]), default=0)
            for arm, rank in job.ranks.items():
                me = arms[arm]
                trip = move(me.place, job.place) if me.place != job.place else 0
                soonest = max(ready, me.free + trip)
                if best is not None and soonest > best_key[0]:
                    continue  # it starts no sooner than that: its key is worse
                trial = self.trial(arm, j)
                if trial is None:
                    continue
                choice = Choice(arm, j, trial, self.tail[j], rank, j)
                key = rule(choice)
                if best is None or key < best_key:
                    best, best_key = choice, key
        if best is None:
            raise NoPlanError("the quick plan found no job it could start next", proven=False)
        self.commit(best.trial, (best.job, best.arm))

    def greedy(self, rule: Rule, among: set[int] | None = None, limit: int | None = None) -> bool:
        """Place jobs by `rule` until every job (of `among`, if given) is placed.

        Return False, unfinished, as soon as the plan ends after tick `limit`.
        """
        end = self.state.end
        left = [] if among is None else list(among)
        while len(end) < len(self.jobs) if among is None else any(j not in end for j in left):
            checkpoint()  # a caller's stop (rplanes.stopping), once per job placed
            self._place_one(rule, among)
            if limit is not None and self.makespan() > limit:
                return False
        return True

    def _arms_for(self, item: Item) -> list[str]:
        j, arm = item
        ranks = self.jobs[j].ranks
        return [arm, *sorted((a for a in ranks if a != arm), key=ranks.__getitem__)]

    def follow(self, items: Sequence[Item], limit: int | None = None) -> bool:
        """Place `items` in order, each the first of those left whose job may go.

        A pair whose arm cannot take it goes to another allowed arm; if none of
        those left may go, the rule places one, so any order ends in a plan.
        Return False, unfinished, as soon as the plan ends after tick `limit`.
        """
        left = [item for item in items if item[0] not in self.state.end]
        while left:
            for i, item in enumerate(left):
                if item[0] in self.state.end:
                    continue
                if not self._may_go(item[0]):
                    continue
                trial = next(
                    (t for a in self._arms_for(item) if (t := self.trial(a, item[0])) is not None),
                    None,
                )
                if trial is not None:
                    self.commit(trial, (item[0], trial.prims[-1].arm))
                    del left[i]
                    break
            else:
                self._place_one(self.rule, {j for j, _ in left})
                left = [item for item in left if item[0] not in self.state.end]
            if limit is not None and self.makespan() > limit:
                return False
        return True

    def run(self) -> list[Step]:
        self.greedy(self.rule)
        return self.steps()

    # -- results --------------------------------------------------------------

    def makespan(self) -> int:
        return max((a.free for a in self.state.arms.values()), default=0)

    def steps(self) -> list[Step]:
        """Return the placed primitives as plan steps, by start then arm."""
        out = [self._step(p) for p in self.state.prims]
        return sorted(out, key=lambda s: (s.start, s.arm))

    def _step(self, p: _Prim) -> Step:
        if p.kind == "move":
            return step_of(Move(p.place), p.arm, p.start, p.end)
        if isinstance(p.what, str):
            return step_of(ToolChange(p.kind, p.what, p.place), p.arm, p.start, p.end)
        assert p.what is not None
        return step_of(self.jobs[p.what], p.arm, p.start, p.end)


def noisy_rule(seed: int) -> Rule:
    """Return the start rule with the tails scaled by a random factor in [0.7, 1.3).

    A job's factor depends on the seed and the job alone, not on which jobs
    were ranked before it (`_place_one` ranks only the choices that may win).
    """
    factors: dict[int, float] = {}

    def rule(c: Choice) -> tuple[int, ...]:
        f = factors.get(c.job)
        if f is None:
            f = factors[c.job] = random.Random(seed * 100_003 + c.job).uniform(0.7, 1.3)
        return (c.trial.act_start, -round(c.tail * f * 100), c.rank, c.order)

    return rule


def list_plan(
    model: Model,
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    tries: int = 8,
    seconds: float = 1.0,
    first_seed: int = 0,
    rules: Sequence[str] = tuple(RULES),
) -> list[Step]:
    """Return the shortest list-scheduled plan over the priority `rules` (names in RULES).

    After the fixed rules, up to `tries` passes with randomly perturbed
    priorities (seeded from `first_seed` on, so the result is repeatable for
    the same number of passes) run while `seconds` last; a pass that meets the
    lower bound ends the search.
    """
    best: list[Step] | None = None
    began = time.perf_counter()
    graph = storage_safe(model, graph, start)  # R13 as precedences
    numbered = Numbered.of(graph, bounds)
    fixed = [RULES[name] for name in rules]
    for i, rule in enumerate(fixed + [noisy_rule(first_seed + n) for n in range(tries)]):
        if i >= len(fixed) and time.perf_counter() - began > seconds:
            break
        steps = ListScheduler(model, graph, bounds, start, rule, numbered).run()
        if best is None or makespan_of(steps) < makespan_of(best):
            best = steps
        if makespan_of(best) <= bounds.lower:
            break
    assert best is not None
    return best


def makespan_of(steps: list[Step]) -> int:
    """Return the tick at which the last of `steps` ends."""
    return max((s.end for s in steps), default=0)
