"""The list scheduler's search: from a plan, shorter plans by changing its sequence.

A list-scheduled plan is rebuilt by replaying its *sequence*, the (job, arm)
pairs in the order they were placed (rplanes.quick.list_schedule).
`improve_list_plan` searches over sequences (iterated greedy): it rebuilds a
random segment greedily with perturbed priorities, or shifts one pair, or
hands one to the other arm, replays the result and keeps it when it is not
worse. With the same seed and number of passes it gives the same plan; a time
limit only decides how many passes run.
"""

from __future__ import annotations

import functools
import random
import time
from collections.abc import Callable
from dataclasses import dataclass

from rplanes.bounds.compute import Bounds
from rplanes.decode.replay import plan_starts
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Model, StartState
from rplanes.plan import Plan, Step
from rplanes.quick.list_schedule import (
    RULES,
    Item,
    ListScheduler,
    Numbered,
    Rule,
    makespan_of,
    noisy_rule,
)
from rplanes.stopping import watching

__all__ = [
    "Budget",
    "Improver",
    "More",
    "Task",
    "improve_list_plan",
    "improve_search",
    "summed_score",
]


@dataclass(frozen=True)
class Task:
    """What every scheduler of one search shares: the task, its bounds and start state."""

    model: Model
    graph: TaskGraph
    bounds: Bounds
    start: StartState

    @functools.cached_property
    def numbered(self) -> Numbered:
        """The jobs numbered for the schedulers, made on first use and shared by all."""
        return Numbered.of(self.graph, self.bounds)

    def scheduler(self, rule: Rule = RULES["start"]) -> ListScheduler:
        """Return an empty scheduler of the task, placing by `rule`."""
        return ListScheduler(self.model, self.graph, self.bounds, self.start, rule, self.numbered)


@dataclass(frozen=True)
class Budget:
    """How long `improve_list_plan` searches: `seconds` on `clock`, or `passes` passes.

    `stop()` ends it between passes; so does a plan at the lower bound.
    """

    seconds: float = 0.0
    passes: int | None = None  # if given, counts instead of `seconds`
    stop: Callable[[], bool] = lambda: False
    # a benchmark on a shared machine may pass `time.process_time`
    clock: Callable[[], float] = time.perf_counter


More = Callable[[int, int], bool]  # (passes done, best makespan) -> run another pass?
# (task, plan to start from, more, progress, seed) -> (best plan, passes run)
Improver = Callable[[Task, list[Step], More, Callable[[int], None], int], tuple[list[Step], int]]


def improve_search(
    task: Task,
    best: list[Step],
    more: More,
    progress: Callable[[int], None],
    seed: int,
    score: Callable[[ListScheduler], tuple[int, int]] | None = None,
) -> tuple[list[Step], int]:
    """Iterated greedy over sequences, from `best` replayed; see the module docstring."""
    _score = score or summed_score
    rng = random.Random(seed)
    current = _replayed(task, best)
    done = 0
    while more(done, min(makespan_of(best), current.makespan())):
        trial = _neighbour(task, current, rng)
        done += 1
        if trial is not None and _score(trial) <= _score(current):
            current = trial
            if current.makespan() < makespan_of(best):
                best = current.steps()
                progress(makespan_of(best))
    return best, done


def summed_score(s: ListScheduler) -> tuple[int, int]:
    """Makespan first; then the arms' summed finish, which leads towards a balanced plan."""
    return (s.makespan(), sum(a.free for a in s.state.arms.values()))


def _replayed(task: Task, steps: list[Step]) -> ListScheduler:
    """Return `steps` as a schedule to search from: its jobs replayed in start order."""
    s = task.scheduler()
    starts = plan_starts(Plan(task.model.name, [], list(steps)), task.graph)
    items: list[Item] = []
    for atom in starts:
        arm, job, _ = atom.arguments
        n = s.number.get(job)
        if n is not None and n not in s.puts:
            items.append((n, arm.string))
    s.follow(items)
    return s


# How the search changes a sequence: the share of segment rebuilds and of
# shifts (the rest hand a pair to the other arm), the longest segment, the
# farthest shift.
SEGMENT_SHARE = 0.5
SHIFT_SHARE = 0.3
SEGMENT_MOST = 30
SHIFT_MOST = 8


def _neighbour(task: Task, current: ListScheduler, rng: random.Random) -> ListScheduler | None:
    """Return a schedule one random change away from `current`'s sequence.

    Return None for one that is sure to end later than `current`: its
    building stops there, which saves most of the time of a bad change.
    """
    limit = current.makespan()
    items = list(current.sequence)
    n = len(items)
    s = task.scheduler()
    pick = rng.random()
    if pick < SEGMENT_SHARE or n < 3:
        size = rng.randint(2, max(2, min(SEGMENT_MOST, n // 4)))
        a = rng.randrange(max(1, n - size + 1))
        s.repeat(current, a)
        rule = noisy_rule(rng.randrange(1 << 30))
        rebuilt = s.greedy(rule, {j for j, _ in items[a : a + size]}, limit)
        return s if rebuilt and s.follow(items[a + size :], limit) else None
    i = rng.randrange(n)
    if pick < SEGMENT_SHARE + SHIFT_SHARE:
        to = max(0, min(n - 1, i + rng.randint(-SHIFT_MOST, SHIFT_MOST)))
        items.insert(to, items.pop(i))
    else:
        to = i
        j, arm = items[i]
        others = [a for a in s.jobs[j].ranks if a != arm]
        if others:
            items[i] = (j, rng.choice(others))
    first = min(i, to)
    s.repeat(current, first)
    return s if s.follow(items[first:], limit) else None


def improve_list_plan(
    task: Task,
    best: list[Step],
    budget: Budget,
    progress: Callable[[int], None] = lambda makespan: None,
    seed: int = 0,
    improver: Improver = improve_search,
) -> tuple[list[Step], int]:
    """Improve `best` within `budget`; return the best plan and the passes run.

    For tasks too big to ground. `improver` is the search of the module
    docstring unless a benchmark passes another (bench/list_improvers.py). A
    pass that meets the lower bound (or `budget.stop()`) ends it. The same
    `seed` and number of passes give the same plan.
    """
    began = budget.clock()

    def more(done: int, makespan: int) -> bool:
        if makespan <= task.bounds.lower or budget.stop():
            return False
        if budget.passes is not None:
            return done < budget.passes
        return budget.clock() - began < budget.seconds

    # A pass is not cut short (that would lose the best plan): `stop()` ends the search
    # between passes, each a fraction of a second, so the checkpoints are off here.
    with watching(None):
        return improver(task, best, more, progress, seed)
