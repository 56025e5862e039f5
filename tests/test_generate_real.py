"""`rplanes generate` with real jobs: each option adds its feature, the workaround none,
and without options the file is what it was."""

from __future__ import annotations

from rplanes import check_plan, model_from_text, plan, resolve_goals
from rplanes.generate.real import RealOptions, realize
from rplanes.generate.satellite import generate_model
from rplanes.search.options import SolveOptions

MADE = generate_model(12, 1)
ALL = RealOptions(sites=True, travel=4, copies=2, action_tools=True, hand_over=True)


def test_no_option_leaves_the_file_as_it_was() -> None:
    assert realize(MADE.text, RealOptions()) == MADE.text


def test_each_option_adds_its_feature() -> None:
    model = model_from_text(realize(MADE.text, ALL), "real.yaml")
    assert set(model.sites) == {"bay-a", "bay-b", "core", "stores", "base"}
    assert model.durations["travel"] == 4
    assert model.move_ticks("door-a", "door-b") == 4  # two bays: a trip
    assert model.move_ticks("door-a", "screw-a1") == 1  # one bay
    assert model.robot.copies == {"screwdriver": 2, "hex-key": 2}
    assert model.robot.hand_over
    assert model.units["door-a"].actions["detach"].tool == "hex-key"
    assert model.units["door-a"].tool == "bare"


def test_the_workaround_says_none_of_it() -> None:
    text = realize(MADE.text, RealOptions(**{**ALL.__dict__, "workaround": True}))
    model = model_from_text(text, "workaround.yaml")
    assert model.sites == {} and model.travel == {} and model.robot.copies == {}
    assert not model.robot.hand_over
    assert model.robot.tools == ("screwdriver", "screwdriver-2", "hex-key", "hex-key-2")
    screws = [u.tool for u in model.units.values() if u.family == "screw"]
    assert set(screws) == {"screwdriver", "screwdriver-2"}  # dealt out in turn
    assert all(e.tool is None for u in model.units.values() for e in u.actions.values())


def test_a_generated_real_job_plans_validly() -> None:
    model = model_from_text(realize(MADE.text, ALL), "real.yaml")
    goals = resolve_goals(model, MADE.goals()[:1])
    result = plan(model, goals, SolveOptions(time_limit=10))
    assert result.plan is not None
    assert check_plan(model, result.plan) == []


def test_blankets_stay_off_and_stow_places_hold_a_few_parts() -> None:
    options = RealOptions(stay_off=1, storage=4)
    model = model_from_text(realize(MADE.text, options), "real.yaml")
    blankets = [u for u in model.units.values() if u.family == "blanket"]
    assert [u.put_back for u in blankets] == [False] + [True] * (len(blankets) - 1)
    spares = [s.location for s in model.spares.values()]
    assert model.storage == {p: 4 + spares.count(p) for p in ("parts-bin", "storage-bin")}
    goals = resolve_goals(model, MADE.goals()[:1])
    result = plan(model, goals, SolveOptions(time_limit=10))
    assert result.plan is not None
    assert check_plan(model, result.plan) == []
    workaround = realize(MADE.text, RealOptions(stay_off=1, storage=4, workaround=True))
    plain = model_from_text(workaround, "workaround.yaml")
    assert plain.storage == {} and all(u.put_back for u in plain.units.values())
