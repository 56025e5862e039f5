"""The plan file reader refuses what is not the plan file of docs/reference.md."""

from __future__ import annotations

import json
import re

import pytest

from rplanes.errors import PlanFileError
from rplanes.outcome import Outcome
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


def test_the_outcome_is_written_beside_optimal_and_read_back() -> None:
    assert '"makespan": 30, "outcome": "feasible", "optimal": false' in (
        plan_from_json(_file()).dumps()
    )
    stopped = plan_from_json(_file(outcome="stopped", lower_bound=24))
    assert (stopped.outcome, stopped.optimal, stopped.stopped) == (Outcome.STOPPED, False, True)
    again = plan_from_json(json.loads(stopped.dumps()))
    assert again.outcome is Outcome.STOPPED and again.lower_bound == 24
    optimal = plan_from_json({**_file(outcome="optimal", lower_bound=30), "optimal": True})
    assert optimal.outcome is Outcome.OPTIMAL and optimal.optimal
    without_optimal = {k: v for k, v in _file(outcome="optimal").items() if k != "optimal"}
    assert plan_from_json(without_optimal).optimal  # `outcome` alone says it


def test_a_plan_file_without_outcome_means_what_it_meant() -> None:
    assert plan_from_json(_file()).outcome is Outcome.FEASIBLE
    assert plan_from_json(_file(optimal=True)).outcome is Outcome.OPTIMAL
    bare = {k: v for k, v in _file().items() if k != "optimal"}
    assert plan_from_json(bare).outcome is Outcome.FEASIBLE


@pytest.mark.parametrize(
    ("fields", "says"),
    [
        ({"outcome": "optimal"}, "'outcome' is 'optimal' but 'optimal' is false"),
        ({"outcome": "stopped", "optimal": True}, "set 'optimal' to false, or leave it out"),
        ({"outcome": "infeasible"}, "one of optimal, feasible, stopped, not 'infeasible'"),
        ({"outcome": "great"}, "'outcome' must be one of"),
        ({"outcome": ["optimal"]}, "'outcome' must be one of"),
    ],
)
def test_an_outcome_that_is_no_plan_outcome_or_contradicts_optimal_is_refused(
    fields: dict[str, object], says: str
) -> None:
    with pytest.raises(PlanFileError, match=re.escape(says)) as caught:
        plan_from_json(_file(**fields), "p.json")
    assert str(caught.value).startswith("p.json: ")
