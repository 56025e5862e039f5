"""`rplanes schema`: the JSON Schema of model files."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.common import (
    EXIT_OK,
    add_command,
)
from rplanes.load.schema import schema_text


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes schema`."""
    add_command(
        commands,
        "schema",
        "Print the JSON Schema (draft 2020-12) of model files, for editors.",
        "examples:\n"
        "  rplanes schema > model.schema.json\n"
        "  then put `# yaml-language-server: $schema=model.schema.json` atop a model file\n"
        "  (see the README for VS Code's yaml.schemas setting).",
        _schema,
    )


def _schema(args: argparse.Namespace) -> int:
    """Print the schema of model files."""
    sys.stdout.write(schema_text())
    return EXIT_OK
