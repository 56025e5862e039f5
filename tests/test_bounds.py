"""The lower bound of rplanes.bounds.compute: never above an optimum, much above the old one.

The optima are makespans of plans rplanes proved optimal (docs/benchmarks.md,
first table, `python bench/run.py --time-limit 30`: rows with "proven" yes
are exact optima; on rows with "no" the incremental formulation reached the
makespan horizon by horizon, so it is the optimal makespan too, with only the
lower objective levels unproven; either way no valid bound exceeds it). The
generated satellite `generate_model(10, 1)`: swap of its deep target 46, stow
42 (solved to optimality, as the seeds of docs/generator.md). The seed's
serial task, stow radar-rt-cable with `--serial`: 37 (docs/benchmarks.md).

Besides, every valid plan bounds every window: the quick plans (checked by the
independent checker) start each job no earlier than its `earliest` and no
later than `makespan - tail`, on small and on big generated tasks.
"""

from __future__ import annotations

import time
from graphlib import TopologicalSorter
from pathlib import Path

import pytest

import rplanes.bounds.compute
from rplanes import Goal, Plan, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.bounds.edges import edges_total
from rplanes.bounds.graph import number_jobs
from rplanes.bounds.tools import tool_precedences
from rplanes.check.checker import format_violations
from rplanes.decode.replay import plan_starts
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, default_start
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import list_plan

FACTS = Path(__file__).resolve().parent.parent / "facts"
MODELS = {
    name: load_model(FACTS / f"{name}.yaml") for name in ("laser-station", "simple-satellite")
}

# (model, script, target, optimal makespan, proven on all three levels), from
# docs/benchmarks.md's first table (incremental formulation).
OPTIMA = [
    ("laser-station", "stow", "screw1", 7, True),
    ("laser-station", "swap", "screw1", 10, True),
    ("laser-station", "adjust-in", "screw1", 5, True),
    ("laser-station", "adjust-out", "screw1", 5, True),
    ("laser-station", "stow", "screw2", 7, True),
    ("laser-station", "swap", "screw2", 10, True),
    ("laser-station", "adjust-in", "screw2", 5, True),
    ("laser-station", "adjust-out", "screw2", 5, True),
    ("laser-station", "stow", "door1", 18, True),
    ("laser-station", "swap", "door1", 20, True),
    ("laser-station", "adjust-in", "door1", 18, True),
    ("laser-station", "adjust-out", "door1", 18, True),
    ("laser-station", "stow", "blanket", 21, True),
    ("laser-station", "swap", "blanket", 25, True),
    ("laser-station", "adjust-in", "blanket", 19, True),
    ("laser-station", "adjust-out", "blanket", 19, True),
    ("laser-station", "stow", "radar-antenna-cable", 30, True),
    ("laser-station", "swap", "radar-antenna-cable", 34, True),
    ("laser-station", "stow", "radar-power-cable", 42, True),
    ("laser-station", "swap", "radar-power-cable", 46, False),
    ("laser-station", "stow", "radar-rt-cable", 30, True),
    ("laser-station", "swap", "radar-rt-cable", 34, True),
    ("laser-station", "stow", "radar-receiver-transmitter", 51, True),
    ("laser-station", "swap", "radar-receiver-transmitter", 54, True),
    ("laser-station", "adjust-in", "radar-receiver-transmitter", 50, True),
    ("laser-station", "adjust-out", "radar-receiver-transmitter", 50, True),
    ("laser-station", "stow", "radar-antenna", 67, True),
    ("laser-station", "swap", "radar-antenna", 70, False),
    ("laser-station", "adjust-in", "radar-antenna", 67, False),
    ("laser-station", "adjust-out", "radar-antenna", 67, False),
    ("laser-station", "stow", "comm-receiver-transmitter", 62, True),
    ("laser-station", "swap", "comm-receiver-transmitter", 66, False),
    ("laser-station", "adjust-in", "comm-receiver-transmitter", 62, True),
    ("laser-station", "adjust-out", "comm-receiver-transmitter", 62, True),
    ("laser-station", "stow", "comm-antenna-cable", 50, True),
    ("laser-station", "swap", "comm-antenna-cable", 54, True),
    ("laser-station", "stow", "comm-antenna", 67, True),
    ("laser-station", "swap", "comm-antenna", 70, True),
    ("laser-station", "adjust-in", "comm-antenna", 67, False),
    ("laser-station", "adjust-out", "comm-antenna", 67, False),
    ("simple-satellite", "stow", "latch-a1", 4, True),
    ("simple-satellite", "swap", "latch-a1", 4, True),
    ("simple-satellite", "adjust-in", "latch-a1", 2, True),
    ("simple-satellite", "adjust-out", "latch-a1", 2, True),
    ("simple-satellite", "stow", "latch-a2", 4, True),
    ("simple-satellite", "swap", "latch-a2", 4, True),
    ("simple-satellite", "adjust-in", "latch-a2", 2, True),
    ("simple-satellite", "adjust-out", "latch-a2", 2, True),
    ("simple-satellite", "stow", "door-a", 7, True),
    ("simple-satellite", "swap", "door-a", 8, True),
    ("simple-satellite", "adjust-in", "door-a", 6, True),
    ("simple-satellite", "adjust-out", "door-a", 6, True),
    ("simple-satellite", "stow", "power-cable", 11, True),
    ("simple-satellite", "swap", "power-cable", 15, True),
    ("simple-satellite", "stow", "battery-box", 20, True),
    ("simple-satellite", "swap", "battery-box", 25, True),
    ("simple-satellite", "adjust-in", "battery-box", 19, True),
    ("simple-satellite", "adjust-out", "battery-box", 19, True),
    ("simple-satellite", "stow", "power-distribution-unit", 30, True),
    ("simple-satellite", "swap", "power-distribution-unit", 35, True),
    ("simple-satellite", "adjust-in", "power-distribution-unit", 28, True),
    ("simple-satellite", "adjust-out", "power-distribution-unit", 28, True),
    ("simple-satellite", "stow", "screw-b1", 7, True),
    ("simple-satellite", "swap", "screw-b1", 10, True),
    ("simple-satellite", "adjust-in", "screw-b1", 5, True),
    ("simple-satellite", "adjust-out", "screw-b1", 5, True),
    ("simple-satellite", "stow", "screw-b2", 7, True),
    ("simple-satellite", "swap", "screw-b2", 10, True),
    ("simple-satellite", "adjust-in", "screw-b2", 5, True),
    ("simple-satellite", "adjust-out", "screw-b2", 5, True),
    ("simple-satellite", "stow", "door-b", 18, True),
    ("simple-satellite", "swap", "door-b", 20, True),
    ("simple-satellite", "adjust-in", "door-b", 18, True),
    ("simple-satellite", "adjust-out", "door-b", 18, True),
    ("simple-satellite", "stow", "blanket-b", 21, True),
    ("simple-satellite", "swap", "blanket-b", 24, True),
    ("simple-satellite", "stow", "data-cable", 31, True),
    ("simple-satellite", "swap", "data-cable", 34, True),
    ("simple-satellite", "stow", "flight-computer", 39, True),
    ("simple-satellite", "swap", "flight-computer", 44, False),
    ("simple-satellite", "adjust-in", "flight-computer", 38, True),
    ("simple-satellite", "adjust-out", "flight-computer", 38, True),
    ("simple-satellite", "stow", "transponder", 39, True),
    ("simple-satellite", "swap", "transponder", 44, False),
    ("simple-satellite", "adjust-in", "transponder", 38, True),
    ("simple-satellite", "adjust-out", "transponder", 38, True),
    ("simple-satellite", "stow", "bus-harness", 26, True),
    ("simple-satellite", "swap", "bus-harness", 30, True),
]

# The lower bound before this one (commit 2b11c78), on the deep goals, and
# what the new bound must at least reach there.
OLD = {
    ("laser-station", "stow", "door1"): (11, 18),
    ("laser-station", "stow", "radar-rt-cable"): (18, 24),
    ("laser-station", "stow", "radar-power-cable"): (29, 34),
    ("laser-station", "swap", "radar-receiver-transmitter"): (34, 46),
    ("laser-station", "stow", "radar-antenna"): (46, 54),
    ("laser-station", "swap", "radar-antenna"): (47, 54),
    ("laser-station", "swap", "comm-receiver-transmitter"): (44, 54),
    ("laser-station", "swap", "comm-antenna"): (47, 54),
    ("simple-satellite", "swap", "power-distribution-unit"): (22, 29),
    ("simple-satellite", "swap", "flight-computer"): (26, 32),
}


def task(model: Model, goals: list[Goal], serial: bool = False) -> tuple[TaskGraph, Bounds]:
    start = default_start(model)
    graph = build_task_graph(build_facts(model, resolve_goals(model, goals), start))
    return graph, compute_bounds(graph, start, serial)


@pytest.mark.parametrize(
    ("name", "script", "target", "optimum", "proven"), OPTIMA, ids=lambda v: str(v)
)
def test_the_bound_is_never_above_the_optimum(
    name: str, script: str, target: str, optimum: int, proven: bool
) -> None:
    _, bounds = task(MODELS[name], [Goal(script, target)])
    assert bounds.lower <= optimum


def test_the_serial_bound_is_never_above_the_serial_optimum() -> None:
    _, bounds = task(MODELS["laser-station"], [Goal("stow", "radar-rt-cable")], serial=True)
    assert 35 <= bounds.lower <= 37


def test_the_two_goal_bound_is_never_above_its_optimum() -> None:
    goals = [Goal("swap", "radar-antenna"), Goal("stow", "comm-antenna-cable")]
    _, bounds = task(MODELS["laser-station"], goals)
    assert 54 <= bounds.lower <= 67  # the old bound: 44


@pytest.mark.parametrize(("script", "optimum"), [("swap", 46), ("stow", 42)])
def test_the_generated_bound_is_never_above_the_optimum(script: str, optimum: int) -> None:
    generated = generate_model(10, 1)
    target = generated.goals()[0].target
    _, bounds = task(generated.model, [Goal(script, target)])
    assert bounds.lower <= optimum
    assert bounds.lower > {"swap": 28, "stow": 26}[script]  # the old bound


@pytest.mark.parametrize(("name", "script", "target"), sorted(OLD), ids=str)
def test_the_bound_is_well_above_the_old_one_on_deep_goals(
    name: str, script: str, target: str
) -> None:
    old, new = OLD[(name, script, target)]
    _, bounds = task(MODELS[name], [Goal(script, target)])
    assert bounds.lower >= new > old


def test_the_screws_then_door_goal_is_bounded_exactly() -> None:
    # The screwdriver's timeline: both screws out (their slide-ins between),
    # the door off, both back in: 18 ticks, the optimum.
    _, bounds = task(MODELS["laser-station"], [Goal("stow", "door1")])
    assert bounds.lower == 18


def _check_windows(model: Model, graph: TaskGraph, bounds: Bounds, steps: Plan) -> None:
    assert not check_plan(model, steps), format_violations(check_plan(model, steps))
    assert bounds.lower <= steps.makespan
    for atom in plan_starts(steps, graph):
        job, t = atom.arguments[1], atom.arguments[2].number
        if job in graph.jobs:
            assert bounds.earliest[job] <= t, job
            assert t + bounds.tail[job] <= steps.makespan, job


@pytest.mark.parametrize(
    ("name", "script", "target"),
    [(n, s, t) for n, s, t, _, _ in OPTIMA if n == "laser-station"][::3],
    ids=str,
)
def test_quick_plans_keep_every_window(name: str, script: str, target: str) -> None:
    model = MODELS[name]
    goals = resolve_goals(model, [Goal(script, target)])
    start = default_start(model)
    graph, bounds = task(model, [Goal(script, target)])
    for steps in (greedy_plan(model, graph, bounds, start), list_plan(model, graph, bounds, start)):
        _check_windows(model, graph, bounds, Plan(model.name, goals, steps))


# Optima of generated satellites (the deep target of `generate_model(units, seed)`),
# proven on all three levels by `rplanes.solve_goals` (the solve was not helped by
# the bound: it cut no horizon above them): (units, seed, script) -> makespan.
GENERATED_OPTIMA = {
    (10, 1, "swap"): 46,
    (10, 1, "stow"): 42,
    (10, 2, "swap"): 46,
    (10, 2, "stow"): 42,
    (10, 3, "swap"): 46,
    (10, 3, "stow"): 42,
    (10, 4, "swap"): 46,
    (10, 4, "stow"): 42,
    (10, 5, "swap"): 46,
    (10, 5, "stow"): 42,
    (10, 6, "swap"): 46,
    (10, 6, "stow"): 42,
    (12, 1, "swap"): 52,
    (12, 1, "stow"): 47,
    (12, 3, "swap"): 52,
    (12, 3, "stow"): 47,
    (12, 4, "swap"): 54,
    (12, 4, "stow"): 50,
    (12, 5, "swap"): 52,
    (12, 5, "stow"): 47,
    (12, 6, "swap"): 52,
    (12, 6, "stow"): 48,
    (14, 5, "stow"): 55,
}


@pytest.mark.parametrize(("units", "seed", "script"), sorted(GENERATED_OPTIMA), ids=str)
def test_the_bound_is_never_above_a_generated_optimum(units: int, seed: int, script: str) -> None:
    generated = generate_model(units, seed)
    target = generated.goals()[0].target
    _, bounds = task(generated.model, [Goal(script, target)])
    assert bounds.lower <= GENERATED_OPTIMA[(units, seed, script)]


@pytest.mark.parametrize(("units", "seed"), [(u, s) for u in (10, 25, 50) for s in (1, 2, 3)])
def test_generated_quick_plans_keep_every_window(units: int, seed: int) -> None:
    generated = generate_model(units, seed)
    model = generated.model
    goals = resolve_goals(model, generated.goals()[:1])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    bounds = compute_bounds(graph, start)
    steps = list_plan(model, graph, bounds, start, tries=2)
    _check_windows(model, graph, bounds, Plan(model.name, goals, steps))


def test_the_bound_is_quick_on_the_deepest_laser_goal() -> None:
    model = MODELS["laser-station"]
    start = default_start(model)
    goals = resolve_goals(model, [Goal("swap", "radar-antenna")])
    graph = build_task_graph(build_facts(model, goals, start))
    began = time.process_time()
    compute_bounds(graph, start)
    assert time.process_time() - began < 1.0


def test_the_exact_tool_order_gives_up_before_its_labels_explode() -> None:
    # generated 25/2: its tool orders once built Pareto sets of thousands of labels
    # (12 s of CPU) before the cap on labels per state
    generated = generate_model(25, seed=2)
    model = generated.model
    start = default_start(model)
    goals = resolve_goals(model, generated.goals()[:1])
    graph = build_task_graph(build_facts(model, goals, start))
    began = time.process_time()
    bounds = compute_bounds(graph, start)
    assert time.process_time() - began < 3.0
    # 95 with and without the cap (the tool order decided it), 98 since the
    # moves of arms tied by carries count (docs/bounds.md, part 6)
    assert bounds.lower >= 95


# Tasks where the terms for moves and tool changes of arms tied by carries decide:
# (model or generated size/seed, goal) -> (the bound without those terms, at least now).
RAISED = {
    ("laser-station", "swap radar-antenna"): (54, 59),
    ("laser-station", "swap comm-antenna"): (54, 59),
    ("generated 25/1", "swap"): (82, 89),
    ("generated 50/1", "swap"): (200, 214),
}


def case_goals(case: tuple[str, str]) -> tuple[Model, list[Goal]]:
    """Return the model and goals of a case: ("generated N/S", script) on the deep
    target of that generated satellite, or (model name, "script target")."""
    name, goal = case
    if name.startswith("generated"):
        units, seed = (int(x) for x in name.split()[1].split("/"))
        generated = generate_model(units, seed)
        return generated.model, [Goal(goal, generated.goals()[0].target)]
    script, target = goal.split()
    return MODELS[name], [Goal(script, target)]


@pytest.mark.parametrize("case", sorted(RAISED), ids=str)
def test_the_moves_and_tool_windows_raise_the_bound(case: tuple[str, str]) -> None:
    model, goals = case_goals(case)
    _, bounds = task(model, goals)
    before, now = RAISED[case]
    assert bounds.lower >= now > before


def test_a_tools_carry_keeps_the_tools_other_jobs_out() -> None:
    # The arm carrying screw1 from its unscrew to its slide-in holds the
    # screwdriver: the receiver-transmitter, unfastened with it after the
    # unscrew, is unfastened after the slide-in too (and fastened back before
    # the screw's slide-out, which is carried to its screwing).
    model = MODELS["laser-station"]
    start = default_start(model)
    goals = resolve_goals(model, [Goal("swap", "radar-antenna")])
    graph, names = number_jobs(build_task_graph(build_facts(model, goals, start)))
    number = {str(s): n for n, s in enumerate(names)}
    slide_in, slide_out = number['act("screw1",2)'], number['act("screw1",3)']
    unfasten = number['act("radar-receiver-transmitter",1)']
    fasten = number['act("radar-receiver-transmitter",4)']
    assert (slide_in, unfasten) not in graph.prec and (fasten, slide_out) not in graph.prec
    ordered = set(tool_precedences(graph).prec)
    assert (slide_in, unfasten) in ordered and (fasten, slide_out) in ordered


def test_tool_precedences_never_close_a_cycle() -> None:
    # On every bundled goal the added precedences leave the jobs acyclic: the
    # graph they return always has a topological order.
    for name, model in MODELS.items():
        start = default_start(model)
        for unit in model.units:
            for script in ("stow", "swap"):
                goals = resolve_goals(model, [Goal(script, unit)])
                graph, _ = number_jobs(build_task_graph(build_facts(model, goals, start)))
                ordered = tool_precedences(graph)
                preds = ordered.preds()
                TopologicalSorter({j: preds.get(j, []) for j in ordered.jobs}).prepare()
                assert set(graph.prec) <= set(ordered.prec), (name, script, unit)


# Part 8 (idle at the start and end, bound3) against the bound without it:
# (model or generated size/seed, goal) -> (without, at least with).
EDGES = {
    ("laser-station", "adjust-in radar-antenna"): (56, 57),
    ("laser-station", "stow comm-receiver-transmitter"): (53, 54),
    ("generated 10/1", "swap"): (33, 34),
    ("generated 25/1", "swap"): (89, 90),
    ("generated 50/2", "swap"): (221, 222),
}


@pytest.mark.parametrize("case", sorted(EDGES), ids=str)
def test_the_idle_at_the_start_and_end_raises_the_bound(
    case: tuple[str, str], monkeypatch: pytest.MonkeyPatch
) -> None:
    model, goals = case_goals(case)
    _, bounds = task(model, goals)
    monkeypatch.setattr(rplanes.bounds.compute, "_edge_idle", lambda *_: ({}, {}))
    _, without = task(model, goals)
    before, now = EDGES[case]
    assert without.lower == before
    assert bounds.lower >= now > before


def test_edge_windows_add_up_only_when_they_fit_in_the_plan() -> None:
    starts = {4: 3, 9: 5}
    ends = {3: 2, 8: 4}
    assert edges_total(starts, ends, 12) == 7  # 4 + 8: 3 + 4; 9 + 3: 5 + 2
    assert edges_total(starts, ends, 11) == 5  # 4 + 3: 3 + 2; 4 + 8 and 9 + 3 do not fit
    assert edges_total(starts, ends, 7) == 5  # 4 + 3: 3 + 2; or 9 alone: 5
    assert edges_total({}, {}, 10) == 0
