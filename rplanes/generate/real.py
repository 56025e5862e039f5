"""Real jobs in a generated satellite: sites and travel, tool copies, a tool per action,
hand-over, blankets that stay off, storage places of a capacity; and the same model
written without them (the workaround), for benchmarks.

Both work on the text `rplanes generate` writes (its layout is fixed: a `tools:`
line, one family block per family, units one a line under `# bay X` comments), so
the model stays byte for byte the same without these options. The workaround is
what a model had to say before real jobs: no sites (every move one `move`), one
tool name per copy with the parts shared out between the names, no tool of an
action's own (the part's tool for everything), no hand-over.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["RealOptions", "realize"]

TOOLS_LINE = re.compile(r"^  tools: \[(?P<tools>[^\]]*)\]$", re.MULTILINE)
RACK_LINE = re.compile(r"^  tool-rack: (?P<rack>\S+)$", re.MULTILINE)
DURATIONS_LINE = re.compile(r"^durations: \{(?P<body>[^}]*)\}$", re.MULTILINE)
UNIT_LINE = re.compile(
    r"^  (?P<name>[^:#\s]+): \{family: (?P<family>[^,}]+)(?P<rest>[^}]*)\}", re.MULTILINE
)
STOW_PLACE = re.compile(r"(?<![\w-])stow: \[[^,\]\n]+, (?P<place>[^,\]\s]+)")
LOCATION = re.compile(r"location: (?P<place>[^,\]\s}]+)")
PLACE = re.compile(r"(?:(?<![\w-])stow: \[[^,\]\n]+, |location: )(?P<place>[^,\]\s}]+)")


@dataclass(frozen=True)
class RealOptions:
    """Which real-job features to write into a generated model, and how."""

    sites: bool = False  # each bay a site, the core, the stores and the base their own
    travel: int = 3  # ticks of a move between two sites (with `sites`)
    copies: int = 1  # copies of each shared tool
    action_tools: bool = False  # a door opens and closes with the box tool (its latches)
    hand_over: bool = False  # the arms may pass a carried part
    workaround: bool = False  # the same model written without these features
    stay_off: int = 0  # this many thermal blankets, in file order, are never put back
    storage: int = 0  # each stow place holds this many parts besides its spares (0: any)

    def any(self) -> bool:
        """Return whether any feature is asked for."""
        return (
            self.sites
            or self.copies > 1
            or self.action_tools
            or self.hand_over
            or self.stay_off > 0
            or self.storage > 0
        )


def realize(text: str, options: RealOptions) -> str:
    """Return the generated model `text` with the features of `options` (or their workaround)."""
    if not options.any():
        return text
    out = text
    if options.action_tools and not options.workaround:
        out = _action_tools(out)
    if options.copies > 1:
        out = (
            _copies_workaround(out, options.copies)
            if options.workaround
            else _copies(out, options.copies)
        )
    if options.hand_over and not options.workaround:
        out = RACK_LINE.sub(lambda m: f"{m.group(0)}\n  hand-over: true", out, count=1)
    if options.sites and not options.workaround:
        out = _sites(out, options.travel)
    if options.stay_off and not options.workaround:
        out = _stay_off(out, options.stay_off)
    if options.storage and not options.workaround:
        out = _storage(out, options.storage)
    return _header(out, options)


def _stay_off(text: str, count: int) -> str:
    """Mark the first `count` thermal blankets `put-back: false` (bagged and left off)."""
    left = [count]

    def mark(found: re.Match[str]) -> str:
        if found.group("family") != "blanket" or left[0] == 0:
            return found.group(0)
        left[0] -= 1
        return found.group(0)[:-1] + ", put-back: false}"

    return UNIT_LINE.sub(mark, text)


def _storage(text: str, capacity: int) -> str:
    """Give each stow place room for `capacity` parts besides the spares kept there (R13:
    spares occupy their place from tick 0, so a smaller room would be an error)."""
    places = sorted(set(STOW_PLACE.findall(text)))
    spares = LOCATION.findall(text)
    rooms = ", ".join(f"{p}: {capacity + spares.count(p)}" for p in places)
    return text.rstrip("\n") + f"\n\nstorage: {{{rooms}}}\n"


def _header(text: str, options: RealOptions) -> str:
    said = [
        *(["sites and travel"] if options.sites else []),
        *([f"{options.copies} copies of each tool"] if options.copies > 1 else []),
        *(["doors with their own tool"] if options.action_tools else []),
        *(["hand-over"] if options.hand_over else []),
        *([f"{options.stay_off} blanket(s) left off"] if options.stay_off else []),
        *([f"stow places of {options.storage} parts"] if options.storage else []),
    ]
    how = "written without them (the workaround)" if options.workaround else "with"
    return f"# Real jobs: {', '.join(said)}; {how}.\n{text}"


def _tools(text: str) -> list[str]:
    found = TOOLS_LINE.search(text)
    return (
        [] if found is None else [t.strip() for t in found.group("tools").split(",") if t.strip()]
    )


def _copies(text: str, copies: int) -> str:
    tools = ", ".join(f"{{{t}: {copies}}}" for t in _tools(text))
    return TOOLS_LINE.sub(f"  tools: [{tools}]", text, count=1)


def _family_tools(text: str) -> dict[str, str]:
    """Return each family's `tool`, from the families section."""
    out: dict[str, str] = {}
    family = None
    for line in text.splitlines():
        head = re.match(r"^  (\S+):$", line)
        if head:
            family = head.group(1)
        tool = re.match(r"^    tool: (\S+)$", line)
        if tool and family is not None:
            out[family] = tool.group(1)
    return out


def _copies_workaround(text: str, copies: int) -> str:
    """One tool name per copy (`screwdriver`, `screwdriver-2`), the parts dealt out in turn."""
    tools = _tools(text)
    names = [t if i == 0 else f"{t}-{i + 1}" for t in tools for i in range(copies)]
    out = TOOLS_LINE.sub(f"  tools: [{', '.join(names)}]", text, count=1)
    family_tool = _family_tools(text)
    count: dict[str, int] = {}

    def deal(match: re.Match[str]) -> str:
        tool = family_tool.get(match.group("family"), "")
        if tool not in tools or "tool:" in match.group("rest"):
            return match.group(0)
        n = count.get(tool, 0)
        count[tool] = n + 1
        if n % copies == 0:
            return match.group(0)
        copy = f"{tool}-{n % copies + 1}"
        return match.group(0).replace(
            f"{{family: {match.group('family')}",
            f"{{family: {match.group('family')}, tool: {copy}",
            1,
        )

    return UNIT_LINE.sub(deal, out)


def _action_tools(text: str) -> str:
    """The door's open and close need a tool of the robot (its latches), its other actions not."""
    tools = _tools(text)
    if not tools:
        return text
    tool = "hex-key" if "hex-key" in tools else tools[-1]
    out, family = [], None
    for line in text.splitlines(keepends=True):
        head = re.match(r"^  (\S+):$", line)
        if head:
            family = head.group(1)
        entry = re.match(r"^(      (?:detach|attach): \[[^,\]]+, [^,\]]+)\]$", line.rstrip("\n"))
        if family == "door" and entry:
            line = f"{entry.group(1)}, {tool}]\n"
        out.append(line)
    return "".join(out)


def _sites(text: str, travel: int) -> str:
    """Each bay's units a site, the core's another, the stores one, home and the rack one."""
    sites: dict[str, list[str]] = {}
    site = None
    section = None
    for line in text.splitlines():
        if re.match(r"^\S", line):
            section = line.split(":")[0]
        if section != "units":
            continue
        bay = re.match(r"^  # bay (\S+)", line)
        if bay:
            site = f"bay-{bay.group(1)}"
        elif re.match(r"^  # ", line):
            site = "core"
        unit = UNIT_LINE.match(line)
        if unit and site is not None:
            sites.setdefault(site, []).append(unit.group("name"))
    stores = sorted({m.group("place") for m in PLACE.finditer(text)} - {"freespace"})
    rack = RACK_LINE.search(text)
    sites["stores"] = stores
    sites["base"] = ["home", *([rack.group("rack")] if rack else [])]
    block = "sites:\n" + "".join(
        f"  {name}: [{', '.join(places)}]\n" for name, places in sites.items()
    )
    block += f"travel:\n  - [base, stores, {max(1, travel // 2)}]\n"
    found = DURATIONS_LINE.search(text)
    if found is None:
        return text.rstrip("\n") + f"\n\n{block}durations: {{travel: {travel}}}\n"
    body = found.group("body")
    return DURATIONS_LINE.sub(f"{block}durations: {{{body}, travel: {travel}}}", text, count=1)
