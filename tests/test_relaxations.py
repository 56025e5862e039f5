"""The relaxations bench/refute.py compares with the schedule encoding.

One relaxation, two models: difference logic on clingo-dl
(bench/dl_relaxation.lp) and CP-SAT (bench/cpsat_relaxation.py).
docs/benchmarks.md compares them on refuting the horizon below the optimum;
that comparison means something only if each is a relaxation: it must allow
every horizon a valid plan meets, and refute what its rules say it refutes.
Tested on small hand-made facts with exact answers and on bundled tasks
against their proven optima.
"""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest
from clingo import Symbol

from rplanes import Goal, load_model, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import StartState, default_start

# The relaxations run on the extra `formulations` (also in `test`); without it, skip.
pytest.importorskip("clingodl", reason="clingo-dl is missing: pip install '.[formulations]'")
pytest.importorskip("ortools", reason="OR-Tools is missing: pip install '.[formulations]'")

from bench import cpsat_relaxation as cpsat
from bench import refute

ROOT = Path(__file__).resolve().parent.parent


def _ask(facts: list[Symbol]) -> tuple[bool, dict[str, int]]:
    """Solve the relaxation on `facts`; return (satisfiable, the starts of one answer)."""
    ctl, theory = refute.dl_control(facts)
    starts: dict[str, int] = {}

    def on_model(model: clingo.Model) -> None:
        theory.on_model(model)
        starts.clear()
        starts.update(
            {str(k): v for k, v in theory.assignment(model.thread_id) if str(k).startswith("s(")}
        )

    result = ctl.solve(on_model=on_model)
    return bool(result.satisfiable), starts


f = refute._f  # a fact from a name and numbers or strings


def _one_tick_jobs(horizon: int, *arms: str) -> list[Symbol]:
    """Jobs 0, 1, ... of one tick each, job n allowed on arm `arms[n]`, within `horizon`."""
    out = [f("horizon", horizon)]
    for j, arm in enumerate(arms):
        out += [f("job", j), f("dur", j, 1), f("allowed", arm, j)]
    return out


def _two_jobs(horizon: int, setup: int) -> list[Symbol]:
    """Two one-tick jobs that only arm a may do, `setup` idle ticks between them."""
    pair = [f("pair", 0, 1), f("setup", "a", 0, 1, setup), f("setup", "a", 1, 0, setup)]
    return _one_tick_jobs(horizon, "a", "a") + pair


def test_one_arm_does_its_jobs_one_by_one_with_the_setup_between() -> None:
    assert _ask(_two_jobs(2, 0))[0]
    assert not _ask(_two_jobs(2, 1))[0]
    sat, starts = _ask(_two_jobs(3, 1))
    assert sat
    assert sorted(starts[f"s({j})"] for j in (0, 1)) == [0, 2]


def test_two_arms_share_the_work_unless_a_shared_tool_must_pass() -> None:
    assert _ask(_one_tick_jobs(1, "a", "b"))[0]
    # one screwdriver: it goes to the rack and to the other arm, 4 ticks between
    tool = [f("shared", 0, "screwdriver"), f("shared", 1, "screwdriver"), f("hand", 0, 1, 4)]
    tool.append(f("hand", 1, 0, 4))
    assert not _ask(_one_tick_jobs(1, "a", "b") + tool)[0]
    assert not _ask(_one_tick_jobs(5, "a", "b") + tool)[0]
    assert _ask(_one_tick_jobs(6, "a", "b") + tool)[0]


def test_a_carrying_arm_does_nothing_between_the_take_and_the_put() -> None:
    # jobs 0 (take) and 1 (put) carried, job 2 free; one arm; 0 before 1
    facts = [
        *_one_tick_jobs(3, "a", "a", "a"),
        *(f("pair", i, j) for i, j in ((0, 1), (0, 2), (1, 2))),
        *(f("setup", "a", i, j, 0) for i in range(3) for j in range(3) if i != j),
        f("prec", 0, 1),
        f("carry", 0, 1),
    ]
    sat, starts = _ask(facts)
    assert sat
    assert starts["s(2)"] != 1  # not between the take at 0 and the put at 1...
    assert starts["s(1)"] == starts["s(0)"] + 1  # ...so the put follows the take at once
    # forced between them by precedences: no answer
    assert not _ask([*facts, f("prec", 0, 2), f("prec", 2, 1)])[0]


def _task(model: str, script: str, unit: str) -> tuple[TaskGraph, Bounds, StartState]:
    loaded = load_model(ROOT / "facts" / f"{model}.yaml")
    goals = resolve_goals(loaded, [Goal(script, unit)])
    start = default_start(loaded)
    graph = build_task_graph(build_facts(loaded, goals, start))
    return graph, compute_bounds(graph, start, False), start


# proven optima (docs/benchmarks.md, the "All goals" table)
@pytest.mark.parametrize(
    ("model", "goal", "optimum"),
    [
        ("laser-station", "stow door1", 18),
        ("laser-station", "swap blanket", 25),
        ("laser-station", "swap radar-rt-cable", 34),
        ("simple-satellite", "swap battery-box", 25),
        ("simple-satellite", "stow power-distribution-unit", 30),
    ],
)
def test_every_optimum_is_allowed(model: str, goal: str, optimum: int) -> None:
    graph, bounds, start = _task(model, *goal.split())
    assert _ask(refute.dl_facts(graph, bounds, start, optimum))[0]
    assert _cpsat(graph, bounds, start, optimum) == "sat"


def _cpsat(graph: TaskGraph, bounds: Bounds, start: StartState, horizon: int) -> str:
    built = cpsat.build(graph, bounds, start, horizon)
    return str(cpsat.decide(built, 60))


def test_a_refutation_by_the_relaxation_is_a_proof() -> None:
    """swap radar-rt-cable: its optimum 34 is also the relaxation's least horizon."""
    graph, bounds, start = _task("laser-station", "swap", "radar-rt-cable")
    assert _ask(refute.dl_facts(graph, bounds, start, 34))[0]
    assert not _ask(refute.dl_facts(graph, bounds, start, 33))[0]
    assert _cpsat(graph, bounds, start, 34) == "sat"
    assert _cpsat(graph, bounds, start, 33) == "unsat"


def test_the_two_models_agree_on_the_seed_task() -> None:
    """stow radar-rt-cable, the seed's task: optimum 30 (Figure 9's task, both arms)."""
    graph, bounds, start = _task("laser-station", "stow", "radar-rt-cable")
    for horizon in range(bounds.lower, 31):
        by_dl = "sat" if _ask(refute.dl_facts(graph, bounds, start, horizon))[0] else "unsat"
        assert _cpsat(graph, bounds, start, horizon) == by_dl, horizon
    assert by_dl == "sat"
