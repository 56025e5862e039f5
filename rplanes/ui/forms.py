"""The request bodies of the web server's JSON API, read into goals, options and faults.

Each function raises HttpError 400 with what is wrong and where (e.g.
`goals[0]: give 'target' (a name)`).
"""

from __future__ import annotations

import math
from http import HTTPStatus
from pathlib import Path
from typing import Any

from rplanes.model import Faults, Goal, Model
from rplanes.search.solve import SolveOptions
from rplanes.ui.http_error import HttpError

MAX_GOALS = 50
MAX_TIME_LIMIT = 24 * 3600.0


def _object(body: Any) -> dict[str, Any]:
    if not isinstance(body, dict):
        raise HttpError(HTTPStatus.BAD_REQUEST, "the request body must be one JSON object")
    return body


def _text(obj: dict[str, Any], key: str, where: str, required: bool = True) -> str | None:
    value = obj.get(key)
    if value is None or value == "":
        if required:
            raise HttpError(HTTPStatus.BAD_REQUEST, f"{where}: give '{key}' (a name)")
        return None
    if not isinstance(value, str):
        raise HttpError(HTTPStatus.BAD_REQUEST, f"{where}: '{key}' must be a string")
    return value


def _flag(obj: dict[str, Any], key: str) -> bool:
    value = obj.get(key, False)
    if not isinstance(value, bool):
        raise HttpError(HTTPStatus.BAD_REQUEST, f"'{key}' must be true or false")
    return value


def plan_request(body: Any) -> tuple[str, list[Goal], SolveOptions]:
    """Return the model id, the goals and the options of a POST /api/plan body."""
    obj = _object(body)
    model_id = _text(obj, "model", "plan")
    raw = obj.get("goals")
    if not isinstance(raw, list) or not raw:
        raise HttpError(HTTPStatus.BAD_REQUEST, "plan: 'goals' must be a list of at least one goal")
    if len(raw) > MAX_GOALS:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"plan: at most {MAX_GOALS} goals at once")
    goals = []
    for i, item in enumerate(raw):
        where = f"goals[{i}]"
        goal = _object(item)
        script, target = _text(goal, "script", where), _text(goal, "target", where)
        assert script is not None and target is not None
        goals.append(Goal(script, target, _text(goal, "replacement", where, required=False)))
    limit = obj.get("time_limit")
    if limit is not None and (
        isinstance(limit, bool)
        or not isinstance(limit, (int, float))
        or not 0 < limit <= MAX_TIME_LIMIT
        or math.isnan(limit)
    ):
        raise HttpError(
            HTTPStatus.BAD_REQUEST,
            f"'time_limit' must be a number of seconds above 0 and at most {MAX_TIME_LIMIT:g}, "
            "or null for none",
        )
    options = SolveOptions(
        serial=_flag(obj, "serial"),
        first_choice=_flag(obj, "first_choice"),
        time_limit=None if limit is None else float(limit),
    )
    assert model_id is not None
    return model_id, goals, options


def replan_request(body: Any, model: Model) -> tuple[int, Faults]:
    """Return the tick and the faults of a POST /api/jobs/ID/replan body:
    ``{"at": T, "lost_arm"?: ARM, "stuck"?: UNIT}``."""
    obj = _object(body)
    at = obj.get("at")
    if isinstance(at, bool) or not isinstance(at, int) or at < 0:
        raise HttpError(HTTPStatus.BAD_REQUEST, "replan: 'at' must be a tick, 0 or more")
    lost = _text(obj, "lost_arm", "replan", required=False)
    stuck = _text(obj, "stuck", "replan", required=False)
    if lost is not None and lost not in model.robot.arms:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"replan: {lost!r} is no arm of the robot")
    if stuck is not None and stuck not in model.units:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"replan: {stuck!r} is no unit of the model")
    return at, Faults(() if lost is None else (lost,), () if stuck is None else (stuck,))


def upload_request(body: Any) -> tuple[str, str]:
    """Return the file name (without folders) and the text of a POST /api/models body."""
    obj = _object(body)
    name = _text(obj, "name", "upload", required=False) or "uploaded.yaml"
    text = obj.get("text")
    if not isinstance(text, str):
        raise HttpError(HTTPStatus.BAD_REQUEST, "upload: 'text' must be the model file's text")
    return Path(name).name, text
