"""What the page's menus offer for a model: its units, the scripts each can run, the spares.

The verdicts are the goal checks `rplanes solve` runs before solving (as `rplanes
show --target` lists them): a script is offered for a unit when the goal `SCRIPT
UNIT` passes them, and a spare for a script that uses one when `SCRIPT UNIT
SPARE` does. Passing them does not prove that a plan exists.
"""

from __future__ import annotations

from typing import Any

from rplanes.errors import ModelError, Problem
from rplanes.load.validate import dismantle_set, resolve_goals
from rplanes.model import Goal, Model
from rplanes.render.text import model_listing, script_text


def problem_json(problem: Problem) -> dict[str, Any]:
    """Return a problem as the page shows it: the full text and its parts."""
    return {
        "text": str(problem),
        "file": problem.file,
        "key": problem.key,
        "message": problem.message,
        "fix": problem.fix,
        "line": problem.line,
        "column": problem.column,
    }


def needs_spare(model: Model, script: str) -> bool:
    """Return whether `script` has steps on the replacement (a swap)."""
    return any(step.role == "replacement" for step in model.scripts.get(script, ()))


def _problems(model: Model, goals: list[Goal]) -> list[str]:
    """Return the messages of the goal checks for `goals`, none if they pass."""
    try:
        resolve_goals(model, goals)
    except ModelError as error:
        return list(dict.fromkeys(p.message for p in error.problems))
    return []


def unit_scripts(model: Model, unit: str) -> list[dict[str, Any]]:
    """Return, for each script of `model`, whether it can run on `unit` and with which spares."""
    out = []
    for script in model.scripts:
        problems = _problems(model, [Goal(script, unit)])
        spares: list[str] = []
        default = None
        if needs_spare(model, script):
            spares = [s for s in model.spares if not _problems(model, [Goal(script, unit, s)])]
            if not problems:
                (goal,) = resolve_goals(model, [Goal(script, unit)])
                default = goal.replacement
            elif spares:  # the default spare fails but another fits: offer that one
                problems = []
                default = spares[0]
        out.append(
            {
                "script": script,
                "ok": not problems,
                "problems": problems,
                "spares": spares,
                "default_spare": default,
            }
        )
    return out


def model_menus(model: Model) -> dict[str, Any]:
    """Return everything the page's menus and model listing show for `model`."""
    robot = model.robot
    return {
        "object": model.name,
        "path": model.path,
        "arms": list(robot.arms),
        "tools": list(robot.tools),
        "tool_rack": robot.tool_rack,
        "scripts": [
            {"name": name, "steps": script_text(steps), "needs_spare": needs_spare(model, name)}
            for name, steps in model.scripts.items()
        ],
        "units": [
            {
                "name": unit.name,
                "family": unit.family,
                "tool": unit.tool,
                "arms": list(unit.arms),
                "connects": list(unit.connects),
                "comes_before": list(unit.comes_before),
                "holds_down": list(unit.holds_down),
                "stays_off": not unit.put_back,
                "dismantle_set": dismantle_set(model, unit.name),
                "scripts": unit_scripts(model, unit.name),
            }
            for unit in model.units.values()
        ],
        "spares": [
            {"name": s.name, "family": s.family, "location": s.location}
            for s in model.spares.values()
        ],
        "storage": dict(model.storage),
        "listing": model_listing(model),
    }
