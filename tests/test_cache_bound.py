"""The tool changes along a chain (rplanes.bounds.cache): exact on small sequences, and
never more than a valid plan's release and acquire ticks, nor the bound with them above a
bundled optimum or above a checked plan the solver finds with them left out.
"""

from __future__ import annotations

from graphlib import TopologicalSorter
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_solve import MODELS, OPTIMA

import rplanes.bounds.compute
from rplanes import (
    Goal,
    Model,
    Plan,
    SolveOptions,
    check_plan,
    model_from_text,
    plan,
    resolve_goals,
)
from rplanes.bounds.cache import ChainCache, Request, chain_change_ticks
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.graph import JobGraph, number_jobs
from rplanes.bounds.tools import tool_precedences
from rplanes.check.checker import format_violations
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import StartState, default_start
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import list_plan

A, B = "left-arm", "right-arm"
CACHE = ChainCache((A, B), ("bare-a", "bare-b"), release=1, acquire=1)


def either(tool: str) -> Request:
    return frozenset({(A, tool), (B, tool)})


BARE: Request = frozenset({(A, "bare-a"), (B, "bare-b")})


@pytest.mark.parametrize(
    ("requests", "ticks"),
    [
        ([], 0),
        ([BARE, BARE], 0),
        ([either("s")], 2),  # one arm gives back its bare tool and takes the screwdriver
        ([either("s"), either("h"), either("s"), either("h")], 4),  # two slots, two tools
        ([either("s"), either("h"), either("x"), either("s")], 6),  # Belady: x evicts h
        ([either("s"), either("h"), either("s"), BARE], 6),  # then one arm bare again
        # the screwdriver on the right arm, then on the left: the right arm gives it back
        ([frozenset({(B, "s")}), frozenset({(A, "s")})], 5),
        ([frozenset({(A, "bare-a")}), either("s"), frozenset({(A, "bare-a")})], 2),
    ],
)
def test_the_fewest_changes_of_small_sequences(requests: list[Request], ticks: int) -> None:
    assert CACHE.changes(requests) == ticks


def _numbered(graph: TaskGraph) -> tuple[JobGraph, list[int]]:
    numbered = tool_precedences(number_jobs(graph)[0])
    preds = numbered.preds()
    order = TopologicalSorter({j: preds.get(j, []) for j in numbered.jobs}).static_order()
    return numbered, list(order)


def _tool_ticks(steps: Plan | list[Any]) -> int:
    listed = steps.steps if isinstance(steps, Plan) else steps
    return sum(s.end - s.start for s in listed if s.kind in ("release", "acquire"))


def _chain_ticks(graph: TaskGraph, start: StartState) -> int:
    """The chain's release and acquire ticks, without the move to the rack."""
    numbered, order = _numbered(graph)
    ticks = chain_change_ticks(numbered, start, order)
    at_rack = any(job.place == graph.rack for job in graph.jobs.values())
    at_rack = at_rack or graph.rack in start.arm_place.values()
    return ticks - (graph.move_ticks if ticks and not at_rack else 0)


@pytest.mark.parametrize(
    ("units", "style"), [(10, "standard"), (10, "many-tools"), (25, "many-tools")]
)
def test_quick_plans_change_tools_at_least_as_much_as_the_chain_says(
    units: int, style: str
) -> None:
    generated = generate_model(units, 1, style=style)
    model = generated.model
    goals = resolve_goals(model, generated.goals()[:1])
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    chain = _chain_ticks(graph, start)
    assert chain > 0
    for serial in (False, True):
        bounds = compute_bounds(graph, start, serial)
        if serial:
            steps = greedy_plan(model, graph, bounds, start)
        else:
            steps = list_plan(model, graph, bounds, start, tries=2)
        found = Plan(model.name, goals, steps)
        assert check_plan(model, found, serial=serial) == []
        assert chain <= _tool_ticks(steps)
        assert bounds.lower <= found.makespan


def test_the_chain_raises_the_bound_of_a_satellite_of_many_tools() -> None:
    generated = generate_model(25, 1, style="many-tools")
    start = default_start(generated.model)
    goals = resolve_goals(generated.model, generated.goals()[:1])
    graph = build_task_graph(build_facts(generated.model, goals, start))
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(rplanes.bounds.compute, "chain_change_ticks", lambda *_: 0)
        without = compute_bounds(graph, start).lower
    assert compute_bounds(graph, start).lower > without


@pytest.mark.parametrize(("name", "script", "unit"), sorted(OPTIMA), ids=str)
def test_the_bound_is_never_above_a_bundled_optimum_two_arm_or_serial(
    name: str, script: str, unit: str
) -> None:
    model = MODELS[name]
    start = default_start(model)
    graph = build_task_graph(build_facts(model, resolve_goals(model, [Goal(script, unit)]), start))
    for serial, optimum in zip((False, True), OPTIMA[(name, script, unit)], strict=True):
        assert optimum is None or compute_bounds(graph, start, serial).lower <= optimum


ARM_LISTS = ((A,), (B,), (B, A), (A, B))
TOOLS = ("screwdriver", "hex-key", "bare")


@st.composite
def models(draw: st.DrawFn) -> tuple[str, tuple[Goal, ...]]:
    """Draw a small model of up to three tools (and the bare ones) and one goal."""
    n = draw(st.integers(2, 5))
    units = [f"u{i}" for i in range(n)]
    families: dict[str, dict[str, Any]] = {}
    for f in range(draw(st.integers(2, min(4, n)))):
        name = f"fam{f}"
        families[name] = {
            "tool": draw(st.sampled_from(TOOLS)),
            "arms": list(draw(st.sampled_from(ARM_LISTS))),
            "actions": {
                "detach": [f"loosen-{name}", "freespace"],
                "remove": [f"pull-{name}", "freespace"],
                "stow": [f"put-{name}", "tool-box"],
                "unstow": [f"take-{name}", "freespace"],
                "attach": [f"fix-{name}", "satellite"],
                "replace": [f"set-{name}", "satellite"],
            },
        }
        if draw(st.booleans()):  # a door: swings open, not carried away
            families[name]["dismantle"] = ["detach"]
            families[name]["reassemble"] = ["attach"]
    written: dict[str, dict[str, Any]] = {}
    for i, unit in enumerate(units):
        entry: dict[str, Any] = {"family": draw(st.sampled_from(sorted(families)))}
        later = units[i + 1 :]
        # most often a chain through every unit: its tools are the requests
        chained = later[:1] if draw(st.integers(0, 3)) else []
        extra = draw(st.lists(st.sampled_from(later[1:]), max_size=1)) if later[1:] else []
        before = chained + [u for u in extra if u not in chained]
        if before:
            entry["comes-before"] = before
        written[unit] = entry
    target = units[-1]
    goal = Goal(draw(st.sampled_from(("stow", "swap"))), target)
    doc: dict[str, Any] = {
        "object": "random-object",
        "robot": {
            "arms": [B, A],
            "bare": {B: "null-tool-1", A: "null-tool-2"},
            "tools": ["screwdriver", "hex-key"],
            "tool-rack": "toolbox",
        },
        "families": families,
        "units": written,
    }
    if goal.script == "swap":
        doc["spares"] = {
            f"spare-{target}": {"family": written[target]["family"], "location": "rack"}
        }
    return yaml.safe_dump(doc, sort_keys=False), (goal,)


def _bound_and_best(model: Model, goals: tuple[Goal, ...], serial: bool) -> tuple[int, int]:
    """Return the bound with the chain, and the best makespan found with the chain left out
    (the optimum when proven; any checked plan's makespan is at least the bound too)."""
    start = default_start(model)
    graph = build_task_graph(build_facts(model, resolve_goals(model, list(goals)), start))
    bound = compute_bounds(graph, start, serial).lower
    chain = _chain_ticks(graph, start)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(rplanes.bounds.compute, "chain_change_ticks", lambda *_: 0)
        result = plan(model, goals, SolveOptions(serial=serial, time_limit=60.0))
    assert result.plan is not None, result.reason
    found = check_plan(model, result.plan, serial=serial)
    assert found == [], format_violations(found)
    assert chain <= _tool_ticks(result.plan)
    return bound, result.plan.makespan


@settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(models(), st.booleans())
def test_random_models_the_bound_with_the_chain_is_at_most_the_best_plan(
    drawn: tuple[str, tuple[Goal, ...]], serial: bool
) -> None:
    model = model_from_text(drawn[0], "<drawn>")
    bound, best = _bound_and_best(model, drawn[1], serial)
    assert bound <= best


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models(), st.booleans())
def test_random_models_more_examples_randomized(
    drawn: tuple[str, tuple[Goal, ...]], serial: bool
) -> None:
    model = model_from_text(drawn[0], "<drawn>")
    bound, best = _bound_and_best(model, drawn[1], serial)
    assert bound <= best
