"""Tiny models and hand-made plans: for each rule a valid plan and a variant that breaks it.

The models are built directly from the dataclasses of `rplanes.model`, not
from YAML, so that any engineer can test against them. Each `RuleCase` pairs
a plan valid under docs/reference.md with a minimal variant that breaks its
`rule` and, as far as we could make it, no other; the checker and the ASP
encodings must both accept every `good` plan and reject every `bad` one.

- `PANEL`: screw1 (screwdriver) comes before door1 (bare, swings open),
  which comes before box1 and box2; a spare new-box waits in the rack.
- `BAY`: cover1 (bare, right arm only) comes before cable1 (bare, left arm
  first), which is plugged into sensor and radio; a spare new-cable, with
  its own plug verb `clip-in`, waits at the tool rack.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

from rplanes.model import (
    FIX,
    SEED_SCRIPTS,
    ActionEntry,
    Goal,
    Model,
    Robot,
    Spare,
    Unit,
)
from rplanes.plan import Plan, Step

RIGHT, LEFT = "right-arm", "left-arm"
BOTH = (RIGHT, LEFT)
NULL_1, NULL_2, SCREWDRIVER = "null-tool-1", "null-tool-2", "screwdriver"
RACK = "toolbox"  # the tool rack; "tool-box" is where parts are stowed


def _entries(table: Mapping[str, tuple[str, str]]) -> dict[str, ActionEntry]:
    return {action: ActionEntry(verb, where) for action, (verb, where) in table.items()}


def robot() -> Robot:
    """Return the seed's robot: two arms, their bare tools and one screwdriver."""
    return Robot(
        arms=BOTH, bare={RIGHT: NULL_1, LEFT: NULL_2}, tools=(SCREWDRIVER,), tool_rack=RACK
    )


SCREW = _entries(
    {
        "detach": ("unscrew", "outset"),
        "remove": ("unscrew", "outset"),
        "stow": ("slide-in", "tool-box"),
        "unstow": ("slide-out", "freespace"),
        "attach": ("screw", "inset"),
        "replace": ("screw", "inset"),
        "adjust-in": ("tighten", "inset"),
        "adjust-out": ("loosen", "outset"),
    }
)
DOOR = _entries({"detach": ("open", "swung-open"), "attach": ("close", "shut")})
BOX = _entries(
    {
        "detach": ("pull-out", "outset"),
        "remove": ("pull-out", "outset"),
        "stow": ("slide-in", "tool-box"),
        "unstow": ("slide-out", "freespace"),
        "attach": ("push-in", "satellite"),
        "replace": ("push-in", "satellite"),
        "adjust-in": ("push", "inset"),
        "adjust-out": ("pull", "outset"),
    }
)
CABLE = _entries(
    {
        "detach": ("detach", "freespace"),
        "remove": ("detach", "freespace"),
        "stow": ("fold", "tool-box"),
        "unstow": ("unfold", "freespace"),
        "attach": ("route", "satellite"),
        "replace": ("route", "satellite"),
    }
)
COVER = _entries(
    {
        "detach": ("unlatch", "open"),
        "stow": ("slide-in", "tool-box"),
        "unstow": ("slide-out", "freespace"),
        "attach": ("latch", "closed"),
    }
)


def _box(name: str, family: str = "box") -> Unit:
    return Unit(name=name, family=family, tool="bare", arms=BOTH, actions=BOX)


PANEL = Model(
    name="panel",
    path="tests/schedules.py",
    robot=robot(),
    scripts=dict(SEED_SCRIPTS),  # as the loader gives every model
    units={
        "screw1": Unit("screw1", "screw", SCREWDRIVER, BOTH, SCREW, comes_before=("door1",)),
        "door1": Unit(
            "door1",
            "door",
            "bare",
            BOTH,
            DOOR,
            dismantle=("detach",),
            reassemble=("attach",),
            comes_before=("box1", "box2"),
        ),
        "box1": _box("box1"),
        "box2": _box("box2"),
    },
    spares={"new-box": Spare("new-box", "box", "bare", BOTH, BOX, location="rack")},
)
PANEL_SLOW = replace(PANEL, durations={"unscrew": 2})  # R1 needs a step longer than a tick

BAY = Model(
    name="bay",
    path="tests/schedules.py",
    robot=robot(),
    scripts=dict(SEED_SCRIPTS),  # as the loader gives every model
    units={
        "cover1": Unit("cover1", "cover", "bare", (RIGHT,), COVER, comes_before=("cable1",)),
        "cable1": Unit(
            "cable1",
            "cable",
            "bare",
            (LEFT, RIGHT),
            CABLE,
            unplug="unplug",
            plug="plug-in",
            connects=("sensor", "radio"),
        ),
        "sensor": _box("sensor", "device"),
        "radio": _box("radio", "device"),
    },
    spares={
        "new-cable": Spare(
            "new-cable",
            "cable",
            "bare",
            (LEFT, RIGHT),
            CABLE,
            unplug="unclip",
            plug="clip-in",
            location=RACK,
        )
    },
)

SWAP_BOX = (Goal("swap", "box1", "new-box"),)
STOW_SCREW = (Goal("stow", "screw1"),)
ADJUST_SCREW_AND_BOX = (Goal("adjust-in", "screw1"), Goal("adjust-in", "box1"))
ADJUST_BOTH_BOXES = (Goal("adjust-in", "box1"), Goal("adjust-in", "box2"))
STOW_CABLE = (Goal("stow", "cable1"),)
SWAP_CABLE = (Goal("swap", "cable1", "new-cable"),)


class Build:
    """Make the steps of a hand-written plan on `model`, with every field and text it implies."""

    def __init__(self, model: Model) -> None:
        self.model = model

    def _step(self, arm: str, start: int, kind: str, place: str, text: str, **extra: str) -> Step:
        end = start + self.model.duration(kind, extra.get("verb"))
        return Step(start, end, arm, kind, place, text.upper(), **extra)

    def move(self, arm: str, start: int, place: str) -> Step:
        """Return a move of `arm` to `place`."""
        return self._step(arm, start, "move", place, f"(MOVE {arm} TO {place})")

    def release(self, arm: str, start: int, tool: str) -> Step:
        """Return a release of `tool` at the tool rack."""
        rack = self.model.robot.tool_rack
        return self._step(arm, start, "release", rack, f"(REPLACE {tool})", tool=tool)

    def acquire(self, arm: str, start: int, tool: str) -> Step:
        """Return an acquire of `tool` at the tool rack."""
        rack = self.model.robot.tool_rack
        return self._step(arm, start, "acquire", rack, f"(ACQUIRE {tool})", tool=tool)

    def act(self, arm: str, start: int, part: str, action: str, place: str = "") -> Step:
        """Return an act; `place` defaults to where a unit (not a replacement) does it."""
        entry = self.model.part(part).actions[action]
        if action == "stow":
            text = f"({entry.verb} {part} IN {entry.where})"
        elif action in FIX or action.startswith("adjust-"):
            text = f"({entry.verb} {part} TO {entry.where})"
        else:
            text = f"({entry.verb} {part})"
        where = place or self._act_place(part, action)
        return self._step(arm, start, "act", where, text, unit=part, action=action, verb=entry.verb)

    def _act_place(self, part: str, action: str) -> str:
        found = self.model.part(part)
        if action == "stow":
            return found.actions["stow"].where
        if action == "unstow":
            return found.location if isinstance(found, Spare) else found.actions["stow"].where
        return part

    def unplug(self, arm: str, start: int, part: str, place: str) -> Step:
        """Return the unplug of `part` at its connection `place`."""
        verb = self.model.part(part).unplug or ""
        return self._step(arm, start, "unplug", place, f"({verb} {part})", unit=part, verb=verb)

    def plug(self, arm: str, start: int, part: str, place: str) -> Step:
        """Return the plug of `part` at connection `place`, with its own plug verb."""
        verb = self.model.part(part).plug or ""
        return self._step(arm, start, "plug", place, f"({verb} {part})", unit=part, verb=verb)


def make_plan(model: Model, goals: Sequence[Goal], steps: Iterable[Step]) -> Plan:
    """Return a plan for `goals` on `model` with its makespan worked out."""
    return Plan(object=model.name, goals=list(goals), steps=list(steps))


def edited(plan: Plan, drop: Iterable[Step] = (), add: Iterable[Step] = ()) -> Plan:
    """Return a copy of `plan` without the `drop` steps and with the `add` ones."""
    steps = list(plan.steps)
    for step in drop:
        steps.remove(step)  # a ValueError here means the case names a step the plan lacks
    return Plan(object=plan.object, goals=list(plan.goals), steps=steps + list(add))


def stow_screw(model: Model = PANEL) -> Plan:
    """Return the stow of screw1 by the right arm, fetching the screwdriver first (7 steps)."""
    b = Build(model)
    remove = b.act(RIGHT, 4, "screw1", "remove")
    steps = [
        b.move(RIGHT, 0, RACK),
        b.release(RIGHT, 1, NULL_1),
        b.acquire(RIGHT, 2, SCREWDRIVER),
        b.move(RIGHT, 3, "screw1"),
        remove,
        b.move(RIGHT, remove.end, "tool-box"),
        b.act(RIGHT, remove.end + 1, "screw1", "stow"),
    ]
    return make_plan(model, STOW_SCREW, steps)


def swap_box(unstow_screw_at: int = 8) -> Plan:
    """Return the swap of box1 for new-box: right arm on screw1, left arm on the rest (22 steps)."""
    b = Build(PANEL)
    right = [
        b.move(RIGHT, 0, RACK),
        b.release(RIGHT, 1, NULL_1),
        b.acquire(RIGHT, 2, SCREWDRIVER),
        b.move(RIGHT, 3, "screw1"),
        b.act(RIGHT, 4, "screw1", "detach"),
        b.move(RIGHT, 5, "tool-box"),
        b.act(RIGHT, 6, "screw1", "stow"),
        b.act(RIGHT, unstow_screw_at, "screw1", "unstow"),
        b.move(RIGHT, unstow_screw_at + 1, "screw1"),
        b.act(RIGHT, 16, "screw1", "attach"),
    ]
    left = [
        b.move(LEFT, 0, "door1"),
        b.act(LEFT, 5, "door1", "detach"),
        b.move(LEFT, 6, "box1"),
        b.act(LEFT, 7, "box1", "remove"),
        b.move(LEFT, 8, "tool-box"),
        b.act(LEFT, 9, "box1", "stow"),
        b.move(LEFT, 10, "rack"),
        b.act(LEFT, 11, "new-box", "unstow"),
        b.move(LEFT, 12, "box1"),
        b.act(LEFT, 13, "new-box", "replace", place="box1"),
        b.move(LEFT, 14, "door1"),
        b.act(LEFT, 15, "door1", "attach"),
    ]
    return make_plan(PANEL, SWAP_BOX, right + left)


def adjust_screw_and_box() -> Plan:
    """Return adjust-in of screw1 (script first, then its dismantling) and of box1 (17 steps)."""
    b = Build(PANEL)
    right = [
        b.move(RIGHT, 0, RACK),
        b.release(RIGHT, 1, NULL_1),
        b.acquire(RIGHT, 2, SCREWDRIVER),
        b.move(RIGHT, 3, "screw1"),
        b.act(RIGHT, 4, "screw1", "adjust-in"),
        b.act(RIGHT, 5, "screw1", "detach"),
        b.move(RIGHT, 6, "tool-box"),
        b.act(RIGHT, 7, "screw1", "stow"),
        b.act(RIGHT, 8, "screw1", "unstow"),
        b.move(RIGHT, 9, "screw1"),
        b.act(RIGHT, 11, "screw1", "attach"),
    ]
    left = [
        b.move(LEFT, 0, "door1"),
        b.act(LEFT, 6, "door1", "detach"),
        b.move(LEFT, 7, "box1"),
        b.act(LEFT, 8, "box1", "adjust-in"),
        b.move(LEFT, 9, "door1"),
        b.act(LEFT, 10, "door1", "attach"),
    ]
    return make_plan(PANEL, ADJUST_SCREW_AND_BOX, right + left)


def adjust_both_boxes() -> Plan:
    """Return adjust-in of box1 and box2 behind one opening of the shared door1 (18 steps)."""
    b = Build(PANEL)
    right = [
        b.move(RIGHT, 0, RACK),
        b.release(RIGHT, 1, NULL_1),
        b.acquire(RIGHT, 2, SCREWDRIVER),
        b.move(RIGHT, 3, "screw1"),
        b.act(RIGHT, 4, "screw1", "detach"),
        b.move(RIGHT, 5, "tool-box"),
        b.act(RIGHT, 6, "screw1", "stow"),
        b.act(RIGHT, 7, "screw1", "unstow"),
        b.move(RIGHT, 8, "screw1"),
        b.act(RIGHT, 12, "screw1", "attach"),
    ]
    left = [
        b.move(LEFT, 0, "door1"),
        b.act(LEFT, 5, "door1", "detach"),
        b.move(LEFT, 6, "box1"),
        b.act(LEFT, 7, "box1", "adjust-in"),
        b.move(LEFT, 8, "box2"),
        b.act(LEFT, 9, "box2", "adjust-in"),
        b.move(LEFT, 10, "door1"),
        b.act(LEFT, 11, "door1", "attach"),
    ]
    return make_plan(PANEL, ADJUST_BOTH_BOXES, right + left)


def _cover_out(b: Build, arm: str = RIGHT) -> list[Step]:
    return [
        b.move(arm, 0, "cover1"),
        b.act(arm, 1, "cover1", "detach"),
        b.move(arm, 2, "tool-box"),
        b.act(arm, 3, "cover1", "stow"),
    ]


def _cover_back(b: Build, unstow: int, attach: int, arm: str = RIGHT) -> list[Step]:
    return [
        b.act(arm, unstow, "cover1", "unstow"),
        b.move(arm, unstow + 1, "cover1"),
        b.act(arm, attach, "cover1", "attach"),
    ]


def stow_cable(cover_arm: str = RIGHT, cable_arm: str = LEFT) -> Plan:
    """Return the stow of cable1, one arm on cover1 and the other on the cable (15 steps)."""
    b = Build(BAY)
    cable = [
        b.move(cable_arm, 0, "sensor"),
        b.unplug(cable_arm, 2, "cable1", "sensor"),
        b.move(cable_arm, 3, "radio"),
        b.unplug(cable_arm, 4, "cable1", "radio"),
        b.move(cable_arm, 5, "cable1"),
        b.act(cable_arm, 6, "cable1", "remove"),
        b.move(cable_arm, 7, "tool-box"),
        b.act(cable_arm, 8, "cable1", "stow"),
    ]
    cover = _cover_out(b, cover_arm) + _cover_back(b, 4, 7, cover_arm)
    return make_plan(BAY, STOW_CABLE, cover + cable)


def stow_cable_serial() -> Plan:
    """Return the stow of cable1 with one primitive at a time in the whole robot (15 steps)."""
    b = Build(BAY)
    left = [
        b.move(LEFT, 4, "sensor"),
        b.unplug(LEFT, 5, "cable1", "sensor"),
        b.move(LEFT, 6, "radio"),
        b.unplug(LEFT, 7, "cable1", "radio"),
        b.move(LEFT, 8, "cable1"),
        b.act(LEFT, 9, "cable1", "remove"),
        b.move(LEFT, 10, "tool-box"),
        b.act(LEFT, 11, "cable1", "stow"),
    ]
    return make_plan(BAY, STOW_CABLE, _cover_out(b) + left + _cover_back(b, 12, 14))


def stow_cable_shared(right_unplugs_at: int = 6) -> Plan:
    """Return the stow of cable1 with the right arm doing the unplug at radio (16 steps)."""
    b = Build(BAY)
    right = [
        b.move(RIGHT, 4, "radio"),
        b.unplug(RIGHT, right_unplugs_at, "cable1", "radio"),
        b.move(RIGHT, 7, "tool-box"),
    ]
    left = [
        b.move(LEFT, 0, "sensor"),
        b.unplug(LEFT, 5, "cable1", "sensor"),
        b.move(LEFT, 6, "cable1"),
        b.act(LEFT, 7, "cable1", "remove"),
        b.move(LEFT, 8, "tool-box"),
        b.act(LEFT, 9, "cable1", "stow"),
    ]
    steps = _cover_out(b) + right + left + _cover_back(b, 8, 10)
    return make_plan(BAY, STOW_CABLE, steps)


def swap_cable() -> Plan:
    """Return the swap of cable1 for new-cable, which plugs in where cable1 was (23 steps)."""
    b = Build(BAY)
    left = [
        b.move(LEFT, 0, "sensor"),
        b.unplug(LEFT, 2, "cable1", "sensor"),
        b.move(LEFT, 3, "radio"),
        b.unplug(LEFT, 4, "cable1", "radio"),
        b.move(LEFT, 5, "cable1"),
        b.act(LEFT, 6, "cable1", "remove"),
        b.move(LEFT, 7, "tool-box"),
        b.act(LEFT, 8, "cable1", "stow"),
        b.move(LEFT, 9, RACK),
        b.act(LEFT, 10, "new-cable", "unstow"),
        b.move(LEFT, 11, "cable1"),
        b.act(LEFT, 12, "new-cable", "replace", place="cable1"),
        b.move(LEFT, 13, "sensor"),
        b.plug(LEFT, 14, "new-cable", "sensor"),
        b.move(LEFT, 15, "radio"),
        b.plug(LEFT, 16, "new-cable", "radio"),
    ]
    return make_plan(BAY, SWAP_CABLE, _cover_out(b) + left + _cover_back(b, 14, 17))


@dataclass(frozen=True)
class RuleCase:
    """A valid plan and a variant of it that breaks `rule`, in the given modes."""

    name: str
    rule: str
    model: Model
    goals: tuple[Goal, ...]
    good: Plan
    bad: Plan
    serial: bool = False
    first_choice: bool = False


def _arm_overlap() -> RuleCase:
    """The right arm leaves while its two-tick unscrew still runs."""
    b = Build(PANEL_SLOW)
    good = stow_screw(PANEL_SLOW)
    late = [s for s in good.steps if s.start >= 6]
    early = [b.move(RIGHT, 5, "tool-box"), b.act(RIGHT, 6, "screw1", "stow")]
    return RuleCase("arm-overlap", "R1", PANEL_SLOW, STOW_SCREW, good, edited(good, late, early))


def _wrong_tool() -> RuleCase:
    """The right arm unscrews with its bare gripper, never fetching the screwdriver."""
    b = Build(PANEL)
    bad = make_plan(
        PANEL,
        STOW_SCREW,
        [
            b.move(RIGHT, 0, "screw1"),
            b.act(RIGHT, 1, "screw1", "remove"),
            b.move(RIGHT, 2, "tool-box"),
            b.act(RIGHT, 3, "screw1", "stow"),
        ],
    )
    return RuleCase("wrong-tool", "R2", PANEL, STOW_SCREW, stow_screw(), bad)


def _foreign_bare_tool() -> RuleCase:
    """The left arm takes null-tool-1, the right arm's bare tool, from the rack."""
    b = Build(PANEL)
    good = stow_screw()
    extra = [b.move(LEFT, 0, RACK), b.release(LEFT, 3, NULL_2), b.acquire(LEFT, 4, NULL_1)]
    return RuleCase("foreign-bare-tool", "R2", PANEL, STOW_SCREW, good, edited(good, add=extra))


def _move_between_tools() -> RuleCase:
    """The right arm leaves the rack between releasing its gripper and taking the screwdriver."""
    b = Build(PANEL)
    bad = make_plan(
        PANEL,
        STOW_SCREW,
        [
            b.move(RIGHT, 0, RACK),
            b.release(RIGHT, 1, NULL_1),
            b.move(RIGHT, 2, "screw1"),
            b.move(RIGHT, 3, RACK),
            b.acquire(RIGHT, 4, SCREWDRIVER),
            b.move(RIGHT, 5, "screw1"),
            b.act(RIGHT, 6, "screw1", "remove"),
            b.move(RIGHT, 7, "tool-box"),
            b.act(RIGHT, 8, "screw1", "stow"),
        ],
    )
    return RuleCase("move-between-tools", "R2", PANEL, STOW_SCREW, stow_screw(), bad)


def _act_away() -> RuleCase:
    """The right arm stows screw1 in the tool-box without going there."""
    b = Build(PANEL)
    good = stow_screw()
    late = [s for s in good.steps if s.start >= 5]
    bad = edited(good, late, [b.act(RIGHT, 5, "screw1", "stow")])
    return RuleCase("act-away-from-arm", "R3", PANEL, STOW_SCREW, good, bad)


def _crowded() -> RuleCase:
    """The right arm takes screw1 out of the tool-box while the left arm stows box1 there."""
    return RuleCase("crowded-tool-box", "R4", PANEL, SWAP_BOX, swap_box(8), swap_box(9))


def _door_too_soon() -> RuleCase:
    """The left arm opens door1 while screw1 is still being unscrewed."""
    b = Build(PANEL)
    good = swap_box()
    opening = b.act(LEFT, 5, "door1", "detach")
    bad = edited(good, [opening], [b.act(LEFT, 4, "door1", "detach")])
    return RuleCase("door-before-screw", "R5", PANEL, SWAP_BOX, good, bad)


def _script_late() -> RuleCase:
    """The right arm adjusts screw1 after its reassembly, not before its dismantling."""
    b = Build(PANEL)
    good = adjust_screw_and_box()
    adjust = b.act(RIGHT, 4, "screw1", "adjust-in")
    bad = edited(good, [adjust], [b.act(RIGHT, 12, "screw1", "adjust-in")])
    return RuleCase("script-out-of-order", "R6", PANEL, ADJUST_SCREW_AND_BOX, good, bad)


def _same_part_overlap() -> RuleCase:
    """Both arms unplug cable1 at once, at its two ends."""
    good, bad = stow_cable_shared(6), stow_cable_shared(5)
    return RuleCase("same-part-overlap", "R6", BAY, STOW_CABLE, good, bad)


def _put_by_other_arm() -> RuleCase:
    """The right arm folds away cable1 that the left arm took out."""
    b = Build(BAY)
    left = [
        b.move(LEFT, 0, "sensor"),
        b.unplug(LEFT, 2, "cable1", "sensor"),
        b.move(LEFT, 3, "radio"),
        b.unplug(LEFT, 4, "cable1", "radio"),
        b.move(LEFT, 5, "cable1"),
        b.act(LEFT, 6, "cable1", "remove"),
    ]
    fold = [b.act(RIGHT, 7, "cable1", "stow")]
    steps = _cover_out(b) + left + fold + _cover_back(b, 8, 10)
    bad = make_plan(BAY, STOW_CABLE, steps)
    return RuleCase("put-by-other-arm", "R7", BAY, STOW_CABLE, stow_cable(), bad)


def _tools_while_carrying() -> RuleCase:
    """The right arm changes tools while it carries screw1 back."""
    b = Build(PANEL)
    good = swap_box()
    carry = b.move(RIGHT, 9, "screw1")
    detour = [
        b.move(RIGHT, 9, RACK),
        b.release(RIGHT, 10, SCREWDRIVER),
        b.acquire(RIGHT, 11, SCREWDRIVER),
        b.move(RIGHT, 12, "screw1"),
    ]
    bad = edited(good, [carry], detour)
    return RuleCase("tool-change-while-carrying", "R7", PANEL, SWAP_BOX, good, bad)


def _unplug_stowed() -> RuleCase:
    """The left arm unplugs cable1 at radio after it has folded the cable away."""
    b = Build(BAY)
    left = [
        b.move(LEFT, 0, "sensor"),
        b.unplug(LEFT, 2, "cable1", "sensor"),
        b.move(LEFT, 3, "cable1"),
        b.act(LEFT, 4, "cable1", "remove"),
        b.move(LEFT, 5, "tool-box"),
        b.act(LEFT, 6, "cable1", "stow"),
        b.move(LEFT, 7, "radio"),
        b.unplug(LEFT, 8, "cable1", "radio"),
    ]
    bad = make_plan(BAY, STOW_CABLE, _cover_out(b) + left + _cover_back(b, 4, 9))
    return RuleCase("unplug-after-remove", "R8", BAY, STOW_CABLE, stow_cable(), bad)


def _arm_not_allowed() -> RuleCase:
    """The arms trade work, so the left arm handles cover1, which only the right arm may."""
    good, bad = stow_cable(), stow_cable(cover_arm=LEFT, cable_arm=RIGHT)
    return RuleCase("arm-not-allowed", "R9", BAY, STOW_CABLE, good, bad)


def _door_left_open() -> RuleCase:
    """The left arm never closes door1 again."""
    good = swap_box()
    close = Build(PANEL).act(LEFT, 15, "door1", "attach")
    return RuleCase("door-left-open", "R10", PANEL, SWAP_BOX, good, edited(good, [close]))


def _needless_touch() -> RuleCase:
    """The left arm opens door1, which stowing screw1 does not need."""
    b = Build(PANEL)
    good = stow_screw()
    extra = [b.move(LEFT, 0, "door1"), b.act(LEFT, 5, "door1", "detach")]
    return RuleCase("needless-touch", "R10", PANEL, STOW_SCREW, good, edited(good, add=extra))


def _parallel_in_serial() -> RuleCase:
    """Both arms work at once, which serial mode forbids."""
    good, bad = stow_cable_serial(), stow_cable()
    return RuleCase("parallel-arms", "serial", BAY, STOW_CABLE, good, bad, serial=True)


def _second_choice() -> RuleCase:
    """The right arm unplugs cable1, whose first choice is the left arm."""
    good, bad = stow_cable(), stow_cable_shared(6)
    return RuleCase("second-arm", "first-choice", BAY, STOW_CABLE, good, bad, first_choice=True)


RULE_CASES: tuple[RuleCase, ...] = (
    _arm_overlap(),
    _wrong_tool(),
    _foreign_bare_tool(),
    _move_between_tools(),
    _act_away(),
    _crowded(),
    _door_too_soon(),
    _script_late(),
    _same_part_overlap(),
    _put_by_other_arm(),
    _tools_while_carrying(),
    _unplug_stowed(),
    _arm_not_allowed(),
    _door_left_open(),
    _needless_touch(),
    _parallel_in_serial(),
    _second_choice(),
)
