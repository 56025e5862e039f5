"""The two-arm list-scheduled quick plan: valid on every goal, never worse than serial."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from bench.list_improvers import FIRST_RULES, IMPROVERS, balanced_score
from rplanes import Goal, Plan, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.check.checker import format_violations
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, StartState, default_start
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import RULES, Choice, ListScheduler, list_plan, noisy_rule
from rplanes.quick.list_search import Budget, Task, improve_list_plan, summed_score

ROOT = Path(__file__).resolve().parent.parent
FACTS = ROOT / "facts"
MODELS = {
    name: load_model(FACTS / f"{name}.yaml") for name in ("laser-station", "simple-satellite")
}


def goals_of(name: str) -> list[tuple[str, Goal]]:
    model = MODELS[name]
    out = []
    for unit in model.units:
        for script in ("stow", "swap", "adjust-in"):
            try:
                resolve_goals(model, [Goal(script, unit)])
            except Exception:  # the unit's table does not allow this script
                continue
            out.append((name, Goal(script, unit)))
    return out


CASES = goals_of("laser-station") + goals_of("simple-satellite")


@pytest.mark.parametrize(("name", "goal"), CASES, ids=str)
def test_every_rule_gives_a_valid_plan_and_the_best_beats_serial(name: str, goal: Goal) -> None:
    model = MODELS[name]
    goals = resolve_goals(model, [goal])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    bounds = compute_bounds(graph, start)
    for rule in RULES.values():
        plan = Plan(model.name, goals, ListScheduler(model, graph, bounds, start, rule).run())
        assert check_plan(model, plan) == [], format_violations(check_plan(model, plan))
        assert plan.makespan >= bounds.lower
    best = Plan(model.name, goals, list_plan(model, graph, bounds, start))
    serial = Plan(model.name, goals, greedy_plan(model, graph, bounds, start))
    assert best.makespan <= serial.makespan


def test_the_deepest_laser_swap_is_scheduled_in_parallel() -> None:
    # measured: 78 ticks against the serial greedy plan's 123 and the optimum 70
    model = MODELS["laser-station"]
    goals = resolve_goals(model, [Goal("swap", "radar-antenna")])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    plan = Plan(model.name, goals, list_plan(model, graph, compute_bounds(graph, start), start))
    assert plan.makespan <= 78
    assert {s.arm for s in plan.steps} == {"left-arm", "right-arm"}
    assert check_plan(model, plan) == []


def task_of(model_name: str, goal: Goal) -> tuple[Model, list[Goal], TaskGraph, Bounds, StartState]:
    model = MODELS[model_name]
    goals = resolve_goals(model, [goal])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    return model, goals, graph, compute_bounds(graph, start), start


def generated_task() -> tuple[Model, list[Goal], TaskGraph, Bounds, StartState]:
    generated = generate_model(25, seed=1)
    model = generated.model
    goals = resolve_goals(model, generated.goals()[:1])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    return model, goals, graph, compute_bounds(graph, start), start


DEEP = [
    ("laser-station", Goal("swap", "radar-antenna")),
    ("laser-station", Goal("swap", "comm-receiver-transmitter")),
    ("simple-satellite", Goal("swap", "power-distribution-unit")),
]


@pytest.mark.parametrize("rule", sorted(RULES))
def test_a_replayed_sequence_rebuilds_the_same_plan(rule: str) -> None:
    # the search works on sequences, so replaying one must give its plan back
    model, _, graph, bounds, start = generated_task()
    built = ListScheduler(model, graph, bounds, start, RULES[rule])
    steps = built.run()
    again = ListScheduler(model, graph, bounds, start, RULES[rule])
    again.follow(built.sequence)
    assert again.steps() == steps


def test_any_order_of_the_pairs_replays_to_a_valid_plan() -> None:
    # a shifted pair may come before its predecessors: it waits for them
    model, goals, graph, bounds, start = task_of("laser-station", Goal("swap", "radar-antenna"))
    built = ListScheduler(model, graph, bounds, start, RULES["start"])
    built.run()
    shuffled = list(reversed(built.sequence))
    again = ListScheduler(model, graph, bounds, start, RULES["start"])
    again.follow(shuffled)
    plan = Plan(model.name, goals, again.steps())
    assert check_plan(model, plan) == [], format_violations(check_plan(model, plan))
    assert len(again.sequence) == len(built.sequence)


@pytest.mark.parametrize(("name", "goal"), DEEP, ids=str)
def test_the_search_gives_checked_plans_no_worse_than_its_start(name: str, goal: Goal) -> None:
    model, goals, graph, bounds, start = task_of(name, goal)
    first = list_plan(model, graph, bounds, start)
    best, passes = improve_list_plan(Task(model, graph, bounds, start), first, Budget(passes=300))
    plan = Plan(model.name, goals, best)
    assert check_plan(model, plan) == [], format_violations(check_plan(model, plan))
    assert bounds.lower <= plan.makespan <= max(s.end for s in first)
    assert passes == 300 or plan.makespan == bounds.lower


def test_the_search_shortens_the_deepest_laser_swap() -> None:
    # measured: 76 from list_plan, 71 after 2000 passes (the optimum is 70)
    model, goals, graph, bounds, start = task_of("laser-station", Goal("swap", "radar-antenna"))
    first = list_plan(model, graph, bounds, start)
    best, _ = improve_list_plan(Task(model, graph, bounds, start), first, Budget(passes=2000))
    assert max(s.end for s in best) < max(s.end for s in first)
    assert check_plan(model, Plan(model.name, goals, best)) == []


@pytest.mark.parametrize("method", ["search", "balance", "noisy"])
def test_a_generated_task_is_improved_the_same_way_twice(method: str) -> None:
    model, goals, graph, bounds, start = generated_task()
    first = list_plan(model, graph, bounds, start)
    runs = [
        improve_list_plan(
            Task(model, graph, bounds, start),
            first,
            Budget(passes=40),
            seed=3,
            improver=IMPROVERS[method],
        )
        for _ in range(2)
    ]
    assert runs[0] == runs[1]
    best, passes = runs[0]
    assert passes == 40
    assert check_plan(model, Plan(model.name, goals, best)) == []
    assert max(s.end for s in best) <= max(s.end for s in first)


def test_the_search_on_a_generated_task_beats_the_independent_passes() -> None:
    # measured on gen:25/1, from list_plan's 122: 122 after 100 noisy passes, 115 after
    # 100 search passes
    model, goals, graph, bounds, start = generated_task()
    first = list_plan(model, graph, bounds, start)
    made = {
        method: improve_list_plan(
            Task(model, graph, bounds, start), first, Budget(passes=100), improver=IMPROVERS[method]
        )
        for method in ("noisy", "search")
    }
    assert max(s.end for s in made["search"][0]) < max(s.end for s in made["noisy"][0])
    assert check_plan(model, Plan(model.name, goals, made["search"][0])) == []


def test_an_unknown_method_is_refused() -> None:
    run = subprocess.run(
        [sys.executable, "-m", "bench.list_quality", "--methods", "search,annealing"],
        cwd=ROOT,  # bench is a package of the repository's root, run as docs/benchmarks.md says
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 2
    assert "unknown method annealing: one of balance, noisy, search" in run.stderr


def test_the_first_rules_stay_reachable() -> None:
    model, _, graph, bounds, start = generated_task()
    old = list_plan(model, graph, bounds, start, tries=0, rules=FIRST_RULES)
    expected = min(
        (ListScheduler(model, graph, bounds, start, RULES[r]).run() for r in FIRST_RULES),
        key=lambda steps: max(s.end for s in steps),
    )
    assert max(s.end for s in old) == max(s.end for s in expected)


def test_the_skipped_trials_change_no_choice() -> None:
    # _place_one skips the trials that cannot start before the best so far; ranking every
    # trial (a rule whose first key is later than any start skips none) picks the same pairs
    model, _, graph, bounds, start = generated_task()
    noisy = noisy_rule(7)

    def unskippable(c: Choice) -> tuple[int, ...]:
        return (10**9, *noisy(c))

    fast = ListScheduler(model, graph, bounds, start, noisy)
    fast.run()
    slow = ListScheduler(model, graph, bounds, start, unskippable)
    slow.run()
    assert fast.sequence == slow.sequence


def test_a_noisy_factor_does_not_depend_on_the_order_jobs_are_ranked() -> None:
    model, _, graph, bounds, start = generated_task()
    s = ListScheduler(model, graph, bounds, start, RULES["start"])
    choices = [
        Choice(arm, j, trial, s.tail[j], rank, j)
        for j in s._candidates()
        for arm, rank in s.jobs[j].ranks.items()
        if (trial := s.trial(arm, j)) is not None
    ]
    assert len({c.job for c in choices}) > 1
    forward, backward = noisy_rule(5), noisy_rule(5)
    keys = [forward(c) for c in choices]
    assert keys == [backward(c) for c in reversed(choices)][::-1]
    assert keys != [noisy_rule(6)(c) for c in choices]


def test_the_balanced_score_prefers_the_earlier_arm_later() -> None:
    # of two plans of one makespan, the one whose other arm has taken more work
    model, _, graph, bounds, start = generated_task()
    a = ListScheduler(model, graph, bounds, start, RULES["start"])
    a.run()
    b = ListScheduler(model, graph, bounds, start, RULES["start"])
    b.run()
    late, early = sorted(b.state.arms, key=lambda arm: b.state.arms[arm].free, reverse=True)
    b.state.arms[early].free += 1
    assert b.state.arms[early].free <= b.state.arms[late].free
    assert balanced_score(b) < balanced_score(a)
    assert summed_score(a) < summed_score(b)
