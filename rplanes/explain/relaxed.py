"""Read a model for `rplanes explain`: its form strictly, its meaning not at all.

`rplanes.load.loader` rejects a model whose meaning already rules out a plan (a
comes-before cycle, a tool no permitted arm can hold, an action list out of
order, a script step missing from an action table). `rplanes explain` wants
those to reach the solver, so that an unsatisfiable core names the statements
that conflict. So this reading keeps every check of form and reference (YAML,
keys, types, unknown names, the robot's bare tools, a part with no tool or
arms, durations) and leaves out the checks of meaning. It also remembers where
each statement is written (`Origins`), for the sentences of explain.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from rplanes.load.checks import check_draft
from rplanes.load.loader import build_model, read_model_file
from rplanes.load.reader import Draft, comes_before, read_draft
from rplanes.load.validate import Key, Report, render_key, resolve_goals
from rplanes.model import Goal, Model


def load_relaxed(path: str | os.PathLike[str]) -> Model:
    """Read the model file at `path`, checking its form only; raise ModelError if it is bad."""
    return relaxed_from_text(*read_model_file(path))


def relaxed_from_text(text: str, path: str = "<string>") -> Model:
    """Read a model from YAML `text`, checking its form only (see the module's docstring)."""
    report = Report(path)
    draft = read_draft(report, text)
    if draft is not None:
        check_draft(report, draft, meaning=False)
    return build_model(report, draft)


def resolve_relaxed(
    model: Model, goals: Sequence[Goal], source: str = "command line"
) -> list[Goal]:
    """Check that each goal names a script, a unit and a spare of `model`; fill in swaps' spares.

    The goal checks of `rplanes.load.validate.resolve_goals` less those of meaning
    (an action table that lacks a script's action, actions out of order):
    those are for the solver's cores to find. Raises ModelError.
    """
    return resolve_goals(model, goals, source, meaning=False)


class Origins:
    """Where each statement of a model is written: key paths such as `families.knob.tool`.

    Read again from the model's file; a model with no readable file (one read
    from a string) gets the key paths its merged fields suggest, unit first.
    """

    def __init__(self, model: Model) -> None:
        self.model = model
        self.written: Draft | None = None
        try:
            text = Path(model.path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError, ValueError):
            return
        written = read_draft(Report(model.path), text)
        if written is not None and written.name == model.name:
            self.written = written

    def field(self, part: str, name: str, index: int | None = None) -> str:
        """Return where family field `name` of `part` is written: its own, or its family's."""
        section = "units" if part in self.model.units else "spares"
        key: Key = (section, part, name)
        if self.written is not None:
            mine = getattr(self.written, section).get(part)
            own = mine.own.written() if mine is not None else frozenset()
            if name not in own:
                key = ("families", self.model.part(part).family, name)
        return render_key(key if index is None else (*key, index))

    def action(self, part: str, action: str) -> str:
        """Return where the action table entry `action` of `part` is, or would be, written."""
        section = "units" if part in self.model.units else "spares"
        if self.written is not None:
            mine = getattr(self.written, section).get(part)
            own = (mine.own.actions or {}) if mine is not None else {}
            family = self.written.families.get(self.model.part(part).family)
            theirs = (family.own.actions or {}) if family is not None else {}
            if action in own or (action not in theirs and own):
                return render_key((section, part, "actions"))
            return render_key(("families", self.model.part(part).family, "actions"))
        return render_key((section, part, "actions"))

    def edge(self, first: str, then: str) -> str:
        """Return where `first` is said to come before `then` (a comes-before or comes-after)."""
        if self.written is not None:
            _, where = comes_before(self.written)
            if (first, then) in where:
                return render_key(where[(first, then)])
        return render_key(("units", first, "comes-before"))

    def script(self, name: str) -> str:
        """Return where script `name` is written, or `` for a seed script the model keeps."""
        if self.written is not None:
            return render_key(("scripts", name)) if name in self.written.scripts else ""
        return render_key(("scripts", name))

    def bare(self, arm: str) -> str:
        """Return where the bare tool of `arm` is written."""
        return render_key(("robot", "bare", arm))

    def robot(self, key: str) -> str:
        """Return where robot key `key` is written (or would be)."""
        return render_key(("robot", key))
