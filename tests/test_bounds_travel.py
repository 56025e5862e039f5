"""The site-aware part of the lower bound (rplanes.bounds.travel): the distances it
reads, that it adds nothing where every move lasts alike, that it raises the bound
where travel binds, and that it never exceeds a proven optimum."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from unittest import mock

import pytest
from clingo import Symbol
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from travel_util import walk_closed

from rplanes import (
    Goal,
    SolveOptions,
    Status,
    check_plan,
    load_model,
    model_from_text,
    plan,
    resolve_goals,
)
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.travel import SiteMap, travel_varies
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, default_start
from rplanes.plan import Plan, Step
from rplanes.replan.state import state_at

ROOT = Path(__file__).resolve().parent.parent


def _task(**fields: object) -> TaskGraph:
    base: dict[str, object] = dict(
        jobs={}, prec=[], carry={}, move_ticks=1, release_ticks=1, acquire_ticks=1, rack="rack"
    )
    return TaskGraph(**{**base, **fields})  # type: ignore[arg-type]


def test_distances_are_shortest_walks_over_the_travel_table() -> None:
    # a-c is given as 9, but a-b-c walks it in 2 + 3; an unnamed place costs the
    # travel ticks (4) each way; two places of one site are a move apart.
    task = _task(
        sites={"a1": "a", "a2": "a", "b1": "b", "c1": "c"},
        gaps={("a", "c"): 9, ("c", "a"): 9, ("a", "b"): 2, ("b", "a"): 2},
        travel_ticks=4,
    )
    sites = SiteMap(task, ["a1", "a2", "b1", "c1", "x"])
    assert sites.between("a1", "c1") == 6  # a-b 2, then b-c 4 (the travel ticks)
    assert sites.between("c1", "a2") == 6
    assert sites.between("a1", "a2") == 1
    assert sites.between("a1", "a1") == 0
    assert sites.between("x", "c1") == 4
    assert sites.between("b1", "x") == 4
    assert sites.entry("a") == 2


def test_a_way_out_and_back_may_beat_a_move_within_a_site() -> None:
    task = _task(
        move_ticks=5,
        sites={"a1": "a", "a2": "a"},
        gaps={("a", "b"): 1, ("b", "a"): 1},
        travel_ticks=7,
    )
    sites = SiteMap(task, ["a1", "a2", "b"])
    assert sites.between("a1", "a2") == 2
    assert sites.arrival("a2") == 1


def _bounds(model: Model, goal: Goal) -> tuple[TaskGraph, int]:
    start = default_start(model)
    graph = build_task_graph(build_facts(model, resolve_goals(model, [goal]), start))
    return graph, compute_bounds(graph, start).lower


@pytest.mark.parametrize(
    ("name", "script", "unit", "lower"),
    [
        ("laser-station", "swap", "comm-antenna", 59),
        ("simple-satellite", "swap", "battery-box", 20),
    ],
)
def test_models_whose_moves_last_alike_skip_it(
    name: str, script: str, unit: str, lower: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    model = load_model(ROOT / "facts" / f"{name}.yaml")
    graph, found = _bounds(model, Goal(script, unit))
    assert not travel_varies(graph)

    def refuse(*args: object) -> None:
        raise AssertionError("the travel term ran on a model without travel")

    monkeypatch.setattr("rplanes.bounds.compute.travel_bounds", refuse)
    assert _bounds(model, Goal(script, unit))[1] == found == lower


def _far_bin(travel_ticks: int, hand_over: bool = False) -> str:
    """Return a model of two units in a bay, their bin far away in the stores."""
    return f"""object: far-bin
robot:
  arms: [right-arm, left-arm]
  bare: {{right-arm: right-gripper, left-arm: left-gripper}}
  tools: [driver]
  tool-rack: rack
  hand-over: {"true" if hand_over else "false"}
sites:
  bay: [u0, u1]
  stores: [bin]
  base: [rack, home]
travel:
  - [bay, stores, {travel_ticks}]
  - [base, bay, 2]
  - [base, stores, {travel_ticks}]
families:
  part:
    tool: bare
    arms: [right-arm, left-arm]
    actions:
      detach: [undo, freespace]
      stow: [drop, bin]
      unstow: [lift, freespace]
      attach: [fix, mount]
      remove: [pull, freespace]
units:
  u0: {{family: part, comes-before: [u1]}}
  u1: {{family: part}}
"""


@pytest.mark.parametrize("hand_over", [False, True])
def test_a_carried_part_travels_to_its_put(hand_over: bool) -> None:
    # u1 is pulled in the bay and dropped in the bin 6 ticks away (by any way): no
    # plan is shorter than home to the bay (2), u0, the pull, the travel, the drop.
    model = model_from_text(_far_bin(6, hand_over), "far-bin.yaml")
    goal = Goal("stow", "u1")
    graph, lower = _bounds(model, goal)
    assert travel_varies(graph)
    result = plan(model, [goal], SolveOptions(time_limit=60))
    assert result.status is Status.OPTIMAL
    assert check_plan(model, result.plan) == []
    assert 2 + 1 + 1 + 6 + 1 <= lower <= result.plan.makespan


def test_the_bundled_battery_change_stays_under_its_optimum() -> None:
    model = load_model(ROOT / "facts" / "hubble-sm4-battery.yaml")
    goal = Goal("swap", "battery-module", "new-battery-module")
    graph, lower = _bounds(model, goal)
    assert travel_varies(graph)
    assert lower <= 48  # proven optimum


@st.composite
def models(draw: st.DrawFn) -> str:
    """Return a chain of 2-4 units in random sites, with a random travel table cut to
    its walks (the loader refuses a move longer than a walk), random durations and
    maybe hand-over."""
    count = draw(st.integers(2, 4))
    units = [f"u{i}" for i in range(count)]
    places = [*units, "bin", "rack", "home"]
    site_of = {p: draw(st.sampled_from(["a", "b", "c", None])) for p in places}
    sites: dict[str, list[str]] = {}
    for place, site in site_of.items():
        if site is not None:
            sites.setdefault(site, []).append(place)
    names = sorted(sites) + [p for p in places if site_of[p] is None]
    pairs = [(x, y) for i, x in enumerate(names) for y in names[i + 1 :]]
    table = draw(st.lists(st.sampled_from(pairs), unique=True, max_size=4)) if pairs else []
    hand = draw(st.booleans())
    lines = [
        "object: random",
        "robot:",
        "  arms: [right-arm, left-arm]",
        "  bare: {right-arm: right-gripper, left-arm: left-gripper}",
        f"  tools: [{{driver: {draw(st.integers(1, 2))}}}]",
        "  tool-rack: rack",
        f"  hand-over: {'true' if hand else 'false'}",
    ]
    if sites:
        lines.append("sites:")
        lines += [f"  {s}: [{', '.join(ps)}]" for s, ps in sorted(sites.items())]
    ticks = {pair: draw(st.integers(1, 7)) for pair in table}
    move, far = draw(st.integers(1, 2)), draw(st.integers(1, 5))
    if table:  # drawn at random, then cut to the walks, as the loader requires
        lines.append("travel:")
        closed = walk_closed(ticks, names, far)
        lines += [f"  - [{x}, {y}, {closed[(x, y)]}]" for x, y in table]
    lines.append(f"durations: {{travel: {far}, move: {move}}}")
    lines += ["families:", "  part:", f"    tool: {draw(st.sampled_from(['bare', 'driver']))}"]
    arms = draw(st.sampled_from(["[right-arm, left-arm]", "[left-arm, right-arm]", "[right-arm]"]))
    lines += [f"    arms: {arms}", "    actions:"]
    for action, verb, where in (
        ("detach", "undo", "freespace"),
        ("stow", "drop", "bin"),
        ("unstow", "lift", "freespace"),
        ("attach", "fix", "mount"),
        ("remove", "pull", "freespace"),
        ("adjust-in", "tighten", "tight"),
    ):
        lines.append(f"      {action}: [{verb}, {where}]")
    carried = draw(st.booleans())
    lines.append(f"    dismantle: [{'remove, stow' if carried else 'detach'}]")
    lines.append(f"    reassemble: [{'unstow, attach' if carried else 'attach'}]")
    lines.append("units:")
    for i, unit in enumerate(units):
        before = f", comes-before: [{units[i + 1]}]" if i + 1 < count else ""
        lines.append(f"  {unit}: {{family: part{before}}}")
    return "\n".join(lines) + "\n"


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models(), st.booleans(), st.booleans())
def test_the_bound_never_exceeds_a_proven_optimum(text: str, stow: bool, serial: bool) -> None:
    model = model_from_text(text, "random.yaml")
    last = sorted(model.units)[-1]
    goal = Goal("stow", last) if stow else Goal("adjust-in", last)
    # the optimum proven without the travel term, whose heads and tails would
    # narrow the search's windows: a wrong one could not show here
    with mock.patch("rplanes.bounds.compute.travel_varies", lambda graph: False):
        try:
            result = plan(model, [goal], SolveOptions(time_limit=20, serial=serial))
        except NoPlanError:  # the arms and tools may leave none
            return
    assert check_plan(model, result.plan, serial=serial) == [], text
    start = default_start(model)
    graph = build_task_graph(build_facts(model, [goal], start))
    bounds = compute_bounds(graph, start, serial)
    if result.status is Status.OPTIMAL:
        assert bounds.lower <= result.plan.makespan, text
    # every job of the plan found starts no earlier than its head, with its tail after
    for step in result.plan.steps:
        job = _job_of(graph, step)
        if job is not None:
            assert step.start >= bounds.earliest[job], (text, step)
            assert result.plan.makespan - step.start >= bounds.tail[job], (text, step)


def _job_of(graph: TaskGraph, step: Step) -> Symbol | None:
    """Return the job a plan step does, if one only matches it."""
    found = [
        s
        for s, job in graph.jobs.items()
        if job.kind == step.kind
        and job.part == step.unit
        and job.place == step.place
        and (step.kind != "act" or job.action == step.action)
    ]
    return found[0] if len(found) == 1 else None


def test_a_model_of_one_site_has_no_way_in() -> None:
    task = _task(sites={"a1": "a", "a2": "a"}, travel_ticks=3, places=frozenset({"a1", "a2"}))
    sites = SiteMap(task, ["a1", "a2"])
    assert sites.between("a1", "a2") == 1
    assert sites.entry("a") == 1
    assert sites.arrival("a2") == 1


def _move(arm: str, start: int, end: int, place: str) -> Step:
    return Step(start, end, arm, "move", place, f"(MOVE {arm.upper()} TO {place.upper()})")


def test_a_walk_may_stop_on_the_way_where_the_table_is_no_metric() -> None:
    # bay-stores is 6 in the table, but bay-base-stores walks it in 2 + 1: the bound
    # reads the walk, so it stays under this checked plan of 12 ticks.
    # The loader refuses such a table (test_loader_real); a model built in code may.
    loaded = model_from_text(_far_bin(6), "far-bin.yaml")
    model = replace(loaded, travel={frozenset(("bay", "stores")): 6, frozenset(("base", "bay")): 2})
    goal = Goal("stow", "u1")
    right, left = "right-arm", "left-arm"
    steps = [
        _move(right, 0, 2, "u0"),
        Step(2, 3, right, "act", "u0", "(UNDO U0)", unit="u0", action="detach", verb="undo"),
        _move(right, 3, 5, "home"),
        _move(right, 5, 6, "bin"),
        Step(6, 7, right, "act", "bin", "(DROP U0 IN BIN)", unit="u0", action="stow", verb="drop"),
        Step(7, 8, right, "act", "bin", "(LIFT U0)", unit="u0", action="unstow", verb="lift"),
        _move(right, 8, 9, "home"),
        _move(right, 9, 11, "u0"),
        Step(
            11, 12, right, "act", "u0", "(FIX U0 TO MOUNT)", unit="u0", action="attach", verb="fix"
        ),
        _move(left, 1, 3, "u1"),
        Step(3, 4, left, "act", "u1", "(PULL U1)", unit="u1", action="remove", verb="pull"),
        _move(left, 4, 6, "home"),
        _move(left, 6, 7, "bin"),
        Step(8, 9, left, "act", "bin", "(DROP U1 IN BIN)", unit="u1", action="stow", verb="drop"),
    ]
    walked = Plan("far-bin", [goal], steps)
    assert check_plan(model, walked) == []
    graph, lower = _bounds(model, goal)
    assert travel_varies(graph)
    assert lower <= walked.makespan == 12


def test_sites_no_travel_entry_names_are_all_alike() -> None:
    # 400 places, each a site of its own: the walks are found over the named sites
    # and one stand-in for the rest, at once.
    places = [f"p{i}" for i in range(400)]
    task = _task(
        gaps={("p0", "p1"): 1, ("p1", "p0"): 1},
        travel_ticks=5,
        places=frozenset(places),
    )
    sites = SiteMap(task, places)
    assert len(sites.vertices) == 3
    assert sites.between("p0", "p1") == 1
    assert sites.between("p0", "p7") == 5
    assert sites.between("p8", "p9") == 5
    assert sites.loop("p8") == 10
    assert sites.loop("p0") == 2
    assert sites.arrival("p1") == 1
    assert sites.arrival("p9") == 5


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models(), st.integers(1, 30))
def test_from_a_mid_work_state_the_bound_stays_under_the_rest_of_a_plan(
    text: str, cut: int
) -> None:
    model = model_from_text(text, "random.yaml")
    goal = Goal("stow", sorted(model.units)[-1])
    with mock.patch("rplanes.bounds.compute.travel_varies", lambda graph: False):
        try:
            result = plan(model, [goal], SolveOptions(time_limit=20))
        except NoPlanError:
            return
    at = min(cut, result.plan.makespan - 1)
    state = state_at(model, result.plan, at)
    try:
        graph = build_task_graph(build_facts(model, [goal], state))
    except NoPlanError:  # nothing left to do
        return
    # the plan's own steps from `at` on finish the work from that state
    assert compute_bounds(graph, state).lower <= result.plan.makespan - at, (text, at)


def test_who_does_a_chain_binds_on_a_generated_satellite() -> None:
    from rplanes.generate.real import RealOptions, realize
    from rplanes.generate.satellite import generate_model

    generated = generate_model(10, 1)
    model = model_from_text(realize(generated.text, RealOptions(sites=True)), "gen.yaml")
    start = default_start(model)
    goals = resolve_goals(model, generated.goals()[:1])
    graph = build_task_graph(build_facts(model, goals, start))
    with mock.patch("rplanes.bounds.travel.CHAINS", 0):
        without = compute_bounds(graph, start).lower
    # the solver proves 70 (80 s); the chain's arms must walk to the rack and back
    # between the screws, the boxes and the cables
    assert without == 34
    assert compute_bounds(graph, start).lower == 43
