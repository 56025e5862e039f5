"""Tests of the schemas: the loader checks the form with them, editors see the same form.

Each broken model is the laser station with one thing changed: the schema, as an
editor reads it (plain YAML), rejects it, and the loader reports it at its line.
`rplanes schema` prints the very files the loader checks with.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml

from rplanes.batch.tasks import tasks_schema_text
from rplanes.cli.main import main
from rplanes.errors import ModelError
from rplanes.load import loader
from rplanes.load.form import form_schema
from rplanes.load.schema import model_schema, state_schema
from rplanes.model import ABSTRACT_ACTIONS, ROLES, STEP_KINDS

ROOT = Path(__file__).resolve().parent.parent
MODELS = sorted((ROOT / "facts").glob("*.yaml"))
LASER = ROOT / "facts" / "laser-station.yaml"

Data = dict[str, Any]


def validator() -> jsonschema.Draft202012Validator:
    schema = model_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def laser() -> Data:
    data: Data = yaml.safe_load(LASER.read_text(encoding="utf-8"))
    return data


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_the_bundled_models_are_valid(path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert list(validator().iter_errors(data)) == []
    loader.load_model(path)


def _set(path: tuple[str | int, ...], value: object) -> Callable[[Data], None]:
    def change(data: Data) -> None:
        node: Any = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value

    return change


def _drop(path: tuple[str, ...]) -> Callable[[Data], None]:
    def change(data: Data) -> None:
        node: Any = data
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]

    return change


BROKEN: dict[str, Callable[[Data], None]] = {
    "missing object": _drop(("object",)),
    "missing robot": _drop(("robot",)),
    "missing robot tool-rack": _drop(("robot", "tool-rack")),
    "missing unit family": _drop(("units", "screw1", "family")),
    "missing spare location": _drop(("spares", "new-door", "location")),
    "arms not a list": _set(("robot", "arms"), "right-arm"),
    "no arms": _set(("robot", "arms"), []),
    "an arm listed twice": _set(("robot", "arms"), ["right-arm", "right-arm"]),
    "a name that is a mapping": _set(("object",), {"name": "laser"}),
    "an empty name": _set(("robot", "tool-rack"), ""),
    "comes-before not a list": _set(("units", "screw1", "comes-before"), "door1"),
    "an action entry of one word": _set(("families", "screw", "actions", "detach"), ["unscrew"]),
    "an action entry of four words": _set(
        ("families", "screw", "actions", "detach"), ["unscrew", "outset", "screwdriver", "now"]
    ),
    "units not a mapping": _set(("units",), ["screw1"]),
    "no units": _set(("units",), {}),
    "a unit that is not a mapping": _set(("units", "screw1"), "screw"),
    "unknown top-level key": _set(("colour",), "grey"),
    "unknown robot key": _set(("robot", "legs"), 2),
    "unknown family key": _set(("families", "screw", "colour"), "grey"),
    "unknown unit key": _set(("units", "screw1", "colour"), "grey"),
    "location on a unit": _set(("units", "screw1", "location"), "rack"),
    "comes-before on a spare": _set(("spares", "new-door", "comes-before"), ["door1"]),
    "unknown abstract action": _set(("families", "screw", "actions", "twist"), ["twist", "in"]),
    "unknown action in dismantle": _set(("families", "door", "dismantle"), ["swing"]),
    "unknown role in a script": _set(("scripts",), {"peek": ["adjust-in spare"]}),
    "unknown action in a script": _set(("scripts",), {"peek": ["look target"]}),
    "a script step of three words": _set(("scripts",), {"peek": ["adjust-in target now"]}),
    "an empty script": _set(("scripts",), {"peek": []}),
    "a duration of zero": _set(("durations",), {"move": 0}),
    "a duration that is no number": _set(("durations",), {"move": "slow"}),
    "a negative duration": _set(("durations",), {"move": -1}),
    "durations not a mapping": _set(("durations",), [1]),
}


@pytest.mark.parametrize("case", list(BROKEN))
def test_a_broken_model_is_rejected_by_the_schema_and_the_loader(case: str) -> None:
    data = copy.deepcopy(laser())
    BROKEN[case](data)
    assert list(validator().iter_errors(data)) != []
    with pytest.raises(ModelError) as caught:
        loader.model_from_text(yaml.safe_dump(data, sort_keys=False), f"{case}.yaml")
    for problem in caught.value.problems:
        assert problem.line is not None and problem.column is not None and problem.fix


def test_names_stay_names_in_the_schema_as_in_the_loader() -> None:
    data = copy.deepcopy(laser())
    data["units"]["screw1"]["comes-before"] = ["door1", 1, False]  # YAML `1`, `no`
    data["durations"] = {"move": "2"}  # a quoted number of ticks
    assert list(validator().iter_errors(data)) == []


def test_the_schemas_speak_the_models_vocabulary() -> None:
    defs = model_schema()["$defs"]
    assert tuple(defs["abstract-action"]["enum"]) == ABSTRACT_ACTIONS
    assert tuple(defs["role"]["enum"]) == ROLES
    for action in ABSTRACT_ACTIONS:
        for role in ROLES:
            assert validator().is_valid({**laser(), "scripts": {"s": [f"{action} {role}"]}})
    state = state_schema()["properties"]
    assert tuple(state["parts"]["additionalProperties"]["properties"]["after"]["enum"]) == (
        ABSTRACT_ACTIONS
    )
    assert tuple(state["under-way"]["items"]["properties"]["kind"]["enum"]) == STEP_KINDS


def test_a_key_added_to_the_schema_is_all_the_form_check_needs() -> None:
    text = LASER.read_text(encoding="utf-8") + "colour: grey\n"
    with pytest.raises(ModelError) as caught:
        loader.model_from_text(text)
    assert [p.key for p in caught.value.problems] == ["colour"]
    schema = model_schema()
    schema["properties"]["colour"] = {"$ref": "#/$defs/name"}
    form = form_schema("rplanes.load", "model.schema.json")
    assert not list(type(form).of("wider", schema).errors({**laser(), "colour": "grey"}))
    assert list(type(form).of("wider", schema).errors({**laser(), "colour": [1]}))


@pytest.mark.parametrize(
    ("flag", "package", "name"),
    [
        ([], "rplanes.load", "model.schema.json"),
        (["--state"], "rplanes.load", "state.schema.json"),
        (["--tasks"], "rplanes.batch", "tasks.schema.json"),
    ],
)
def test_rplanes_schema_prints_the_schema_the_loader_checks_with(
    flag: list[str], package: str, name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["schema", *flag]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == form_schema(package, name).schema
    jsonschema.Draft202012Validator.check_schema(printed)


def test_the_tasks_schema_accepts_the_example_tasks_files() -> None:
    tasks = json.loads(tasks_schema_text())
    paths = [
        ROOT / "examples" / "contingency.yaml",
        ROOT / "tests" / "data" / "batch" / "tasks.yaml",
    ]
    for path in paths:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        assert list(jsonschema.Draft202012Validator(tasks).iter_errors(data)) == [], path
