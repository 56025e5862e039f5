"""Tests of the structure graph: layers, the SVG parsed and measured, the PNG's pixels read."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread
from svg_util import SVG, by_id, fill, texts
from svg_util import path_box as bounds
from svg_util import path_numbers as numbers

from rplanes.cli.main import main
from rplanes.load.loader import dismantle_set, load_model, model_from_text
from rplanes.model import Model
from rplanes.render.graph import ROLE_STYLES, layer_order, layers, structure_svg, write_graph
from rplanes.render.pictures import PNG_DPI, PictureError

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
TARGET = "radar-rt-cable"

# Figure 2 of the seed, layer by layer (the longest comes-before path to each unit).
LASER_LAYERS = {
    "screw1": 0,
    "screw2": 0,
    "door1": 1,
    "blanket": 2,
    "radar-antenna-cable": 3,
    "radar-rt-cable": 3,
    "radar-power-cable": 4,
    "radar-receiver-transmitter": 5,
    "comm-antenna-cable": 5,
    "comm-receiver-transmitter": 6,
    "radar-antenna": 7,
    "comm-antenna": 7,
}

ODD_NAMES = """\
object: odd
robot:
  arms: [right-arm]
  bare: {right-arm: hand}
  tool-rack: rack
families:
  lid:
    tool: bare
    arms: [right-arm]
    actions:
      detach: [open, freespace]
      remove: [lift, freespace]
      stow: [drop, bin]
      unstow: [pick, freespace]
      attach: [close, box]
      replace: [close, box]
    dismantle: [detach]
    reassemble: [attach]
units:
  "lid a/b": {family: lid, comes-before: [lid_a_b]}
  lid_a_b: {family: lid}
"""


@pytest.fixture(scope="module")
def laser() -> Model:
    return load_model(LASER)


@pytest.fixture(scope="module")
def svg_root(laser: Model) -> ET.Element:
    return ET.fromstring(structure_svg(laser, [TARGET]))


def units(root: ET.Element) -> dict[str, ET.Element]:
    """Return the unit boxes of the SVG by unit name."""
    return {e.attrib["data-unit"]: e for e in root.iter() if "data-unit" in e.attrib}


# ---------------------------------------------------------------- layout


def test_layers_are_longest_paths(laser: Model) -> None:
    assert layers(laser) == LASER_LAYERS


def test_every_edge_goes_down_and_every_layer_is_earned(laser: Model) -> None:
    layer = layers(laser)
    before: dict[str, list[str]] = {u: [] for u in laser.units}
    for first, then in laser.edges():
        assert layer[first] < layer[then]
        before[then].append(first)
    for unit, firsts in before.items():
        assert layer[unit] == max((layer[f] + 1 for f in firsts), default=0)


def test_layer_order_keeps_every_unit_once(laser: Model) -> None:
    rows = layer_order(laser, layers(laser))
    assert sorted(u for row in rows for u in row) == sorted(laser.units)
    assert all(LASER_LAYERS[u] == i for i, row in enumerate(rows) for u in row)


def test_a_cycle_does_not_hang_the_layers() -> None:
    model = model_from_text(ODD_NAMES)
    lid = model.units["lid_a_b"]
    x = dataclasses.replace(lid, name="x", comes_before=("y",))
    y = dataclasses.replace(lid, name="y", comes_before=("x",))
    cyclic = dataclasses.replace(model, units={"top": lid, "x": x, "y": y})  # the loader refuses it
    assert layers(cyclic) == {"top": 0, "x": 1, "y": 1}


# ---------------------------------------------------------------- the SVG


def test_one_box_per_unit_with_its_name(laser: Model, svg_root: ET.Element) -> None:
    found = units(svg_root)
    assert sorted(found) == sorted(laser.units)
    ids = by_id(svg_root)
    for name, box in found.items():
        assert box.attrib["id"] == f"unit-{name}"
        assert texts(ids[f"label-unit-{name}"]) == [name]
        assert box.attrib["data-layer"] == str(LASER_LAYERS[name])


def test_target_dismantle_set_and_untouched_units(laser: Model, svg_root: ET.Element) -> None:
    found = units(svg_root)
    dismantle = set(dismantle_set(laser, TARGET))
    assert dismantle == {"screw1", "screw2", "door1", "blanket"}
    for name, box in found.items():
        role = "target" if name == TARGET else "dismantle" if name in dismantle else "untouched"
        assert box.attrib["class"] == f"unit {role}", name
        assert fill(box) == ROLE_STYLES[role][0], name
    untouched = [n for n, b in found.items() if b.attrib["class"] == "unit untouched"]
    assert len(untouched) == len(laser.units) - 5
    assert len({ROLE_STYLES[r][0] for r in ("target", "dismantle", "untouched")}) == 3


def test_layers_read_top_to_bottom(svg_root: ET.Element) -> None:
    found = units(svg_root)
    tops = {name: bounds(box)[1] for name, box in found.items()}
    for a, la in LASER_LAYERS.items():
        for b, lb in LASER_LAYERS.items():
            if la == lb:
                assert tops[a] == pytest.approx(tops[b], abs=0.01)
            elif la < lb:
                assert tops[a] < tops[b]
    same_layer = [bounds(found[u]) for u in ("screw1", "screw2")]
    assert same_layer[0][2] < same_layer[1][0] or same_layer[1][2] < same_layer[0][0]


def test_one_arrow_per_edge_from_before_to_after(laser: Model, svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    found = units(svg_root)
    arrows = {i: e for i, e in ids.items() if re.fullmatch(r"edge-\d+", i)}
    assert len(arrows) == len(laser.edges())
    for index, (first, then) in enumerate(laser.edges()):
        arrow = arrows[f"edge-{index}"]
        assert (arrow.attrib["data-from"], arrow.attrib["data-to"]) == (first, then)
        start = numbers(arrow)[:2]
        top = bounds(found[first])
        assert start[1] == pytest.approx(top[3], abs=0.5)  # leaves the bottom of `first`
        assert top[0] <= start[0] <= top[2]
        style = next(arrow.iter(f"{SVG}path")).attrib["style"]
        grey = "untouched" in found[first].attrib["class"] + found[then].attrib["class"]
        assert ("#d0d3d4" in style) == grey, (first, then)


def test_legend_and_title(svg_root: ET.Element) -> None:
    ids = by_id(svg_root)
    assert texts(ids["legend"]) == [
        "target",
        "dismantle set (comes before the target)",
        "never touched",
    ]
    title = [t for t in texts(svg_root) if t.startswith("laser-station")]
    assert title == [
        "laser-station: comes-before graph, target radar-rt-cable (dismantle set: 4 units)"
    ]


def test_no_target_greys_nothing(laser: Model) -> None:
    root = ET.fromstring(structure_svg(laser))
    assert {b.attrib["class"] for b in units(root).values()} == {"unit"}
    assert texts(by_id(root)["legend"]) == ["unit"]


def test_names_are_made_safe_for_ids() -> None:
    root = ET.fromstring(structure_svg(model_from_text(ODD_NAMES), ["lid_a_b"]))
    found = units(root)
    assert found["lid a/b"].attrib["id"] == "unit-lid_a_b"
    assert found["lid_a_b"].attrib["id"] == "unit-lid_a_b~2"  # unique all the same
    assert found["lid a/b"].attrib["class"] == "unit dismantle"


@pytest.mark.parametrize(
    ("target", "message"),
    [
        ("radar-rt-cabel", "target radar-rt-cabel is not a unit of laser-station (did you mean "),
        ("new-cable", "target new-cable is a spare, not a unit of laser-station"),
    ],
)
def test_unknown_target_is_a_clear_error(laser: Model, target: str, message: str) -> None:
    with pytest.raises(PictureError, match=re.escape(message)):
        structure_svg(laser, [target])


def test_drawing_leaves_matplotlib_state_alone(laser: Model) -> None:
    before = dict(matplotlib.rcParams)
    structure_svg(laser, [TARGET])
    assert dict(matplotlib.rcParams) == before


# ---------------------------------------------------------------- the PNG


def test_png_pixels_of_target_dismantle_and_untouched(laser: Model, tmp_path: Path) -> None:
    write_graph(laser, tmp_path / "graph.png", [TARGET])
    image = imread(tmp_path / "graph.png")[:, :, :3]
    root = ET.fromstring(structure_svg(laser, [TARGET]))
    scale = PNG_DPI / 72
    assert image.shape[0] == round(float(root.attrib["height"].removesuffix("pt")) * scale)
    for name, box in units(root).items():
        x0, y0, _, y1 = bounds(box)
        x, y = int((x0 + 4) * scale), int((y0 + y1) / 2 * scale)  # left of the name
        role = box.attrib["class"].split()[1]
        expected = np.array(to_rgb(ROLE_STYLES[role][0]))
        assert image[y, x] == pytest.approx(expected, abs=0.02), name


def test_write_graph_rejects_unknown_suffix(laser: Model, tmp_path: Path) -> None:
    with pytest.raises(PictureError, match=r"graph\.jpg: suffix '\.jpg'.*\.svg or \.png"):
        write_graph(laser, tmp_path / "graph.jpg")


# ---------------------------------------------------------------- the command line


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_show_graph_writes_svg(tmp_path: Path) -> None:
    out_svg = tmp_path / "graph.svg"
    code, out, err = run(["show", LASER, "--target", TARGET, "--graph", str(out_svg)])
    assert code == 0
    assert "dismantle" in out  # the listing still prints
    assert str(out_svg) in err
    found = units(ET.parse(out_svg).getroot())
    assert found[TARGET].attrib["class"] == "unit target"


def test_show_graph_png_without_target(tmp_path: Path) -> None:
    code, _, _ = run(["show", LASER, "--graph", str(tmp_path / "graph.png")])
    assert code == 0
    image = imread(tmp_path / "graph.png")
    plain = np.all(np.abs(image[:, :, :3] - to_rgb(ROLE_STYLES["plain"][0])) < 0.01, axis=2)
    assert plain.sum() > 12 * 1000  # twelve filled boxes


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--target", "radar-rt-cabel", "--graph", "{d}/g.svg"], "did you mean radar-rt-cable?"),
        (["--graph", "{d}/g.gif"], "name the file .svg or .png"),
        (["--graph", "{d}/none/g.svg"], "no folder"),
    ],
)
def test_show_graph_bad_input_exits_2(tmp_path: Path, argv: list[str], message: str) -> None:
    code, out, err = run(["show", LASER, *(a.format(d=tmp_path) for a in argv)])
    assert code == 2
    assert message in err
    assert out == "" and "Traceback" not in err
    assert not list(tmp_path.iterdir())
