"""asp/dismantle.lp on tiny facts and on the laser station: each goal's dismantle set.

The tests ground the file, or the shortest stack of files it reads from, on
hand-written facts and state with clintest (tests/asp_util.py) the atoms it
defines as a literal set, or that there is no answer set.
"""

from __future__ import annotations

from pathlib import Path

from asp_util import expect_atoms, solve_one
from task_facts import DISMANTLE

from rplanes.ground.encodings import TASK_FILES
from rplanes.ground.facts import build_facts
from rplanes.load.loader import load_model
from rplanes.model import Goal


def test_before_is_the_transitive_closure_of_a_chain() -> None:
    facts = "comes_before(a,b). comes_before(b,c). target(1,c)."
    expect_atoms(
        facts,
        "before",
        "needed",
        "blocker",
        files=DISMANTLE,
        equal=[
            "before(a,b)",
            "before(a,c)",
            "before(b,c)",
            "blocker(a)",
            "blocker(b)",
            "needed(1,a)",
            "needed(1,b)",
        ],
    )


def test_diamond_gives_each_unit_once_and_goals_their_own_sets() -> None:
    facts = """
    comes_before(a,b). comes_before(a,c). comes_before(b,d). comes_before(c,d).
    target(1,d). target(2,b).
    """
    expect_atoms(
        facts,
        "before",
        "needed",
        "blocker",
        files=DISMANTLE,
        equal=[
            "before(a,b)",
            "before(a,c)",
            "before(a,d)",
            "before(b,d)",
            "before(c,d)",
            "blocker(a)",
            "blocker(b)",
            "blocker(c)",
            "needed(1,a)",
            "needed(1,b)",
            "needed(1,c)",
            "needed(2,a)",
        ],
    )


def test_a_target_nothing_comes_before_has_an_empty_dismantle_set() -> None:
    facts = "comes_before(a,b). target(1,a)."
    expect_atoms(facts, "needed", "blocker", files=DISMANTLE, equal=[])


LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")


def _expect_laser_needed(goal: Goal, equal: list[str]) -> None:
    expect_atoms(build_facts(LASER, [goal]), "needed", files=DISMANTLE, equal=equal)


def test_laser_station_stow_radar_rt_cable_dismantles_screws_door_and_blanket() -> None:
    _expect_laser_needed(
        Goal("stow", "radar-rt-cable"),
        equal=[
            'needed(1,"blanket")',
            'needed(1,"door1")',
            'needed(1,"screw1")',
            'needed(1,"screw2")',
        ],
    )


def test_laser_station_comm_antenna_dismantles_all_but_the_two_antennas() -> None:
    # By hand from facts/laser-station.yaml (comes-after read as the inverse):
    # comm-antenna <- comm-antenna-cable, comm-receiver-transmitter;
    # comm-antenna-cable <- radar-power-cable;
    # comm-receiver-transmitter <- radar-antenna-cable, radar-power-cable,
    #   radar-rt-cable, radar-receiver-transmitter, comm-antenna-cable;
    # radar-receiver-transmitter <- radar-antenna-cable, radar-power-cable,
    #   radar-rt-cable, blanket;
    # radar-power-cable <- blanket, radar-antenna-cable, radar-rt-cable;
    # radar-antenna-cable, radar-rt-cable <- blanket <- door1 <- screw1, screw2.
    # radar-antenna comes after the receiver-transmitters, before nothing.
    _expect_laser_needed(
        Goal("adjust-in", "comm-antenna"),
        equal=[
            'needed(1,"blanket")',
            'needed(1,"comm-antenna-cable")',
            'needed(1,"comm-receiver-transmitter")',
            'needed(1,"door1")',
            'needed(1,"radar-antenna-cable")',
            'needed(1,"radar-power-cable")',
            'needed(1,"radar-receiver-transmitter")',
            'needed(1,"radar-rt-cable")',
            'needed(1,"screw1")',
            'needed(1,"screw2")',
        ],
    )


def test_laser_station_units_outside_the_dismantle_set_get_no_step() -> None:
    facts = build_facts(LASER, [Goal("stow", "radar-rt-cable")])
    answer = solve_one(TASK_FILES, facts)
    assert answer is not None
    parts = sorted({x.string for _, x in answer.args("step_part")})
    # the cable's unplugs at the two receiver-transmitters are the cable's own steps
    assert parts == ["blanket", "door1", "radar-rt-cable", "screw1", "screw2"]
    untouched = set(LASER.units) - set(parts)
    assert untouched == {
        "comm-antenna",
        "comm-antenna-cable",
        "comm-receiver-transmitter",
        "radar-antenna",
        "radar-antenna-cable",
        "radar-power-cable",
        "radar-receiver-transmitter",
    }
    # nor any list: no job at all, not even one a plan could skip
    assert sorted(x.string for (x,) in answer.args("involved")) == parts
