"""The one guard every file rplanes reads passes through: size, encoding, nesting and type.

Models, state files and batch files (YAML), plan files (JSON) and uploads to the web
page are all read here first, so a hostile file (a binary, a gigabyte, a thousand
nested lists) gets the same located `InputError` everywhere instead of a traceback
or a runaway read. What each reader makes of a well-formed text stays its own.
"""

from __future__ import annotations

import json
import os
import re
import stat
from typing import Any

import yaml

from rplanes.errors import Problem, RplanesError

# The largest file read, in bytes. The 100-unit generated satellite is about 30 KB
# and its plan file about 300 KB; 16 MiB leaves room for far larger models while a
# mistaken argument (a disk image, a log) is refused before it is read into memory.
MAX_BYTES = 16 * 1024 * 1024

# The deepest nesting of lists and mappings accepted. The model schema nests five
# deep (units.door1.actions.detach[0]) and a plan file three; 64 is far beyond any
# real file and far below Python's recursion limit, which PyYAML's composer and
# json.loads would otherwise hit with a RecursionError.
MAX_DEPTH = 64

# How many bytes are looked at for a NUL, the mark of a binary file.
_SNIFF = 8192


class InputError(RplanesError):
    """A file that cannot be read as text of its kind: where, what is wrong, what to do."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        super().__init__(str(problem))


def read_text(path: str | os.PathLike[str], what: str, limit: int = MAX_BYTES) -> str:
    """Return the UTF-8 text of the regular file at `path`; InputError if it is not one.

    `what` names the kind of file in messages ("model file", "plan file", ...).
    """
    name = os.fspath(path)
    try:
        with open(name, "rb") as handle:
            info = os.fstat(handle.fileno())
            if stat.S_ISDIR(info.st_mode):
                raise InputError(Problem(name, "", f"is a directory, not a {what}", "give a file"))
            if not stat.S_ISREG(info.st_mode):
                raise InputError(
                    Problem(name, "", f"is not a regular file, so not a {what}", "give a file")
                )
            data = handle.read(limit + 1)
    except IsADirectoryError:
        raise InputError(
            Problem(name, "", f"is a directory, not a {what}", "give a file")
        ) from None
    except OSError as error:
        why = error.strerror or str(error)
        raise InputError(
            Problem(name, "", f"cannot read the {what}: {why}", "check the path and permissions")
        ) from None
    return decode(data, name, what, limit)


def decode(data: bytes, name: str, what: str, limit: int = MAX_BYTES) -> str:
    """Return `data` as UTF-8 text after the size and binary checks; InputError if not."""
    if len(data) > limit:
        raise InputError(
            Problem(
                name,
                "",
                f"the {what} is over {limit // (1024 * 1024)} MiB, larger than any {what}",
                f"give a {what}, which is a text file of a few kilobytes",
            )
        )
    if b"\0" in data[:_SNIFF]:
        raise InputError(
            Problem(name, "", f"this is not a text file, so not a {what}", f"give a {what}")
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        raise InputError(
            Problem(
                name,
                "",
                f"not UTF-8 text (byte 0x{data[error.start]:02x} cannot start a character)",
                "save the file as UTF-8",
                line,
                column,
            )
        ) from None
    return text.removeprefix("\ufeff")


def check_text(text: str, name: str, what: str, limit: int = MAX_BYTES) -> str:
    """Return `text` (already a string, e.g. an upload) after the size and binary checks."""
    if len(text) > limit:
        raise InputError(
            Problem(name, "", f"the {what} is over {limit} characters", f"give a real {what}")
        )
    if "\0" in text:
        raise InputError(
            Problem(name, "", f"this is not a text file, so not a {what}", f"give a {what}")
        )
    return text


def _too_deep(name: str, what: str, line: int, column: int) -> InputError:
    return InputError(
        Problem(
            name,
            "",
            f"lists and mappings nest more than {MAX_DEPTH} deep, deeper than any {what}",
            f"a {what} nests a few levels: remove the extra levels",
            line,
            column,
        )
    )


class _DepthLoader(yaml.SafeLoader):
    """PyYAML's safe loader with a bound on nesting, checked before the composer recurses."""

    def __init__(self, stream: str, name: str, what: str) -> None:
        super().__init__(stream)
        self.depth = 0
        self.name = name
        self.what = what

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                mark = self.peek_event().start_mark  # type: ignore[no-untyped-call]
                raise _too_deep(self.name, self.what, mark.line + 1, mark.column + 1)
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


def compose_yaml(text: str, name: str, what: str) -> yaml.Node | None:
    """Return the YAML node tree of `text` (None if empty); InputError if nested too deep.

    YAML syntax errors pass through as `yaml.YAMLError`, for each reader to place.
    """
    _check_brackets(text, _YAML_TOKENS, name, what)
    loader = _DepthLoader(text, name, what)
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


# A JSON string (with its escapes) or one bracket: the tokens that decide nesting.
_JSON_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')
# The same for YAML's flow collections, quoted scalars and comments skipped. PyYAML's
# scanner looks ahead over a whole flow collection for a possible key, which costs the
# square of its nesting (seconds at 1000 levels), so deep brackets are refused by this
# linear scan first; the composer's own bound (_DepthLoader) covers every other nesting.
_YAML_TOKENS = re.compile(
    r""""(?:[^"\\]|\\.)*"|'(?:[^']|'')*'|(?:^|(?<=\s))#[^\n]*|[\[\]{}]""", re.MULTILINE
)


def _check_brackets(text: str, tokens: re.Pattern[str], name: str, what: str) -> None:
    """Raise InputError at the first bracket that opens past MAX_DEPTH."""
    depth = 0
    for match in tokens.finditer(text):
        token = match.group()
        if token in ("[", "{"):
            depth += 1
            if depth > MAX_DEPTH:
                start = match.start()
                line = text.count("\n", 0, start) + 1
                raise _too_deep(name, what, line, start - (text.rfind("\n", 0, start) + 1) + 1)
        elif token in ("]", "}"):
            depth = max(0, depth - 1)


def load_json(text: str, name: str, what: str, expect: type = dict) -> Any:
    """Return the JSON value of `text`, which must be of type `expect`; InputError if not."""
    _check_brackets(text, _JSON_TOKENS, name, what)
    try:
        value = json.loads(text)
    except json.JSONDecodeError as error:
        raise InputError(
            Problem(name, "", f"not JSON: {error.msg}", "fix the JSON", error.lineno, error.colno)
        ) from None
    if not isinstance(value, expect):
        kinds: dict[type, str] = {dict: "one JSON object", list: "one JSON list"}
        wanted = kinds.get(expect, expect.__name__)
        raise InputError(
            Problem(
                name,
                "",
                f"a {what} holds {wanted}, not {type(value).__name__}",
                f"write the {what} as {wanted}",
            )
        )
    return value
