"""Say a JSON Schema error in the words of a user: where, what is wrong, what would fix it.

Each kind of schema error (`type`, `required`, `enum`, `additionalProperties`,
...) has one sentence here, filled in from the schema itself, so a key added to
a schema needs no code. A schema may speak for itself where the generic sentence
is too vague, with annotations that validators ignore:

- `x-expected`: what the value is, as a noun ("a name"), for `type` and `pattern`;
- `x-noun`: what one of an `enum` is ("abstract action"): "unknown abstract action X";
- `x-errors`: `{KEYWORD or "*": {"message": ..., "fix": ...}}`, sentences for the
  errors of this schema, with `{found}` (what is written, described), `{value}` (its
  text) and `{key}` (the last key of its path) filled in;
- `x-fix`: the fix of every error of this schema that `x-errors` gives none;
- `x-words`: a string of words each from an `enum` (`["#/$defs/role", ...]`), so that
  a string that does not fit names the word that is wrong.

An `anyOf` or `oneOf` without its own sentence is said by its best-matching branch.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import yaml

from rplanes.load.validate import Key, suggest

if TYPE_CHECKING:
    from jsonschema.exceptions import ValidationError

__all__ = ["Sentence", "Spot", "resolve_ref", "sentences"]

Sentence = tuple[Key, str, str]  # key path, what is wrong, what would fix it

_NOUNS = {
    "object": "a mapping",
    "array": "a list",
    "string": "a string",
    "integer": "a whole number",
    "number": "a number",
    "boolean": "true or false",
    "null": "nothing",
}
_FIXES = {
    "object": "write key: value",
    "boolean": "write true or false",
    "integer": "write a whole number, e.g. 1",
    "number": "write a number, e.g. 10",
}


@dataclass(frozen=True)
class Spot:
    """A value of the file as messages speak of it: its key path and its YAML node."""

    key: Key
    node: yaml.Node | None

    def found(self) -> str:
        """Return what is written, for messages: a list, a mapping, nothing, or `the text`."""
        node = self.node
        if isinstance(node, yaml.SequenceNode):
            return f"a list of {len(node.value)}"
        if isinstance(node, yaml.MappingNode):
            return "a mapping"
        if node is None or not str(node.value).strip():
            return "nothing"
        return f"`{node.value}`"

    def text(self) -> str | None:
        """Return the text of a scalar, None for a list or a mapping."""
        return str(self.node.value) if isinstance(self.node, yaml.ScalarNode) else None

    def last(self) -> str:
        """Return the last key of the path, e.g. `time-limit`, or `the file`."""
        return str(self.key[-1]) if self.key else "the file"


Lookup = Callable[[Key], Spot]


def sentences(error: ValidationError, spot: Lookup, root: Mapping[str, Any]) -> list[Sentence]:
    """Return the sentences that say `error`; `root` is the whole schema (for `$ref`s)."""
    schema = _schema_of(error)
    keyword = str(error.validator)
    key: Key = tuple(error.absolute_path)
    here = spot(key)
    if keyword in ("anyOf", "oneOf") and error.context and not _own(schema, keyword):
        return _branches(error, here, spot, root)
    if "propertyNames" in error.absolute_schema_path:  # the error is about a key, not its value
        key = (*key, str(error.instance))
        here = Spot(key, yaml.ScalarNode("tag:yaml.org,2002:str", str(error.instance)))
    if "x-words" in schema and keyword in ("pattern", "type"):
        return _words(here, schema, root)
    said = _generic(error, schema, here)
    own = _own(schema, keyword)
    if own is None or not said:
        return said
    return [
        (at, _fill(own.get("message", message), here), _fill(own.get("fix", fix), here))
        for at, message, fix in said
    ]


_PLACEHOLDER = re.compile(r"\{(found|value|key)\}")


def _fill(template: str, here: Spot) -> str:
    """Return a sentence of the schema with `{found}`, `{value}` and `{key}` filled in.

    Only these three are placeholders, so a sentence may show a mapping: `{arm: A}`.
    """
    fill = {"found": here.found(), "value": here.text() or here.found(), "key": here.last()}
    return _PLACEHOLDER.sub(lambda match: fill[match.group(1)], template)


def _schema_of(error: ValidationError) -> Mapping[str, Any]:
    """Return the schema whose keyword `error` is an error of (`{}` for a boolean schema)."""
    return error.schema if isinstance(error.schema, Mapping) else {}


def _own(schema: Mapping[str, Any], keyword: str) -> Mapping[str, str] | None:
    """Return the sentences a schema gives for errors of `keyword`, if any."""
    errors = schema.get("x-errors", {})
    own = dict(errors.get(keyword) or errors.get("*") or {})
    if "x-fix" in schema:
        own.setdefault("fix", str(schema["x-fix"]))
    return own or None


def _branches(
    error: ValidationError, here: Spot, spot: Lookup, root: Mapping[str, Any]
) -> list[Sentence]:
    """Say an anyOf or oneOf error: by its best-matching branch, or all if none fits its type."""
    context = error.context or []
    if all(sub.validator == "type" and sub.absolute_path == error.absolute_path for sub in context):
        kinds = " or ".join(dict.fromkeys(_expected(_schema_of(sub)) for sub in context))
        return [(here.key, f"expected {kinds}, found {here.found()}", f"write {kinds}")]
    return [s for branch in _best_branch(error) for s in sentences(branch, spot, root)]


def _best_branch(error: ValidationError) -> list[ValidationError]:
    """Return the errors of the branch of an anyOf/oneOf that fits the value best.

    Deepest first, as jsonschema's best_match descends: a branch whose errors are
    further in (a list whose one item is wrong) fits better than one that fails
    at the value itself (not a string).
    """
    from jsonschema.exceptions import relevance  # jsonschema is imported by then

    branches: dict[object, list[ValidationError]] = {}
    for sub in error.context or ():
        branches.setdefault(sub.relative_schema_path[0], []).append(sub)
    best = min(branches.values(), key=lambda errors: min(map(relevance, errors)))
    return best


def _generic(error: ValidationError, schema: Mapping[str, Any], here: Spot) -> list[Sentence]:
    """Return the sentences of one schema error, in the generic words of its keyword."""
    say = _SAYERS.get(str(error.validator))
    if say is not None:
        return say(error.validator_value, error.instance, schema, here)
    return [(here.key, error.message, "see `rplanes schema` for the form")]


def _unknown_keys(_: Any, instance: Any, schema: Mapping[str, Any], here: Spot) -> list[Sentence]:
    allowed = list(schema.get("properties", {}))
    patterns = list(schema.get("patternProperties", {}))
    extra = [
        name
        for name in (instance if isinstance(instance, dict) else ())
        if name not in allowed and not any(re.search(p, name) for p in patterns)
    ]
    return [
        ((*here.key, name), f"unknown key {name}{suggest(name, allowed)}", _one_of(allowed))
        for name in extra
    ]


def _missing(value: Any, instance: Any, _: Mapping[str, Any], here: Spot) -> list[Sentence]:
    missing = [name for name in value if isinstance(instance, dict) and name not in instance]
    return [((*here.key, name), f"missing required key {name}", f"add {name}") for name in missing]


def _wrong_type(_: Any, __: Any, schema: Mapping[str, Any], here: Spot) -> list[Sentence]:
    return [
        (here.key, f"expected {_expected(schema)}, found {here.found()}", _type_fix(schema, here))
    ]


def _no_match(value: Any, _: Any, schema: Mapping[str, Any], here: Spot) -> list[Sentence]:
    expected = schema.get("x-expected", f"text matching {value}")
    return [(here.key, f"expected {expected}, found {here.found()}", f"write {expected}")]


def _not_one_of(value: Any, _: Any, schema: Mapping[str, Any], here: Spot) -> list[Sentence]:
    options = [str(option) for option in (value if isinstance(value, list) else [value])]
    noun = str(schema.get("x-noun", "value"))
    text = here.text()
    if text is None:
        return [(here.key, f"expected {_a(noun)}, found {here.found()}", _one_of(options))]
    return [(here.key, f"unknown {noun} {text}{suggest(text, options)}", _one_of(options))]


def _twice(_: Any, __: Any, ___: Mapping[str, Any], here: Spot) -> list[Sentence]:
    """Say the first name a list holds twice, as written (`yes` and `on` are two names)."""
    seen: set[str] = set()
    items: Iterable[yaml.Node] = here.node.value if isinstance(here.node, yaml.SequenceNode) else ()
    for index, item in enumerate(items):
        text = str(item.value) if isinstance(item, yaml.ScalarNode) else None
        if text is not None and text in seen:
            return [((*here.key, index), f"{text} is listed twice", "list it once")]
        if text is not None:
            seen.add(text)
    return []


def _too_few(value: Any, _: Any, __: Mapping[str, Any], here: Spot) -> list[Sentence]:
    return [(here.key, f"{here.last()} is empty", f"add at least {value}")]


def _too_many(value: Any, _: Any, __: Mapping[str, Any], here: Spot) -> list[Sentence]:
    return [(here.key, f"{here.last()} has more than {value}", f"keep at most {value}")]


def _bound(words: str) -> Say:
    def say(value: Any, _: Any, __: Mapping[str, Any], here: Spot) -> list[Sentence]:
        what = f"{here.last()} must be {words} {value}"
        return [(here.key, f"{what}, found {here.found()}", f"write a number {words} {value}")]

    return say


Say = Callable[[Any, Any, Mapping[str, Any], Spot], list[Sentence]]
_SAYERS: dict[str, Say] = {
    "additionalProperties": _unknown_keys,
    "required": _missing,
    "type": _wrong_type,
    "pattern": _no_match,
    "enum": _not_one_of,
    "const": _not_one_of,
    "uniqueItems": _twice,
    "minItems": _too_few,
    "minProperties": _too_few,
    "maxItems": _too_many,
    "maxProperties": _too_many,
    "minimum": _bound("at least"),
    "exclusiveMinimum": _bound("more than"),
    "maximum": _bound("at most"),
    "exclusiveMaximum": _bound("less than"),
}


def _expected(schema: Mapping[str, Any]) -> str:
    if "x-expected" in schema:
        return str(schema["x-expected"])
    kinds = schema.get("type", [])
    return " or ".join(_NOUNS.get(k, k) for k in ([kinds] if isinstance(kinds, str) else kinds))


def _type_fix(schema: Mapping[str, Any], here: Spot) -> str:
    kinds = schema.get("type", [])
    kind = kinds if isinstance(kinds, str) else (kinds[0] if len(kinds) == 1 else "")
    if kind == "array":
        text = here.text()
        return f"write [{text}]" if text and text.strip() else "write [a, b]"
    return _FIXES.get(kind, f"write {_expected(schema)}")


def _one_of(options: Sequence[str]) -> str:
    return f"use one of: {', '.join(options)}"


def _a(noun: str) -> str:
    return f"an {noun}" if noun[:1] in "aeiou" else f"a {noun}"


def _words(here: Spot, schema: Mapping[str, Any], root: Mapping[str, Any]) -> list[Sentence]:
    """Say which word of a string of `x-words` is wrong (or that it has too few or many)."""
    kinds = [resolve_ref(root, ref) for ref in schema["x-words"]]
    text = here.text()
    words = (text or "").split()
    if text is None or len(words) != len(kinds):
        own = _own(schema, "pattern") or {}
        message = _fill(own.get("message", "expected {value} words, found {found}"), here)
        return [(here.key, message, _fill(own.get("fix", "see `rplanes schema`"), here))]
    out: list[Sentence] = []
    for word, kind in zip(words, kinds, strict=True):
        options = [str(o) for o in kind.get("enum", ())]
        if word not in options:
            noun = kind.get("x-noun", "word")
            out.append(
                (here.key, f"unknown {noun} {word}{suggest(word, options)}", _one_of(options))
            )
    return out


def resolve_ref(root: Mapping[str, Any], ref: str) -> Mapping[str, Any]:
    """Return the schema a local `$ref` (`#/$defs/name`) names."""
    node: Any = root
    for part in ref.removeprefix("#/").split("/"):
        node = node[part]
    resolved: Mapping[str, Any] = node
    return resolved
