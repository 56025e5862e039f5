"""The list scheduler's other improvers, which bench/list_quality.py compares with its search.

`rplanes.quick.list_search.improve_search` is the one the planner runs; these
are the first method (independent randomised passes from the first priority
rules) and the search with another score. Each is an `Improver` for
`improve_list_plan(..., improver=...)`.
"""

from __future__ import annotations

from collections.abc import Callable

from rplanes.plan import Step
from rplanes.quick.list_schedule import ListScheduler, makespan_of, noisy_rule
from rplanes.quick.list_search import Improver, More, Task, improve_search

# The rules of the first list scheduler, before "start-finish".
FIRST_RULES = ("start", "finish")


def improve_noisy(
    task: Task, best: list[Step], more: More, progress: Callable[[int], None], seed: int
) -> tuple[list[Step], int]:
    """Independent passes with perturbed tails, the best kept."""
    done = 0
    while more(done, makespan_of(best)):
        steps = task.scheduler(noisy_rule(1000 + seed + done)).run()
        done += 1
        if makespan_of(steps) < makespan_of(best):
            best = steps
            progress(makespan_of(best))
    return best, done


def balanced_score(s: ListScheduler) -> tuple[int, int]:
    """Makespan first; then the earliest arm's finish, latest first: work off the last arm."""
    return (s.makespan(), -min(a.free for a in s.state.arms.values()))


def improve_balance(
    task: Task, best: list[Step], more: More, progress: Callable[[int], None], seed: int
) -> tuple[list[Step], int]:
    """The search with `balanced_score` as its score."""
    return improve_search(task, best, more, progress, seed, score=balanced_score)


IMPROVERS: dict[str, Improver] = {
    "balance": improve_balance,
    "noisy": improve_noisy,
    "search": improve_search,
}
