"""Strips under a Gantt chart: one row of coloured cells per strip, on the plan's tick axis.

A strip says something about each tick of the plan (e.g. what a fault at that
tick leaves: rplanes.campaign.summary); this only draws it. SVG ids:
`strip-K` (class `strip`, `data-label`), `cell-K-I` (class `cell`,
`data-start`, `data-end`, `data-text`), `strip-legend`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from rplanes.render.pictures import Tags

STRIP_INCHES = 0.3  # the height of one strip
LEGEND_INCHES = 0.4  # under the strips
GAP_INCHES = 0.15  # between the chart's legend and the first strip
EMPTY_COLOUR = "#f4f6f9"  # a tick no cell covers


@dataclass(frozen=True)
class Cell:
    """The ticks [start, end) of a strip, with a colour and what it stands for."""

    start: int
    end: int
    colour: str
    text: str


@dataclass(frozen=True)
class Strip:
    """One row of cells under the chart, named by `label` at its left."""

    label: str
    cells: tuple[Cell, ...]


def strips_inches(strips: Sequence[Strip]) -> float:
    """Return the height the strips and their legend take under the chart."""
    if not strips:
        return 0.0
    return GAP_INCHES + len(strips) * STRIP_INCHES + LEGEND_INCHES


def draw_strips(
    figure: Figure,
    strips: Sequence[Strip],
    legend: Sequence[tuple[str, str]],
    span: int,
    box: tuple[float, float, float],
    tags: Tags,
) -> None:
    """Draw `strips` in an axes of their own at `box` (left, bottom, width in inches),
    on the ticks [0, span], with `legend` ((name, colour) pairs) under them."""
    if not strips:
        return
    left, bottom, width = box
    total_w, total_h = figure.get_figwidth(), figure.get_figheight()
    height = len(strips) * STRIP_INCHES
    axes = figure.add_axes(
        (
            left / total_w,
            (bottom + LEGEND_INCHES) / total_h,
            width / total_w,
            height / total_h,
        )
    )
    axes.set_xlim(0, span + 0.6)  # as the chart's axis
    axes.set_ylim(len(strips), 0)
    for k, strip in enumerate(strips):
        gid = f"strip-{k}"
        axes.add_patch(Rectangle((0, k + 0.1), span, 0.8, facecolor=EMPTY_COLOUR, lw=0, gid=gid))
        tags[gid] = {"class": "strip", "data-label": strip.label}
        for i, cell in enumerate(strip.cells):
            cid = f"cell-{k}-{i}"
            axes.add_patch(
                Rectangle(
                    (cell.start, k + 0.1),
                    cell.end - cell.start,
                    0.8,
                    facecolor=cell.colour,
                    edgecolor="white",
                    lw=0.5,
                    gid=cid,
                )
            )
            tags[cid] = {
                "class": "cell",
                "data-start": str(cell.start),
                "data-end": str(cell.end),
                "data-text": cell.text,
            }
    axes.set_yticks([k + 0.5 for k in range(len(strips))], [s.label for s in strips])
    axes.tick_params(axis="y", length=0, labelsize=7.5)
    axes.set_xticks([])
    for side in ("top", "right", "left", "bottom"):
        axes.spines[side].set_visible(False)
    handles = [Patch(facecolor=colour, label=name) for name, colour in legend]
    shown = axes.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0, -0.1 / height),
        ncol=max(1, len(handles)),
        frameon=False,
        fontsize=7.5,
        handlelength=1.6,
        columnspacing=1.4,
        borderaxespad=0,
    )
    shown.set_gid("strip-legend")
