"""Draw a model's comes-before graph in layers, with a target's dismantle set highlighted.

Each unit is a box; each direct comes-before pair (`Model.edges()`) an arrow
from the unit that must be out of the way to the one it blocks. A unit's
layer is the length of the longest comes-before path that ends at it, so
the order reads from top to bottom; within a layer, units are ordered to
put each near its neighbours (a few barycentre sweeps). With targets, the
targets are red, their dismantle sets (`rplanes.load.loader.dismantle_set`)
amber, and every unit no goal on them touches is greyed. A unit that stays off
once dismantled (`put-back: false`) has a dashed border.

SVG ids (for tests and the web UI): `unit-NAME` (class `unit target`,
`unit dismantle`, `unit untouched`, or `unit` with no target, then ` stays-off`
for a unit that is not put back; `data-unit`,
`data-layer`), `label-unit-NAME`, `edge-I` (class `edge`, `data-from`,
`data-to`; I: the pair's index in `Model.edges()`) and `legend`. Names are
made safe for ids (any character but letters, digits, `_.-` becomes `_`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch, Patch
from matplotlib.textpath import TextPath

from rplanes.load.loader import dismantle_set
from rplanes.load.validate import suggest
from rplanes.model import Model
from rplanes.render.pictures import (
    Ids,
    PictureError,
    Tags,
    figure_bytes,
    new_figure,
    picture_format,
    picture_style,
    write_picture,
)

# role -> (fill, edge, text colour, legend name)
ROLE_STYLES: Mapping[str, tuple[str, str, str, str]] = {
    "target": ("#c0392b", "#7b241c", "white", "target"),
    "dismantle": ("#f0a33a", "#a0621a", "#1c2833", "dismantle set (comes before the target)"),
    "untouched": ("#f2f3f4", "#c8ccd0", "#a6acaf", "never touched"),
    "plain": ("#d6e4f5", "#3b76c4", "#1c2833", "unit"),
}
EDGE_COLOUR, EDGE_GREY = "#4d5656", "#d0d3d4"
STAYS_OFF = "stays off once dismantled (put-back: false)"
NAME_SIZE = 8.5  # points
LAYER_GAP = 0.85  # inches from one layer's centre to the next
COLUMN_GAP = 0.35  # inches between two boxes of one layer
BOX_HEIGHT = 0.36
MARGIN = 0.35
TITLE_ROOM, LEGEND_ROOM = 0.5, 0.45


def layers(model: Model) -> dict[str, int]:
    """Return each unit's layer: the number of units on the longest comes-before path to it.

    Units on a cycle (which the loader rejects) go one layer below all others.
    """
    before: dict[str, list[str]] = {name: [] for name in model.units}
    for first, then in model.edges():
        before[then].append(first)
    layer: dict[str, int] = {}
    todo = list(model.units)
    while todo:
        ready = [u for u in todo if all(b in layer for b in before[u])]
        if not ready:  # a cycle
            deepest = max(layer.values(), default=-1) + 1
            layer.update({u: deepest for u in todo})
            break
        for unit in ready:
            layer[unit] = max((layer[b] + 1 for b in before[unit]), default=0)
        todo = [u for u in todo if u not in layer]
    return layer


def layer_order(model: Model, layer: Mapping[str, int], sweeps: int = 4) -> list[list[str]]:
    """Return the units of each layer, ordered so that arrows cross little.

    Starts from file order, then sorts each layer by the mean position of its
    neighbours in the layers already placed, down and up `sweeps` times.
    """
    rows: list[list[str]] = [[] for _ in range(max(layer.values(), default=-1) + 1)]
    for unit in model.units:
        rows[layer[unit]].append(unit)
    neighbours: dict[str, list[str]] = {u: [] for u in model.units}
    for first, then in model.edges():
        neighbours[first].append(then)
        neighbours[then].append(first)

    def sweep(order: Sequence[int]) -> None:
        place = {u: i / max(len(r), 1) for r in rows for i, u in enumerate(r)}
        for index in order:
            row = rows[index]

            def centre(unit: str, row: list[str] = row) -> float:
                near = [place[n] for n in neighbours[unit] if n not in row]
                return sum(near) / len(near) if near else place[unit]

            row.sort(key=centre)
            place.update({u: i / max(len(row), 1) for i, u in enumerate(row)})

    for _ in range(sweeps):
        sweep(range(1, len(rows)))
        sweep(range(len(rows) - 2, -1, -1))
    return rows


def roles(model: Model, targets: Sequence[str]) -> dict[str, str]:
    """Return each unit's role: target, dismantle, untouched, or plain when no target is given.

    Raises PictureError for a target that is not a unit of `model`.
    """
    for target in targets:
        if target not in model.units:
            what = "a spare, not a unit" if target in model.spares else "not a unit"
            hint = "" if target in model.spares else suggest(target, model.units)
            raise PictureError(f"target {target} is {what} of {model.name}{hint}")
    if not targets:
        return {unit: "plain" for unit in model.units}
    dismantled = {u for t in targets for u in dismantle_set(model, t)}
    out = {}
    for unit in model.units:
        if unit in targets:
            out[unit] = "target"
        elif unit in dismantled:
            out[unit] = "dismantle"
        else:
            out[unit] = "untouched"
    return out


def structure_svg(model: Model, targets: Sequence[str] = ()) -> str:
    """Return the comes-before graph of `model` as SVG text, with `targets` highlighted."""
    with picture_style():
        figure, tags = draw_graph(model, targets)
        return figure_bytes(figure, "svg", tags).decode("utf-8")


def write_graph(model: Model, path: str | Path, targets: Sequence[str] = ()) -> None:
    """Write the comes-before graph of `model` to `path`, SVG or PNG by its suffix.

    Raises PictureError for another suffix, an unknown target or a file that
    cannot be written.
    """
    fmt = picture_format(path)
    with picture_style():
        figure, tags = draw_graph(model, targets)
        write_picture(figure, path, fmt, tags)


def _text_width(text: str, size: float) -> float:
    """Return the width of `text` at `size` points, in inches."""
    path = TextPath((0, 0), text, size=size, prop=FontProperties(family=["sans-serif"]))
    return float(path.get_extents().width) / 72


def draw_graph(model: Model, targets: Sequence[str] = ()) -> tuple[Figure, Tags]:
    """Return the graph's figure and the SVG attributes of its tagged elements."""
    role = roles(model, targets)
    layer = layers(model)
    rows = layer_order(model, layer)
    box_width = max((_text_width(u, NAME_SIZE) for u in model.units), default=1.0) + 0.3
    widest = max((len(r) for r in rows), default=1)
    inner_w = widest * box_width + (widest - 1) * COLUMN_GAP
    inner_h = max(len(rows) - 1, 0) * LAYER_GAP + BOX_HEIGHT
    width = max(inner_w + 2 * MARGIN, 6.5)
    height = inner_h + 2 * MARGIN + TITLE_ROOM + LEGEND_ROOM
    figure = new_figure(width, height)
    axes = figure.add_axes((0, 0, 1, 1))
    axes.set_xlim(0, width)
    axes.set_ylim(height, 0)  # inches, y down: the first layer on top
    axes.set_axis_off()
    centre: dict[str, tuple[float, float]] = {}
    for index, row in enumerate(rows):
        y = TITLE_ROOM + MARGIN + BOX_HEIGHT / 2 + index * LAYER_GAP
        row_w = len(row) * box_width + (len(row) - 1) * COLUMN_GAP
        left = (width - row_w) / 2
        for k, unit in enumerate(row):
            centre[unit] = (left + k * (box_width + COLUMN_GAP) + box_width / 2, y)
    tags: Tags = {}
    ids = Ids()
    for index, (first, then) in enumerate(model.edges()):
        (x0, y0), (x1, y1) = centre[first], centre[then]
        span = layer[then] - layer[first]
        grey = role[first] == "untouched" or role[then] == "untouched"
        bend = 0.0 if span <= 1 else (0.25 if x1 >= x0 else -0.25)
        arrow = FancyArrowPatch(
            (x0, y0 + BOX_HEIGHT / 2),
            (x1, y1 - BOX_HEIGHT / 2),
            arrowstyle="-|>,head_length=5,head_width=2.5",
            connectionstyle=f"arc3,rad={bend}",
            color=EDGE_GREY if grey else EDGE_COLOUR,
            lw=0.9,
            shrinkA=0,
            shrinkB=1,
            zorder=0.9 if grey else 1,  # grey arrows under the others
            gid=f"edge-{index}",
        )
        axes.add_patch(arrow)
        tags[f"edge-{index}"] = {"class": "edge", "data-from": first, "data-to": then}
    for unit, (x, y) in centre.items():
        fill, edge, ink, _ = ROLE_STYLES[role[unit]]
        gid = ids.new("unit", unit)
        box = FancyBboxPatch(
            (x - box_width / 2, y - BOX_HEIGHT / 2),
            box_width,
            BOX_HEIGHT,
            boxstyle="round,pad=0,rounding_size=0.08",
            facecolor=fill,
            edgecolor=edge,
            lw=1.0,
            linestyle="-" if model.units[unit].put_back else "--",
            zorder=2,
            gid=gid,
        )
        axes.add_patch(box)
        kind = "unit" if role[unit] == "plain" else f"unit {role[unit]}"
        tags[gid] = {
            "class": kind if model.units[unit].put_back else f"{kind} stays-off",
            "data-unit": unit,
            "data-layer": str(layer[unit]),
        }
        axes.text(
            x,
            y,
            unit,
            ha="center",
            va="center",
            fontsize=NAME_SIZE,
            color=ink,
            zorder=3,
            gid=ids.new("label-unit", unit),
        )
    _title_and_legend(figure, model, targets, role, width, height)
    return figure, tags


def _title_and_legend(
    figure: Figure,
    model: Model,
    targets: Sequence[str],
    role: Mapping[str, str],
    width: float,
    height: float,
) -> None:
    """Write what the graph shows above it, and the legend of roles below it."""
    title = f"{model.name}: comes-before graph"
    if targets:
        count = sum(r == "dismantle" for r in role.values())
        title += f", target {', '.join(targets)} (dismantle set: {count} units)"
    figure.text(MARGIN / width, 1 - 0.2 / height, title, ha="left", va="top", fontsize=10)
    shown = ("target", "dismantle", "untouched") if targets else ("plain",)
    handles = [
        Patch(facecolor=ROLE_STYLES[r][0], edgecolor=ROLE_STYLES[r][1], label=ROLE_STYLES[r][3])
        for r in shown
    ]
    if any(not unit.put_back for unit in model.units.values()):
        handles.append(
            Patch(facecolor="white", edgecolor=EDGE_COLOUR, linestyle="--", label=STAYS_OFF)
        )
    legend = figure.legend(
        handles=handles,
        loc="lower left",
        bbox_to_anchor=(MARGIN / width, 0.12 / height),
        ncol=len(handles),
        frameon=False,
        fontsize=7.5,
    )
    legend.set_gid("legend")
