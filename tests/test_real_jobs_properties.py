"""Properties of random models that use the real-job keys (docs/reference.md, Real jobs).

Drawn: families that stay off or not, a part's own durations, an inspection
of the replacement, a one-place storage slot, a restraint on a spare. For
each: every plan passes the checker, quick plan >= plan >= lower bound, and
the bound said by a second formulation is never above a proven optimum.
"""

from __future__ import annotations

from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_properties import LIMIT, Drawn, _solve

from rplanes import Goal, SolveOptions, Status, model_from_text
from rplanes.errors import NoPlanError


@st.composite
def real_models(draw: st.DrawFn) -> Drawn:
    """Draw a chain of units in front of a target that is swapped, some of them staying off."""
    n = draw(st.integers(1, 3))
    blockers = [f"b{i}" for i in range(n)]
    families: dict[str, Any] = {}
    for name in ("stays", "goes-back"):
        families[name] = {
            "tool": draw(st.sampled_from(("screwdriver", "bare"))),
            "arms": ["right-arm", "left-arm"],
            "actions": {
                "detach": [f"undo-{name}", "free"],
                "stow": [f"bag-{name}", draw(st.sampled_from(("bag", "slot")))],
                "unstow": [f"unbag-{name}", "free"],
                "attach": [f"do-{name}", "on"],
            },
        }
    families["stays"]["put-back"] = "false"
    if draw(st.booleans()):
        families["stays"]["durations"] = {"undo-stays": draw(st.integers(1, 3))}
    families["box"] = {
        "tool": "bare",
        "arms": draw(st.sampled_from((["right-arm", "left-arm"], ["left-arm"]))),
        "actions": {
            "remove": ["pull", "free"],
            "stow": ["slide-in", draw(st.sampled_from(("bag", "slot")))],
            "unstow": ["slide-out", "free"],
            "replace": ["seat", "seated"],
            "inspect": ["test", "tested"],
        },
        "dismantle": ["remove", "stow"],
        "reassemble": ["unstow", "replace"],
        "durations": {"test": draw(st.integers(1, 3))},
    }
    units: dict[str, Any] = {}
    for i, name in enumerate(blockers):
        units[name] = {
            "family": draw(st.sampled_from(("stays", "goes-back"))),
            "comes-before": [blockers[i + 1] if i + 1 < n else "box"],
        }
    restraint = draw(st.booleans())
    if restraint:
        units["bolt"] = {"family": "goes-back", "comes-before": ["new-box"]}
    units["box"] = {"family": "box"}
    doc: dict[str, Any] = {
        "object": "random-real-job",
        "robot": {
            "arms": ["right-arm", "left-arm"],
            "bare": {"right-arm": "null-tool-1", "left-arm": "null-tool-2"},
            "tools": ["screwdriver"],
            "tool-rack": "toolbox",
        },
        "families": families,
        "units": units,
        "spares": {"new-box": {"family": "box", "location": "slot"}},
        "scripts": {
            "swap-and-test": [
                "remove target",
                "stow target",
                "unstow replacement",
                "replace replacement",
                "inspect replacement",
            ]
        },
    }
    if draw(st.booleans()):
        doc["storage"] = {"slot": 1}
    goal = Goal(draw(st.sampled_from(("swap", "swap-and-test"))), "box", "new-box")
    return Drawn(yaml.safe_dump(doc, sort_keys=False), (goal,), draw(st.booleans()))


@settings(
    max_examples=8,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(real_models())
def test_random_real_jobs_plan_validly_with_bounds_below_the_optimum(drawn: Drawn) -> None:
    model = model_from_text(drawn.text, "<drawn>")
    fc = drawn.first_choice
    try:
        best = _solve(model, drawn.goals, SolveOptions(first_choice=fc, time_limit=LIMIT), True)
    except NoPlanError as error:
        # only a full slot rules every plan out here (one arm would hold two boxes), proven
        assert error.proven and model.storage, error
        roomy = model_from_text(drawn.text.replace("storage:\n  slot: 1\n", ""), "<drawn>")
        _solve(roomy, drawn.goals, SolveOptions(first_choice=fc, time_limit=LIMIT), True)
        return
    options = SolveOptions(first_choice=fc, formulation="bisect", lns=0.0, time_limit=LIMIT)
    bisect = _solve(model, drawn.goals, options, True)
    assert bisect.plan is not None and best.plan is not None
    if best.status is Status.OPTIMAL:
        assert max(best.lower_bound, bisect.lower_bound) <= best.plan.makespan
        assert bisect.plan.makespan == best.plan.makespan
    serial = _solve(
        model, drawn.goals, SolveOptions(serial=True, first_choice=fc, time_limit=LIMIT), True
    )
    assert best.lower_bound <= serial.plan.makespan
