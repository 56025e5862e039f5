"""Take what real jobs add to a model out of its checked document: sites, travel, tool
copies and hand-over (docs/reference.md, Real jobs). Their form is the schema's to
check (rplanes.load.form); `rplanes.load.robotics` checks what they mean.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rplanes.load.form import Document
from rplanes.load.validate import Key

__all__ = ["Places", "TravelEntry", "read_places", "read_tools"]


@dataclass(frozen=True)
class TravelEntry:
    """One `travel` entry as written: two sites and the ticks of a move between them."""

    first: str
    second: str
    ticks: int
    key: Key


@dataclass
class Places:
    """The keys of real jobs as written: sites, travel, tool copies, hand-over."""

    sites: dict[str, list[str]] = field(default_factory=dict)  # site -> its places, in order
    travel: list[TravelEntry] = field(default_factory=list)
    copies: dict[str, int] = field(default_factory=dict)  # tool -> copies, when written
    hand_over: bool = False


def read_tools(written: Any, out: Places) -> list[str] | None:
    """Return the names of `robot.tools` as written (a name, or `{name: copies}`), noting
    the copies in `out`; None when the list is not readable."""
    if not isinstance(written, list):
        return None
    names: list[str] = []
    for item in written:
        if isinstance(item, dict) and len(item) == 1:
            ((name, count),) = item.items()
            names.append(str(name))
            if int(count) != 1:
                out.copies[str(name)] = int(count)
        else:
            names.append(str(item))
    return names


def read_places(doc: Document, out: Places) -> None:
    """Read `sites`, `travel` and `robot.hand-over` where the form check found them readable."""
    for site, places in doc.entries(("sites",)):
        if doc.ok(("sites", site)) and isinstance(places, list):
            out.sites[site] = [str(p) for p in places]
    for index, entry in enumerate(doc.elements(("travel",))):
        key: Key = ("travel", index)
        if doc.ok(key) and isinstance(entry, list) and len(entry) == 3:
            out.travel.append(TravelEntry(str(entry[0]), str(entry[1]), int(entry[2]), key))
    out.hand_over = doc.get(("robot", "hand-over"), typed=True) is True
