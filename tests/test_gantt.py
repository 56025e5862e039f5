"""Tests of the Gantt chart: the SVG parsed and measured, the PNG opened and its pixels read."""

from __future__ import annotations

import contextlib
import io
import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread
from svg_util import by_id, fill, path_box, texts

from rplanes import Goal, SolveOptions, check_plan, load_model, plan
from rplanes.cli.main import main
from rplanes.model import Goal as ModelGoal
from rplanes.plan import Plan, Step
from rplanes.render.gantt import (
    CARRY_COLOUR,
    KIND_COLOUR,
    LANE_COLOURS,
    MAKESPAN_COLOUR,
    carries,
    gantt_svg,
    lane_arms,
    write_gantt,
)
from rplanes.render.pictures import PNG_DPI, PictureError

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
ARMS = ("right-arm", "left-arm")


@pytest.fixture(scope="module")
def stow_plan() -> Plan:
    """The laser-station's two-arm plan for `stow radar-rt-cable`, checked valid."""
    model = load_model(LASER)
    result = plan(model, [Goal("stow", "radar-rt-cable")], SolveOptions(time_limit=60))
    assert check_plan(model, result.plan) == []
    assert {s.arm for s in result.plan.steps} == set(ARMS)  # both arms work
    return result.plan


@pytest.fixture(scope="module")
def svg_root(stow_plan: Plan) -> ET.Element:
    return ET.fromstring(gantt_svg(stow_plan, ARMS))


# ---------------------------------------------------------------- reading the SVG


def tick_scale(stow_plan: Plan, ids: dict[str, ET.Element]) -> tuple[float, float]:
    """Return (x of tick 0, points per tick), fitted from the first and last boxes."""
    first, last = 0, len(stow_plan.steps) - 1
    x_first = path_box(ids[f"box-{first}"])[0]
    x_last = path_box(ids[f"box-{last}"])[0]
    a, b = stow_plan.steps[first].start, stow_plan.steps[last].start
    per_tick = (x_last - x_first) / (b - a)
    return x_first - a * per_tick, per_tick


# ---------------------------------------------------------------- the SVG


def test_one_lane_per_arm_first_arm_on_top(svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    lanes = sorted(i for i in ids if i.startswith("lane-"))
    assert lanes == ["lane-left-arm", "lane-right-arm"]
    assert ids["lane-right-arm"].attrib["data-arm"] == "right-arm"
    right, left = path_box(ids["lane-right-arm"]), path_box(ids["lane-left-arm"])
    assert right[3] <= left[1] + 0.01  # right-arm's lane ends where left-arm's begins
    assert fill(ids["lane-right-arm"]) != fill(ids["lane-left-arm"])


def test_one_box_per_primitive_at_its_ticks(stow_plan: Plan, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    boxes = [i for i in ids if re.fullmatch(r"box-\d+", i)]
    assert len(boxes) == len(stow_plan.steps)
    origin, per_tick = tick_scale(stow_plan, ids)
    assert per_tick > 5  # a tick is several points wide
    for index, step in enumerate(stow_plan.steps):
        box = ids[f"box-{index}"]
        x0, y0, x1, y1 = path_box(box)
        assert x0 == pytest.approx(origin + step.start * per_tick, abs=0.05), step
        assert x1 == pytest.approx(origin + step.end * per_tick, abs=0.05), step
        lane = path_box(ids[f"lane-{step.arm}"])
        assert lane[1] < y0 < y1 < lane[3], step  # inside its arm's lane
        assert box.attrib["class"] == f"box {step.kind}"
        assert box.attrib["data-start"] == str(step.start)
        assert box.attrib["data-arm"] == step.arm
        assert box.attrib["data-text"] == step.text


def test_boxes_coloured_by_kind(stow_plan: Plan, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    kinds = {step.kind for step in stow_plan.steps}
    assert kinds == {"move", "release", "acquire", "act", "unplug"}
    for index, step in enumerate(stow_plan.steps):
        assert fill(ids[f"box-{index}"]) == KIND_COLOUR[step.kind]
    groups = {KIND_COLOUR[k] for k in ("move", "release", "act", "unplug")}
    assert len(groups) == 4  # four kinds of box, four colours
    assert KIND_COLOUR["release"] == KIND_COLOUR["acquire"]


def test_labels_say_verb_and_unit_where_they_fit(stow_plan: Plan, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    labelled = 0
    for index, step in enumerate(stow_plan.steps):
        words = texts(ids[f"label-{index}"])
        if not words:
            continue
        labelled += 1
        if step.kind in ("act", "unplug", "plug"):
            assert words[0] == step.verb
            assert words[1:] in ([], [step.unit])
        elif step.kind == "move":
            assert words[0] == "move" and words[1:] in ([], [step.place])
        else:
            assert words == [step.kind, step.tool]
    assert labelled == len(stow_plan.steps)  # at 1 tick a box, each verb fits
    acts = [i for i, s in enumerate(stow_plan.steps) if s.kind == "act" and s.unit == "screw1"]
    assert all(texts(ids[f"label-{i}"])[1] == "screw1" for i in acts)


def test_makespan_line_and_title(stow_plan: Plan, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    origin, per_tick = tick_scale(stow_plan, ids)
    x0, _, x1, _ = path_box(ids["makespan"])
    assert x0 == x1 == pytest.approx(origin + stow_plan.makespan * per_tick, abs=0.05)
    assert ids["makespan"].attrib["data-tick"] == str(stow_plan.makespan)
    assert texts(ids["makespan-label"]) == [f"makespan {stow_plan.makespan} "]
    assert f"makespan {stow_plan.makespan}, proven optimal" in texts(ids["title"])[0]
    assert "laser-station: stow radar-rt-cable" in texts(ids["title"])[0]


def test_legend_entries(svg_root: ET.Element) -> None:
    legend = by_id(svg_root)["legend"]
    assert texts(legend) == [
        "move",
        "tool change",
        "act",
        "unplug/plug",
        "carrying (part in hand)",
        "makespan",
    ]


def test_carrying_bars_from_take_to_put(stow_plan: Plan, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    steps = stow_plan.steps
    # The cable is detached then folded into the tool box by one arm, moving in between.
    (detach,) = [s for s in steps if s.unit == "radar-rt-cable" and s.action == "remove"]
    (fold,) = [s for s in steps if s.unit == "radar-rt-cable" and s.action == "stow"]
    bars = {i: e for i, e in ids.items() if re.fullmatch(r"carry-\d+", i)}
    cable = [e for e in bars.values() if e.attrib["data-part"] == "radar-rt-cable"]
    assert len(cable) == 1
    assert cable[0].attrib["data-arm"] == detach.arm == fold.arm
    assert (cable[0].attrib["data-start"], cable[0].attrib["data-end"]) == (
        str(detach.start),
        str(fold.end),
    )
    origin, per_tick = tick_scale(stow_plan, ids)
    x0, y0, x1, _ = path_box(cable[0])
    assert x0 == pytest.approx(origin + detach.start * per_tick, abs=0.05)
    assert x1 == pytest.approx(origin + fold.end * per_tick, abs=0.05)
    box_bottom = path_box(ids[f"box-{steps.index(fold)}"])[3]
    assert y0 > box_bottom  # under the boxes
    # Screws and the blanket are carried twice each (to the tool box, back); the door never.
    parts = sorted(e.attrib["data-part"] for e in bars.values())
    assert parts == sorted(["radar-rt-cable"] + ["screw1", "screw2", "blanket"] * 2)
    assert len(bars) == len(carries(stow_plan))
    labels = [texts(ids[f"carry-label-{i}"]) for i in range(len(bars))]
    assert ["radar-rt-cable"] in labels


def step(start: int, arm: str, kind: str = "move", **fields: str) -> Step:
    """Return a one-tick step for a hand-made plan."""
    return Step(start, start + 1, arm, kind, fields.pop("place", "x"), "", **fields)


def act(start: int, arm: str, unit: str, action: str) -> Step:
    return step(start, arm, "act", unit=unit, action=action, verb=action, place=unit)


def test_carries_follow_r7_from_the_steps_alone() -> None:
    steps = [
        act(0, "a", "door", "detach"),  # the door swings open ...
        act(1, "a", "cable", "detach"),  # ... the arm works in between ...
        step(2, "a"),
        act(3, "a", "cable", "stow"),  # carried: only a move between take and put
        act(4, "a", "door", "attach"),  # ... so the door was not carried
        act(0, "b", "screw", "unstow"),
        act(2, "c", "screw", "attach"),  # put by another arm: not a carry
    ]
    found = carries(Plan("o", [ModelGoal("stow", "cable")], steps))
    assert [(c.arm, c.part, c.start, c.end) for c in found] == [("a", "cable", 1, 4)]


def test_long_primitives_get_long_boxes() -> None:
    steps = [
        Step(0, 3, "a", "move", "p", "(MOVE A TO P)"),
        Step(3, 4, "a", "act", "p", "", unit="p", action="detach", verb="open"),
        Step(1, 6, "b", "acquire", "rack", "", tool="drill"),
    ]
    p = Plan("o", [], steps)
    ids = by_id(ET.fromstring(gantt_svg(p)))
    edges = [path_box(ids[f"box-{i}"]) for i in range(3)]
    per_tick = (edges[0][2] - edges[0][0]) / 3
    origin = edges[0][0]
    for (x0, _, x1, _), s in zip(edges, p.steps, strict=True):
        assert (x0, x1) == pytest.approx((origin + s.start * per_tick, origin + s.end * per_tick))
    assert path_box(ids["makespan"])[0] == pytest.approx(origin + 6 * per_tick)
    acquire = next(i for i, s in enumerate(p.steps) if s.kind == "acquire")
    assert texts(ids[f"label-{acquire}"]) == ["acquire", "drill"]  # five ticks: read it level


def test_lanes_for_arms_the_robot_does_not_list() -> None:
    steps = [step(0, "left-arm"), step(0, "third-arm")]
    p = Plan("o", [], steps)
    assert lane_arms(p, ARMS) == ["right-arm", "left-arm", "third-arm"]
    ids = by_id(ET.fromstring(gantt_svg(p)))
    assert sorted(i for i in ids if i.startswith("lane-")) == ["lane-left-arm", "lane-third-arm"]


def test_empty_plan_draws_no_box() -> None:
    ids = by_id(ET.fromstring(gantt_svg(Plan("o", [], []))))
    assert not [i for i in ids if i.startswith(("box-", "lane-"))]
    assert "makespan" in ids


# ---------------------------------------------------------------- the PNG


def rgb(colour: str) -> np.ndarray:
    return np.array(to_rgb(colour))


def test_png_pixels_where_lanes_boxes_bars_and_makespan_are(
    stow_plan: Plan, tmp_path: Path
) -> None:
    out = tmp_path / "plan.png"
    write_gantt(stow_plan, out, ARMS)
    image = imread(out)[:, :, :3]
    root = ET.fromstring(gantt_svg(stow_plan, ARMS))  # same layout, in points
    ids = by_id(root)
    scale = PNG_DPI / 72
    width_pt = float(root.attrib["width"].removesuffix("pt"))
    assert image.shape[1] == round(width_pt * scale)

    def pixel(x_pt: float, y_pt: float) -> np.ndarray:
        return np.asarray(image[int(y_pt * scale), int(x_pt * scale)])

    for index, s in enumerate(stow_plan.steps):  # just inside each box's top-left corner
        x0, y0, _, _ = path_box(ids[f"box-{index}"])
        assert pixel(x0 + 2.5, y0 + 2.5) == pytest.approx(rgb(KIND_COLOUR[s.kind]), abs=0.02), s
    for i, carry in enumerate(carries(stow_plan)):  # the right end of each bar, past its label
        _, y0, x1, y1 = path_box(ids[f"carry-{i}"])
        assert pixel(x1 - 2.5, (y0 + y1) / 2) == pytest.approx(rgb(CARRY_COLOUR), abs=0.02), carry
    for i, arm in enumerate(ARMS):  # the strip above the boxes is bare lane
        x0, y0, x1, _ = path_box(ids[f"lane-{arm}"])
        colour = rgb(LANE_COLOURS[i % 2])
        assert pixel((x0 + x1) / 3, y0 + 3) == pytest.approx(colour, abs=0.02), arm
    x, _, _, _ = path_box(ids["makespan"])
    lane_top = path_box(ids["lane-left-arm"])[1]
    assert pixel(x, lane_top + 3) == pytest.approx(rgb(MAKESPAN_COLOUR), abs=0.08)


def test_svg_and_png_files_by_suffix(stow_plan: Plan, tmp_path: Path) -> None:
    write_gantt(stow_plan, tmp_path / "a.SVG", ARMS)
    text = (tmp_path / "a.SVG").read_text(encoding="utf-8")
    assert text == gantt_svg(stow_plan, ARMS)  # the same picture every time
    write_gantt(stow_plan, str(tmp_path / "a.png"))
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", ["plan.pdf", "plan", "plan.svg.txt"])
def test_unknown_suffix_is_a_clear_error(stow_plan: Plan, tmp_path: Path, name: str) -> None:
    with pytest.raises(PictureError, match=r"name the file \.svg or \.png"):
        write_gantt(stow_plan, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_unwritable_path_is_a_clear_error(stow_plan: Plan, tmp_path: Path) -> None:
    (tmp_path / "taken.svg").mkdir()
    with pytest.raises(PictureError, match=r"taken\.svg: cannot write: .*writable folder"):
        write_gantt(stow_plan, tmp_path / "taken.svg")
    with pytest.raises(PictureError, match=r"cannot write"):
        write_gantt(stow_plan, tmp_path / "missing" / "plan.png")


def test_drawing_leaves_matplotlib_state_alone(stow_plan: Plan) -> None:
    before = dict(matplotlib.rcParams)
    gantt_svg(stow_plan)
    assert dict(matplotlib.rcParams) == before


# ---------------------------------------------------------------- the command line


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_render_draws_a_plan_file(stow_plan: Plan, tmp_path: Path) -> None:
    (tmp_path / "plan.json").write_text(stow_plan.dumps(), encoding="utf-8")
    code, out, err = run(
        ["render", str(tmp_path / "plan.json"), "--gantt", str(tmp_path / "g.svg")]
    )
    assert (code, out) == (0, "")
    assert "g.svg" in err
    ids = by_id(ET.parse(tmp_path / "g.svg").getroot())
    assert len([i for i in ids if re.fullmatch(r"box-\d+", i)]) == len(stow_plan.steps)
    assert {"lane-right-arm", "lane-left-arm"} <= set(ids)


def test_solve_with_gantt_writes_png_and_prints_the_plan(tmp_path: Path) -> None:
    out_png = tmp_path / "plan.png"
    argv = ["solve", LASER, "stow", "radar-rt-cable", "--json", "--quiet", "--gantt", str(out_png)]
    code, out, err = run(argv)
    assert (code, err) == (0, "")
    steps = json.loads(out)["steps"]
    image = imread(out_png)
    assert image.ndim == 3 and image.shape[1] > 30 * 0.4 * PNG_DPI  # 30 ticks wide
    green = np.all(np.abs(image[:, :, :3] - rgb(KIND_COLOUR["unplug"])) < 0.01, axis=2)
    tick_px, box_px = 0.42 * PNG_DPI, 0.64 * 1.5 * PNG_DPI  # a one-tick box, less its label
    assert green.sum() > 2 * 0.7 * tick_px * box_px  # the cable's two unplugs
    assert len(steps) > 40


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--gantt", "{d}/plan.pdf"], "plan.pdf': name the file .svg or .png"),
        (["--gantt", "{d}/no/plan.svg"], "no folder"),
    ],
)
def test_bad_gantt_paths_exit_2_before_solving(
    tmp_path: Path, argv: list[str], message: str
) -> None:
    extra = [a.format(d=tmp_path) for a in argv]
    for command in (["solve", LASER, "stow", "radar-rt-cable", "--quiet"], ["render", "x.json"]):
        code, out, err = run(command + extra)
        assert code == 2, err
        assert message in err
        assert out == "" and "Traceback" not in err


def test_render_a_bad_plan_file_exits_2(tmp_path: Path) -> None:
    (tmp_path / "plan.json").write_text('{"object": "o"}', encoding="utf-8")
    code, _, err = run(["render", str(tmp_path / "plan.json"), "--gantt", str(tmp_path / "g.svg")])
    assert code == 2
    assert "missing key 'goals'" in err
    assert not (tmp_path / "g.svg").exists()
