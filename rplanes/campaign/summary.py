"""What a fault campaign found, per fault kind and tick, in words and as strips of colour.

For each kind (a lost arm, a stuck unit) and tick, the faults with the same
outcome are named together: all goals kept (with the delay), a safe restore
(with the goals dropped), no safe end (with the reason in the model's words).
Under the plan's Gantt chart (rplanes.render.strips) a strip per arm lost and
one for a unit stuck show each tick's worst outcome as a colour.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from rplanes.campaign.cases import LOST_ARM, STUCK
from rplanes.campaign.run import ERROR, KEPT, NO_SAFE_END, RESTORED, UNKNOWN
from rplanes.parallel.results import Record
from rplanes.render.strips import Cell, Strip

# The worst outcome colours a cell: no way back first.
SEVERITY = {KEPT: 0, RESTORED: 1, UNKNOWN: 2, ERROR: 2, NO_SAFE_END: 3}
# (outcome, legend name, colour); kept with a delay is a paler green than on time.
OUTCOME_STYLES: tuple[tuple[str, str, str], ...] = (
    (KEPT, "all goals kept", "#2e8b57"),
    ("late", "all goals kept, later", "#a9d18e"),
    (RESTORED, "safe restore (goals dropped)", "#f0a33a"),
    (NO_SAFE_END, "no safe end", "#c0392b"),
    (UNKNOWN, "not proven (time limit) or failed", "#95a5a6"),
)
COLOUR = {name: colour for name, _, colour in OUTCOME_STYLES}
KIND_WORDS = {LOST_ARM: "arm lost", STUCK: "unit stuck"}


def outcome_words(record: Record) -> str:
    """Say what one fault leaves, e.g. `all goals kept, 3 ticks later`."""
    status = record.get("status")
    proven = "" if record.get("proven") else " (not proven optimal)"
    invalid = "" if record.get("valid") is not False else " [the checker rejects it]"
    if status == KEPT:
        delay = int(record.get("delay") or 0)
        later = "later" if delay > 0 else "sooner"
        when = "on time" if delay == 0 else f"{abs(delay)} ticks {later}"
        return f"all goals kept, {when}{proven}{invalid}"
    if status == RESTORED:
        dropped = ", ".join(d["goal"] for d in record.get("dropped") or ())
        return f"safe restore, dropped {dropped}{proven}{invalid}"
    if status == NO_SAFE_END:
        reason = str(record.get("reason"))
        return reason if reason.startswith("no safe end") else f"no safe end: {reason}"
    if status == UNKNOWN:
        return f"unknown: {record.get('reason')}"
    first = str(record.get("error") or "").split("\n")[0]
    return f"error: {first}"


def _colour(record: Record) -> str:
    status = str(record.get("status"))
    if status == KEPT and int(record.get("delay") or 0) > 0:
        return COLOUR["late"]
    return COLOUR.get(status, COLOUR[UNKNOWN])


@dataclass(frozen=True)
class Tally:
    """The records of a campaign, by kind and tick."""

    kinds: tuple[str, ...]
    ticks: tuple[int, ...]
    by_cell: dict[tuple[str, int], list[Record]]

    @staticmethod
    def of(records: Iterable[Record], kinds: Sequence[str], ticks: Sequence[int]) -> Tally:
        cells: dict[tuple[str, int], list[Record]] = {}
        for record in records:
            cells.setdefault((record["fault"], record["tick"]), []).append(record)
        for found in cells.values():
            found.sort(key=lambda r: str(r["subject"]))
        return Tally(tuple(kinds), tuple(ticks), cells)

    def counts(self) -> Counter[str]:
        return Counter(str(r["status"]) for found in self.by_cell.values() for r in found)

    def lines(self) -> list[str]:
        """Return the summary: per kind, per tick, the faults grouped by outcome."""
        out: list[str] = []
        for kind in self.kinds:
            out.append(f"{KIND_WORDS.get(kind, kind)}:")
            for tick in self.ticks:
                found = self.by_cell.get((kind, tick), [])
                if not found:
                    continue
                said: dict[str, list[str]] = {}
                for record in found:
                    said.setdefault(outcome_words(record), []).append(str(record["subject"]))
                parts = [f"{', '.join(who)}: {words}" for words, who in said.items()]
                out.append(f"  tick {tick}: " + "; ".join(parts))
        return out

    def strips(self, arms: Sequence[str]) -> list[Strip]:
        """Return the strips: one per arm lost (the arms are few, and which one is lost
        decides), one for any unit stuck; each tick's cell coloured by its worst outcome."""
        rows: list[tuple[str, str, str | None]] = []
        for kind in self.kinds:
            if kind == LOST_ARM:
                rows += [(f"{arm} lost", kind, arm) for arm in arms]
            else:
                rows.append((f"{KIND_WORDS.get(kind, kind)} (worst)", kind, None))
        strips: list[Strip] = []
        for label, kind, subject in rows:
            cells: list[Cell] = []
            for tick in self.ticks:
                found = [
                    r
                    for r in self.by_cell.get((kind, tick), [])
                    if subject is None or r["subject"] == subject
                ]
                if not found:
                    continue
                worst = max(found, key=lambda r: SEVERITY.get(str(r["status"]), 2))
                text = "; ".join(f"{r['subject']}: {outcome_words(r)}" for r in found)
                cells.append(Cell(tick, tick + 1, _colour(worst), f"tick {tick}: {text}"))
            strips.append(Strip(label, tuple(cells)))
        return strips


def legend() -> list[tuple[str, str]]:
    """Return the strips' legend: (name, colour) per outcome."""
    return [(name, colour) for _, name, colour in OUTCOME_STYLES]
