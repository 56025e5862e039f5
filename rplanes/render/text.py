"""Render plans and models as text for a terminal, as the seed's Figure 9 prints primitives.

Rendering only formats: it decides nothing about a plan or a model. A plan
prints as a table with one row per tick at which some step starts and one
column per arm, each step in its start tick's row (a step lasting several
ticks shows once); a model prints as aligned listings of its units, spares
and scripts.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

from rplanes.model import Model, Part, ScriptStep
from rplanes.plan import Plan, gap_ratio


@dataclass(frozen=True)
class ScriptVerdict:
    """Whether one script can run on a target, and why not (the problems) if it cannot."""

    script: str
    replacement: str | None
    problems: tuple[str, ...]


def one_line(text: str) -> str:
    """Return `text` with its control characters (a newline in a name) written as escapes.

    Names stay the strings written, so a model may name a unit "a\\nb"; a table cell
    must still be one line.
    """
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode() for c in text)


def columns(rows: Sequence[Sequence[str]], sep: str = "  ", right: int = 0) -> list[str]:
    """Return `rows` as lines with every column padded to its widest cell.

    The first `right` columns are right-aligned; trailing blanks are cut; a cell's
    control characters are escaped (`one_line`), so each row stays one line.
    """
    rows = [[one_line(cell) for cell in row] for row in rows]
    widths = column_widths(rows)
    lines = []
    for row in rows:
        cells = [
            cell.rjust(width) if i < right else cell.ljust(width)
            for i, (cell, width) in enumerate(zip(row, widths, strict=True))
        ]
        lines.append(sep.join(cells).rstrip())
    return lines


def column_widths(rows: Sequence[Sequence[str]]) -> list[int]:
    """Return the width of each column of `rows`: its widest cell."""
    return [max(len(row[i]) for row in rows) for i in range(len(rows[0]))] if rows else []


def plan_arms(plan: Plan, arms: Sequence[str]) -> list[str]:
    """Return the arms to give columns: `arms` in order, then any other the plan names."""
    extra = sorted({step.arm for step in plan.steps} - set(arms))
    return [*arms, *extra]


def plan_table(plan: Plan, arms: Sequence[str]) -> str:
    """Return the plan's steps by start tick, one column per arm, under a header line.

    Two steps of one arm at one tick (no valid plan has them) share a cell, joined by `; `.
    """
    cells: dict[int, dict[str, list[str]]] = defaultdict(lambda: defaultdict(list))
    for step in plan.steps:
        for arm in step.arms():  # a hand-over shows in both arms' columns
            cells[step.start][arm].append(step.text or step.kind)
    names = plan_arms(plan, arms)
    rows = [["tick", *names]]
    for tick in sorted(cells):
        rows.append([str(tick), *("; ".join(cells[tick][arm]) for arm in names)])
    lines = columns(rows, sep=" | ", right=1)
    rule = "-+-".join("-" * width for width in column_widths(rows))
    return "\n".join([lines[0], rule, *lines[1:]])


def makespan_line(plan: Plan, lower_bound: int) -> str:
    """Return `makespan N, proven optimal` or what is known when it is not proven.

    Every line ends with the ratio makespan / lower bound (1.00 when the
    makespan is proven minimal). A lower bound equal to the makespan means the
    makespan is optimal but the lower objective levels (off-choice arms, number
    of primitives) are not proven.
    """
    ratio = f"makespan / lower bound = {gap_ratio(plan.makespan, lower_bound):.2f}"
    if plan.optimal:
        return f"makespan {plan.makespan}, proven optimal ({ratio})"
    if lower_bound >= plan.makespan:
        return (
            f"makespan {plan.makespan}, not proven optimal (lower bound {lower_bound}: "
            f"the makespan is minimal, the lower objectives are not proven; {ratio})"
        )
    return f"makespan {plan.makespan}, not proven optimal (lower bound {lower_bound}; {ratio})"


def render_plan(plan: Plan, arms: Sequence[str], lower_bound: int) -> str:
    """Return the plan table followed by its makespan line."""
    return f"{plan_table(plan, arms)}\n{makespan_line(plan, lower_bound)}"


def _names(names: Sequence[str]) -> str:
    """Return names joined by commas, or `-` for none."""
    return ", ".join(names) if names else "-"


def _part_cells(part: Part) -> list[str]:
    """Return the name, family, tool and arms cells of a part."""
    return [part.name, part.family, part.tool, _names(part.arms)]


def model_listing(model: Model) -> str:
    """Return the robot, units, spares and scripts of `model`, one aligned block each."""
    robot = model.robot
    bare = ", ".join(f"{arm} (bare {robot.bare_of(arm)})" for arm in robot.arms)
    tools = [
        f"{t} ({robot.copies_of(t)} copies)" if robot.copies_of(t) > 1 else t for t in robot.tools
    ]
    out = [
        f"object {model.name} ({model.path})",
        f"robot: arms {bare}; tools {_names(tools)}; tool rack {robot.tool_rack}"
        + ("; hands parts over" if robot.hand_over else ""),
        *(f"site {site}: {', '.join(places)}" for site, places in model.sites.items()),
        *(
            [
                "travel: "
                + ", ".join(f"{' - '.join(sorted(p))} {t}" for p, t in model.travel.items())
            ]
            if model.travel
            else []
        ),
        "",
        f"units ({len(model.units)}):",
    ]
    rows = [["unit", "family", "tool", "arms", "plugs into", "comes before"]]
    for unit in model.units.values():
        before = _names(unit.comes_before)
        if unit.holds_down:  # the spares it holds down (R14)
            before += f" (holds down {_names(unit.holds_down)})"
        if not unit.put_back:
            before += " (stays off)"
        rows.append([*_part_cells(unit), _names(unit.connects), before])
    out += ["  " + line for line in columns(rows)]
    out += ["", f"spares ({len(model.spares)}):"]
    if model.spares:
        rows = [["spare", "family", "tool", "arms", "stored at"]]
        rows += [[*_part_cells(s), s.location] for s in model.spares.values()]
        out += ["  " + line for line in columns(rows)]
    if model.storage:  # R13
        held = ", ".join(f"{place} holds {n}" for place, n in model.storage.items())
        out += ["", f"storage: {held}"]
    out += ["", f"scripts ({len(model.scripts)}):"]
    rows = [[f"{name}:", script_text(steps)] for name, steps in model.scripts.items()]
    out += ["  " + line for line in columns(rows, sep=" ")]
    return "\n".join(out)


def script_text(steps: Sequence[ScriptStep]) -> str:
    """Return a script as a model file writes it: `remove target, stow target`."""
    return ", ".join(f"{step.action} {step.role}" for step in steps)


def target_listing(
    model: Model, target: str, dismantle: Sequence[str], verdicts: Sequence[ScriptVerdict]
) -> str:
    """Return what planning on `target` involves: its dismantle set and the scripts it allows."""
    unit = model.units[target]
    out = [
        f"target {target}: family {unit.family}, tool {unit.tool}, arms {_names(unit.arms)}",
        f"  actions: {_names([f'{a} ({e.verb} -> {e.where})' for a, e in unit.actions.items()])}",
        f"  dismantle set ({len(dismantle)}): {_names(dismantle)}",
        "  scripts:",
    ]
    for verdict in verdicts:
        if verdict.problems:
            out.append(f"    {verdict.script}: no")
            out += [f"      {problem}" for problem in verdict.problems]
        elif verdict.replacement is not None:
            out.append(f"    {verdict.script}: yes (replacement {verdict.replacement})")
        else:
            out.append(f"    {verdict.script}: yes")
    return "\n".join(out)
