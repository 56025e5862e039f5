"""asp/deadline.lp in isolation: one grounding asked a horizon below its last tick.

The bisecting formulation grounds every tick up to the quick plan's makespan
and then assumes `query(h)` for smaller h; deadline.lp must then keep every
tick from h on empty, and leave the ticks before h alone.
"""

from __future__ import annotations

import clingo
from clingo import Function, Number

from rplanes.ground.encodings import DEADLINE_FILES, encoding_paths

# What the other encodings would supply: the horizon external (endstate.lp) and
# an arm that may run job j at any tick (schedule.lp).
STUB = """
#external query(t).
{ run(a,j,t) }.
"""


def answers(ticks: int, horizon: int | None) -> list[list[str]]:
    ctl = clingo.Control(["--warn=none", "0"])
    for path in encoding_paths(DEADLINE_FILES):
        ctl.load(path)
    ctl.add("step", ["t"], STUB)
    ctl.ground([("base", [])] + [("step", [Number(t)]) for t in range(ticks)])
    if horizon is not None:
        ctl.assign_external(Function("query", [Number(horizon)]), True)
    out: list[list[str]] = []
    ctl.solve(on_model=lambda m: out.append(sorted(str(s) for s in m.symbols(atoms=True))))
    return sorted(out)


def test_ticks_from_the_horizon_on_are_past_and_empty() -> None:
    found = answers(5, horizon=3)
    # ticks 0..2 are free: 8 answers; tick 3 and 4 never run
    assert len(found) == 8
    for atoms in found:
        assert [a for a in atoms if a.startswith("past")] == ["past(3)", "past(4)"]
        assert not any(a in atoms for a in ("run(a,j,3)", "run(a,j,4)"))
    assert ["past(3)", "past(4)", "query(3)", "run(a,j,0)", "run(a,j,1)", "run(a,j,2)"] in found


def test_without_a_horizon_nothing_is_past() -> None:
    found = answers(3, horizon=None)
    assert len(found) == 8
    assert not any(a.startswith("past") for atoms in found for a in atoms)
