"""The rules of real jobs that compare steps over time: spares held down (R14), storage (R13).

R14: a spare's unstow happens only while every unit that holds it down, and
every unit before one, is out of the way (not attached), as R5 says of the acts
at a unit's place. R13: a part occupies its storage place from the start of its
stow to the end of the unstow that takes it out again; a part stored there at
the start, from tick 0; no tick sees more parts in a place than its capacity.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from rplanes.check.core import Context, Violation, at
from rplanes.check.rules import free_spans
from rplanes.model import Model, StartState
from rplanes.plan import Step

OPEN = 10**9  # an occupation that no unstow ends


def restraints(ctx: Context) -> Iterator[Violation]:
    """Find unstows of a spare while a unit that holds it down is attached (R14)."""
    for step in ctx.steps:
        if step.kind != "act" or step.action != "unstow" or step.unit not in ctx.model.spares:
            continue
        for holder in sorted(ctx.model.holders(step.unit or "")):
            spans = free_spans(ctx, holder)
            if not any(a <= step.start and (b is None or step.end <= b) for a, b in spans):
                yield at("R14", step, f"unstows {step.unit} while {holder} holds it down")


def occupations(
    model: Model, start: StartState, steps: Sequence[Step]
) -> list[tuple[str, str, int, int, Step | None]]:
    """Return (place, part, from, until, the stow or None) of every part in a storage place
    that has a capacity; `until` is OPEN when nothing takes it out again."""
    found: list[tuple[str, str, int, int, Step | None]] = []
    ordered = sorted(steps, key=lambda s: (s.start, s.arm))
    for part in [*model.units, *model.spares]:
        acts = [s for s in ordered if s.kind == "act" and s.unit == part]
        stowed = start.status.get(part) == "stowed"
        place, since, stow = start.stored_at.get(part) if stowed else None, 0, None
        for step in acts:
            if step.action == "stow":
                place, since, stow = step.place, step.start, step
            elif step.action == "unstow" and place is not None:
                if place in model.storage:
                    found.append((place, part, since, step.end, stow))
                place = None
        if place is not None and place in model.storage:
            found.append((place, part, since, OPEN, stow))
    return found


def storage(ctx: Context) -> Iterator[Violation]:
    """Find ticks at which more parts occupy a storage place than its capacity (R13)."""
    return overfilled(ctx.model, ctx.start, ctx.steps)


def overfilled(model: Model, start: StartState, steps: Sequence[Step]) -> Iterator[Violation]:
    """Find ticks at which `steps` put more parts in a storage place than its capacity (R13)."""
    spans = occupations(model, start, steps)
    for place, capacity in sorted(model.storage.items()):
        here = [s for s in spans if s[0] == place]
        for _, part, since, _, stow in here:
            inside = [other for _, other, a, b, _ in here if a <= since < b]
            if len(inside) > capacity:
                others = ", ".join(sorted(o for o in inside if o != part))
                found = (
                    f"puts {part} into {place}, which holds {capacity}, while {others} are there"
                )
                if stow is not None:
                    yield at("R13", stow, found)
                else:
                    yield Violation("R13", 0, None, f"{place} holds {capacity}: {found}")
