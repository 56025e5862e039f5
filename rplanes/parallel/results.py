"""A results file of JSON Lines: one object a line, each with an `id` and how it ended.

How a line's work ended is its `outcome` (`rplanes batch`: docs/reference.md,
Outcomes) or its `status` (`rplanes campaign`, and batch files written before
`outcome`).

Each line is written the moment its piece of work finishes, and flushed, so
that a crash loses at most the work still running; a rerun reads the file
back, skips every id already recorded with a finished status, and tolerates a
truncated last line (what a crash mid-write leaves). `rplanes batch` and
`rplanes campaign` write their results this way (docs/batch.md).
"""

from __future__ import annotations

import json
import os
from collections.abc import Collection
from dataclasses import dataclass, field
from typing import Any, TextIO

from rplanes.errors import RplanesError

Record = dict[str, Any]


def ended(record: Record) -> Any:
    """Return how a line's work ended: its `outcome`, else its `status` (None: neither)."""
    return record.get("outcome", record.get("status"))


class RunError(RplanesError):
    """A run that cannot go on: an unreadable results file, a missing Dask, no scheduler."""


@dataclass
class Results:
    """What a results file already holds: the latest line of each id, and where it ends."""

    path: str
    finished: Collection[str] = ()  # the statuses a rerun skips
    records: dict[str, Record] = field(default_factory=dict)
    keep: int = 0  # bytes of whole lines; anything after is a truncated line
    size: int = 0
    needs_newline: bool = False  # the last line is whole but has no newline

    def done(self) -> dict[str, Record]:
        """Return the lines a rerun skips: those whose status is finished."""
        return {i: r for i, r in self.records.items() if ended(r) in self.finished}

    def truncated(self) -> bool:
        return self.keep < self.size


def _parse(line: bytes) -> Record | None:
    try:
        data = json.loads(line.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(data, dict) or not isinstance(data.get("id"), str) or ended(data) is None:
        return None
    return data


def read_results(path: str, finished: Collection[str] = ()) -> Results:
    """Read the results file at `path` (none yet is fine).

    A last line with no newline that is not a whole results line is what a
    crash mid-write leaves: it is ignored (and cut off before appending). Any
    other line that is not a results line raises RunError naming it.
    """
    results = Results(path, finished)
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except FileNotFoundError:
        return results
    except OSError as exc:
        raise RunError(f"{path}: cannot read the results file: {exc.strerror}") from exc
    results.size = len(data)
    lines = data.split(b"\n")
    tail = lines.pop()  # b"" when the file ends with a newline
    offset = 0
    for number, line in enumerate(lines, 1):
        offset += len(line) + 1
        if not line.strip():
            continue
        record = _parse(line)
        if record is None:
            raise RunError(
                f"{path}:{number}: not a results line (a JSON object with an id and an outcome "
                "or a status); "
                "fix or delete that line, or write the results to another file with --out"
            )
        results.records[record["id"]] = record
    results.keep = offset
    if tail.strip():
        record = _parse(tail)
        if record is not None:
            results.records[record["id"]] = record
            results.keep = len(data)
            results.needs_newline = True
    return results


def open_results(
    path: str, finished: Collection[str] = (), writer: str = "rplanes batch"
) -> tuple[TextIO, Results]:
    """Open the results file to append lines; return it and what it already holds.

    The file is locked (on POSIX) so that two runs cannot interleave their
    lines in it (`writer` names the command in the message), and a truncated
    last line is cut off before anything is appended.
    """
    directory = os.path.dirname(path)
    try:
        if directory:
            os.makedirs(directory, exist_ok=True)
        handle = open(path, "a", encoding="utf-8")  # noqa: SIM115 (closed by the caller)
    except OSError as exc:
        raise RunError(f"{path}: cannot write the results file: {exc.strerror}") from exc
    try:
        _lock(handle, path, writer)
        results = read_results(path, finished)
        if results.truncated():
            os.truncate(path, results.keep)
        if results.needs_newline:
            handle.write("\n")
    except BaseException:
        handle.close()
        raise
    return handle, results


def _lock(handle: TextIO, path: str, writer: str) -> None:
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        return
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise RunError(
            f"{path}: another {writer} is writing this results file; "
            "wait for it to end, or give another --out"
        ) from None


def results_line(record: Record) -> str:
    """Return a record as one line of the results file (with its newline)."""
    return json.dumps(record, ensure_ascii=False, separators=(", ", ": ")) + "\n"
