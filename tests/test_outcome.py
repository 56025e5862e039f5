"""One outcome vocabulary (rplanes.outcome): exit codes, errors, results and the docs agree."""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path
from typing import Any

import pytest

import rplanes.cli.solve
from rplanes import (
    DeadlineError,
    Goal,
    InternalError,
    ModelError,
    NoPlanError,
    Outcome,
    Plan,
    PlanFileError,
    Problem,
    SolveResult,
    Status,
)
from rplanes.check.gate import InvalidPlanError
from rplanes.cli.main import main
from rplanes.outcome import PLAN_OUTCOMES, plan_outcome

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")


def run_main(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_each_outcome_has_the_exit_code_the_commands_had() -> None:
    assert {o.value: o.exit_code for o in Outcome} == {
        "optimal": 0,
        "feasible": 0,
        "stopped": 0,
        "infeasible": 1,
        "no-plan": 1,
        "bad-input": 2,
        "internal-error": 3,
    }
    assert {o for o in Outcome if o.has_plan} == PLAN_OUTCOMES
    assert Status is Outcome  # the API's older name


def test_a_plan_outcome_is_optimal_when_proven_else_why_the_search_ended() -> None:
    assert plan_outcome(optimal=True, stopped=False) is Outcome.OPTIMAL
    assert plan_outcome(optimal=True, stopped=True) is Outcome.OPTIMAL  # proven before the stop
    assert plan_outcome(optimal=False, stopped=True) is Outcome.STOPPED
    assert plan_outcome(optimal=False, stopped=False) is Outcome.FEASIBLE


def test_every_error_says_its_outcome() -> None:
    assert ModelError([Problem("m.yaml", "units", "empty")]).outcome is Outcome.BAD_INPUT
    assert PlanFileError("p.json: missing key 'steps'").outcome is Outcome.BAD_INPUT
    assert NoPlanError("a cycle", proven=True).outcome is Outcome.INFEASIBLE
    assert NoPlanError("the time limit ran out", proven=False).outcome is Outcome.NO_PLAN
    assert DeadlineError("none by 20", True, 20, 30, 30).outcome is Outcome.INFEASIBLE
    assert DeadlineError("none by 20 yet", False, 20, 18, None).outcome is Outcome.NO_PLAN
    assert InternalError("internal error: a bound").outcome is Outcome.INTERNAL_ERROR
    assert issubclass(InvalidPlanError, InternalError)  # the checker gate's refusal


def _plan(makespan: int = 30) -> Plan:
    return Plan("laser-station", [Goal("stow", "screw1")], [], makespan=makespan)


def test_a_result_the_stop_cut_short_is_stopped_and_its_plan_file_says_so() -> None:
    result = SolveResult(Outcome.FEASIBLE, _plan(), 24, 30, stopped=True).certify()
    assert result.status is Outcome.STOPPED and result.plan.outcome is Outcome.STOPPED
    assert json.loads(result.plan.dumps())["outcome"] == "stopped"
    timed_out = SolveResult(Outcome.FEASIBLE, _plan(), 24, 30).certify()
    assert timed_out.status is Outcome.FEASIBLE and timed_out.plan.outcome is Outcome.FEASIBLE


def test_a_lower_bound_above_the_plan_is_an_internal_error() -> None:
    with pytest.raises(InternalError, match="internal error: the lower bound 31 is above"):
        SolveResult(Outcome.FEASIBLE, _plan(30), 31, 30).certify()


def test_the_cli_writes_the_outcome_into_the_plan_file() -> None:
    code, out, _ = run_main(["solve", LASER, "stow", "screw1", "--json", "--quiet"])
    assert code == 0 and json.loads(out)["outcome"] == "optimal"


@pytest.mark.parametrize(
    ("raised", "code", "says"),
    [
        (NoPlanError("a cycle", proven=True), 1, "no plan: proven impossible: a cycle"),
        (NoPlanError("no schedule", proven=False), 1, "not proven impossible"),
        (InternalError("internal error: a plan broke R1"), 3, "rplanes: internal error: a plan"),
        (ZeroDivisionError("oops"), 3, "please report it): ZeroDivisionError('oops')"),
    ],
)
def test_the_exit_code_is_the_outcome_s(
    monkeypatch: pytest.MonkeyPatch, raised: Exception, code: int, says: str
) -> None:
    def solve(*_args: Any, **_kwargs: Any) -> Any:
        raise raised

    monkeypatch.setattr(rplanes.cli.solve, "solve_goals", solve)
    got, out, err = run_main(["solve", LASER, "stow", "screw1"])
    assert (got, out) == (code, ""), err
    assert says in err
    # a defect rplanes caught needs no traceback; one it did not is reported with one
    assert ("Traceback" in err) == isinstance(raised, ZeroDivisionError)


def test_bad_input_is_2_without_a_traceback() -> None:
    code, _, err = run_main(["solve", LASER, "stow", "no-such-unit"])
    assert code == Outcome.BAD_INPUT.exit_code == 2 and "Traceback" not in err


def _table(text: str, heading: str) -> list[list[str]]:
    """Return the body rows' cells of the first table under `heading` in a Markdown page."""
    lines = text.split(f"\n{heading}\n", 1)[1].splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows: list[list[str]] = []
    for line in lines[first:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split(" | ")])
    return rows[2:]  # the header and the rule above the body


def test_the_reference_lists_every_outcome_with_its_exit_code() -> None:
    text = (ROOT / "docs" / "reference.md").read_text(encoding="utf-8")
    rows = _table(text, "## Outcomes")
    assert [r[0] for r in rows] == [f"`{o.value}`" for o in Outcome]
    assert [int(r[2]) for r in rows] == [o.exit_code for o in Outcome]
    codes = [int(r[0]) for r in _table(text, "## Exit codes")]
    assert set(codes) >= {o.exit_code for o in Outcome}
    assert re.search(r"\| 3 \| internal error \(`internal-error`\)", text)
