"""Where the ASP encodings are, and which ones each stage grounds."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

# Stratified rules that turn facts into jobs: one model, computed while grounding.
TASK_FILES = (
    "dismantle.lp",
    "restore.lp",
    "lists.lp",
    "sites.lp",
    "inspect.lp",
    "access.lp",
    "restraints.lp",
    "resources.lp",
    "durations.lp",
    "travel.lp",
    "handing.lp",
    "faults.lp",
)
# Time-stepped rules over `#program step(t).`: the schedule and its rules.
SCHEDULE_FILES = (
    "schedule.lp",
    "moves.lp",
    "tools.lp",
    "carrying.lp",
    "handover.lp",
    "crowding.lp",
    "storage.lp",
    "serial.lp",
    "midwork.lp",
    "endstate.lp",
    "objectives.lp",
    "show.lp",
)
# Dominance: cuts plans that some plan at least as good beats, never an optimum.
# Not part of the rules, so a valid plan may be refused: the solver loads it,
# the tests of the rules do not.
DOMINANCE_FILES = ("nogap.lp",)
# One grounding asked many horizons (the bisecting formulation): no work after the one asked.
DEADLINE_FILES = ("deadline.lp",)
# `#program horizon(h).`: the makespan objective of the fixed-horizon formulation.
HORIZON_FILES = ("makespan.lp",)
# `rplanes solve --robust`: fewest ticks at which a lost arm would hold a carried part.
ROBUST_FILES = ("robust.lp",)
# `rplanes explain`: the model's statements as assumptions, for unsatisfiable cores.
EXPLAIN_FILES = ("assumptions.lp",)


def encoding_dir() -> Path:
    """Return the folder holding the `.lp` files, installed or in a source checkout."""
    try:
        installed = Path(str(resources.files("rplanes.asp")))
    except ModuleNotFoundError:  # a source checkout that was never installed
        installed = Path(__file__).resolve().parents[2] / "asp"
    return installed


def encoding_paths(names: tuple[str, ...]) -> list[str]:
    """Return the full paths of the named encoding files."""
    folder = encoding_dir()
    return [str(folder / name) for name in names]
