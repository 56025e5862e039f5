"""Random small models with sites and travel, tool copies, a tool per action and
hand-over: every plan passes the checker, and no lower bound exceeds the optimum."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from travel_util import walk_closed

from rplanes import Goal, SolveOptions, Status, check_plan, model_from_text, plan
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.destructive import destructive_bound
from rplanes.check.checker import format_violations
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start

TOOLS = ("bare", "driver", "right-gripper", "left-gripper")


@st.composite
def models(draw: st.DrawFn) -> str:
    """Return the text of a chain of 2-3 units, the last one the target, with random
    sites, travel, copies, per-action tools and hand-over."""
    count = draw(st.integers(2, 3))
    units = [f"u{i}" for i in range(count)]
    places = [*units, "bin", "rack", "home"]
    site_of = {p: draw(st.sampled_from(["a", "b", "c", None])) for p in places}
    sites: dict[str, list[str]] = {}
    for place, site in site_of.items():
        if site is not None:
            sites.setdefault(site, []).append(place)
    names = sorted(sites) + [p for p in places if site_of[p] is None]
    pairs = [(x, y) for i, x in enumerate(names) for y in names[i + 1 :]]
    travel = draw(st.lists(st.sampled_from(pairs), unique=True, max_size=3)) if pairs else []
    copies = draw(st.integers(1, 2))
    hand = draw(st.booleans())
    lines = [
        "object: random",
        "robot:",
        "  arms: [right-arm, left-arm]",
        "  bare: {right-arm: right-gripper, left-arm: left-gripper}",
        f"  tools: [{{driver: {copies}}}]",
        "  tool-rack: rack",
        f"  hand-over: {'true' if hand else 'false'}",
    ]
    if sites:
        lines.append("sites:")
        lines += [f"  {s}: [{', '.join(ps)}]" for s, ps in sorted(sites.items())]
    ticks = {pair: draw(st.integers(1, 4)) for pair in travel}
    far = draw(st.integers(1, 3)) if draw(st.booleans()) else None
    if travel:
        lines.append("travel:")
        closed = walk_closed(ticks, names, 1 if far is None else far)
        lines += [f"  - [{x}, {y}, {closed[(x, y)]}]" for x, y in travel]
    if far is not None:
        lines.append(f"durations: {{travel: {far}, move: 1}}")
    lines += ["families:", "  part:", f"    tool: {draw(st.sampled_from(['bare', 'driver']))}"]
    lines += ["    arms: [right-arm, left-arm]", "    actions:"]
    for action, verb, where in (
        ("detach", "undo", "freespace"),
        ("stow", "drop", "bin"),
        ("unstow", "lift", "freespace"),
        ("attach", "fix", "mount"),
        ("remove", "pull", "freespace"),
    ):
        own = draw(st.sampled_from([None, *TOOLS]))
        lines.append(f"      {action}: [{verb}, {where}{', ' + own if own else ''}]")
    lines.append("units:")
    for i, unit in enumerate(units):
        before = f", comes-before: [{units[i + 1]}]" if i + 1 < count else ""
        lines.append(f"  {unit}: {{family: part{before}}}")
    return "\n".join(lines) + "\n"


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_plans_are_valid_and_bounds_at_most_the_optimum(text: str) -> None:
    model = model_from_text(text, "random.yaml")
    goal = Goal("stow", sorted(model.units)[-1])
    try:
        result = plan(model, [goal], SolveOptions(time_limit=20))
    except NoPlanError:  # the tools and arms may leave none: a take and its put by one arm
        return
    assert result.plan is not None
    found = check_plan(model, result.plan)
    assert found == [], f"{text}\n{format_violations(found)}"
    if result.status is Status.OPTIMAL:
        start = default_start(model)
        graph = build_task_graph(build_facts(model, [goal], start))
        bounds = compute_bounds(graph, start)
        assert bounds.lower <= result.plan.makespan, text
        assert destructive_bound(graph, bounds).lower <= result.plan.makespan, text
