"""The JSON Schema (draft 2020-12) of model files, for editors and other tools.

The schema is `rplanes/load/model.schema.json`, shipped with the package. It says
the form `rplanes.load.loader` accepts: the keys (required ones, and no others
where the loader rejects unknown keys), their types, the abstract actions and
roles. What only the loader can check (that names refer to arms, tools,
families and units; cycles; action lists in status order) is not in it.
tests/test_schema.py keeps the two in step.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

SCHEMA_FILE = "model.schema.json"


def schema_text() -> str:
    """Return the schema of model files as JSON text."""
    return resources.files("rplanes.load").joinpath(SCHEMA_FILE).read_text(encoding="utf-8")


def model_schema() -> dict[str, Any]:
    """Return the schema of model files as a JSON object."""
    data: dict[str, Any] = json.loads(schema_text())
    return data


STATE_SCHEMA_FILE = "state.schema.json"


def state_schema_text() -> str:
    """Return the schema of state files (rplanes.load.state) as JSON text."""
    return resources.files("rplanes.load").joinpath(STATE_SCHEMA_FILE).read_text(encoding="utf-8")


def state_schema() -> dict[str, Any]:
    """Return the schema of state files as a JSON object."""
    data: dict[str, Any] = json.loads(state_schema_text())
    return data
