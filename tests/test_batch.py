"""`rplanes batch`: tasks files, parallel runs, the JSON Lines results, resume and Dask.

Every task here is a quick goal (well under a second each: stow screw1, swap
door1, swap latch-a1, ...) or one held to a short time limit, so the whole file
runs in a few seconds of solving; most of the time is worker start-up.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

import rplanes.batch.run
from rplanes import Violation, check_plan, load_model
from rplanes.batch.run import (
    BatchError,
    Record,
    open_results,
    outcome_of,
    read_results,
    run_batch,
    run_task,
)
from rplanes.batch.tasks import TasksFileError, load_tasks
from rplanes.cli.main import main
from rplanes.plan import plan_from_json

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data" / "batch"
TASKS = DATA / "tasks.yaml"
LASER = ROOT / "facts" / "laser-station.yaml"
SATELLITE = ROOT / "facts" / "simple-satellite.yaml"


def run_main(argv: list[str]) -> tuple[int, str, str]:
    """Run `main(argv)` in-process; return (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def lines(path: Path) -> list[Record]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


def write_tasks(path: Path, entries: list[str]) -> Path:
    """Write a tasks file of `entries` (YAML flow mappings) to `path`."""
    path.write_text("tasks:\n" + "".join(f"  - {e}\n" for e in entries), encoding="utf-8")
    return path


def quick(tmp_path: Path) -> Path:
    """A tasks file of three quick goals that all have plans."""
    return write_tasks(
        tmp_path / "quick.yaml",
        [
            f'{{model: {LASER}, goals: ["stow screw1"]}}',
            f'{{model: {LASER}, goals: ["swap screw2"]}}',
            f'{{model: {SATELLITE}, goals: ["swap latch-a1"]}}',
        ],
    )


def assert_plans_pass_the_checker(records: list[Record], base: Path) -> None:
    """Check the plan of every line that has one, against the model of its task."""
    for record in records:
        if record["plan"] is None:
            continue
        model = load_model(base / record["model"])
        plan = plan_from_json(record["plan"])
        options = record["options"]
        found = check_plan(
            model, plan, serial=options["serial"], first_choice=options["first-choice"]
        )
        assert found == [], (record["task"], found)
        assert record["valid"] is True
        assert plan.makespan == record["makespan"]
        assert record["lower_bound"] <= record["makespan"]


# ---------------------------------------------------------------- the tasks file


def test_tasks_file_expands_each_and_fills_spares() -> None:
    listing = load_tasks(TASKS)
    keys = [t.key for t in listing.tasks]
    assert keys == ["tasks[0]", "tasks[1]", "tasks[2]", "tasks[3] adjust-in knob1", "tasks[4]"]
    swap = listing.tasks[1].goals[0]
    assert (swap.script, swap.target, swap.replacement) == ("swap", "door1", "new-door")
    assert listing.tasks[2].options.time_limit == 20
    assert listing.tasks[3].options.first_choice
    assert listing.tasks[4].error is not None and "cycle" in listing.tasks[4].error
    assert all(t.error is None for t in listing.tasks[:4])
    (note,) = listing.notes
    assert "1 task;" in note and "skipped swap knob1" in note


def test_each_swap_is_one_task_per_unit_of_the_model(tmp_path: Path) -> None:
    path = write_tasks(tmp_path / "t.yaml", [f"{{model: {LASER}, each: swap}}"])
    tasks = load_tasks(path).tasks
    model = load_model(LASER)
    assert [t.goals[0].target for t in tasks] == list(model.units)
    assert all(t.goals[0].replacement in model.spares for t in tasks)


def test_task_ids_hash_content_goals_and_options_not_paths(tmp_path: Path) -> None:
    copy = tmp_path / "copy.yaml"
    shutil.copy(LASER, copy)
    path = write_tasks(
        tmp_path / "t.yaml",
        [
            f'{{model: {LASER}, goals: ["stow screw1"]}}',
            f'{{model: {copy}, goals: ["stow screw1"]}}',  # same content: same task
            f'{{model: {LASER}, goals: ["stow screw1"], time-limit: 5}}',
            f'{{model: {LASER}, goals: ["swap door1"]}}',
            f'{{model: {LASER}, goals: ["swap door1 new-door"]}}',  # the spare it gets
        ],
    )
    ids = [t.id for t in load_tasks(path).tasks]
    assert ids == [t.id for t in load_tasks(path).tasks]  # stable
    assert ids[0] == ids[1] and ids[3] == ids[4]
    assert len({ids[0], ids[2], ids[3]}) == 3
    copy.write_text(copy.read_text(encoding="utf-8") + "\n# changed\n", encoding="utf-8")
    assert load_tasks(path).tasks[1].id != ids[1]
    assert load_tasks(path, time_limit=5).tasks[0].id == ids[2]  # --time-limit as a default


def test_bad_tasks_file_names_every_problem_with_line_key_and_fix() -> None:
    with pytest.raises(TasksFileError) as caught:
        load_tasks(DATA / "bad-keys.yaml")
    text = [str(p) for p in caught.value.problems]
    where = str(DATA / "bad-keys.yaml")
    assert all(t.startswith(where + ":") for t in text)
    joined = "\n".join(text)
    assert ":4:5: tasks[0].goal: unknown key goal (did you mean goals?)" in joined
    assert "tasks[1].goals[0]: a goal is one string of 2 or 3 words" in joined
    assert ":7:5: tasks[2].model: missing required key model" in joined
    assert "tasks[3]: give either goals or each" in joined
    assert "tasks[4].time-limit: time-limit must be a positive number" in joined
    assert "tasks[4].serial: serial must be true or false" in joined
    assert all("(" in t and t.endswith(")") for t in text)  # each with its fix


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "the tasks file is empty"),
        ("- {model: x.yaml}\n", "a tasks file is a mapping"),
        ("jobs: []\n", "unknown key jobs"),
        ("tasks: []\n", "tasks must be a non-empty list"),
        ("tasks: [1]\n", "tasks[0]: an entry is a mapping"),
        ("tasks:\n  - {model: m.yaml, goals: [stow a b c]}\n", "2 or 3 words"),
        ('tasks:\n  - {model: m.yaml, goals: ["stow \'a b"]}\n', "no closing quotation"),
        ("tasks:\n  - {model: m.yaml, each: {swap: 1}}\n", "each must be a script"),
        ("tasks:\n  - {model: m.yaml, goals: [a b], formulation: fix}\n", "did you mean fixed?"),
        ("tasks:\n  - {model: m.yaml, goals: [a b], time-limit: -1}\n", "positive number"),
        ("tasks: [{model: m.yaml\n", "YAML syntax error"),
    ],
)
def test_bad_tasks_files_exit_2_with_a_clear_message(
    tmp_path: Path, text: str, expected: str
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_main(["batch", str(path), "--quiet"])
    assert (code, out) == (2, "")
    assert expected in err and str(path) in err
    assert "Traceback" not in err
    assert not (tmp_path / "bad.jsonl").exists()


def test_a_missing_tasks_file_exits_2(tmp_path: Path) -> None:
    code, _, err = run_main(["batch", str(tmp_path / "none.yaml")])
    assert code == 2 and "cannot read the tasks file" in err


# ---------------------------------------------------------------- running


def test_batch_records_every_outcome_and_goes_on(tmp_path: Path) -> None:
    out = tmp_path / "results.jsonl"
    code, stdout, err = run_main(["batch", str(TASKS), "--out", str(out), "--workers", "2"])
    assert code == 1, err  # the knob has no plan, the cycle is bad input
    assert stdout == ""
    records = lines(out)
    by_task = {r["task"]: r for r in records}
    assert sorted(by_task) == [
        "tasks[0]",
        "tasks[1]",
        "tasks[2]",
        "tasks[3] adjust-in knob1",
        "tasks[4]",
    ]
    assert by_task["tasks[0]"]["outcome"] == "optimal"
    assert by_task["tasks[0]"]["makespan"] == by_task["tasks[0]"]["lower_bound"]
    assert by_task["tasks[0]"]["ratio"] == 1.0
    assert by_task["tasks[0]"]["plan"]["lower_bound"] == by_task["tasks[0]"]["makespan"]
    assert by_task["tasks[1]"]["goals"][0] == {
        "script": "swap",
        "target": "door1",
        "replacement": "new-door",
    }
    assert by_task["tasks[1]"]["plan"]["goals"] == by_task["tasks[1]"]["goals"]
    assert by_task["tasks[2]"]["options"]["time-limit"] == 20
    knob = by_task["tasks[3] adjust-in knob1"]
    assert (knob["outcome"], knob["plan"], knob["valid"]) == ("infeasible", None, None)
    assert (knob["lower_bound"], knob["ratio"]) == (None, None)
    assert knob["error"].startswith("proven impossible")
    bad = by_task["tasks[4]"]
    assert bad["outcome"] == "bad-input" and "cycle" in bad["error"]
    for record in records:
        assert set(record) >= {"id", "model", "goals", "outcome", "makespan", "lower_bound"}
        assert "status" not in record  # the one vocabulary's name for it is `outcome`
        if record["plan"] is not None:  # the plan is at most `ratio` times the optimum
            assert record["ratio"] == round(record["makespan"] / record["lower_bound"], 4)
        assert set(record) >= {"seconds", "valid", "plan", "error"}
        assert record["seconds"] >= 0
    assert_plans_pass_the_checker(records, DATA)  # model paths are relative to it
    assert "batch: 5 tasks (0 already done, 5 run): 3 optimal, 1 infeasible, 1 bad-input;" in err
    assert "tasks[4]: bad-input:" in err


def test_every_task_planned_exits_0_and_default_out_is_next_to_the_tasks(
    tmp_path: Path,
) -> None:
    path = quick(tmp_path)
    code, _, err = run_main(["batch", str(path), "--workers", "2", "--quiet"])
    assert (code, err) == (0, "")
    records = lines(tmp_path / "quick.jsonl")
    assert [r["outcome"] for r in records] == ["optimal"] * 3
    assert_plans_pass_the_checker(records, tmp_path)


def test_a_rerun_plans_nothing_again(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    first = run_batch(load_tasks(path).tasks, str(out), workers=2, progress=False)
    assert (first.ran, first.skipped, first.exit_code()) == (3, 0, 0)
    before = out.read_bytes()
    seen: list[Record] = []
    again = run_batch(load_tasks(path).tasks, str(out), progress=False, on_record=seen.append)
    assert (again.ran, again.skipped, again.exit_code(), seen) == (0, 3, 0, [])
    assert out.read_bytes() == before
    code, _, err = run_main(["batch", str(path), "--out", str(out)])
    assert code == 0 and "3 already done, 0 run" in err
    code, listing, _ = run_main(["batch", str(path), "--out", str(out), "--list"])
    assert code == 0 and listing.count("optimal") == 3


def test_a_truncated_last_line_is_dropped_and_its_task_planned_again(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    run_batch(load_tasks(path).tasks, str(out), workers=2, progress=False)
    whole = out.read_text(encoding="utf-8").splitlines(keepends=True)
    lost = json.loads(whole[-1])
    out.write_text("".join(whole[:-1]) + whole[-1][: len(whole[-1]) // 2], encoding="utf-8")
    assert set(read_results(str(out)).done()) == {json.loads(x)["id"] for x in whole[:-1]}
    seen: list[Record] = []
    summary = run_batch(load_tasks(path).tasks, str(out), progress=False, on_record=seen.append)
    assert [r["id"] for r in seen] == [lost["id"]]
    assert (summary.ran, summary.skipped) == (1, 2)
    records = lines(out)  # every line whole JSON again: the fragment was cut off
    assert len(records) == 3 and {r["id"] for r in records} == {json.loads(x)["id"] for x in whole}


def test_a_whole_last_line_without_newline_is_kept(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    run_batch(load_tasks(path).tasks, str(out), workers=2, progress=False)
    out.write_text(out.read_text(encoding="utf-8").rstrip("\n"), encoding="utf-8")
    extra = write_tasks(tmp_path / "more.yaml", [f'{{model: {LASER}, goals: ["stow screw2"]}}'])
    summary = run_batch(load_tasks(extra).tasks, str(out), progress=False)
    assert summary.ran == 1
    assert len(lines(out)) == 4  # the earlier last line kept, the new one on its own line


def test_a_line_that_is_not_a_result_is_a_clear_error(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    out.write_text('{"id": "x", "status": "optimal"}\nnot json\n{"id": "y"', encoding="utf-8")
    with pytest.raises(BatchError, match=r"r\.jsonl:2: not a results line"):
        read_results(str(out))
    code, _, err = run_main(["batch", str(path), "--out", str(out), "--quiet"])
    assert code == 2 and "r.jsonl:2: not a results line" in err and "Traceback" not in err


@pytest.mark.skipif(sys.platform == "win32", reason="the lock is POSIX flock")
def test_two_batches_cannot_write_one_results_file(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    handle, _ = open_results(str(out))
    try:
        code, _, err = run_main(["batch", str(path), "--out", str(out), "--quiet"])
        assert code == 2 and "another rplanes batch is writing" in err
    finally:
        handle.close()
    assert run_main(["batch", str(path), "--out", str(out), "--quiet"])[0] == 0


def test_a_worker_error_line_is_planned_again(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    first = load_tasks(path).tasks[0]
    failed = {"id": first.id, "task": first.key, "status": "error", "error": "MemoryError"}
    out.write_text(json.dumps(failed) + "\n", encoding="utf-8")
    summary = run_batch([first], str(out), progress=False)
    assert summary.ran == 1
    assert [r.get("outcome", r.get("status")) for r in lines(out)] == ["error", "optimal"]


def test_a_plan_that_breaks_a_rule_is_an_internal_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*_args: Any, **_kwargs: Any) -> list[Violation]:
        return [Violation("R1", 3, "left-arm", "two primitives at once")]

    monkeypatch.setattr(rplanes.batch.run, "check_plan", broken)
    record = run_task(load_tasks(quick(tmp_path)).tasks[0])
    assert (record["outcome"], record["valid"]) == ("internal-error", False)
    assert record["plan"] is not None and "R1" in record["error"]


def test_results_lines_before_outcome_are_read_as_the_outcome_they_meant(tmp_path: Path) -> None:
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    first, second, third = load_tasks(path).tasks
    old = [
        {"id": first.id, "task": first.key, "status": "no-plan", "error": "proven impossible"},
        {"id": second.id, "task": second.key, "status": "optimal", "valid": True},
        {"id": third.id, "task": third.key, "outcome": "internal-error", "error": "a defect"},
    ]
    out.write_text("".join(json.dumps(r) + "\n" for r in old), encoding="utf-8")
    results = read_results(str(out))
    assert {r["task"]: outcome_of(r) for r in results.records.values()} == {
        first.key: "no-plan",
        second.key: "optimal",
        third.key: "internal-error",
    }
    assert sorted(results.done()) == sorted([first.id, second.id])
    summary = run_batch([first, second, third], str(out), progress=False)
    assert (summary.skipped, summary.ran) == (2, 1)  # an internal error is planned again
    assert lines(out)[-1]["outcome"] == "optimal"


def test_the_same_task_twice_is_planned_once(tmp_path: Path) -> None:
    path = write_tasks(
        tmp_path / "t.yaml",
        [f'{{model: {LASER}, goals: ["swap door1"]}}'] * 2
        + [f'{{model: {LASER}, goals: ["swap door1 new-door"]}}'],
    )
    code, _, err = run_main(["batch", str(path), "--workers", "1"])
    assert code == 0
    assert len(lines(tmp_path / "t.jsonl")) == 1
    assert "2 tasks written twice were planned once" in err


def test_lines_stream_as_tasks_finish(tmp_path: Path) -> None:
    # One slow task first (held to its 3 s limit), then quick ones: with two
    # workers the quick ones finish, and are written, while the slow one runs.
    path = write_tasks(
        tmp_path / "t.yaml",
        [
            f'{{model: {LASER}, goals: ["swap radar-antenna"], time-limit: 3}}',
            f'{{model: {LASER}, goals: ["stow screw1"]}}',
            f'{{model: {LASER}, goals: ["stow screw2"]}}',
            f'{{model: {SATELLITE}, goals: ["stow latch-a1"]}}',
        ],
    )
    out = tmp_path / "r.jsonl"
    written: list[int] = []

    def on_record(record: Record) -> None:  # the line is in the file before this is called
        written.append(len(lines(out)))
        assert lines(out)[-1]["id"] == record["id"]

    summary = run_batch(
        load_tasks(path).tasks, str(out), workers=2, progress=False, on_record=on_record
    )
    assert written == [1, 2, 3, 4]
    order = [r["task"] for r in lines(out)]
    assert order[-1] == "tasks[0]", order  # the slow one last, though written first
    slow = lines(out)[-1]
    assert slow["outcome"] == "feasible" and slow["lower_bound"] < slow["makespan"]
    assert summary.exit_code() == 0  # a plan not proven optimal is still a plan
    assert_plans_pass_the_checker(lines(out), tmp_path)


def test_progress_bar_goes_to_stderr(tmp_path: Path) -> None:
    path = write_tasks(tmp_path / "t.yaml", [f'{{model: {LASER}, goals: ["stow screw1"]}}'])
    code, out, err = run_main(["batch", str(path), "--workers", "1"])
    assert code == 0 and out == ""
    assert "1/1" in err and "task" in err


# ---------------------------------------------------------------- Dask


def test_dask_local_cluster_runs_the_batch(tmp_path: Path) -> None:
    distributed = pytest.importorskip("dask.distributed")
    path = quick(tmp_path)
    out = tmp_path / "r.jsonl"
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        code, _, err = run_main(["batch", str(path), "--out", str(out), "--scheduler", address])
        assert code == 0, err
        records = lines(out)
        assert sorted(r["task"] for r in records) == ["tasks[0]", "tasks[1]", "tasks[2]"]
        assert_plans_pass_the_checker(records, tmp_path)
        # a rerun on the cluster plans nothing again
        code, _, err = run_main(["batch", str(path), "--out", str(out), "--scheduler", address])
        assert code == 0 and "3 already done, 0 run" in err
    assert len(lines(out)) == 3


def test_scheduler_without_dask_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import fails
    path = quick(tmp_path)
    code, _, err = run_main(["batch", str(path), "--scheduler", "tcp://127.0.0.1:8786"])
    assert code == 2
    assert "pip install 'rplanes[dask]'" in err and "Traceback" not in err


def test_workers_and_scheduler_exclude_each_other(tmp_path: Path) -> None:
    path = quick(tmp_path)
    argv: list[Any] = ["batch", str(path), "--workers", "2", "--scheduler", "tcp://x:1"]
    code, _, err = run_main(argv)
    assert code == 2 and "not allowed with" in err


# ---------------------------------------------------------------- interrupting


def test_ctrl_c_stops_the_workers_and_a_rerun_goes_on(tmp_path: Path) -> None:
    path = write_tasks(
        tmp_path / "t.yaml",
        [
            f'{{model: {LASER}, goals: ["stow screw1"]}}',
            f'{{model: {LASER}, goals: ["swap radar-antenna"], time-limit: 60}}',
            f'{{model: {LASER}, goals: ["swap comm-antenna"], time-limit: 60}}',
        ],
    )
    out = tmp_path / "t.jsonl"
    argv = [sys.executable, "-m", "rplanes", "batch", str(path), "--workers", "2", "--quiet"]
    # its own session: the signal goes to the batch and its workers, as Ctrl-C would
    proc = subprocess.Popen(argv, start_new_session=True, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out.exists() and out.read_text(encoding="utf-8").count("\n") >= 1):
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.1)
        time.sleep(0.5)  # the slow tasks are running now
        began = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130 and "interrupted" in err
    assert time.monotonic() - began < 10  # not waiting for the 60 s tasks
    assert [r["task"] for r in lines(out)] == ["tasks[0]"]
    code, listing, _ = run_main(["batch", str(path), "--list"])
    assert code == 0
    assert [line.split()[1] for line in listing.splitlines()] == ["optimal", "to-do", "to-do"]
