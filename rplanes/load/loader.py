"""Read a model file into a `Model`, reporting every problem at once.

The format is docs/reference.md, The model file. Reading goes in three stages,
each public so that `rplanes explain` can run them with fewer checks:
`read_draft` (rplanes.load.reader) turns the YAML into a `Draft` of what was
written, its problems of form reported by the schema check of
`rplanes.load.form`; `check_draft` (rplanes.load.checks)
reports problems of reference and meaning, on the family fields merged under
each unit's and spare's own; `build_model` sorts every problem into file
order, raises them as one ModelError, or assembles the `Model`.
"""

from __future__ import annotations

import os
from typing import Any, TypeVar

from rplanes.errors import ModelError, Problem
from rplanes.inputs import InputError, read_text
from rplanes.load.checks import check_draft
from rplanes.load.reader import Draft, WrittenPart, comes_before, merged, read_draft
from rplanes.load.realjobs import held_down
from rplanes.load.validate import Report, dismantle_set, resolve_goals
from rplanes.model import SEED_SCRIPTS, Model, Spare, Unit

__all__ = [
    "build_model",
    "dismantle_set",
    "load_model",
    "model_from_text",
    "read_model_file",
    "resolve_goals",
]

T = TypeVar("T")
P = TypeVar("P", Unit, Spare)


def read_model_file(path: str | os.PathLike[str], what: str = "model file") -> tuple[str, str]:
    """Return the text and name of the file at `path` (a `what`: "model file", "state
    file"); ModelError if unreadable."""
    name = os.fspath(path)
    try:
        return read_text(name, what), name
    except InputError as error:
        raise ModelError([error.problem]) from None


def load_model(path: str | os.PathLike[str]) -> Model:
    """Read the model file at `path`; raise ModelError with every problem in it."""
    return model_from_text(*read_model_file(path))


def model_from_text(text: str, path: str = "<string>") -> Model:
    """Read a model from YAML `text`; `path` names it in problems.

    Raises one ModelError listing every problem found, in file order, each with its
    key path, line and column.
    """
    report = Report(path)
    draft = read_draft(report, text)
    if draft is not None:
        check_draft(report, draft)
    return build_model(report, draft)


def build_model(report: Report, draft: Draft | None) -> Model:
    """Return the Model of `draft`, or raise every problem in `report` as one ModelError.

    `draft` None (no YAML node) with no problem reported is an empty file.
    """
    if draft is None:
        report.raise_if_any()
        raise ModelError(
            [Problem(report.file, "", "the file is empty", "write a model: see docs/reference.md")]
        )
    report.sort()
    report.raise_if_any()
    return _build(draft, report.file)


def _need(value: T | None) -> T:
    """Return a value that checking has made sure is there."""
    if value is None:
        raise AssertionError("a checked model lacks a value")
    return value


def _build(model: Draft, path: str) -> Model:
    """Assemble the Model of a draft that has no problem left."""
    after, _ = comes_before(model)
    holds = held_down(model)
    units = {
        name: _part(
            Unit,
            model,
            unit,
            connects=tuple(unit.connects),
            comes_before=tuple(after[name]),
            holds_down=tuple(holds[name]),
        )
        for name, unit in model.units.items()
    }
    spares = {
        name: _part(Spare, model, spare, location=_need(spare.location))
        for name, spare in model.spares.items()
    }
    return Model(
        name=_need(model.name),
        path=path,
        robot=model.robot,
        units=units,
        spares=spares,
        scripts={**SEED_SCRIPTS, **model.scripts},
        durations=dict(model.durations),
        storage=dict(model.storage),
        sites={site: tuple(places) for site, places in model.places.sites.items()},
        travel={frozenset((t.first, t.second)): t.ticks for t in model.places.travel},
    )


def _part(kind: type[P], model: Draft, part: WrittenPart, **extra: Any) -> P:
    """Return the Unit or Spare of a checked part, its family fields merged."""
    family = _need(part.family)
    values, _ = merged(model.families[family], part)
    return kind(
        name=part.name,
        family=family,
        tool=_need(values.tool),
        arms=_need(values.arms),
        actions=dict(values.actions or {}),
        dismantle=_need(values.dismantle),
        reassemble=_need(values.reassemble),
        unplug=values.unplug,
        plug=values.plug,
        put_back=values.put_back is not False,
        durations=dict(values.durations or {}),
        **extra,
    )
