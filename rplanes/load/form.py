"""The one form check of every YAML file rplanes reads: its JSON Schema, each problem located.

A file is composed into YAML nodes (so every scalar keeps the text written and
every key its line and column), turned into a `Document`, and validated once
against its schema (`model.schema.json`, `state.schema.json`, the batch's
`tasks.schema.json`). Each schema error becomes a `Problem` at the key path it
names, placed at the line and column of that key; `rplanes.load.messages` says
it in a sentence. What a schema cannot say (names that refer to nothing, cycles,
status order) is left to each file's own checks, which read the `Document`.
"""

from __future__ import annotations

import functools
import json
import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from importlib import resources
from typing import TYPE_CHECKING, Any

import yaml

from rplanes.errors import Problem
from rplanes.inputs import InputError, check_text, compose_yaml
from rplanes.load.messages import Spot, resolve_ref, sentences
from rplanes.load.validate import Key, Report

if TYPE_CHECKING:
    from jsonschema.exceptions import ValidationError
    from jsonschema.protocols import Validator

__all__ = ["Document", "FormSchema", "check_form", "compose", "form_schema"]

_DECIMAL = re.compile(r"[-+]?[0-9]+")
# A float as YAML 1.2 writes one and PyYAML's YAML 1.1 reads as a string (`1e3`): a
# number to the schema, as to an editor's YAML 1.2 language server.
_FLOAT_1_2 = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
_CONSTRUCTOR = yaml.constructor.SafeConstructor()


def _is_integer(_: object, value: object) -> bool:
    """JSON's integer: a whole number written as one (YAML `3.0` is no count of ticks)."""
    return isinstance(value, int) and not isinstance(value, bool)


@functools.cache
def _validator_class() -> Any:
    """Return draft 2020-12's validator with JSON's integer (above).

    jsonschema is imported here, on the first file read, not with this module:
    commands that read no YAML file need not pay its tenth of a second.
    """
    import jsonschema

    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine("integer", _is_integer)
    return jsonschema.validators.extend(base, type_checker=checker)  # type: ignore[no-untyped-call]


@dataclass(frozen=True)
class FormSchema:
    """A JSON Schema and its validator, built once per schema file."""

    name: str
    schema: dict[str, Any]
    validator: Validator

    def errors(self, instance: Any) -> Iterator[ValidationError]:
        """Return every way `instance` does not fit the schema."""
        errors: Iterator[ValidationError] = self.validator.iter_errors(instance)
        return errors

    @classmethod
    def of(cls, name: str, schema: dict[str, Any]) -> FormSchema:
        """Return the form schema of a JSON Schema (draft 2020-12) named `name`.

        The validator checks a copy with every local `$ref` written out in place:
        the same schema, validated some seven times faster than by following
        each `$ref` at each value of the file. The schema itself is not checked
        against the metaschema here (a tenth of a second at each start): the
        tests check the shipped ones.
        """
        validator: Validator = _validator_class()(_inlined(schema, schema, ()))
        return cls(name, schema, validator)


# What a schema may say beside a `$ref` without changing what the `$ref` checks.
_ANNOTATIONS = frozenset({"description", "title", "$comment", "default", "examples"})


def _inlined(node: Any, root: Mapping[str, Any], through: tuple[str, ...]) -> Any:
    """Return `node` with each local `$ref` replaced by what it names (not a recursive one).

    The keywords written beside a `$ref` are kept: annotations (and `x-` sentences)
    override those of what it names, any other keyword applies too (`allOf`).
    """
    if isinstance(node, list):
        return [_inlined(item, root, through) for item in node]
    if not isinstance(node, dict):
        return node
    ref = node.get("$ref")
    if not (isinstance(ref, str) and ref.startswith("#/")) or ref in through:
        return {key: _inlined(value, root, through) for key, value in node.items()}
    named = _inlined(resolve_ref(root, ref), root, (*through, ref))
    beside = {key: _inlined(value, root, through) for key, value in node.items() if key != "$ref"}
    checks = {key for key in beside if key not in _ANNOTATIONS and not key.startswith("x-")}
    if checks & set(named):
        return {**beside, "allOf": [named]}
    return {**named, **beside}


@functools.cache
def form_schema(package: str, name: str) -> FormSchema:
    """Return the schema file `name` shipped in `package`, its validator built once."""
    text = resources.files(package).joinpath(name).read_text(encoding="utf-8")
    schema: dict[str, Any] = json.loads(text)
    return FormSchema.of(name, schema)


@dataclass(frozen=True)
class Document:
    """A YAML file as a schema sees it, and as it is written, with where its problems are.

    `typed` holds scalars as YAML types them (what the schema checks: `3` is a
    number, `true` a boolean); `written` the same tree with every scalar the
    text written (`no`, `1` stay names) and an empty one None. `tainted` holds
    every key path at or above a problem of form: a reader takes only what is
    not tainted, so no problem is reported twice.
    """

    typed: Any
    written: Any
    nodes: dict[Key, yaml.Node]
    tainted: frozenset[Key]

    def ok(self, key: Key) -> bool:
        """Return whether nothing at or under `key` has a problem of form."""
        return key not in self.tainted

    def get(self, key: Key, typed: bool = False) -> Any:
        """Return the value at `key` (written, or `typed`), or None if absent or tainted."""
        return _at(self.typed if typed else self.written, key) if self.ok(key) else None

    def entries(self, key: Key) -> list[tuple[str, Any]]:
        """Return the written entries of the mapping at `key`, even those with problems."""
        value = _at(self.written, key)
        return list(value.items()) if isinstance(value, dict) else []

    def elements(self, key: Key) -> list[Any]:
        """Return the written elements of the list at `key`, even those with problems."""
        value = _at(self.written, key)
        return list(value) if isinstance(value, list) else []


def _at(value: Any, key: Key) -> Any:
    """Return what is at `key` under `value`, or None."""
    for part in key:
        if isinstance(part, str) and isinstance(value, dict):
            value = value.get(part)
        elif isinstance(part, int) and isinstance(value, list) and part < len(value):
            value = value[part]
        else:
            return None
    return value


def compose(report: Report, text: str, what: str) -> yaml.Node | None:
    """Return the YAML node tree of `text`, or None (empty, or a problem reported).

    `what` names the kind of file ("model file", "state file", "tasks file").
    """
    try:
        return compose_yaml(check_text(text, report.file, what), report.file, what)
    except InputError as error:
        report.problems.append(error.problem)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        message = f"YAML syntax error: {error.problem or error.context}"
        if error.context and error.problem:
            message += f" ({error.context})"
        fix = "fix the YAML syntax at this line and column"
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        report.problems.append(Problem(report.file, "", message, fix, line, column))
    except yaml.YAMLError as error:
        report.problems.append(Problem(report.file, "", f"YAML error: {error}", "fix the file"))
    return None


def check_form(report: Report, root: yaml.Node, schema: FormSchema) -> Document:
    """Return the `Document` of a node tree, every problem of form reported into `report`."""
    tree = _Tree(report)
    report.marks[()] = _position(root)
    try:
        typed, written = tree.convert(root, ())
    except _TooMany:
        report.add(
            (),
            f"its aliases (*name) copy more than {MAX_COPIES} values, more than any file needs",
            "write the values out, or alias fewer of them",
        )
        return Document(None, None, {}, frozenset({()}))
    errors = list(schema.errors(typed))
    # A value of the wrong type gets that said alone: a list is not told it lacks keys.
    mistyped = {tuple(e.absolute_path) for e in errors if e.validator == "type"}
    for error in errors:
        if error.validator != "type" and tuple(error.absolute_path) in mistyped:
            continue
        for key, message, fix in sentences(error, tree.spot, schema.schema):
            tree.problem(key, message, fix)
    return Document(typed, written, tree.nodes, frozenset(tree.tainted))


def _position(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _typed(node: yaml.ScalarNode) -> object:
    """Return a scalar as YAML types it; a form JSON has no word for stays its text."""
    text = str(node.value)
    kind = node.tag.rsplit(":", 1)[-1] if node.tag.startswith("tag:yaml.org,2002:") else "str"
    if not text.strip() and node.style is None:
        return None  # `key:` with nothing after it
    if kind == "bool":
        return bool(_CONSTRUCTOR.construct_yaml_bool(node))
    if kind == "int" and _DECIMAL.fullmatch(text):
        return int(text)
    if kind == "float":
        number = float(_CONSTRUCTOR.construct_yaml_float(node))
        return number if math.isfinite(number) else text  # JSON has no NaN nor infinity
    if kind == "str" and node.style is None and _FLOAT_1_2.fullmatch(text):
        return float(text)
    return text  # a string, `~` and `null` written out too: they are names in a model


# The most values that aliases (*name) may copy into a file. Sharing an action
# table between families copies some tens; an alias of an alias of a list,
# nested (a "billion laughs"), would copy without end from a few hundred bytes.
MAX_COPIES = 20_000


class _TooMany(Exception):
    """A file whose aliases copy more than MAX_COPIES values."""


class _Tree:
    """Turn a node tree into the two views of a `Document`, noting where each key is."""

    def __init__(self, report: Report) -> None:
        self.report = report
        self.nodes: dict[Key, yaml.Node] = {}
        self.tainted: set[Key] = set()
        self.seen: set[tuple[Key, str, str]] = set()
        self.inside: set[int] = set()  # the collections being converted, by id
        self.done: set[int] = set()  # the collections converted, by id
        self.copying = 0  # how many aliases the value being converted is inside
        self.copies = 0

    def problem(self, key: Key, message: str, fix: str) -> None:
        """Report a problem at `key` once, and taint `key` and every key path above it."""
        if (key, message, fix) in self.seen:
            return  # jsonschema says a missing key once per `required` it is in
        self.seen.add((key, message, fix))
        self.report.add(key, message, fix)
        for end in range(len(key) + 1):
            self.tainted.add(key[:end])

    def spot(self, key: Key) -> Spot:
        """Return what messages need to know of the value at `key`."""
        return Spot(key, self.nodes.get(key))

    def convert(self, node: yaml.Node, key: Key) -> tuple[object, object]:
        """Return the typed and the written value of `node`, found at `key`."""
        self.nodes[key] = node
        self.copies += self.copying > 0
        if self.copies > MAX_COPIES:
            raise _TooMany
        if isinstance(node, yaml.ScalarNode):
            typed_value = _typed(node)
            return typed_value, None if typed_value is None else str(node.value)
        if id(node) in self.inside:  # an alias inside what it names: `&a [*a]`
            self.problem(key, "an alias (*name) inside what it names", "write the value out")
            return None, None
        copy = id(node) in self.done
        self.copying += copy
        self.inside.add(id(node))
        try:
            return self.collection(node, key)
        finally:
            self.inside.discard(id(node))
            self.done.add(id(node))
            self.copying -= copy

    def collection(self, node: yaml.Node, key: Key) -> tuple[object, object]:
        """Return the typed and the written value of a mapping or list node."""
        if isinstance(node, yaml.MappingNode):
            typed: dict[str, object] = {}
            written: dict[str, object] = {}
            for key_node, value in node.value:
                name = str(key_node.value) if isinstance(key_node, yaml.ScalarNode) else ""
                if not name.strip():
                    found = Spot(key, key_node).found()
                    self.problem(key, f"expected a name as key, found {found}", "write a name")
                    continue
                self.report.marks[(*key, name)] = _position(key_node)
                if name in typed:
                    self.problem((*key, name), f"duplicate key {name}", "write each key once")
                    continue
                typed[name], written[name] = self.convert(value, (*key, name))
            return typed, written
        if isinstance(node, yaml.SequenceNode):
            pairs = []
            for index, item in enumerate(node.value):
                self.report.marks[(*key, index)] = _position(item)
                pairs.append(self.convert(item, (*key, index)))
            return [t for t, _ in pairs], [w for _, w in pairs]
        raise TypeError(f"not a YAML node: {node!r}")
