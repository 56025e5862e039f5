"""Tests of the form check (rplanes.load.form, rplanes.load.messages) on small schemas.

Each schema keyword has its sentence, at the key it names and the line and column
where that key is written; a schema's own `x-` sentences replace the generic ones.
"""

from __future__ import annotations

import time
from typing import Any

import pytest
from test_loader import BASE

from rplanes.errors import Problem
from rplanes.load.form import Document, FormSchema, check_form, compose, form_schema
from rplanes.load.loader import model_from_text
from rplanes.load.validate import Report

NAME = {"type": ["string", "number", "boolean"], "pattern": "\\S", "x-expected": "a name"}
SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "required": ["name"],
    "additionalProperties": False,
    "properties": {
        "name": {"$ref": "#/$defs/name"},
        "count": {"type": "integer", "minimum": 1},
        "limit": {"type": "number", "exclusiveMinimum": 0},
        "flag": {"type": "boolean"},
        "colour": {"enum": ["red", "green"], "x-noun": "colour"},
        "names": {"type": "array", "items": {"$ref": "#/$defs/name"}, "uniqueItems": True},
        "pair": {
            "type": "array",
            "minItems": 2,
            "maxItems": 2,
            "x-errors": {
                "*": {"message": "a pair is two names, found {found}", "fix": "write {key}: [a, b]"}
            },
        },
        "table": {"type": "object", "propertyNames": {"$ref": "#/$defs/colour"}},
        "step": {
            "type": "string",
            "pattern": "^\\s*(red|green)\\s+(up|down)\\s*$",
            "x-words": ["#/$defs/colour", "#/$defs/way"],
            "x-errors": {"pattern": {"message": "a step is `COLOUR WAY`, found {found}"}},
        },
        "one-or-many": {
            "anyOf": [
                {"$ref": "#/$defs/name"},
                {
                    "type": "array",
                    "items": {"$ref": "#/$defs/name"},
                    "x-expected": "a list of names",
                },
            ]
        },
        "place": {"$ref": "#/$defs/name", "x-fix": "write where it is, e.g. rack"},
        "note": {
            "type": "string",
            "x-errors": {"type": {"message": "a note is text", "fix": "write - {text: T}"}},
        },
    },
    "$defs": {
        "name": NAME,
        "colour": {"enum": ["red", "green"], "x-noun": "colour"},
        "way": {"enum": ["up", "down"], "x-noun": "way"},
    },
}
FORM = FormSchema.of("test", SCHEMA)


def check(text: str) -> tuple[Document | None, list[Problem]]:
    report = Report("f.yaml")
    root = compose(report, text, "test file")
    doc = None if root is None else check_form(report, root, FORM)
    report.sort()
    return doc, report.problems


def said(text: str) -> list[tuple[str, str, str]]:
    return [(p.key, p.message, p.fix) for p in check(text)[1]]


def test_a_valid_file_gives_both_views() -> None:
    doc, problems = check("name: no\ncount: 3\nnames: [1, on, ~, .nan]\nflag: yes\n")
    assert problems == [] and doc is not None
    assert doc.get(("name",)) == "no" and doc.get(("name",), typed=True) is False
    assert doc.get(("count",), typed=True) == 3 and doc.get(("count",)) == "3"
    assert doc.get(("names",)) == ["1", "on", "~", ".nan"]
    assert doc.get(("flag",), typed=True) is True


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "name: a\ncolor: red\n",
            ("color", "unknown key color (did you mean colour?)", "use one of: "),
        ),
        ("count: 1\n", ("name", "missing required key name", "add name")),
        ("name: [a]\n", ("name", "expected a name, found a list of 1", "write a name")),
        ("name:\n", ("name", "expected a name, found nothing", "write a name")),
        ("name: ''\n", ("name", "expected a name, found nothing", "write a name")),
        ("name: a\nnames: b\n", ("names", "expected a list, found `b`", "write [b]")),
        (
            "name: a\ncount: 0\n",
            ("count", "count must be at least 1, found `0`", "write a number at least 1"),
        ),
        (
            "name: a\ncount: 3.0\n",
            ("count", "expected a whole number, found `3.0`", "write a whole number, e.g. 1"),
        ),
        (
            "name: a\nlimit: .inf\n",
            ("limit", "expected a number, found `.inf`", "write a number, e.g. 10"),
        ),
        (
            "name: a\nlimit: 0\n",
            ("limit", "limit must be more than 0, found `0`", "write a number more than 0"),
        ),
        (
            "name: a\nflag: maybe\n",
            ("flag", "expected true or false, found `maybe`", "write true or false"),
        ),
        (
            "name: a\ncolour: rad\n",
            ("colour", "unknown colour rad (did you mean red?)", "use one of: red, green"),
        ),
        (
            "name: a\ncolour: {a: 1}\n",
            ("colour", "expected a colour, found a mapping", "use one of: red, green"),
        ),
        ("name: a\nnames: [x, y, x]\n", ("names[2]", "x is listed twice", "list it once")),
        (
            "name: a\npair: [x]\n",
            ("pair", "a pair is two names, found a list of 1", "write pair: [a, b]"),
        ),
        (
            "name: a\ntable: {grean: 1}\n",
            ("table.grean", "unknown colour grean (did you mean green?)", "use one of: red, green"),
        ),
        (
            "name: a\nstep: red\n",
            ("step", "a step is `COLOUR WAY`, found `red`", "see `rplanes schema`"),
        ),
        ("name: a\nstep: red sideways\n", ("step", "unknown way sideways", "use one of: up, down")),
        (
            "name: a\none-or-many: [a, [b]]\n",
            ("one-or-many[1]", "expected a name, found a list of 1", "write a name"),
        ),
        (
            "name: a\none-or-many: {a: b}\n",
            (
                "one-or-many",
                "expected a name or a list of names, found a mapping",
                "write a name or a list of names",
            ),
        ),
        ("name: a\nnote: [1]\n", ("note", "a note is text", "write - {text: T}")),
        ("name: a\nname: b\n", ("name", "duplicate key name", "write each key once")),
        ("name: a\nplace: [r]\n", ("place", "expected a name, found a list of 1", "write where")),
    ],
)
def test_each_keyword_has_its_sentence(text: str, expected: tuple[str, str, str]) -> None:
    [(key, message, fix)] = said(text)
    assert (key, message) == expected[:2]
    assert fix.startswith(expected[2])


def test_names_are_twice_only_as_written() -> None:
    assert said("name: a\nnames: [yes, on, 1, '1', 01]\n") == [
        ("names[3]", "1 is listed twice", "list it once")
    ]


def test_a_problem_is_at_the_line_and_column_of_its_key() -> None:
    text = "name: a\ntable:\n  red: 1\n  grean: 2\nnames: [x,\n  x]\n"
    problems = check(text)[1]
    assert [(p.key, p.line, p.column) for p in problems] == [
        ("table.grean", 4, 3),
        ("names[1]", 6, 3),
    ]


def test_a_mistyped_value_gets_its_type_said_alone() -> None:
    assert said("[1, 2]\n") == [("", "expected a mapping, found a list of 2", "write key: value")]


def test_what_has_a_problem_is_not_read() -> None:
    doc, _ = check("name: a\ntable: {grean: 1, red: 2}\nnames: [x, x]\ncount: 2\n")
    assert doc is not None
    assert doc.get(("table",)) is None and doc.get(("names",)) is None
    assert doc.get(("count",), typed=True) == 2
    assert doc.entries(("table",)) == [("grean", "1"), ("red", "2")]


def test_a_yaml_error_is_located() -> None:
    [problem] = check("name: [a\n")[1]
    assert problem.message.startswith("YAML syntax error") and problem.line == 2


def test_a_schema_file_is_read_and_its_validator_built_once() -> None:
    assert form_schema("rplanes.load", "model.schema.json") is form_schema(
        "rplanes.load", "model.schema.json"
    )


def test_a_key_that_is_no_name() -> None:
    doc, problems = check("? [a]\n: 1\nname: b\n")
    assert [(p.key, p.message) for p in problems] == [
        ("", "expected a name as key, found a list of 1")
    ]
    assert doc is not None and doc.get(("name",)) == "b"


def test_the_fix_of_a_wrong_list_quotes_what_is_written() -> None:
    assert said("name: a\nnames: {b: 1}\n") == [
        ("names", "expected a list, found a mapping", "write [a, b]")
    ]


def test_an_alias_shares_a_value_as_if_written_out() -> None:
    shared = model_from_text(
        BASE.replace(
            "      detach: [unscrew, outset]\n", "      detach: &undo [unscrew, outset]\n"
        ).replace("      remove: [unscrew, outset]\n", "      remove: *undo\n")
    )
    assert shared == model_from_text(BASE)


def test_an_alias_inside_what_it_names_is_a_problem_not_a_hang() -> None:
    [problem] = [p for p in check("name: a\nnames: &x [b, *x]\n")[1] if "alias" in p.message]
    assert (problem.key, problem.line) == ("names[1]", 2)  # placed at what it names


def test_aliases_that_copy_without_end_are_refused_at_once() -> None:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    start = time.monotonic()
    [problem] = check("\n".join(lines) + "\n")[1]
    assert "copy more than" in problem.message and problem.fix
    assert time.monotonic() - start < 5


@pytest.mark.parametrize(
    ("written", "typed"),
    [("3", 3), ("01", 1), ("+3", 3), ("1e3", 1000.0), ("1.5", 1.5), ("'3'", "3"), ("0x1F", "0x1F")],
)
def test_numbers_are_typed_as_an_editor_types_them(written: str, typed: object) -> None:
    doc, _ = check(f"name: {written}\n")
    assert doc is not None and doc.get(("name",), typed=True) == typed
    assert doc.get(("name",)) == written.strip("'")
