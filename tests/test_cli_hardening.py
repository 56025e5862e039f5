"""The command line against hostile files, silly options and signals.

Each defect has its regression test here: exit 2 with a message and no traceback for
bad input, the best plan so far after SIGINT or SIGTERM, a batch whose workers die
with it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_cli import run_main

from rplanes.generate.satellite import generate_yaml

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
DEEP_YAML = "object: x\nunits: " + "[" * 1000 + "]" * 1000 + "\n"


def _no_traceback(err: str) -> None:
    assert "Traceback" not in err and "Error:" not in err.replace("error:", "")


@pytest.mark.parametrize(
    ("option", "says"),
    [
        (["--time-limit", "-1"], "positive number of seconds, at most 2592000"),
        (["--time-limit", "1e10"], "30 days: no solve needs longer"),
        (["--time-limit", "nan"], "positive number of seconds"),
        (["--threads", "65"], "at most 64 solver threads"),
        (["--threads", "0"], "from 1 to 64"),
        (["--ground-limit", "1000000000"], "fits no machine"),
    ],
)
def test_option_values_out_of_range_exit_2_with_the_range_and_why(
    option: list[str], says: str
) -> None:
    code, out, err = run_main(["solve", LASER, "stow", "radar-rt-cable", *option])
    assert code == 2 and out == "" and says in err and "rplanes solve: error:" in err
    _no_traceback(err)


def test_batch_workers_out_of_range_exit_2() -> None:
    code, _, err = run_main(["batch", "tasks.yaml", "--workers", "0"])
    assert code == 2 and "about 130 MB" in err


def test_a_spare_written_third_is_the_replacement() -> None:
    code, out, _ = run_main(["solve", LASER, "swap", "door1", "new-door", "--quiet"])
    assert code == 0 and "NEW-DOOR" in out  # was the top-level usage


def test_an_extra_word_gets_the_commands_own_usage() -> None:
    code, _, err = run_main(["solve", LASER, "swap", "door1", "new-door", "extra"])
    assert code == 2 and "rplanes solve: error: unrecognized arguments: extra" in err
    assert "usage: rplanes solve" in err


@pytest.mark.parametrize("command", ["show", "solve"])
def test_a_deeply_nested_model_exits_2_with_its_place(tmp_path: Path, command: str) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text(DEEP_YAML)
    argv = [command, str(path)] + (["stow", "x"] if command == "solve" else [])
    code, _, err = run_main(argv)
    assert code == 2 and f"{path}:2:" in err and "nest more than 64 deep" in err
    _no_traceback(err)


def test_a_binary_model_is_not_a_text_file(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(bytes(range(256)))
    code, _, err = run_main(["show", str(path)])
    assert code == 2 and "not a text file" in err and "check the path" not in err


@pytest.mark.parametrize("command", ["check", "render"])
@pytest.mark.parametrize("content", [bytes(range(256)), b"[" * 100_000 + b"]" * 100_000])
def test_a_hostile_plan_file_exits_2(tmp_path: Path, command: str, content: bytes) -> None:
    path = tmp_path / "plan.json"
    path.write_bytes(content)
    argv = ["check", LASER, str(path)] if command == "check" else ["render", str(path)]
    if command == "render":
        argv += ["--gantt", str(tmp_path / "g.svg")]
    code, _, err = run_main(argv)
    assert code == 2 and str(path) in err
    _no_traceback(err)


def test_a_plan_on_stdin_goes_through_the_guard() -> None:
    code, _, err = run_main(["check", LASER, "-"], stdin="[" * 100_000)
    assert code == 2 and "<stdin>" in err and "nest more than" in err


def test_render_of_a_step_at_a_far_tick_is_quick(tmp_path: Path) -> None:
    plan = {
        "object": "laser-station",
        "goals": [],
        "makespan": 10**9 + 1,
        "optimal": False,
        "steps": [
            {"start": 10**9, "end": 10**9 + 1, "arm": "right-arm", "kind": "move"}
            | {"place": "toolbox", "text": "(MOVE RIGHT-ARM TO TOOLBOX)"}
        ],
    }
    path = tmp_path / "far.json"
    path.write_text(json.dumps(plan))
    began = time.perf_counter()
    code, _, err = run_main(["render", str(path), "--gantt", str(tmp_path / "far.png")])
    assert code == 0, err
    assert time.perf_counter() - began < 30  # was killed at 9.5 GB


# ---------------------------------------------------------------- signals


def _default_signals() -> None:  # a shell's background job may have inherited SIGINT ignored
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(args: list[str], cwd: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "rplanes", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        preexec_fn=_default_signals,
    )


def _wait_for_line(child: subprocess.Popen[str], start: str) -> list[str]:
    assert child.stderr is not None
    lines = []
    for line in child.stderr:
        lines.append(line)
        if line.startswith(start):
            return lines
    raise AssertionError(f"no line {start!r} in {lines}")


@pytest.fixture(scope="module")
def satellite(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("sat") / "sat25.yaml"
    path.write_text(generate_yaml(25, 1))
    return path


@pytest.mark.parametrize("number", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_after_the_quick_plan_prints_the_best_plan_not_proven(
    satellite: Path, number: int
) -> None:
    child = _start(["solve", str(satellite), "stow", "core-propulsion-controller"], ROOT)
    try:
        _wait_for_line(child, "quick plan:")
        time.sleep(0.5)
        child.send_signal(number)
        out, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == 0, err  # was 130 with an empty stdout
    assert "not proven optimal" in out and out.count("|") > 50
    assert "stopped by a signal" in err and "time limit" not in err


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_a_signal_before_any_plan_exits_1_with_the_reason(satellite: Path) -> None:
    child = _start(["solve", str(satellite), "stow", "core-propulsion-controller"], ROOT)
    try:
        # once the solve catches SIGTERM it is under way, bounding: no plan exists yet
        end = time.monotonic() + 60
        while time.monotonic() < end and not _catches(child.pid, signal.SIGTERM):
            time.sleep(0.05)
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == 1 and out == ""
    assert "stopped before the first plan was found" in err


def _catches(pid: int, number: int) -> bool:
    """Say whether process `pid` has a handler for signal `number` (Linux /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (number - 1) & 1)
    return False


def _children(pid: int) -> list[int]:
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def _threads(pid: int) -> int:
    try:
        return len(list(Path(f"/proc/{pid}/task").iterdir()))
    except OSError:
        return 0


def _batch_files(folder: Path, satellite: Path) -> Path:
    (folder / "sat.yaml").write_text(satellite.read_text())
    tasks = folder / "tasks.yaml"
    tasks.write_text(
        "tasks:\n"
        "  - {model: sat.yaml, goals: [stow core-propulsion-controller], time-limit: 300}\n"
        "  - {model: sat.yaml, goals: [stow battery-b5-1], time-limit: 300}\n"
    )
    return tasks


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="reads /proc")
def test_the_workers_of_a_batch_killed_with_kill_9_die_with_it(
    satellite: Path, tmp_path: Path
) -> None:
    _batch_files(tmp_path, satellite)
    child = _start(["batch", "tasks.yaml", "--workers", "2", "--quiet"], tmp_path)
    try:
        end = time.monotonic() + 120
        workers: list[int] = []
        # started: each worker runs its parent watch beside its main thread
        while time.monotonic() < end and len([w for w in workers if _threads(w) >= 2]) < 2:
            time.sleep(0.2)
            workers = [w for w in _children(child.pid) if "spawn_main" in _cmdline(w)]
        assert len(workers) == 2, workers
        child.kill()
        child.wait()
        end = time.monotonic() + 10
        while time.monotonic() < end and any(_threads(w) for w in workers):
            time.sleep(0.1)
        assert not any(_threads(w) for w in workers)  # were left running for ever
    finally:
        child.kill()


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


@pytest.mark.slow
def test_a_batch_sent_sigterm_exits_130_with_whole_lines(satellite: Path, tmp_path: Path) -> None:
    _batch_files(tmp_path, satellite)
    child = _start(["batch", "tasks.yaml", "--workers", "2", "--quiet"], tmp_path)
    try:
        time.sleep(15)
        child.send_signal(signal.SIGTERM)
        _, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == 130, err
    results = tmp_path / "tasks.jsonl"
    text = results.read_text() if results.exists() else ""
    assert text == "" or text.endswith("\n")
    for line in text.splitlines():
        json.loads(line)
