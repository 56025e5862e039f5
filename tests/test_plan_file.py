"""The plan file reader refuses what is not the plan file of docs/reference.md."""

from __future__ import annotations

import pytest

from rplanes.errors import PlanFileError
from rplanes.plan import plan_from_json


def test_a_plan_file_whose_optimal_is_a_string_is_refused() -> None:
    data = {"object": "x", "goals": [], "makespan": 0, "optimal": "false", "steps": []}
    with pytest.raises(PlanFileError, match="optimal"):
        plan_from_json(data)
    assert plan_from_json({**data, "optimal": False}).optimal is False
