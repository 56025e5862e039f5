"""Draw a plan as a Gantt chart: one lane per arm, one box per primitive on the tick axis.

Boxes are coloured by kind (move, tool change, act, unplug/plug) and labelled
with the verb and the unit (a move: its place; a tool change: the tool) where
the label fits inside; a thin bar under the boxes shows each part carried in
hand (R7); a red line marks the makespan. Like `rplanes.render.text`, this only
draws: it decides nothing about the plan.

SVG ids (for tests and the web UI): `lane-ARM`, `box-I` (I: the step's index
in `plan.steps`, with class `box KIND` and `data-start`, `data-end`,
`data-arm`, `data-text`), `label-I`, `carry-K` (class `carry`, `data-part`,
`data-arm`, `data-start`, `data-end`), `makespan` and `legend`.
"""

from __future__ import annotations

import itertools
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.text import Text
from matplotlib.ticker import MaxNLocator

from rplanes.errors import PictureLimitError
from rplanes.model import PUTS, TAKES
from rplanes.plan import Plan, Step
from rplanes.render.pictures import (
    Ids,
    Tags,
    figure_bytes,
    new_figure,
    picture_format,
    picture_style,
    write_picture,
)
from rplanes.render.strips import Strip, draw_strips, strips_inches

TITLE_CHARS_PER_INCH = 11  # a replan's title lines are wrapped to the chart's width
EXECUTED_ALPHA = 0.3  # the steps a replan kept from before its tick, greyed out
REPLANNED_COLOUR = "#566573"  # the dashed line at the replan's tick
# (legend name, kinds, fill colour); also the order of the legend.
KIND_STYLES: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("move", ("move",), "#c5cfdd"),
    ("tool change", ("release", "acquire"), "#f0a33a"),
    ("act", ("act",), "#3b76c4"),
    ("unplug/plug", ("unplug", "plug"), "#3aa356"),
)
HAND_OVER_STYLE = ("hand-over", ("hand-over",), "#8e44ad")  # in the legend only when used
KIND_COLOUR = {
    kind: colour for _, kinds, colour in (*KIND_STYLES, HAND_OVER_STYLE) for kind in kinds
}
DARK_KINDS = frozenset({"act", "unplug", "plug", "hand-over"})  # labelled in white
CARRY_COLOUR = "#d7bde2"
CARRY_EDGE = "#7d3c98"
MAKESPAN_COLOUR = "#c0392b"
LANE_COLOURS = ("#f4f6f9", "#e9edf3")

TICK_INCHES = 0.42  # width of one tick, shrunk for long plans so the chart stays readable
MAX_WIDTH_INCHES = 40.0
MAX_TICK_MARKS = 40  # marks on the tick axis, at most
# The outer limits of a chart: the 100-unit generated satellite's plan has under 1000
# steps on two arms, and 5000 boxes already take matplotlib several seconds.
MAX_BOXES = 5000
MAX_LANES = 16
LANE_INCHES = 1.5
LEFT, RIGHT, TOP, BOTTOM = 1.1, 0.4, 0.55, 0.95  # margins, inches
BOX_TOP, BOX_BOTTOM = -0.42, 0.22  # box edges relative to the lane's centre (y grows down)
CARRY_TOP, CARRY_BOTTOM = 0.29, 0.42
LABEL_SIZE = 6.5


@dataclass(frozen=True)
class Carry:
    """A part in an arm's hand from the start of its take to the end of its put (R7)."""

    arm: str
    part: str
    take: int  # index of the take in plan.steps
    put: int  # index of the put
    start: int
    end: int


def carries(plan: Plan) -> list[Carry]:
    """Return every carry of `plan`, derived from its steps alone, in order of start.

    A take (detach, remove, unstow) is carried when the next step on the same
    part is a put (stow, attach, replace) by the same arm and that arm runs
    nothing but moves in between: a part in hand. A door that swings open and
    is closed later by an arm that works in between is not carried.
    """
    steps = plan.steps
    on_part: dict[str, list[int]] = {}
    for index, step in enumerate(steps):
        if step.unit is not None:
            on_part.setdefault(step.unit, []).append(index)
    found = []
    for part, indices in on_part.items():
        ordered = sorted(indices, key=lambda i: (steps[i].start, steps[i].end))
        for take, put in itertools.pairwise(ordered):
            a, b = steps[take], steps[put]
            # a hand-over ends one arm's carry and starts the taking arm's (R12)
            holder = a.to if a.kind == "hand-over" and a.to else a.arm
            picks = a.action in TAKES or a.kind == "hand-over"
            drops = b.action in PUTS or b.kind == "hand-over"
            if picks and drops and holder == b.arm:
                between = [s for s in steps if s.arm == holder and a.end <= s.start < b.start]
                if all(s.kind == "move" for s in between):
                    found.append(Carry(holder, part, take, put, a.start, b.end))
    return sorted(found, key=lambda c: (c.start, c.arm))


def lane_arms(plan: Plan, arms: Sequence[str] = ()) -> list[str]:
    """Return the arms to give lanes: `arms` in order, then the plan's others in order of use."""
    names = list(dict.fromkeys(arms))
    for step in plan.steps:
        if step.arm not in names:
            names.append(step.arm)
    return names


def label_lines(step: Step) -> tuple[str, str]:
    """Return the verb and the object of a step's label: its unit, tool or place."""
    if step.kind == "move":
        return "move", step.place
    if step.kind in ("release", "acquire"):
        return step.kind, step.tool or ""
    if step.kind == "hand-over":
        return "hand-over", f"{step.unit} to {step.to}"
    return step.verb or step.action or step.kind, step.unit or ""


def taking_label_lines(step: Step) -> tuple[str, str]:
    """Return the verb and the object of the label of a hand-over's taking arm."""
    return "take", f"{step.unit} from {step.arm}"


def gantt_svg(plan: Plan, arms: Sequence[str] = (), strips: Sequence[Strip] = ()) -> str:
    """Return the Gantt chart of `plan` as SVG text (lanes: `arms` first, then any other)."""
    with picture_style():
        figure, tags = draw_gantt(plan, arms, strips)
        return figure_bytes(figure, "svg", tags).decode("utf-8")


def write_gantt(
    plan: Plan,
    path: str | Path,
    arms: Sequence[str] = (),
    strips: Sequence[Strip] = (),
    strip_legend: Sequence[tuple[str, str]] = (),
) -> None:
    """Write the Gantt chart of `plan` to `path`, SVG or PNG by its suffix, with
    `strips` under it (rplanes.render.strips) and their legend.

    Raises PictureError for another suffix or a file that cannot be written.
    """
    fmt = picture_format(path)
    with picture_style():
        figure, tags = draw_gantt(plan, arms, strips, strip_legend)
        write_picture(figure, path, fmt, tags)


def draw_gantt(
    plan: Plan,
    arms: Sequence[str] = (),
    strips: Sequence[Strip] = (),
    strip_legend: Sequence[tuple[str, str]] = (),
) -> tuple[Figure, Tags]:
    """Return the chart's figure and the SVG attributes of its tagged elements.

    Raises PictureLimitError for a plan of more than MAX_BOXES steps or MAX_LANES arms:
    its chart would take minutes and be unreadable; the width and the axis are bounded
    for any ticks.
    """
    if len(plan.steps) > MAX_BOXES:
        raise PictureLimitError(
            f"the plan has {len(plan.steps)} steps; a Gantt chart draws at most {MAX_BOXES} "
            "(one box each, unreadable and slow beyond): read the plan as text instead"
        )
    names = lane_arms(plan, arms)
    if len(names) > MAX_LANES:
        raise PictureLimitError(
            f"the plan names {len(names)} arms; a Gantt chart draws at most {MAX_LANES} lanes"
        )
    span = max(plan.makespan, max((s.end for s in plan.steps), default=0), 1)
    tick = min(TICK_INCHES, MAX_WIDTH_INCHES / span)
    width, height = (span + 0.6) * tick, max(len(names), 1) * LANE_INCHES
    bottom = BOTTOM + strips_inches(strips)
    figure = new_figure(LEFT + width + RIGHT, TOP + height + bottom)
    total_w, total_h = LEFT + width + RIGHT, TOP + height + bottom
    axes = figure.add_axes((LEFT / total_w, bottom / total_h, width / total_w, height / total_h))
    axes.set_xlim(0, span + 0.6)  # room for the makespan line at the right end
    axes.set_ylim(max(len(names), 1) - 0.5, -0.5)  # first arm on top
    tags: Tags = {}
    ids = Ids()
    lane_of = {arm: i for i, arm in enumerate(names)}
    for arm, i in lane_of.items():
        gid = ids.new("lane", arm)
        colour = LANE_COLOURS[i % 2]
        axes.add_patch(Rectangle((0, i - 0.5), span, 1, facecolor=colour, lw=0, gid=gid))
        tags[gid] = {"class": "lane", "data-arm": arm}
    labels: list[tuple[Text, Rectangle, list[tuple[str, float]]]] = []
    cut = plan.replanned_at
    for index, step in enumerate(plan.steps):
        gid = f"box-{index}"
        y = lane_of[step.arm]
        executed = cut is not None and step.start < cut  # a replan's prefix, greyed
        box = Rectangle(
            (step.start, y + BOX_TOP),
            step.end - step.start,
            BOX_BOTTOM - BOX_TOP,
            facecolor=KIND_COLOUR.get(step.kind, "#999999"),
            edgecolor="white",
            lw=0.8,
            gid=gid,
            alpha=EXECUTED_ALPHA if executed else 1.0,
        )
        axes.add_patch(box)
        if step.to is not None and step.to in lane_of:  # a hand-over: the taking arm too
            taking = Rectangle(
                (step.start, lane_of[step.to] + BOX_TOP),
                step.end - step.start,
                BOX_BOTTOM - BOX_TOP,
                facecolor=KIND_COLOUR.get(step.kind, "#999999"),
                edgecolor="white",
                lw=0.8,
                gid=f"{gid}-to",
                alpha=EXECUTED_ALPHA if executed else 1.0,
            )
            axes.add_patch(taking)
            tags[f"{gid}-to"] = {
                "class": f"box {step.kind} taking",
                "data-start": str(step.start),
                "data-end": str(step.end),
                "data-arm": step.to,
                "data-text": step.text,
            }
            labels.append(_label(axes, step, lane_of[step.to], f"label-{index}-to", taking))
        tags[gid] = {
            "class": f"box {step.kind}" + (" executed" if executed else ""),
            "data-start": str(step.start),
            "data-end": str(step.end),
            "data-arm": step.arm,
            "data-text": step.text,
        }
        labels.append(_label(axes, step, y, f"label-{index}", box))
    for k, carry in enumerate(carries(plan)):
        gid = f"carry-{k}"
        y = lane_of[carry.arm]
        bar = Rectangle(
            (carry.start, y + CARRY_TOP),
            carry.end - carry.start,
            CARRY_BOTTOM - CARRY_TOP,
            facecolor=CARRY_COLOUR,
            edgecolor=CARRY_EDGE,
            lw=0.6,
            gid=gid,
        )
        axes.add_patch(bar)
        tags[gid] = {
            "class": "carry",
            "data-part": carry.part,
            "data-arm": carry.arm,
            "data-start": str(carry.start),
            "data-end": str(carry.end),
        }
        text = axes.text(
            carry.start + 0.15,
            y + (CARRY_TOP + CARRY_BOTTOM) / 2,
            "",
            ha="left",
            va="center",
            fontsize=LABEL_SIZE - 0.5,
            color="#4a235a",
            gid=f"carry-label-{k}",
        )
        labels.append((text, bar, [(carry.part, 0.0)]))
    if cut is not None:
        axes.axvline(cut, color=REPLANNED_COLOUR, lw=1.2, ls="--", gid="replanned")
        tags["replanned"] = {"class": "replanned", "data-tick": str(cut)}
    makespan = axes.axvline(plan.makespan, color=MAKESPAN_COLOUR, lw=1.6, gid="makespan")
    tags["makespan"] = {"class": "makespan", "data-tick": str(plan.makespan)}
    axes.text(
        plan.makespan,
        -0.5,
        f"makespan {plan.makespan} ",
        color=MAKESPAN_COLOUR,
        ha="right",
        va="bottom",
        fontsize=8,
        gid="makespan-label",
    )
    _axes_dressing(axes, names, span)
    _title(figure, plan)
    _legend(axes, makespan, -0.62 / height, any(s.kind == "hand-over" for s in plan.steps))
    draw_strips(figure, strips, strip_legend, span, (LEFT, 0.1, width), tags)
    _fit_labels(figure, labels)
    return figure, tags


def _axes_dressing(axes: Axes, names: Sequence[str], span: int) -> None:
    """Put the arm names on the lanes and the ticks on the x axis."""
    axes.set_yticks(range(len(names)), list(names))
    axes.tick_params(axis="y", length=0)
    # At most MAX_TICK_MARKS marks on integer ticks, whatever the span: a plan with one
    # step at tick 10**9 gets an axis of a few dozen marks, not 2*10**8 of them.
    axes.xaxis.set_major_locator(MaxNLocator(nbins=MAX_TICK_MARKS, integer=True, min_n_ticks=1))
    axes.tick_params(axis="x", labelsize=7)
    axes.set_xlabel("tick")
    axes.grid(axis="x", color="white", lw=0.6)
    axes.set_axisbelow(True)
    for side in ("top", "right", "left"):
        axes.spines[side].set_visible(False)


def _title(figure: Figure, plan: Plan) -> None:
    """Write the object, the goals and the makespan above the chart."""
    goals = ", ".join(
        " ".join(w for w in (g.script, g.target, g.replacement) if w) for g in plan.goals
    )
    proven = "proven optimal" if plan.optimal else "not proven optimal"
    title = f"{plan.object}: {goals or 'no goal'}  ·  makespan {plan.makespan}, {proven}"
    if plan.replanned_at is not None:
        faults = [f"{a} lost" for a in plan.faults.lost_arms]
        faults += [f"{u} stuck" for u in plan.faults.stuck]
        title += f"  ·  replanned at {plan.replanned_at} ({', '.join(faults) or 'no fault'})"
        title += "".join(f"\ndropped: {d.reason}" for d in plan.dropped)
        width = max(40, int(figure.get_figwidth() * TITLE_CHARS_PER_INCH))
        title = "\n".join(textwrap.fill(line, width) for line in title.split("\n"))
    figure.text(
        LEFT / figure.get_figwidth(),
        1 - 0.18 / figure.get_figheight(),
        title,
        ha="left",
        va="top",
        fontsize=10,
        gid="title",
    )


def _legend(axes: Axes, makespan: Line2D, below: float, hand_over: bool = False) -> None:
    """Put the legend of kinds, carrying and the makespan under the tick axis."""
    handles: list[Patch | Line2D] = [
        Patch(facecolor=colour, label=name) for name, _, colour in KIND_STYLES
    ]
    if hand_over:
        handles.append(Patch(facecolor=HAND_OVER_STYLE[2], label=HAND_OVER_STYLE[0]))
    handles.append(
        Patch(facecolor=CARRY_COLOUR, edgecolor=CARRY_EDGE, label="carrying (part in hand)")
    )
    handles.append(Line2D([], [], color=makespan.get_color(), lw=1.6, label="makespan"))
    legend = axes.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0, below),
        ncol=len(handles),
        frameon=False,
        fontsize=7.5,
        handlelength=1.6,
        columnspacing=1.4,
        borderaxespad=0,
    )
    legend.set_gid("legend")


def _label(
    axes: Axes, step: Step, lane: int, gid: str, box: Rectangle
) -> tuple[Text, Rectangle, list[tuple[str, float]]]:
    """Return the empty label of `step`'s box in `lane` and the texts it may show;
    the box of a hand-over's taking arm (gid ending "-to") says what it takes."""
    taking = gid.endswith("-to")
    verb, what = taking_label_lines(step) if taking else label_lines(step)
    text = axes.text(
        (step.start + step.end) / 2,
        lane + (BOX_TOP + BOX_BOTTOM) / 2,
        "",
        ha="center",
        va="center",
        fontsize=LABEL_SIZE,
        color="white" if step.kind in DARK_KINDS else "#1c2833",
        gid=gid,
        linespacing=1.1,
    )
    choices = [(f"{verb}\n{what}", 0.0), (f"{verb}\n{what}", 90.0), (verb, 90.0)]
    return text, box, choices if what else choices[2:]


def _fit_labels(
    figure: Figure, labels: Sequence[tuple[Text, Rectangle, Sequence[tuple[str, float]]]]
) -> None:
    """Give each label the first text and rotation that fits inside its box, or none."""
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    for text, box, choices in labels:
        room = box.get_window_extent(renderer)
        for content, rotation in choices:
            text.set_text(content)
            text.set_rotation(rotation)
            ink = text.get_window_extent(renderer)
            if ink.width <= room.width * 0.9 and ink.height <= room.height * 0.92:
                break
        else:
            text.set_text("")
