"""The generator's styles (`rplanes generate --style`): each deterministic, exact, plannable."""

from __future__ import annotations

import pytest
from test_generate import depth_of

from rplanes import Goal, SolveOptions, check_plan, plan
from rplanes.generate.satellite import GenerateError, generate_model, generate_yaml
from rplanes.generate.styles import (
    DEEP_MAX_DEPTH,
    MAX_BAYS,
    MIN_DEPTH,
    STYLES,
    style_depth,
)
from rplanes.load.loader import dismantle_set, model_from_text
from rplanes.model import BARE, Model

NAMES = sorted(STYLES)


def bays(model: Model) -> int:
    return sum(1 for unit in model.units.values() if unit.family == "door")


@pytest.mark.parametrize("style", NAMES)
@pytest.mark.parametrize("units", [10, 25, 60])
def test_each_style_has_exactly_the_units_asked_for_and_loads(style: str, units: int) -> None:
    made = generate_model(units, 2, style=style)
    assert made.dismantle_size == units == len(dismantle_set(made.model, made.target))
    assert made.style == style
    assert depth_of(made.model, made.target) == made.depth
    again = model_from_text(made.text, "<again>")
    assert again.units.keys() == made.model.units.keys()


@pytest.mark.parametrize("style", NAMES)
def test_each_style_gives_the_same_file_for_the_same_arguments(style: str) -> None:
    text = generate_yaml(40, 7, style=style)
    assert text == generate_yaml(40, 7, style=style) == generate_model(40, 7, style=style).text
    assert text != generate_yaml(40, 8, style=style)
    # the header's own command line makes the same file again
    assert generate_yaml(40, 7, generate_model(40, 7, style=style).depth, style) == text


def test_the_standard_style_is_the_generator_without_a_style() -> None:
    assert generate_yaml(50, 3, style="standard") == generate_yaml(50, 3)
    assert "--style" not in generate_yaml(50, 3)


@pytest.mark.parametrize("style", [name for name in NAMES if name != "standard"])
def test_the_header_names_the_style_and_every_style_differs_from_the_standard(
    style: str,
) -> None:
    made = generate_model(40, 7, style=style)
    assert f"--depth {made.depth} --style {style}`" in made.text.splitlines()[0]
    assert f"# Style {style}: {STYLES[style].summary}." in made.text
    assert made.model.name == f"generated-satellite-{style}-40-7"
    standard = generate_model(40, 7)
    assert made.text.split("\nobject: ")[1] != standard.text.split("\nobject: ")[1]


def test_shallow_is_four_deep_with_as_many_bays_as_fit() -> None:
    made = generate_model(60, 1, style="shallow")
    assert made.depth == MIN_DEPTH
    assert (
        bays(made.model) == min(MAX_BAYS, 60 // (MIN_DEPTH + 1)) > bays(generate_model(60, 1).model)
    )


def test_deep_is_two_bays_a_third_of_the_units_deep() -> None:
    made = generate_model(30, 1, style="deep")
    assert made.depth == style_depth(STYLES["deep"], 30) == 10 > generate_model(30, 1).depth
    assert bays(made.model) == 2
    assert generate_model(200, 1, style="deep").depth == DEEP_MAX_DEPTH
    assert generate_model(40, 1, 11, "deep").depth == 11  # deeper than the standard's 8


def test_wide_puts_every_unit_left_into_two_bays() -> None:
    made, standard = generate_model(60, 1, style="wide"), generate_model(60, 1)
    assert made.depth == standard.depth and bays(made.model) == 2 < bays(standard.model)


def test_few_tools_has_one_tool_and_many_tools_five_in_use() -> None:
    few = generate_model(40, 1, style="few-tools").model
    assert few.robot.tools == ("screwdriver",)
    assert {u.tool for u in few.units.values()} == {"screwdriver", BARE}
    many = generate_model(40, 1, style="many-tools").model
    assert len(many.robot.tools) == 5
    used = {u.tool for u in many.units.values()} - {BARE}
    assert used == set(many.robot.tools)
    # the tools drawn per unit leave the structure the standard one
    standard = generate_model(40, 1).model
    assert [(u.name, u.comes_before) for u in many.units.values()] == [
        (u.name, u.comes_before) for u in standard.units.values()
    ]


def test_long_makes_moves_screws_plugs_clips_and_bolts_slower() -> None:
    durations = generate_model(25, 1, style="long").model.durations
    assert durations["move"] == 2 and durations["unbolt"] == 4
    assert all(ticks >= 2 for ticks in durations.values())


@pytest.mark.parametrize(
    ("units", "depth", "style", "says"),
    [
        (25, None, "tall", "no style 'tall': the styles are standard, shallow, deep"),
        (40, 9, "standard", "the depth must be 4 to 8, not 9"),
        (40, 13, "deep", "the depth must be 4 to 12 in style deep, not 13"),
        (20, 12, "deep", "20 units are too few for depth 12"),
    ],
)
def test_a_style_refuses_what_it_cannot_draw(
    units: int, depth: int | None, style: str, says: str
) -> None:
    with pytest.raises(GenerateError, match=says):
        generate_model(units, 1, depth, style)


@pytest.mark.parametrize("style", NAMES)
def test_a_ten_unit_satellite_of_each_style_plans_and_checks(style: str) -> None:
    made = generate_model(10, 1, style=style)
    result = plan(made.model, [Goal("stow", made.target)], SolveOptions(time_limit=3))
    assert result.plan is not None
    assert check_plan(made.model, result.plan) == []
    assert result.plan.lower_bound is not None
    assert result.plan.lower_bound <= result.plan.makespan <= result.quick_makespan
