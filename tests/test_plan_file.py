"""The plan file reader refuses what is not the plan file of docs/reference.md."""

from __future__ import annotations

import json
import re

import pytest

from rplanes.errors import PlanFileError
from rplanes.plan import plan_from_json


def test_a_plan_file_whose_optimal_is_a_string_is_refused() -> None:
    data = {"object": "x", "goals": [], "makespan": 0, "optimal": "false", "steps": []}
    with pytest.raises(PlanFileError, match="optimal"):
        plan_from_json(data)
    assert plan_from_json({**data, "optimal": False}).optimal is False


def _file(**fields: object) -> dict[str, object]:
    return {"object": "x", "goals": [], "makespan": 30, "optimal": False, "steps": [], **fields}


def test_the_lower_bound_reads_back_and_an_older_file_without_it_still_reads() -> None:
    assert plan_from_json(_file(lower_bound=24)).lower_bound == 24
    assert plan_from_json(_file(optimal=True, lower_bound=30)).lower_bound == 30
    assert plan_from_json(_file()).lower_bound is None  # written before the field
    assert plan_from_json(_file(lower_bound=None)).lower_bound is None


def test_a_plan_written_and_read_keeps_its_lower_bound() -> None:
    written = plan_from_json(_file(lower_bound=24)).dumps()
    assert '"optimal": false, "lower_bound": 24, "steps": []' in written
    assert plan_from_json(json.loads(written)).lower_bound == 24
    assert "lower_bound" not in plan_from_json(_file()).dumps()


@pytest.mark.parametrize(
    ("fields", "says"),
    [
        ({"optimal": True, "lower_bound": 28}, "set 'lower_bound' to 30, or 'optimal' to false"),
        ({"lower_bound": 31}, "above the plan's own 'makespan' 30"),
        ({"optimal": True, "lower_bound": 31}, "set 'lower_bound' to at most 30"),
        ({"lower_bound": -1}, "'lower_bound' is -1"),
        ({"lower_bound": "24"}, "'lower_bound' must be an integer"),
        ({"lower_bound": 24.0}, "'lower_bound' must be an integer"),
        ({"lower_bound": True}, "'lower_bound' must be an integer"),
    ],
)
def test_a_lower_bound_the_plan_contradicts_is_refused(
    fields: dict[str, object], says: str
) -> None:
    with pytest.raises(PlanFileError, match=re.escape(says)) as caught:
        plan_from_json(_file(**fields), "p.json")
    assert str(caught.value).startswith("p.json: ")
