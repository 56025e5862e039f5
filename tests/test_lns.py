"""The large-neighbourhood search: its windows, its loop, and its plans on real goals."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from clingo import Function, Number, Symbol

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan
from rplanes.search.lns import fixed_around, shorten, starts_of

FACTS = Path(__file__).resolve().parent.parent / "facts"


def start(arm: str, job: str, tick: int) -> Symbol:
    return Function("start", [Function(arm), Function(job), Number(tick)])


def test_a_window_frees_its_starts_and_moves_the_later_ones_earlier() -> None:
    starts = [start("a", "j0", 0), start("a", "j1", 3), start("b", "j2", 5), start("b", "j3", 9)]
    assert fixed_around(starts, 3, 4, 1) == [start("a", "j0", 0), start("b", "j3", 8)]
    assert fixed_around(starts, 0, 10, 1) == []
    assert fixed_around(starts, 10, 4, 1) == starts


def test_a_later_start_that_cannot_be_earlier_stays() -> None:
    starts = [start("a", "j0", 0), start("b", "j2", 5), start("b", "j3", 9)]
    pinned = start("b", "j2", 4)  # as if j2's earliest start were 5
    kept = fixed_around(starts, 0, 2, 1, exists=lambda atom: atom != pinned)
    assert kept == [start("b", "j2", 5), start("b", "j3", 8)]


def test_only_start_atoms_make_a_plan() -> None:
    atoms = [start("a", "j0", 0), Function("holds", [Function("a"), Number(1)])]
    assert starts_of(atoms) == [start("a", "j0", 0)]


class FakeSolver:
    """A toy subproblem: a window saves a tick when it frees a job named in `movable`.

    It answers with the fixed starts and the freed ones a tick earlier, as if the
    movable job had made room, and uses each movable job once.
    """

    def __init__(self, starts: list[Symbol], movable: set[str]) -> None:
        self.current = starts
        self.movable = movable
        self.asked: list[int] = []

    def __call__(
        self, horizon: int, fixed: Sequence[Symbol], seconds: float
    ) -> list[Symbol] | bool | None:
        self.asked.append(horizon)
        kept = {a.arguments[1] for a in fixed}
        freed = [a for a in self.current if a.arguments[1] not in kept]
        names = {str(a.arguments[1]) for a in freed} & self.movable
        if not names:
            return False
        self.movable.discard(min(names))
        earlier = [
            Function("start", [*a.arguments[:2], Number(a.arguments[2].number - 1)]) for a in freed
        ]
        self.current = [*fixed, *earlier]
        return self.current


def ends(atoms: list[Symbol]) -> int:
    return max(a.arguments[2].number for a in atoms) + 1


def test_the_search_saves_until_no_window_helps() -> None:
    starts = [start("a", f"j{t}", t) for t in range(20)]
    solver = FakeSolver(starts, {"j2", "j15"})
    found = shorten(starts, 20, 0, solver, ends, float("inf"), 1.0)
    assert found.makespan == 18  # one tick per movable job, then a fruitless round
    assert not solver.movable and found.starts == solver.current
    assert found.asked == len(solver.asked)
    # the outcomes counted: two windows saved a tick, the others were refuted
    assert found.counts() == {
        "lns.asked": found.asked,
        "lns.improved": 2,
        "lns.refuted": found.asked - 2,
        "lns.timed_out": 0,
    }
    # each question asks for one tick less than the plan in hand
    assert solver.asked[0] == 19 and min(solver.asked) == 17


def test_rounds_of_refuted_windows_end_the_search() -> None:
    starts = [start("a", f"j{t}", t) for t in range(20)]
    solver = FakeSolver(starts, set())
    found = shorten(starts, 20, 0, solver, ends, float("inf"), 1.0)
    assert found.makespan == 20
    # three rounds (widths 4, 8, 16, half a width apart, each round offset): no more
    assert 3 * 15 <= found.asked <= 3 * 18
    # one round, when the caller can afford the whole refutation instead
    solver = FakeSolver(starts, set())
    once = shorten(starts, 20, 0, solver, ends, float("inf"), 1.0, rounds=1)
    assert once.makespan == 20 and 15 <= once.asked <= 18


def test_one_sweep_saves_what_its_windows_can_and_ends() -> None:
    starts = [start("a", f"j{t}", t) for t in range(20)]
    solver = FakeSolver(starts, {"j2", "j15"})
    found = shorten(starts, 20, 0, solver, ends, float("inf"), 1.0, rounds=1)
    assert found.makespan == 18 and not solver.movable
    every = shorten(starts, 20, 0, FakeSolver(starts, {"j2", "j15"}), ends, float("inf"), 1.0)
    assert found.asked < every.asked  # no fruitless rounds after it


class SlowSolver:
    """Knows the answer only when given `needs` seconds; saves one tick, once."""

    def __init__(self, needs: float) -> None:
        self.needs = needs
        self.seconds: list[float] = []

    def __call__(
        self, horizon: int, fixed: Sequence[Symbol], seconds: float
    ) -> list[Symbol] | bool | None:
        self.seconds.append(seconds)
        if seconds < self.needs:
            return None
        if horizon < 20:  # one save only: 21 -> 20
            return False
        kept = {a.arguments[1] for a in fixed}
        freed = [
            start("a", str(a.arguments[1]), a.arguments[2].number - 1)
            for a in STARTS
            if a.arguments[1] not in kept
        ]
        return [*fixed, *freed]


STARTS = [start("a", f"j{t}", t) for t in range(1, 21)]


def test_calls_that_run_out_of_time_get_more_seconds() -> None:
    solver = SlowSolver(needs=4.0)
    found = shorten(STARTS, 21, 0, solver, ends, float("inf"), 1.0)
    assert found.makespan == 20  # found once the calls had 4 s
    assert sorted(set(solver.seconds)) == [1.0, 2.0, 4.0]
    hopeless = SlowSolver(needs=100.0)
    found = shorten(STARTS, 21, 0, hopeless, ends, float("inf"), 1.0)
    assert found.makespan == 21
    assert sorted(set(hopeless.seconds)) == [1.0, 2.0, 4.0, 8.0]  # up to 8 times, then it ends
    # with one round allowed, timed-out windows buy no second one
    once = SlowSolver(needs=4.0)
    found = shorten(STARTS, 21, 0, once, ends, float("inf"), 1.0, rounds=1)
    assert found.makespan == 21 and set(once.seconds) == {1.0}
    assert found.asked == len(once.seconds) == 11 + 6 + 3  # one round: widths 4, 8, 16


def test_the_search_stops_at_the_lower_bound() -> None:
    starts = [start("a", f"j{t}", t) for t in range(20)]
    solver = FakeSolver(starts, {f"j{t}" for t in range(20)})
    found = shorten(starts, 20, 19, solver, ends, float("inf"), 1.0)
    assert found.makespan == 19
    assert found.asked == 1


def test_the_search_stops_at_the_deadline() -> None:
    starts = [start("a", f"j{t}", t) for t in range(20)]
    solver = FakeSolver(starts, {"j2"})
    found = shorten(starts, 20, 0, solver, ends, 0.0, 1.0)
    assert (found.makespan, found.asked) == (20, 0)


def test_it_shortens_the_quick_plan_and_the_proof_follows() -> None:
    model = load_model(FACTS / "laser-station.yaml")
    options = SolveOptions(formulation="bisect", lns=2.0)
    result = plan(model, [Goal("swap", "radar-antenna-cable")], options)
    assert result.status is Status.OPTIMAL
    assert check_plan(model, result.plan) == []
    assert result.quick_makespan > result.plan.makespan == 34
