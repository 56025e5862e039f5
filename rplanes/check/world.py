"""Replay a plan tick by tick against the world, for the rules that depend on its state.

Conditions are checked when a step starts and effects happen when it ends;
at one tick every end comes before every start (docs/reference.md, Primitives).
This covers R2 (tools held and in the rack), R3 (where each arm is), the
status half of R6 and the attached half of R8, and that an inspect finds its
part plugged everywhere (R8); unplugs and plugs change no status, so which
connections end plugged is left to the job count (R10).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rplanes.check.core import Context, Violation, at
from rplanes.check.jobs import ATTACHED, LEAVES, NEEDS, STOWED
from rplanes.model import HOME, Model
from rplanes.plan import Step


@dataclass
class World:
    """The state of the robot and the parts at one moment of the replay."""

    place: dict[str, str | None]  # arm -> place, None while it moves
    held: dict[str, str | None]  # arm -> tool, None between a release and an acquire
    rack: dict[str, int]  # tools in the tool rack -> how many copies of each
    status: dict[str, str]
    stored_at: dict[str, str]
    plugged: set[tuple[str, str]] = field(default_factory=set)  # (part, connection place)
    found: list[Violation] = field(default_factory=list)


def start_world(ctx: Context) -> World:
    """Return the world as the start state says, with defaults for what it leaves out."""
    model, start = ctx.model, ctx.start
    robot = model.robot
    held = {arm: start.arm_tool.get(arm, robot.bare.get(arm)) for arm in robot.arms}
    status = {name: ATTACHED for name in model.units}
    status.update({name: STOWED for name in model.spares})
    status.update(start.status)
    stored_at = {name: spare.location for name, spare in model.spares.items()}
    stored_at.update(start.stored_at)
    return World(
        place={arm: start.arm_place.get(arm, HOME) for arm in robot.arms},
        held=held,
        rack=_rack(model, held),
        status=status,
        stored_at={name: where for name, where in stored_at.items() if status.get(name) == STOWED},
        plugged=set(start.plugged),
    )


def _rack(model: Model, held: dict[str, str | None]) -> dict[str, int]:
    """Return the copies of each tool in the rack: all of them but those held (R2)."""
    robot = model.robot
    rack = {tool: robot.copies_of(tool) for tool in [*robot.tools, *robot.bare.values()]}
    for tool in held.values():
        if tool is not None and tool in rack:
            rack[tool] -= 1
    return rack


def replay(ctx: Context) -> list[Violation]:
    """Replay the steps of `ctx` and return what the world forbade."""
    world = simulate(ctx)
    end = max((s.end for s in ctx.steps), default=0)
    for arm, tool in world.held.items():
        if tool is None and arm not in ctx.start.lost:  # a lost arm keeps what it has
            world.found.append(Violation("R2", end, arm, "the plan ends with no tool held"))
    return world.found


def simulate(ctx: Context) -> World:
    """Replay the steps of `ctx` and return the world after the last one ends."""
    world = start_world(ctx)
    events = [(s.start, 1, i) for i, s in enumerate(ctx.steps)]
    events += [(s.end, 0, i) for i, s in enumerate(ctx.steps)]
    for _tick, phase, i in sorted(events):
        step = ctx.steps[i]
        if phase == 0:
            _finish(ctx, world, step)
        else:
            _begin(ctx, world, step)
    return world


def _begin(ctx: Context, world: World, step: Step) -> None:
    if step.kind == "move":
        world.place[step.arm] = None
    elif step.kind in ("release", "acquire"):
        _where(world, step, ctx.model.robot.tool_rack)
        _begin_tool_change(ctx, world, step)
    else:
        _begin_part_step(ctx, world, step)


def _begin_tool_change(ctx: Context, world: World, step: Step) -> None:
    held = world.held[step.arm]
    if step.kind == "release":
        if held is None:
            world.found.append(at("R2", step, "releases a tool but the arm holds none"))
        elif step.tool != held:
            world.found.append(at("R2", step, f"releases {step.tool} but the arm holds {held}"))
        return
    tool = step.tool or ""
    owner = ctx.model.robot.owner_of_bare(tool)
    if held is not None:
        world.found.append(at("R2", step, f"acquires a tool while the arm holds {held}"))
    if owner is not None and owner != step.arm:
        world.found.append(at("R2", step, f"takes {tool}, the bare tool of {owner}"))
    if world.rack.get(tool, 0) < 1:
        copies = ctx.model.robot.copies_of(tool)
        every = f" (all {copies} copies are out)" if copies > 1 else ""
        world.found.append(at("R2", step, f"acquires {tool}, which is not in the rack{every}"))
    else:  # it is out of the rack from the acquire's start
        world.rack[tool] -= 1


def _begin_part_step(ctx: Context, world: World, step: Step) -> None:
    part = step.unit or ""
    if step.kind == "hand-over":
        _begin_hand_over(world, step)
        return
    action = step.action if step.kind == "act" else None
    tool, held = ctx.tool_for(part, step.arm, action), world.held[step.arm]
    if held != tool:
        world.found.append(at("R2", step, f"needs {tool} but the arm holds {held or 'nothing'}"))
    status = world.status.get(part)
    if step.kind == "act":
        action = step.action or ""
        _where(world, step, _act_place(ctx, world, part, action))
        if NEEDS[action] != status:
            found = f"needs {part} {NEEDS[action]}, but it is {status}"
            world.found.append(at("R6", step, found))
        if action == "inspect":
            loose = [
                k for k in ctx.jobs.connections.get(part, ()) if (part, k) not in world.plugged
            ]
            if loose:
                found = f"inspects {part} while it is unplugged at {', '.join(loose)}"
                world.found.append(at("R8", step, found))
        return
    if step.place in ctx.jobs.connections.get(part, ()):
        _where(world, step, step.place)
    else:
        world.found.append(at("R3", step, f"happens at {step.place}, no connection of {part}"))
    if status != ATTACHED:
        world.found.append(at("R8", step, f"needs {part} attached, but it is {status}"))


def _begin_hand_over(world: World, step: Step) -> None:
    """Both arms of a hand-over are at its place (R3, R12); R4 allows them there together."""
    _where(world, step, step.place)
    taker = step.to or ""
    now = world.place.get(taker, step.place)
    if now != step.place:
        found = "moving" if now is None else f"at {now}"
        world.found.append(at("R12", step, f"hands over at {step.place}, but {taker} is {found}"))


def _act_place(ctx: Context, world: World, part: str, action: str) -> str:
    if action == "stow":
        return ctx.model.part(part).actions["stow"].where
    if action == "unstow":
        return world.stored_at.get(part, "nowhere")
    return ctx.jobs.own_place(part)


def _where(world: World, step: Step, place: str) -> None:
    """Check that `step` names `place` and that its arm is there (R3)."""
    if step.place != place:
        world.found.append(at("R3", step, f"names place {step.place}, but happens at {place}"))
    now = world.place[step.arm]
    if now != place:
        found = "moving" if now is None else f"at {now}"
        world.found.append(at("R3", step, f"happens at {place}, but the arm is {found}"))


def _finish(ctx: Context, world: World, step: Step) -> None:
    if step.kind == "move":
        world.place[step.arm] = step.place
    elif step.kind == "release":
        held = world.held[step.arm]
        if held is not None:
            world.rack[held] = world.rack.get(held, 0) + 1
        world.held[step.arm] = None
    elif step.kind == "acquire":
        world.held[step.arm] = step.tool
    elif step.kind == "act":
        _finish_act(ctx, world, step.unit or "", step.action or "")
    elif step.kind == "unplug":
        world.plugged.discard((step.unit or "", step.place or ""))
    elif step.kind == "plug":
        world.plugged.add((step.unit or "", step.place or ""))


def _finish_act(ctx: Context, world: World, part: str, action: str) -> None:
    world.status[part] = LEAVES[action]
    if action == "stow":
        world.stored_at[part] = ctx.model.part(part).actions["stow"].where
    elif action == "unstow":
        world.stored_at.pop(part, None)
