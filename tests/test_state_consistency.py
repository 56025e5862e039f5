"""State files checked for consistency, not only for form (rplanes.load.state_consistency).

Each contradiction is exit 2 with its key path; every state `rplanes state` writes
(every tick of the seed plan and a satellite plan, with and without faults) has none.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from test_cli import LASER, ROOT, run_main

from rplanes import Goal, load_model, plan
from rplanes.errors import ModelError
from rplanes.load.state import state_from_text, state_text
from rplanes.model import Faults, Model
from rplanes.replan.state import state_at

MODEL = load_model(LASER)
SATELLITE = load_model(ROOT / "facts" / "simple-satellite.yaml")

# the state at tick 12 of the seed plan, then one contradiction each
AT_12 = """\
arms:
  right-arm: {place: toolbox, holds: screwdriver}
  left-arm: {place: blanket, holds: null-tool-2, carries: blanket}
parts:
  screw1: {status: stowed, place: tool-box, after: stow}
  screw2: {status: stowed, place: tool-box, after: stow}
  door1: {status: loose, after: detach}
  blanket: {status: loose, after: remove}
"""

CONTRADICTIONS = {
    "a part in both hands": (
        AT_12.replace("holds: screwdriver}", "holds: null-tool-1, carries: blanket}"),
        "arms.right-arm.carries",
    ),
    "stowed at an unknown place": (
        AT_12.replace(
            "screw1: {status: stowed, place: tool-box", "screw1: {status: stowed, place: rack"
        ),
        "parts.screw1.place",
    ),
    "two primitives under way on one arm": (
        AT_12
        + "under-way:\n- {arm: right-arm, ticks: 1, kind: move}\n"
        + "- {arm: right-arm, ticks: 1, kind: release, tool: screwdriver, place: toolbox}\n",
        "under-way[1].arm",
    ),
    "an unknown part under way": (
        AT_12.replace("place: toolbox, holds: screwdriver", "place: screw1, holds: screwdriver")
        + "under-way:\n- {arm: right-arm, ticks: 1, kind: act, place: screw1, part: screw9, "
        "action: detach}\n",
        "under-way[0].part",
    ),
    "a plug into what is no connection": (
        AT_12 + "  radar-rt-cable: {status: attached, plugged: [door1]}\n",
        "parts.radar-rt-cable.plugged",
    ),
    "a part carried with the wrong tool": (
        AT_12.replace(
            "holds: null-tool-2, carries: blanket", "holds: screwdriver, carries: blanket"
        ).replace("holds: screwdriver}", "holds: null-tool-1}"),
        "arms.left-arm.holds",
    ),
    "an arm at no place": (AT_12.replace("place: blanket,", "place: moon,"), "arms.left-arm.place"),
    "a lost arm's step under way": (
        AT_12.replace("carries: blanket}", "carries: blanket, lost: true}")
        + "under-way:\n- {arm: left-arm, ticks: 1, kind: move}\n",
        "under-way[0].arm",
    ),
    "an act under way that the status contradicts": (
        AT_12.replace("place: toolbox, holds: screwdriver", "place: screw1, holds: screwdriver")
        + "under-way:\n- {arm: right-arm, ticks: 1, kind: act, place: screw1, part: screw1, "
        "action: detach}\n",
        "parts.screw1.status",
    ),
}


@pytest.mark.parametrize("case", sorted(CONTRADICTIONS))
def test_a_contradiction_is_reported_at_its_key(case: str) -> None:
    text, key = CONTRADICTIONS[case]
    state_from_text(AT_12, MODEL)  # the state it was made from is consistent
    with pytest.raises(ModelError) as caught:
        state_from_text(text, MODEL, "s.yaml")
    keys = [p.key for p in caught.value.problems]
    assert key in keys, keys
    assert all(p.fix and p.line is not None for p in caught.value.problems)


@pytest.mark.parametrize("case", sorted(CONTRADICTIONS))
def test_the_cli_refuses_a_contradiction_with_exit_2(case: str, tmp_path: Path) -> None:
    text, key = CONTRADICTIONS[case]
    path = tmp_path / "state.yaml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_main(["solve", LASER, "stow", "radar-rt-cable", "--start", str(path)])
    assert (code, out) == (2, "") and f" {key}: " in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("model", "goal"),
    [
        (MODEL, Goal("stow", "radar-rt-cable")),
        (SATELLITE, Goal("swap", "power-distribution-unit", "new-box")),
    ],
    ids=["laser", "satellite"],
)
def test_every_state_written_reads_back_with_no_contradiction(model: Model, goal: Goal) -> None:
    base = plan(model, [goal]).plan
    assert base is not None
    faults = [Faults(), *(Faults(lost_arms=(arm,)) for arm in model.robot.arms)]
    for at in range(base.makespan + 1):
        for fault in faults:
            state = state_at(model, base, at, fault)
            again = state_from_text(state_text(model, state, at), model)
            assert again.carrying == state.carrying and again.under_way == state.under_way
