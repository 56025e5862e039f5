"""The two-processor unit-time optimum against brute force, and as a bound."""

from __future__ import annotations

import random
from functools import cache

import pytest

from rplanes.bounds.two_arms import two_processor_optimum


def brute_optimum(lengths: list[int], edges: list[tuple[int, int]]) -> int:
    """Return the least makespan on two processors by search over the sets of done units."""
    units: list[tuple[int, int]] = [(b, i) for b, n in enumerate(lengths) for i in range(n)]
    number = {u: k for k, u in enumerate(units)}
    preds = [0] * len(units)
    for (b, i), k in number.items():
        if i:
            preds[k] |= 1 << number[(b, i - 1)]
    for a, b in edges:
        # b's first unit after a's last; empty blocks pass their predecessors on
        for head in _firsts(b, lengths, edges):
            for tail in _lasts(a, lengths, edges):
                preds[number[(head, 0)]] |= 1 << number[(tail, lengths[tail] - 1)]
    full = (1 << len(units)) - 1

    @cache
    def steps(done: int) -> int:
        if done == full:
            return 0
        ready = [k for k in range(len(units)) if not done >> k & 1 and preds[k] & ~done == 0]
        best = len(units)
        for x in range(len(ready)):
            for y in range(x, len(ready)):
                best = min(best, 1 + steps(done | 1 << ready[x] | 1 << ready[y]))
        return best

    return steps(0)


def _firsts(b: int, lengths: list[int], edges: list[tuple[int, int]]) -> set[int]:
    if lengths[b]:
        return {b}
    return {h for a, c in edges if a == b for h in _firsts(c, lengths, edges)}


def _lasts(a: int, lengths: list[int], edges: list[tuple[int, int]]) -> set[int]:
    if lengths[a]:
        return {a}
    return {t for p, c in edges if c == a for t in _lasts(p, lengths, edges)}


def random_dag(rng: random.Random) -> tuple[list[int], list[tuple[int, int]]]:
    n = rng.randint(1, 7)
    lengths = [rng.choice([0, 1, 1, 1, 2, 3]) for _ in range(n)]
    while sum(lengths) > 11:
        lengths[rng.randrange(n)] = 1
    density = rng.random()
    edges = [(a, b) for a in range(n) for b in range(a + 1, n) if rng.random() < density]
    return lengths, edges


@pytest.mark.parametrize("seed", range(300))
def test_optimum_matches_brute_force(seed: int) -> None:
    lengths, edges = random_dag(random.Random(seed))
    assert two_processor_optimum(lengths, edges) == brute_optimum(lengths, edges)


def test_unit_jobs_where_a_greedy_order_loses() -> None:
    # two chains of 3 and 3 free jobs: 3 ticks; a tree that list scheduling by the
    # wrong priority stretches (Coffman-Graham's own kind of example)
    assert two_processor_optimum([3, 1, 1, 1, 1, 1, 1], []) == 5
    lengths = [1] * 6
    edges = [(0, 3), (1, 3), (2, 4), (2, 5)]
    assert two_processor_optimum(lengths, edges) == brute_optimum(lengths, edges) == 3


def test_chains_and_empty_blocks() -> None:
    assert two_processor_optimum([2, 0, 3], [(0, 1), (1, 2)]) == 5
    assert two_processor_optimum([4, 4], []) == 4
    assert two_processor_optimum([], []) == 0
