"""The list scheduler's search: from a plan, shorter plans by changing its sequence.

A list-scheduled plan is rebuilt by replaying its *sequence*, the (job, arm)
pairs in the order they were placed (rplanes.quick.list_schedule). The searches
here change a sequence (rebuild a random segment greedily with perturbed
priorities, shift one pair, hand one to the other arm) and replay it; with
the same seed and number of passes they give the same plan.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass

from rplanes.bounds.compute import Bounds
from rplanes.decode.replay import plan_starts
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Model, StartState
from rplanes.plan import Plan, Step
from rplanes.quick.list_schedule import (
    Item,
    ListScheduler,
    Rule,
    _by_start,
    _makespan,
    _noisy,
    _Numbered,
)


@dataclass
class Task:
    """What every scheduler of one search shares; the numbered jobs are made on first use."""

    model: Model
    graph: TaskGraph
    bounds: Bounds
    start: StartState
    numbered: _Numbered | None = None

    def scheduler(self, rule: Rule = _by_start) -> ListScheduler:
        if self.numbered is None:
            self.numbered = _Numbered.of(self.graph, self.bounds)
        return ListScheduler(self.model, self.graph, self.bounds, self.start, rule, self.numbered)


More = Callable[[int, int], bool]  # (passes done, best makespan) -> run another pass?


def _improve_noisy(
    task: Task, best: list[Step], more: More, progress: Callable[[int], None], seed: int
) -> tuple[list[Step], int]:
    """Independent passes with perturbed tails, the best kept."""
    done = 0
    while more(done, _makespan(best)):
        steps = task.scheduler(_noisy(1000 + seed + done)).run()
        done += 1
        if _makespan(steps) < _makespan(best):
            best = steps
            progress(_makespan(best))
    return best, done


def _improve_search(
    task: Task,
    best: list[Step],
    more: More,
    progress: Callable[[int], None],
    seed: int,
    score: Callable[[ListScheduler], tuple[int, int]] | None = None,
) -> tuple[list[Step], int]:
    """Iterated greedy over sequences, from `best` replayed; see the module docstring."""
    _score = score or _summed
    rng = random.Random(seed)
    current = _replayed(task, best)
    done = 0
    while more(done, min(_makespan(best), current.makespan())):
        trial = _neighbour(task, current, rng)
        done += 1
        if trial is not None and _score(trial) <= _score(current):
            current = trial
            if current.makespan() < _makespan(best):
                best = current.steps()
                progress(_makespan(best))
    return best, done


def _balanced(s: ListScheduler) -> tuple[int, int]:
    """Makespan first; then the earliest arm's finish, latest first: work off the last arm."""
    return (s.makespan(), -min(a.free for a in s.state.arms.values()))


def _summed(s: ListScheduler) -> tuple[int, int]:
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
        rule = _noisy(rng.randrange(1 << 30))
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


def _improve_balance(
    task: Task, best: list[Step], more: More, progress: Callable[[int], None], seed: int
) -> tuple[list[Step], int]:
    """The search with `_balanced` as its score."""
    return _improve_search(task, best, more, progress, seed, score=_balanced)


IMPROVERS = {
    "balance": _improve_balance,
    "noisy": _improve_noisy,
    "search": _improve_search,
}
