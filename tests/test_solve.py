"""End-to-end solves on the models of facts/, every plan through the independent checker.

- the seed's Figure 9 (docs/reference.md, The seed's example), in serial first-choice mode;
- every unit of both models as the target of every seed script its table
  allows, two-arm and serial, proven optimal, against the optima found so far;
- several goals in one plan, model durations, and names that look like ASP;
- the bugs these tests found, with the smallest reproduction of each.

Solves slower than about 2 s are marked `slow` (run them with `--slow`); the
goals fast enough for the default run are listed in `FAST`.
"""

from __future__ import annotations

import functools
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml

from rplanes import (
    Goal,
    Model,
    ModelError,
    SolveOptions,
    SolveResult,
    Status,
    check_plan,
    load_model,
    model_from_text,
    plan,
    resolve_goals,
)
from rplanes.check.checker import format_violations
from rplanes.errors import NoPlanError
from rplanes.load.loader import dismantle_set
from rplanes.model import HOME, PRIMITIVE_KINDS
from rplanes.plan import Plan, Step

FACTS = Path(__file__).resolve().parent.parent / "facts"
LASER_FILE = FACTS / "laser-station.yaml"
SATELLITE_FILE = FACTS / "simple-satellite.yaml"
MODELS: dict[str, Model] = {
    "laser-station": load_model(LASER_FILE),
    "simple-satellite": load_model(SATELLITE_FILE),
}
LASER = MODELS["laser-station"]
SATELLITE = MODELS["simple-satellite"]
SEED_SCRIPTS = ("stow", "swap", "adjust-in", "adjust-out")

# A solve that needs longer than this fails its test as not proven optimal.
TIME_LIMIT = 120.0

TWO_ARM = SolveOptions(time_limit=TIME_LIMIT)
SERIAL = SolveOptions(serial=True, time_limit=TIME_LIMIT)
# The serial plan of a goal only bounds the two-arm optimum from above, and proving
# the serial optimum of the deep goals takes longer than this (docs/benchmarks.md):
# the per-goal test checks it, and compares with it, without requiring the proof.
SERIAL_BOUND = SolveOptions(serial=True, time_limit=30.0)
SERIAL_FIRST_CHOICE = SolveOptions(serial=True, first_choice=True, time_limit=TIME_LIMIT)


def checked(model: Model, result: SolveResult, options: SolveOptions) -> Plan:
    """Return the plan of `result` once the checker accepts it and it is proven optimal.

    SERIAL_BOUND solves need only pass the checker.
    """
    found = check_plan(model, result.plan, serial=options.serial, first_choice=options.first_choice)
    assert found == [], format_violations(found)
    if options is not SERIAL_BOUND:
        assert result.status is Status.OPTIMAL, f"{result.status}: {result.reason}"
        assert result.plan.optimal
    return result.plan


def solve(model: Model, goals: Sequence[Goal], options: SolveOptions = TWO_ARM) -> SolveResult:
    """Solve `goals` on `model` and check the plan."""
    result = plan(model, goals, options)
    checked(model, result, options)
    return result


@functools.cache
def solve_fact(name: str, goals: tuple[Goal, ...], options: SolveOptions) -> SolveResult:
    """Solve `goals` on the model of facts/ called `name`, once per session."""
    return solve(MODELS[name], goals, options)


def makespan(result: SolveResult) -> int:
    return result.plan.makespan


def objective(model: Model, result: SolveResult) -> tuple[int, int, int]:
    """Return (makespan, part steps by an arm not the part's first choice, primitives)."""
    steps = result.plan.steps
    off = sum(1 for s in steps if s.unit is not None and s.arm != model.part(s.unit).arms[0])
    return (result.plan.makespan, off, len(steps))


def take_outs(steps: Sequence[Step]) -> Counter[str]:
    """Count the detach and remove acts of each part."""
    return Counter(
        s.unit for s in steps if s.kind == "act" and s.action in ("detach", "remove") and s.unit
    )


# -- 1. The seed's Figure 9 ------------------------------------------------------------

# docs/reference.md, The seed's example, transcribed line by line: right arm unless the
# line says left.
FIGURE_9 = """\
REPLACE NULL-TOOL-1, ACQUIRE SCREWDRIVER, UNSCREW SCREW1, SLIDE-IN SCREW1,
UNSCREW SCREW2, SLIDE-IN SCREW2, REPLACE SCREWDRIVER, ACQUIRE NULL-TOOL-1,
OPEN DOOR1, REMOVE BLANKET, SLIDE-IN BLANKET,
left: UNPLUG (at RADAR-RECEIVER-TRANSMITTER), UNPLUG (at COMM-RECEIVER-TRANSMITTER),
left: DETACH RADAR-RT-CABLE, FOLD RADAR-RT-CABLE,
SLIDE-OUT BLANKET, REPLACE BLANKET, CLOSE DOOR1, REPLACE NULL-TOOL-1,
ACQUIRE SCREWDRIVER, SLIDE-OUT SCREW1, SCREW SCREW1, SLIDE-OUT SCREW2, SCREW SCREW2
"""
STOW_RT_CABLE = (Goal("stow", "radar-rt-cable"),)


def figure_9() -> dict[str, list[str]]:
    """Return the non-move primitives of Figure 9 arm by arm, upper-cased."""
    arms: dict[str, list[str]] = {"right-arm": [], "left-arm": []}
    for line in FIGURE_9.splitlines():
        arm = "right-arm"
        if line.startswith("left:"):
            arm, line = "left-arm", line.removeprefix("left:")
        arms[arm] += [item.strip().upper() for item in line.split(",") if item.strip()]
    return arms


def figure_item(step: Step) -> str:
    """Return how Figure 9 writes a non-move step: `REPLACE NULL-TOOL-1`, `UNSCREW SCREW1`."""
    if step.kind == "release":
        return f"REPLACE {step.tool}".upper()
    if step.kind == "acquire":
        return f"ACQUIRE {step.tool}".upper()
    if step.kind == "unplug":
        return f"{step.verb} (at {step.place})".upper()
    return f"{step.verb} {step.unit}".upper()


def trade(items: list[str], first: str, second: str) -> list[str]:
    """Return `items` with the names `first` and `second` traded."""
    swap = {first: second, second: first}
    return [" ".join(swap.get(word, word) for word in item.split(" ")) for item in items]


def right_arm_variants(items: list[str]) -> set[tuple[str, ...]]:
    """Return the right arm's sequence with screw1 and screw2 traded out and back, or not."""
    door = items.index("OPEN DOOR1")
    out, back = items[:door], items[door:]
    return {
        tuple(a + b)
        for a in (out, trade(out, "SCREW1", "SCREW2"))
        for b in (back, trade(back, "SCREW1", "SCREW2"))
    }


def left_arm_variants(items: list[str]) -> set[tuple[str, ...]]:
    """Return the left arm's sequence with its two unplugs in either order."""
    unplugs = [i for i, item in enumerate(items) if item.startswith("UNPLUG")]
    assert len(unplugs) == 2
    traded = list(items)
    traded[unplugs[0]], traded[unplugs[1]] = items[unplugs[1]], items[unplugs[0]]
    return {tuple(items), tuple(traded)}


def test_figure_9_literal_reads_as_24_primitives() -> None:
    arms = figure_9()
    assert len(arms["right-arm"]) == 20 and len(arms["left-arm"]) == 4
    assert len(right_arm_variants(arms["right-arm"])) == 4


def test_seed_figure_9_serial_first_choice() -> None:
    result = solve_fact("laser-station", STOW_RT_CABLE, SERIAL_FIRST_CHOICE)
    steps = checked(LASER, result, SERIAL_FIRST_CHOICE).steps
    expected = figure_9()
    got = {
        arm: [figure_item(s) for s in steps if s.arm == arm and s.kind != "move"]
        for arm in LASER.robot.arms
    }
    assert tuple(got["right-arm"]) in right_arm_variants(expected["right-arm"]), got["right-arm"]
    assert tuple(got["left-arm"]) in left_arm_variants(expected["left-arm"]), got["left-arm"]
    assert all(s.unit == "radar-rt-cable" for s in steps if s.kind == "unplug")
    assert sum(1 for s in steps if s.kind == "move") <= 21  # the paper's 21, one of them idle
    assert makespan(result) <= 45  # the paper's 45 lines
    assert makespan(result) == 44  # its idle move dropped: proven optimal


# -- 2. Every unit as the target of every seed script ----------------------------------


def spare_for(model: Model, unit: str) -> str | None:
    """Return the spare a lone swap of `unit` gets: the first of its family, in file order."""
    family = model.units[unit].family
    return next((s.name for s in model.spares.values() if s.family == family), None)


def lacking(model: Model, script: str, unit: str) -> list[str]:
    """Return the actions the script needs that the target's (or its spare's) table lacks."""
    spare = spare_for(model, unit)
    missing = []
    for step in model.scripts[script]:
        name = unit if step.role == "target" else spare
        if name is not None and step.action not in model.part(name).actions:
            missing.append(f"{step.action} on {name}")
    return missing


# Proven optimal makespans (two-arm, serial) the solver found at commit 72d440d; each plan
# passed the checker. None: not proven within the time limit so far. A change here
# means the encodings now find a different optimum: find out which one is right.
OPTIMA: dict[tuple[str, str, str], tuple[int | None, int | None]] = {
    ("laser-station", "stow", "screw1"): (7, 7),
    ("laser-station", "swap", "screw1"): (10, 10),
    ("laser-station", "adjust-in", "screw1"): (5, 5),
    ("laser-station", "adjust-out", "screw1"): (5, 5),
    ("laser-station", "stow", "screw2"): (7, 7),
    ("laser-station", "swap", "screw2"): (10, 10),
    ("laser-station", "adjust-in", "screw2"): (5, 5),
    ("laser-station", "adjust-out", "screw2"): (5, 5),
    ("laser-station", "stow", "door1"): (18, 22),
    ("laser-station", "swap", "door1"): (20, 25),
    ("laser-station", "adjust-in", "door1"): (18, 20),
    ("laser-station", "adjust-out", "door1"): (18, 20),
    ("laser-station", "stow", "blanket"): (21, 26),
    ("laser-station", "swap", "blanket"): (25, 30),
    ("laser-station", "adjust-in", "blanket"): (19, 24),
    ("laser-station", "adjust-out", "blanket"): (19, 24),
    ("laser-station", "stow", "radar-antenna-cable"): (30, 37),
    ("laser-station", "swap", "radar-antenna-cable"): (34, 46),
    ("laser-station", "stow", "radar-power-cable"): (42, None),
    ("laser-station", "swap", "radar-power-cable"): (46, None),
    ("laser-station", "stow", "radar-rt-cable"): (30, 37),
    ("laser-station", "swap", "radar-rt-cable"): (34, 46),
    ("laser-station", "stow", "radar-receiver-transmitter"): (51, None),
    ("laser-station", "swap", "radar-receiver-transmitter"): (54, None),
    ("laser-station", "adjust-in", "radar-receiver-transmitter"): (50, None),
    ("laser-station", "adjust-out", "radar-receiver-transmitter"): (50, None),
    ("laser-station", "stow", "radar-antenna"): (67, None),
    ("laser-station", "swap", "radar-antenna"): (70, None),
    ("laser-station", "adjust-in", "radar-antenna"): (67, None),
    ("laser-station", "adjust-out", "radar-antenna"): (67, None),
    ("laser-station", "stow", "comm-receiver-transmitter"): (62, None),
    ("laser-station", "swap", "comm-receiver-transmitter"): (66, None),
    ("laser-station", "adjust-in", "comm-receiver-transmitter"): (62, None),
    ("laser-station", "adjust-out", "comm-receiver-transmitter"): (62, None),
    ("laser-station", "stow", "comm-antenna-cable"): (50, None),
    ("laser-station", "swap", "comm-antenna-cable"): (54, None),
    ("laser-station", "stow", "comm-antenna"): (67, None),
    ("laser-station", "swap", "comm-antenna"): (70, None),
    ("laser-station", "adjust-in", "comm-antenna"): (67, None),
    ("laser-station", "adjust-out", "comm-antenna"): (67, None),
    ("simple-satellite", "stow", "latch-a1"): (4, 4),
    ("simple-satellite", "swap", "latch-a1"): (4, 7),
    ("simple-satellite", "adjust-in", "latch-a1"): (2, 2),
    ("simple-satellite", "adjust-out", "latch-a1"): (2, 2),
    ("simple-satellite", "stow", "latch-a2"): (4, 4),
    ("simple-satellite", "swap", "latch-a2"): (4, 7),
    ("simple-satellite", "adjust-in", "latch-a2"): (2, 2),
    ("simple-satellite", "adjust-out", "latch-a2"): (2, 2),
    ("simple-satellite", "stow", "door-a"): (7, 11),
    ("simple-satellite", "swap", "door-a"): (8, 14),
    ("simple-satellite", "adjust-in", "door-a"): (6, 9),
    ("simple-satellite", "adjust-out", "door-a"): (6, 9),
    ("simple-satellite", "stow", "power-cable"): (11, 19),
    ("simple-satellite", "swap", "power-cable"): (15, 26),
    ("simple-satellite", "stow", "battery-box"): (20, 35),
    ("simple-satellite", "swap", "battery-box"): (25, 39),
    ("simple-satellite", "adjust-in", "battery-box"): (19, 32),
    ("simple-satellite", "adjust-out", "battery-box"): (19, 32),
    ("simple-satellite", "stow", "power-distribution-unit"): (30, 44),
    ("simple-satellite", "swap", "power-distribution-unit"): (35, 49),
    ("simple-satellite", "adjust-in", "power-distribution-unit"): (28, 42),
    ("simple-satellite", "adjust-out", "power-distribution-unit"): (28, 42),
    ("simple-satellite", "stow", "screw-b1"): (7, 7),
    ("simple-satellite", "swap", "screw-b1"): (10, 10),
    ("simple-satellite", "adjust-in", "screw-b1"): (5, 5),
    ("simple-satellite", "adjust-out", "screw-b1"): (5, 5),
    ("simple-satellite", "stow", "screw-b2"): (7, 7),
    ("simple-satellite", "swap", "screw-b2"): (10, 10),
    ("simple-satellite", "adjust-in", "screw-b2"): (5, 5),
    ("simple-satellite", "adjust-out", "screw-b2"): (5, 5),
    ("simple-satellite", "stow", "door-b"): (18, 22),
    ("simple-satellite", "swap", "door-b"): (20, 25),
    ("simple-satellite", "adjust-in", "door-b"): (18, 20),
    ("simple-satellite", "adjust-out", "door-b"): (18, 20),
    ("simple-satellite", "stow", "blanket-b"): (21, 26),
    ("simple-satellite", "swap", "blanket-b"): (24, 29),
    ("simple-satellite", "stow", "data-cable"): (31, 38),
    ("simple-satellite", "swap", "data-cable"): (34, 45),
    ("simple-satellite", "stow", "flight-computer"): (39, None),
    ("simple-satellite", "swap", "flight-computer"): (44, None),
    ("simple-satellite", "adjust-in", "flight-computer"): (38, 54),
    ("simple-satellite", "adjust-out", "flight-computer"): (38, 54),
    ("simple-satellite", "stow", "transponder"): (39, None),
    ("simple-satellite", "swap", "transponder"): (44, None),
    ("simple-satellite", "adjust-in", "transponder"): (38, 54),
    ("simple-satellite", "adjust-out", "transponder"): (38, 54),
    ("simple-satellite", "stow", "bus-harness"): (26, 42),
    ("simple-satellite", "swap", "bus-harness"): (30, None),
}

# The goals whose two solves together took at most ~2 s at commit 72d440d, on a busy
# two-core machine; every other goal is marked slow (most take 5-240 s).
FAST: set[tuple[str, str, str]] = {
    ("laser-station", "stow", "screw1"),
    ("laser-station", "swap", "screw1"),
    ("laser-station", "adjust-in", "screw1"),
    ("laser-station", "adjust-out", "screw1"),
    ("laser-station", "stow", "screw2"),
    ("laser-station", "swap", "screw2"),
    ("laser-station", "adjust-in", "screw2"),
    ("laser-station", "adjust-out", "screw2"),
    ("laser-station", "stow", "door1"),
    ("laser-station", "swap", "door1"),
    ("laser-station", "adjust-in", "door1"),
    ("laser-station", "adjust-out", "door1"),
    ("laser-station", "stow", "blanket"),
    ("laser-station", "adjust-in", "blanket"),
    ("simple-satellite", "stow", "latch-a1"),
    ("simple-satellite", "swap", "latch-a1"),
    ("simple-satellite", "adjust-in", "latch-a1"),
    ("simple-satellite", "adjust-out", "latch-a1"),
    ("simple-satellite", "stow", "latch-a2"),
    ("simple-satellite", "swap", "latch-a2"),
    ("simple-satellite", "adjust-in", "latch-a2"),
    ("simple-satellite", "adjust-out", "latch-a2"),
    ("simple-satellite", "stow", "door-a"),
    ("simple-satellite", "swap", "door-a"),
    ("simple-satellite", "adjust-in", "door-a"),
    ("simple-satellite", "adjust-out", "door-a"),
    ("simple-satellite", "stow", "power-cable"),
    ("simple-satellite", "swap", "power-cable"),
    ("simple-satellite", "stow", "screw-b1"),
    ("simple-satellite", "swap", "screw-b1"),
    ("simple-satellite", "adjust-in", "screw-b1"),
    ("simple-satellite", "adjust-out", "screw-b1"),
    ("simple-satellite", "stow", "screw-b2"),
    ("simple-satellite", "swap", "screw-b2"),
    ("simple-satellite", "adjust-in", "screw-b2"),
    ("simple-satellite", "adjust-out", "screw-b2"),
    ("simple-satellite", "stow", "door-b"),
    ("simple-satellite", "swap", "door-b"),
    ("simple-satellite", "adjust-in", "door-b"),
    ("simple-satellite", "adjust-out", "door-b"),
    ("simple-satellite", "stow", "blanket-b"),
    ("simple-satellite", "swap", "blanket-b"),
}


def goal_cases(refused: bool) -> Iterator[Any]:
    """Yield a pytest param per (model, script, unit): legal ones, or the refused ones."""
    for name, model in MODELS.items():
        for unit in model.units:
            for script in SEED_SCRIPTS:
                if bool(lacking(model, script, unit)) != refused:
                    continue
                key = (name, script, unit)
                # the deep goals: slow, and `deep`, the set CI runs with --slow -m deep
                marks = [] if key in FAST or refused else [pytest.mark.slow, pytest.mark.deep]
                yield pytest.param(name, script, unit, id=f"{name}-{script}-{unit}", marks=marks)


@pytest.mark.parametrize(("name", "script", "unit"), list(goal_cases(refused=True)))
def test_goal_the_table_cannot_do_is_refused(name: str, script: str, unit: str) -> None:
    model = MODELS[name]
    with pytest.raises(ModelError, match="lacks"):
        resolve_goals(model, [Goal(script, unit)])


def test_the_refused_goals_are_the_adjusts_of_cables_and_satellite_blanket() -> None:
    refused = {(p.values[0], p.values[1], p.values[2]) for p in goal_cases(refused=True)}
    cables = {u for m in MODELS.values() for u, unit in m.units.items() if unit.family == "cable"}
    expected = {
        (name, script, unit)
        for name, model in MODELS.items()
        for unit in model.units
        for script in ("adjust-in", "adjust-out")
        if unit in cables or (name, unit) == ("simple-satellite", "blanket-b")
    }
    assert refused == expected


@pytest.mark.parametrize(("name", "script", "unit"), list(goal_cases(refused=False)))
def test_every_goal_plans_optimally_two_arm_and_serial(name: str, script: str, unit: str) -> None:
    model = MODELS[name]
    (goal,) = resolve_goals(model, [Goal(script, unit)])
    if script == "swap":
        assert goal.replacement == spare_for(model, unit) is not None
    else:
        assert goal.replacement is None
    two_arm = solve_fact(name, (Goal(script, unit),), TWO_ARM)
    serial = solve_fact(name, (Goal(script, unit),), SERIAL_BOUND)
    assert two_arm.plan.goals == [goal]
    for result in (two_arm, serial):
        assert result.quick_makespan >= makespan(result) >= result.lower_bound
        assert result.plan is not None and result.plan.lower_bound == result.lower_bound
    assert makespan(two_arm) <= makespan(serial)
    want_two_arm, want_serial = OPTIMA.get((name, script, unit), (None, None))
    # the plan file's bound is never above the proven optimum, proven or not here
    assert want_two_arm is None or two_arm.lower_bound <= want_two_arm
    assert want_serial is None or serial.lower_bound <= want_serial
    if want_two_arm is not None:
        assert makespan(two_arm) == want_two_arm
    if (name, script, unit) in FAST:
        assert serial.status is Status.OPTIMAL
        assert serial.plan.optimal
    if want_serial is not None and serial.status is Status.OPTIMAL:
        assert makespan(serial) == want_serial


def test_stow_radar_rt_cable_two_arms_beat_serial() -> None:
    two_arm = solve_fact("laser-station", STOW_RT_CABLE, TWO_ARM)
    serial_first = solve_fact("laser-station", STOW_RT_CABLE, SERIAL_FIRST_CHOICE)
    assert makespan(two_arm) == 30
    assert makespan(serial_first) == 44  # Figure 9's mode
    assert makespan(two_arm) < makespan(serial_first)


@pytest.mark.slow
def test_stow_radar_rt_cable_serial_with_both_arms() -> None:
    # Serial but free to use either arm: the left arm keeps its bare gripper for door,
    # blanket and cable while the right keeps the screwdriver, saving 7 ticks.
    serial = solve_fact("laser-station", STOW_RT_CABLE, SERIAL)
    assert makespan(serial) == 37
    assert makespan(solve_fact("laser-station", STOW_RT_CABLE, TWO_ARM)) == 30


# -- 3. Several goals in one plan -------------------------------------------------------


def check_shared(model: Model, goals: tuple[Goal, ...], name: str) -> None:
    """Solve `goals` together: each part taken out at most once, shared blockers once,
    and faster than the goals one after the other."""
    together = solve_fact(name, goals, TWO_ARM)
    counts = take_outs(together.plan.steps)
    assert max(counts.values()) == 1, counts
    sets = [set(dismantle_set(model, g.target)) for g in goals]
    shared = set.intersection(*sets)
    assert shared, "the goals share no blocker"
    assert all(counts[unit] == 1 for unit in shared)
    alone = [solve_fact(name, (goal,), TWO_ARM) for goal in goals]
    assert makespan(together) < sum(makespan(r) for r in alone)


def test_two_goals_behind_one_door_on_the_satellite() -> None:
    goals = (Goal("swap", "power-cable"), Goal("adjust-out", "battery-box"))
    check_shared(SATELLITE, goals, "simple-satellite")
    assert makespan(solve_fact("simple-satellite", goals, TWO_ARM)) == 19


@pytest.mark.slow
def test_swap_radar_antenna_and_stow_comm_antenna_cable() -> None:
    goals = (Goal("swap", "radar-antenna"), Goal("stow", "comm-antenna-cable"))
    check_shared(LASER, goals, "laser-station")
    # Shorter than the swap alone (70): the stowed cable need not be put back.
    assert makespan(solve_fact("laser-station", goals, TWO_ARM)) == 67


# -- 4. Durations -----------------------------------------------------------------------


def slow_laser() -> Model:
    """Return the laser-station with moves of 3 ticks and unscrews of 2."""
    text = LASER_FILE.read_text(encoding="utf-8")
    assert "\ndurations:" not in text
    return model_from_text(text + "\ndurations: {move: 3, unscrew: 2}\n", "slow-laser")


@pytest.mark.parametrize(
    ("script", "unit", "expected"),
    [
        pytest.param("adjust-in", "door1", 36, id="adjust-in-door1"),
        pytest.param(
            "stow", "radar-rt-cable", 58, id="stow-radar-rt-cable", marks=pytest.mark.slow
        ),
    ],
)
def test_durations_stretch_the_plan(script: str, unit: str, expected: int) -> None:
    model = slow_laser()
    goals = (Goal(script, unit),)
    result = solve(model, goals)
    steps = result.plan.steps
    moves = [s for s in steps if s.kind == "move"]
    unscrews = [s for s in steps if s.verb == "unscrew"]
    assert moves and unscrews
    assert all(s.end - s.start == 3 for s in moves)
    assert all(s.end - s.start == 2 for s in unscrews)
    assert all(s.end - s.start == 1 for s in steps if s.kind != "move" and s.verb != "unscrew")
    assert makespan(result) > makespan(solve_fact("laser-station", goals, TWO_ARM))
    assert makespan(result) == expected


# -- 5. Names ---------------------------------------------------------------------------


def rename_model(doc: dict[str, Any], rename: Callable[[str], str]) -> dict[str, Any]:
    """Return a model file's mapping with every name in it renamed: object, arms,
    tools, rack, families, units, spares, places, verbs and states."""

    def fields(part: dict[str, Any]) -> dict[str, Any]:
        out = dict(part)
        if part.get("tool", "bare") != "bare":
            out["tool"] = rename(part["tool"])
        for key in ("family", "location", "unplug", "plug"):
            if key in part:
                out[key] = rename(part[key])
        for key in ("arms", "comes-before", "comes-after", "connects"):
            if key in part:
                out[key] = [rename(x) for x in part[key]]
        if "actions" in part:
            out["actions"] = {a: [rename(v), rename(w)] for a, (v, w) in part["actions"].items()}
        return out

    robot = doc["robot"]
    out: dict[str, Any] = {
        "object": rename(doc["object"]),
        "robot": {
            "arms": [rename(a) for a in robot["arms"]],
            "bare": {rename(a): rename(t) for a, t in robot["bare"].items()},
            "tools": [rename(t) for t in robot["tools"]],
            "tool-rack": rename(robot["tool-rack"]),
        },
    }
    for section in ("families", "units", "spares"):
        out[section] = {rename(n): fields(p) for n, p in doc.get(section, {}).items()}
    if "durations" in doc:
        out["durations"] = {
            k if k in PRIMITIVE_KINDS else rename(k): v for k, v in doc["durations"].items()
        }
    return out


def names_of(doc: dict[str, Any]) -> list[str]:
    """Return every name `rename_model` renames in `doc`, sorted."""
    seen: set[str] = set()

    def record(name: str) -> str:
        seen.add(name)
        return name

    rename_model(doc, record)
    return sorted(seen)


ODD = '"). #false. % '


def odd_keeping_order(name: str) -> str:
    """Return `name` in capitals with quotes, spaces, `"). #false.` and `%` after it.

    The renaming keeps the order of names, so the solver meets the same facts in
    the same order and must find the very same plan.
    """
    return f'{name.upper()} {ODD}"Q\'s"'


def odd_reversing_order(names: Sequence[str]) -> Callable[[str], str]:
    """Return a renaming into odd names that reverses the order of `names`."""
    rank = {name: len(names) - i for i, name in enumerate(sorted(names))}
    return lambda name: f"{rank[name]:03d} {ODD}{name.title()} 'q'"


def renamed_text(step: Step, rename: Callable[[str], str], names: set[str]) -> str:
    """Return the text the renamed model gives `step` of the plain model."""
    keywords = {"move": {0, 2}, "release": {0}, "acquire": {0}, "act": {2}}.get(step.kind, set())
    upper = {name.upper(): rename(name).upper() for name in names}
    words = step.text[1:-1].split(" ")
    return (
        "(" + " ".join(w if i in keywords else upper.get(w, w) for i, w in enumerate(words)) + ")"
    )


def renamed_step(step: Step, rename: Callable[[str], str], names: set[str]) -> Step:
    """Return `step` of the plain model as the renamed model must give it."""

    def r(name: str | None) -> str | None:
        return None if name is None or name == HOME else rename(name)

    return Step(
        step.start,
        step.end,
        rename(step.arm),
        step.kind,
        r(step.place) or HOME,
        renamed_text(step, rename, names),
        tool=r(step.tool),
        unit=r(step.unit),
        action=step.action,
        verb=r(step.verb),
    )


NAME_CASES = [
    pytest.param(Goal("stow", "radar-rt-cable"), TWO_ARM, id="stow-radar-rt-cable"),
    pytest.param(Goal("swap", "door1"), SERIAL, id="swap-door1-serial"),
    pytest.param(
        Goal("adjust-in", "blanket"),
        SolveOptions(first_choice=True, time_limit=TIME_LIMIT),
        id="adjust-in-blanket-first-choice",
    ),
]


@pytest.mark.parametrize(("goal", "options"), NAME_CASES)
def test_odd_names_plan_like_plain_ones(goal: Goal, options: SolveOptions, tmp_path: Path) -> None:
    doc = yaml.safe_load(LASER_FILE.read_text(encoding="utf-8"))
    names = names_of(doc)
    assert [odd_keeping_order(n) for n in names] == sorted(odd_keeping_order(n) for n in names)
    path = tmp_path / "odd-laser.yaml"
    path.write_text(
        yaml.safe_dump(rename_model(doc, odd_keeping_order), sort_keys=False), encoding="utf-8"
    )
    odd = load_model(path)
    assert set(odd.units) == {odd_keeping_order(u) for u in LASER.units}
    assert odd.robot.arms == tuple(odd_keeping_order(a) for a in LASER.robot.arms)
    plain = solve_fact("laser-station", (goal,), options)
    renamed = solve(odd, [Goal(goal.script, odd_keeping_order(goal.target))], options)
    assert makespan(renamed) == makespan(plain)
    assert renamed.costs == plain.costs
    assert renamed.plan.object == odd_keeping_order(LASER.name)
    expected = [renamed_step(s, odd_keeping_order, set(names)) for s in plain.plan.steps]
    assert renamed.plan.steps == expected


@pytest.mark.parametrize(("goal", "options"), NAME_CASES)
def test_odd_names_in_another_order_plan_as_well(goal: Goal, options: SolveOptions) -> None:
    # In another order the solver may pick another plan, but never a worse one.
    doc = yaml.safe_load(LASER_FILE.read_text(encoding="utf-8"))
    rename = odd_reversing_order(names_of(doc))
    odd = model_from_text(yaml.safe_dump(rename_model(doc, rename), sort_keys=False), "odd-laser")
    plain = solve_fact("laser-station", (goal,), options)
    renamed = solve(odd, [Goal(goal.script, rename(goal.target))], options)
    assert renamed.costs == plain.costs
    assert objective(odd, renamed) == objective(LASER, plain)


def test_plain_round_trip_of_the_model_file_is_the_same_model() -> None:
    doc = yaml.safe_load(LASER_FILE.read_text(encoding="utf-8"))
    same = model_from_text(
        yaml.safe_dump(rename_model(doc, lambda n: n), sort_keys=False), "round-trip"
    )
    assert same.units == LASER.units and same.spares == LASER.spares
    assert same.robot == LASER.robot


# -- Bugs found here, fixed in afcd9e6 -----------------------------------------------

# outer comes before inner; each has a spare. The left arm alone may handle inner
# and its spare, which takes 5 ticks to unwrap; the right arm alone outer and its.
NESTED = """\
object: nested
robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
  tools: []
  tool-rack: toolbox
families:
  outer-box:
    tool: bare
    arms: [right-arm]
    actions:
      detach: [pull, freespace]
      remove: [pull, freespace]
      stow: [put, tool-box]
      unstow: [take, freespace]
      attach: [fix, satellite]
      replace: [set, satellite]
  inner-box:
    tool: bare
    arms: [left-arm]
    actions:
      detach: [pull, freespace]
      remove: [pull, freespace]
      stow: [put, rack]
      unstow: [unwrap, freespace]
      attach: [fix, satellite]
      replace: [set, satellite]
units:
  outer: {family: outer-box, comes-before: [inner]}
  inner: {family: inner-box}
spares:
  new-outer: {family: outer-box, location: tool-box}
  new-inner: {family: inner-box, location: rack}
durations: {unwrap: 5}
"""


def test_nested_swaps_put_the_inner_replacement_back_first() -> None:
    # Once the solver set new-outer first and new-inner behind it (R5), in 12 ticks:
    # a replacement did not guard another goal's replacement. The left arm sets
    # new-inner at 11-12 at the earliest (move, pull after outer's pull at 1-2, move,
    # put, unwrap 5-10, move); new-outer goes on after it: 13.
    model = model_from_text(NESTED, "nested")
    result = solve(model, [Goal("swap", "outer"), Goal("swap", "inner")])
    assert makespan(result) == 13


def test_swap_of_a_plugged_unit_needs_a_spare_that_can_plug_in() -> None:
    # outer plugs into inner with its own verbs; its spare's family has none. Once
    # resolve_goals let this through and plan() raised a vague NoPlanError.
    text = NESTED.replace(
        "comes-before: [inner]", "connects: [inner], unplug: unplug, plug: plug-in"
    )
    model = model_from_text(text, "unpluggable")
    with pytest.raises(ModelError, match="plug"):
        resolve_goals(model, [Goal("swap", "outer")])


def test_a_stop_from_another_thread_ends_the_solve_with_the_best_plan_so_far() -> None:
    import threading

    model = LASER
    stop = threading.Event()

    def stop_after_the_quick_plan(message: str) -> None:
        if message.startswith("quick plan:"):
            stop.set()

    # stopped once the quick plan exists: it comes back, not proven, the stop named
    result = plan(
        model, [Goal("swap", "radar-antenna")], stop=stop, progress=stop_after_the_quick_plan
    )
    assert result.status is Status.STOPPED and result.stopped
    assert result.plan is not None and not result.plan.optimal
    assert result.plan.to_json()["outcome"] == "stopped"  # the plan file says it too
    assert "before the stop" in result.reason and "time limit" not in result.reason
    assert check_plan(model, result.plan) == []


def test_a_stop_before_the_first_plan_is_no_plan_and_not_a_proof() -> None:
    import threading

    stop = threading.Event()
    stop.set()  # stopped before it starts: the bounds give up, no plan exists yet
    with pytest.raises(NoPlanError) as caught:
        plan(LASER, [Goal("swap", "radar-antenna")], stop=stop)
    assert not caught.value.proven and "stopped" in caught.value.reason
