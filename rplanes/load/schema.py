"""The JSON Schemas (draft 2020-12) of model files and state files, as `rplanes schema` prints them.

The schemas are `rplanes/load/model.schema.json` and `state.schema.json`,
shipped with the package. They are the one statement of the form these files
take: `rplanes.load.form` checks every file read against its schema, and
editors can check a file as it is written. What only a model can tell (that
names refer to arms, tools, families and units; cycles; action lists in status
order) is checked by `rplanes.load.checks` and `rplanes.load.state`.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

SCHEMA_FILE = "model.schema.json"
STATE_SCHEMA_FILE = "state.schema.json"


def schema_text() -> str:
    """Return the schema of model files as JSON text."""
    return resources.files("rplanes.load").joinpath(SCHEMA_FILE).read_text(encoding="utf-8")


def model_schema() -> dict[str, Any]:
    """Return the schema of model files as a JSON object (a fresh copy)."""
    data: dict[str, Any] = json.loads(schema_text())
    return data


def state_schema_text() -> str:
    """Return the schema of state files (rplanes.load.state) as JSON text."""
    return resources.files("rplanes.load").joinpath(STATE_SCHEMA_FILE).read_text(encoding="utf-8")


def state_schema() -> dict[str, Any]:
    """Return the schema of state files as a JSON object (a fresh copy)."""
    data: dict[str, Any] = json.loads(state_schema_text())
    return data
