"""A hand-over in the pictures and tables: both arms show it."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from svg_util import by_id, texts

from rplanes.plan import Plan, Step
from rplanes.render.gantt import carries, gantt_svg, taking_label_lines
from rplanes.render.text import plan_table
from rplanes.ui.jobs import arm_lists

L, R = "left-arm", "right-arm"
TEXT = "(HAND-OVER BOX FROM LEFT-ARM TO RIGHT-ARM)"
PLAN = Plan(
    "handing",
    [],
    [
        Step(0, 1, L, "act", "box", "(PULL BOX)", unit="box", action="remove", verb="pull"),
        Step(1, 2, L, "hand-over", "box", TEXT, unit="box", to=R),
        Step(2, 3, R, "act", "box", "(DROP BOX IN BIN)", unit="box", action="stow", verb="drop"),
    ],
)


def test_the_table_shows_a_hand_over_in_both_arms_columns() -> None:
    row = next(
        line for line in plan_table(PLAN, [R, L]).splitlines() if line.strip().startswith("1 |")
    )
    assert row.count(TEXT) == 2


def test_the_gantt_draws_a_hand_over_in_both_lanes() -> None:
    svg = gantt_svg(PLAN, [R, L])
    assert svg.count('class="box hand-over"') == 1
    assert svg.count('class="box hand-over taking"') == 1
    steps = [s for s in PLAN.steps if s.kind != "hand-over"]
    assert "hand-over" not in gantt_svg(Plan("handing", [], steps), [R, L])


def test_the_web_page_lists_a_hand_over_under_both_arms() -> None:
    lists = {entry["arm"]: [s["text"] for s in entry["steps"]] for entry in arm_lists(PLAN, [R, L])}
    assert TEXT in lists[L] and TEXT in lists[R]


def test_the_carry_passes_to_the_taking_arm_in_the_gantt() -> None:
    found = [(c.arm, c.part, c.start, c.end) for c in carries(PLAN)]
    assert found == [(L, "box", 0, 2), (R, "box", 1, 3)]


def test_the_taking_arm_of_a_hand_over_says_what_it_takes_and_from_whom() -> None:
    hand = PLAN.steps[1]
    assert taking_label_lines(hand) == ("take", "box from left-arm")
    ids = by_id(ET.fromstring(gantt_svg(PLAN, [R, L])))
    # a one-tick box: the label stands on end, the verb alone if the rest does not fit
    assert texts(ids["label-1-to"])[0] == "take"
    assert texts(ids["label-1"])[0] == "hand-over"
    wide = Plan("handing", [], [Step(0, 12, L, "hand-over", "box", TEXT, unit="box", to=R)])
    ids = by_id(ET.fromstring(gantt_svg(wide, [R, L])))
    assert texts(ids["label-0-to"]) == ["take", "box from left-arm"]
