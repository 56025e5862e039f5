"""`rplanes ui` end to end in a real headless browser: Debian's Chromium driven by Playwright.

Playwright's own browser download cannot be had here, so the test launches the
system Chromium (`/usr/bin/chromium`, `apt-get install chromium`; the README's test
command installs it through scripts/test-setup). Without it the tests skip with
the reason on a developer's machine, and fail under CI (env CI set), where a
missing browser is a broken set-up, not a reason to test less.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from ui_util import serving

from rplanes import check_plan, load_model
from rplanes.plan import plan_from_json
from rplanes.ui import UiServer, make_server

ROOT = Path(__file__).resolve().parent.parent
LAUNCH_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def under_ci() -> bool:
    """Return whether the tests run under CI (env CI set, and not to 0 or false)."""
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def missing(reason: str) -> None:
    """Skip on a developer's machine, fail under CI."""
    if under_ci():
        pytest.fail(f"{reason} (under CI the browser test must run: see scripts/test-setup)")
    pytest.skip(f"{reason}; `sh scripts/test-setup` installs it (as root)")


def find_chromium() -> str | None:
    """Return the system Chromium's path (env RPLANES_CHROMIUM first), or None."""
    found = os.environ.get("RPLANES_CHROMIUM") or shutil.which("chromium")
    if found is None and Path("/usr/bin/chromium").exists():
        found = "/usr/bin/chromium"
    return found


def chromium_path() -> str:
    """Return the system Chromium, or skip/fail saying how to install it."""
    found = find_chromium()
    if found is None:
        missing("Chromium is not installed (apt-get install chromium)")
    assert found is not None
    return found


@pytest.fixture(scope="module")
def server() -> Iterator[UiServer]:
    with serving(make_server(port=0)) as srv:
        yield srv


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    executable = chromium_path()
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing("Playwright is not installed (pip install '.[test]')")
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=executable, args=LAUNCH_ARGS, headless=True
        )
        yield launched
        launched.close()


@pytest.fixture
def page(browser: Any, server: UiServer) -> Iterator[Any]:
    context = browser.new_context(accept_downloads=True)
    opened = context.new_page()
    opened.set_default_timeout(60_000)
    errors: list[str] = []
    opened.on("pageerror", lambda error: errors.append(str(error)))
    opened.goto(server.url)
    opened.wait_for_selector("#unit option", state="attached")
    yield opened
    context.close()
    assert errors == [], f"errors in the page's script: {errors}"


@pytest.mark.parametrize(("ci", "outcome"), [("1", "fail"), ("true", "fail"), ("", "skip")])
def test_a_missing_chromium_fails_under_ci_and_skips_elsewhere(
    monkeypatch: pytest.MonkeyPatch, ci: str, outcome: str
) -> None:
    monkeypatch.setitem(globals(), "find_chromium", lambda: None)
    monkeypatch.setenv("CI", ci)
    expected = pytest.fail.Exception if outcome == "fail" else pytest.skip.Exception
    with pytest.raises(expected, match="Chromium is not installed"):
        chromium_path()


def pick(page: Any, model: str, unit: str, action: str) -> None:
    """Pick a model, a unit and an action from the menus, as a user would."""
    if page.input_value("#model") != model:
        page.select_option("#model", model)
        page.wait_for_function(
            "m => document.querySelector('#model-listing').textContent.includes('object ' + m)",
            arg=model,
        )
    page.select_option("#unit", unit)
    page.select_option("#action", action)


def test_plan_stow_radar_rt_cable_shows_the_chart(page: Any) -> None:
    pick(page, "laser-station", "radar-rt-cable", "stow")
    actions = page.eval_on_selector_all("#action option", "os => os.map(o => o.value)")
    assert actions == ["swap", "stow"]  # a cable has no adjust-in or adjust-out
    assert page.is_hidden("#spare-label")
    page.click("#plan")
    page.wait_for_selector("#plan-result:not([hidden])")
    assert (
        page.text_content("#makespan")
        == "makespan 30, proven optimal (makespan / lower bound = 1.00)"
    )
    assert page.text_content("#figure-makespan") == "30 (proven optimal)"
    assert page.text_content("#figure-lower-bound") == "30"
    assert page.text_content("#figure-ratio") == "1.00"
    lanes = page.eval_on_selector_all("#gantt svg .lane", "ls => ls.map(l => l.dataset.arm)")
    assert lanes == ["right-arm", "left-arm"]
    assert page.locator("#gantt svg .box").count() == 44
    first = page.locator("#gantt svg .box").first
    assert first.get_attribute("data-text") == "(MOVE RIGHT-ARM TO TOOLBOX)"
    assert page.locator("#gantt svg").bounding_box()["width"] > 100
    assert page.locator("#structure svg").count() == 1
    assert page.text_content("#dismantle") == (
        "Dismantle set - radar-rt-cable: screw1, screw2, door1, blanket"
    )
    right = page.locator("#arms table[data-arm='right-arm'] tr")
    assert right.nth(1).text_content() == "0(MOVE RIGHT-ARM TO TOOLBOX)"
    assert page.is_hidden("#conflicts")
    assert "screw1: screw1 \u2192 door1 \u2192 blanket \u2192 radar-rt-cable" in page.text_content(
        "#why"
    )
    progress = page.text_content("#progress")
    assert progress.startswith("quick plan: makespan ")
    with page.expect_download() as download_info:
        page.click("#download")
    download = download_info.value
    assert download.suggested_filename == "laser-station-plan.json"
    plan = plan_from_json(json.loads(Path(download.path()).read_text()))
    assert plan.makespan == 30 and plan.optimal
    assert check_plan(load_model(ROOT / "facts" / "laser-station.yaml"), plan) == []


def test_an_impossible_goal_shows_the_conflict(page: Any) -> None:
    pick(page, "laser-station", "radar-rt-cable", "stow")
    page.click("#add-goal")
    page.select_option("#action", "swap")
    assert page.is_visible("#spare-label")
    assert page.eval_on_selector_all("#spare option", "os => os.map(o => o.value)") == ["new-cable"]
    page.click("#add-goal")
    goals = page.eval_on_selector_all("#goals li", "ls => ls.map(l => l.firstChild.textContent)")
    assert goals == ["stow radar-rt-cable", "swap radar-rt-cable new-cable"]
    page.click("#plan")
    page.wait_for_selector("#conflicts:not([hidden])")
    assert page.text_content("#conflicts h3") == "The goals conflict with the model"
    text = page.text_content("#conflicts")
    assert "goals[1].target: radar-rt-cable is already the target of goals[0]" in text
    assert page.is_hidden("#plan-result")
    assert page.is_enabled("#plan") and page.is_disabled("#stop")


def test_a_goal_with_no_plan_shows_the_conflicting_statements(page: Any) -> None:
    # valid, but in first-choice mode only the right arm may act and only the left can hold the tool
    page.set_input_files("#upload", str(ROOT / "tests" / "data" / "explain" / "first-choice.yaml"))
    page.wait_for_function(
        "() => document.querySelector('#status').textContent.startsWith('uploaded')"
    )
    assert page.input_value("#unit") == "knob1"
    assert page.eval_on_selector_all("#action option", "os => os.map(o => o.value)") == [
        "adjust-in"
    ]
    page.check("#first-choice")
    page.click("#plan")
    page.wait_for_selector("#conflicts:not([hidden])")
    assert page.text_content("#conflicts h3") == "No plan"
    lines = page.eval_on_selector_all("#conflicts li", "ls => ls.map(l => l.textContent)")
    assert lines[0].startswith("no plan: proven impossible:")
    assert "goal: goal 1: adjust-in knob1" in lines
    assert any(line.startswith("arm: in first-choice mode only the first arm") for line in lines)
    assert page.is_hidden("#plan-result")


def test_upload_a_broken_model_shows_the_loaders_problems(page: Any, tmp_path: Path) -> None:
    text = (ROOT / "facts" / "laser-station.yaml").read_text()
    broken = tmp_path / "broken-station.yaml"
    broken.write_text(text.replace("comes-before: [door1]", "comes-before: [door9]", 1))
    page.set_input_files("#upload", str(broken))
    page.wait_for_selector("#model-problems:not([hidden])")
    assert "broken-station.yaml does not load: 1 problem" in page.text_content("#model-problems")
    assert "units.screw1.comes-before[0]" in page.text_content("#model-problems li")


def test_names_from_an_uploaded_model_are_shown_as_text(page: Any, tmp_path: Path) -> None:
    hostile = "<img src=x onerror=alert(1)>"
    text = (ROOT / "facts" / "laser-station.yaml").read_text().replace("screw1", f"'{hostile}'")
    model = tmp_path / "hostile.yaml"
    model.write_text(text)
    dialogs: list[str] = []
    page.on("dialog", lambda dialog: (dialogs.append(dialog.message), dialog.dismiss()))
    page.set_input_files("#upload", str(model))
    page.wait_for_function(
        "() => document.querySelector('#status').textContent.startsWith('uploaded')"
    )
    page.select_option("#unit", hostile)
    page.select_option("#action", "adjust-in")
    page.click("#plan")
    page.wait_for_selector("#plan-result:not([hidden])")
    assert page.locator("#gantt svg .lane").count() == 2
    assert hostile.upper() in page.text_content("#arms")
    assert page.locator("img").count() == 0 and dialogs == []


def test_stop_a_long_solve_keeps_the_best_plan(page: Any) -> None:
    pick(page, "laser-station", "radar-antenna", "swap")
    page.fill("#time-limit", "120")
    page.click("#plan")
    page.wait_for_function("() => document.querySelector('#progress').textContent.length > 0")
    assert page.is_enabled("#stop") and page.is_disabled("#plan")
    page.wait_for_timeout(1000)
    page.click("#stop")
    page.wait_for_selector("#plan-result:not([hidden])", timeout=30_000)
    makespan = page.text_content("#makespan")
    assert "not proven optimal" in makespan and "stopped early" in makespan
    shown = int(page.text_content("#figure-makespan"))
    bound = int(page.text_content("#figure-lower-bound"))
    assert 0 < bound <= min(70, shown)  # 70: the proven optimum of this swap
    assert page.text_content("#figure-ratio") == f"{shown / bound:.2f}"
    assert page.text_content("#status") == "stopped: best plan so far"
    assert page.locator("#gantt svg .lane").count() == 2


def test_replan_from_a_tick_of_the_chart_after_a_stuck_unit(page: Any) -> None:
    pick(page, "laser-station", "radar-rt-cable", "stow")
    page.click("#plan")
    page.wait_for_selector("#plan-result:not([hidden])")
    page.locator("#gantt svg .box[data-start='5']").first.click(force=True)
    assert page.input_value("#replan-at") == "5"
    page.select_option("#fault", "stuck")
    page.select_option("#fault-name", "door1")
    page.click("#replan")
    page.wait_for_selector("#replan-note:not([hidden])")
    assert page.text_content("#replan-note").startswith("Replanned at tick 5")
    assert "door1" in page.text_content("#replan-dropped")
    assert page.locator("#gantt svg .box.executed").count() == 5
    assert page.is_hidden("#violations")
