"""Property tests: the planner on small random models, every plan through the checker.

Hypothesis draws a model of 2-6 units (a random comes-before DAG, random
families with the screwdriver or the bare tool and random arm lists, random
connections) and one or two goals (stow, swap, adjust-in, adjust-out), writes it
as YAML and reads it with `rplanes.model_from_text`, so the loader validates
every drawn model. On each the planner must give plans the checker accepts in
two-arm and serial mode, the two-arm optimum never exceeds the serial one, and
quick plan >= optimum >= lower bound: the plan file's, and every bound the
progress says while the search refutes horizons (bisecting as well).

The default run is derandomized (the same examples every run, so a failure
reproduces); `--slow` adds a randomized run with more examples.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rplanes import (
    Goal,
    Model,
    SolveOptions,
    SolveResult,
    Status,
    check_plan,
    model_from_text,
    plan,
)
from rplanes.check.checker import format_violations

ARM_LISTS = (("right-arm",), ("left-arm",), ("right-arm", "left-arm"), ("left-arm", "right-arm"))
SCRIPTS = ("stow", "swap", "adjust-in", "adjust-out")
STOW_PLACES = ("tool-box", "rack")
SPARE_PLACES = ("rack", "toolbox", "tool-box")  # toolbox is the tool rack
LIMIT = 60.0  # seconds per solve
RISE = re.compile(r"lower bound (\d+) at ")  # a progress line: the bound rose


@dataclass(frozen=True)
class Drawn:
    """A drawn model, as the YAML text the loader reads, its goals and the arm mode."""

    text: str
    goals: tuple[Goal, ...]
    first_choice: bool


def _table(family: str, stow_place: str) -> dict[str, list[str]]:
    """Return a full action table whose verbs name the family."""
    return {
        "detach": [f"loosen-{family}", "freespace"],
        "remove": [f"pull-{family}", "freespace"],
        "stow": [f"put-{family}", stow_place],
        "unstow": [f"take-{family}", "freespace"],
        "attach": [f"fix-{family}", "satellite"],
        "replace": [f"set-{family}", "satellite"],
        "adjust-in": [f"push-{family}", "inset"],
        "adjust-out": [f"pull-{family}", "outset"],
    }


@st.composite
def models(draw: st.DrawFn) -> Drawn:
    """Draw a small model and one or two goals on distinct targets."""
    n = draw(st.integers(2, 6))
    units = [f"u{i}" for i in range(n)]
    families: dict[str, dict[str, Any]] = {}
    for f in range(draw(st.integers(1, min(3, n)))):
        name = f"fam{f}"
        family: dict[str, Any] = {
            "tool": draw(st.sampled_from(("screwdriver", "bare"))),
            "arms": list(draw(st.sampled_from(ARM_LISTS))),
            "actions": _table(name, draw(st.sampled_from(STOW_PLACES))),
            # on the family, so that a spare of a plugged unit's family can plug in too
            "unplug": f"unplug-{name}",
            "plug": f"plug-{name}",
        }
        if draw(st.booleans()):  # a door: swings open, not carried away
            family["dismantle"] = ["detach"]
            family["reassemble"] = ["attach"]
        families[name] = family
    written: dict[str, dict[str, Any]] = {}
    for i, unit in enumerate(units):
        entry: dict[str, Any] = {"family": draw(st.sampled_from(sorted(families)))}
        later = units[i + 1 :]
        before = draw(st.lists(st.sampled_from(later), unique=True, max_size=2)) if later else []
        if before:
            entry["comes-before"] = before
        others = [u for u in units if u != unit]
        connects = draw(st.lists(st.sampled_from(others), unique=True, max_size=2))
        if connects:
            entry["connects"] = connects
        written[unit] = entry
    targets = draw(st.lists(st.sampled_from(units), unique=True, min_size=1, max_size=2))
    goals = tuple(Goal(draw(st.sampled_from(SCRIPTS)), target) for target in targets)
    spares = {
        f"spare-{goal.target}": {
            "family": written[goal.target]["family"],
            "location": draw(st.sampled_from(SPARE_PLACES)),
        }
        for goal in goals
        if goal.script == "swap"
    }
    doc: dict[str, Any] = {
        "object": "random-object",
        "robot": {
            "arms": ["right-arm", "left-arm"],
            "bare": {"right-arm": "null-tool-1", "left-arm": "null-tool-2"},
            "tools": ["screwdriver"],
            "tool-rack": "toolbox",
        },
        "families": families,
        "units": written,
    }
    if spares:
        doc["spares"] = spares
    if draw(st.booleans()):
        doc["durations"] = {"move": draw(st.integers(1, 2)), "loosen-fam0": 2}
    return Drawn(yaml.safe_dump(doc, sort_keys=False), goals, draw(st.booleans()))


def _solve(
    model: Model, goals: tuple[Goal, ...], options: SolveOptions, proven: bool
) -> SolveResult:
    """Solve and return the result once its plan checks and its bounds hold.

    `proven`: insist that the solve end proven optimal within its time limit.
    """
    said: list[str] = []
    result = plan(model, goals, options, progress=said.append)
    assert result.plan is not None
    # the plan file carries the bound; every bound said while it rose is at most it
    assert result.plan.lower_bound == result.lower_bound
    rises = [int(m.group(1)) for m in map(RISE.match, said) if m]
    assert all(bound <= result.lower_bound for bound in rises), said
    found = check_plan(model, result.plan, serial=options.serial, first_choice=options.first_choice)
    assert found == [], format_violations(found)
    assert result.quick_makespan >= result.plan.makespan >= result.lower_bound
    assert result.plan.optimal == (result.status is Status.OPTIMAL)
    if result.costs:
        assert result.costs[-1] == len(result.plan.steps)  # the last level counts primitives
    if proven:
        assert result.status is Status.OPTIMAL, result.reason
    return result


def objective(model: Model, result: SolveResult) -> tuple[int, int, int]:
    """Return the objective of docs/reference.md, counted on the plan itself.

    (makespan, acts, unplugs and plugs by an arm other than the part's first
    choice, primitives).
    """
    steps = result.plan.steps
    off = sum(1 for s in steps if s.unit is not None and s.arm != model.part(s.unit).arms[0])
    return (result.plan.makespan, off, len(steps))


def _check_properties(drawn: Drawn, proven: bool = True) -> None:
    model = model_from_text(drawn.text, "<drawn>")
    fc = drawn.first_choice
    two_arm = _solve(model, drawn.goals, SolveOptions(first_choice=fc, time_limit=LIMIT), proven)
    serial = _solve(
        model, drawn.goals, SolveOptions(serial=True, first_choice=fc, time_limit=LIMIT), proven
    )
    # A serial plan is a two-arm plan too.
    assert two_arm.lower_bound <= serial.plan.makespan
    # Bisecting refutes horizons on the way: its bound, said at each, is never above
    # the optimum proven by the others (nor is any formulation's).
    options = SolveOptions(first_choice=fc, formulation="bisect", lns=0.0, time_limit=LIMIT)
    bisect = _solve(model, drawn.goals, options, proven)
    assert bisect.plan is not None
    for best in (two_arm, bisect):
        if best.status is Status.OPTIMAL:
            assert max(two_arm.lower_bound, bisect.lower_bound) <= best.plan.makespan
    if two_arm.status is Status.OPTIMAL:
        assert two_arm.plan.makespan <= serial.plan.makespan
    # Branch and bound from the quick plan proves the same optimum, every level.
    options = SolveOptions(first_choice=fc, formulation="fixed", time_limit=LIMIT)
    fixed = _solve(model, drawn.goals, options, proven)
    if fixed.status is Status.OPTIMAL and two_arm.status is Status.OPTIMAL:
        assert objective(model, fixed) == objective(model, two_arm)
    if two_arm.status is Status.OPTIMAL:
        assert fixed.lower_bound <= two_arm.plan.makespan


@settings(
    max_examples=25,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(models())
def test_random_models_plan_validly_and_two_arms_never_lose(drawn: Drawn) -> None:
    _check_properties(drawn)


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_random_models_more_examples_randomized(drawn: Drawn) -> None:
    # Some drawn models take minutes to prove optimal (a 5-unit one took 18 s two-arm
    # and over 60 s serial): here a solve may end unproven, but its plan must check.
    _check_properties(drawn, proven=False)
