"""asp/travel.lp, asp/handing.lp and what moves.lp, tools.lp, carrying.lp and
handover.lp make of them, on tiny hand-written facts (tests/asp_util.py).

The robot of tests/test_encoding_schedule.py: arms `r` (first) and `l`, bare
tools `n1` and `n2`, a shared tool `sd` at `rack`; parts `y` (bare, left arm
first) and `x` (needs `sd`, right arm first). Each rejection is shown next to
the smallest change that is accepted.
"""

from __future__ import annotations

from asp_util import FIX_STARTS, Answer, expect_atoms, solve_one

from rplanes.ground.encodings import SCHEDULE_FILES

FILES = ("resources.lp", "travel.lp", "handing.lp", *SCHEDULE_FILES)

WORLD = """
arm(r,1). arm(l,2). bare_tool(r,n1). bare_tool(l,n2). tool(sd). tool_rack(rack).
init_at(r,home). init_holds(r,n1). init_holds(l,n2).
part_bare(y). may_act(y,l,1). may_act(y,r,2).
part_tool(x,sd). may_act(x,r,1). may_act(x,l,2).
part_tool(w,sd). may_act(w,l,1). may_act(w,r,2).
"""


def step(name: str, part: str, place: str) -> str:
    return (
        f"step({name}). step_part({name},{part}). step_kind({name},act). "
        f'step_verb({name},"do"). where({name},{place}).\n'
    )


def run(
    facts: str,
    starts: str,
    horizon: int,
    left_at: str = "p",
    consts: dict[str, int] | None = None,
) -> Answer | None:
    fixed = "".join(f"fixed({s.strip()}).\n" for s in starts.split(";") if s.strip())
    return solve_one(
        FILES,
        WORLD + facts + fixed + f"init_at(l,{left_at}).\n",
        step_program=FIX_STARTS,
        consts=consts,
        horizon=horizon,
    )


def accepts(facts: str, starts: str, horizon: int, left_at: str = "p") -> bool:
    return run(facts, starts, horizon, left_at) is not None


# travel.lp alone


def test_sites_and_travel_give_each_pair_of_sites_its_ticks() -> None:
    facts = """
    place_of(j1,a). place_of(j2,b). place_of(j3,c). init_at(r,home). move_ticks(1).
    in_site(a,s). in_site(b,s). travel(c,s,3).
    """
    expect_atoms(
        facts,
        "site_of",
        "gap",
        "travel_ticks",
        "varied",
        "shortest_move",
        files=("travel.lp",),
        equal=[
            "site_of(a,s)",
            "site_of(b,s)",
            "site_of(c,c)",  # a place in no site is a site of its own
            "site_of(home,home)",
            "gap(c,s,3)",  # either order
            "gap(s,c,3)",
            "travel_ticks(1)",  # no durations.travel: a move's ticks
            "varied",
            "shortest_move(1)",
        ],
    )


def test_durations_travel_is_the_default_between_sites_and_may_be_shortest() -> None:
    facts = "place_of(j1,a). move_ticks(2). kind_duration(travel,1)."
    expect_atoms(
        facts,
        "travel_ticks",
        "varied",
        "shortest_move",
        files=("travel.lp",),
        equal=["travel_ticks(1)", "varied", "shortest_move(1)"],
    )


def test_without_sites_or_travel_no_move_varies() -> None:
    facts = "place_of(j1,a). move_ticks(1)."
    expect_atoms(facts, "varied", "shortest_move", files=("travel.lp",), equal=["shortest_move(1)"])


# moves.lp with travel.lp

SITES = "in_site(p,bay). in_site(o,bay). in_site(q,carrier). travel(bay,carrier,3).\n"
SITED = SITES + step("y1", "y", "p") + step("y2", "y", "q") + "prec(y1,y2).\n"
NEAR = SITES + step("y1", "y", "p") + step("y3", "y", "o") + "prec(y1,y3).\n"


def test_a_move_between_sites_lasts_their_travel() -> None:
    assert not accepts(SITED, "l,y1,0; l,y2,3", 6)  # p -> q: 3 idle ticks, not 2
    answer = run(SITED, "l,y1,0; l,y2,4", 6)
    assert answer is not None
    assert answer.of("move_len") == ["move_len(l,4,3)"]


def test_a_move_within_a_site_lasts_one_move() -> None:
    answer = run(NEAR, "l,y1,0; l,y3,2", 4)
    assert answer is not None
    assert answer.of("move_len") == ["move_len(l,2,1)"]


def test_a_move_from_a_place_in_no_site_takes_the_default() -> None:
    facts = SITES + step("y3", "y", "o") + "kind_duration(travel,2).\n"
    # home (no site) -> o (bay): durations.travel, 2 ticks
    assert not accepts(facts, "r,y3,1", 3, left_at="q")
    assert accepts(facts, "r,y3,2", 3, left_at="q")


# tools.lp: copies

BOTH_SD = step("x1", "x", "a") + step("w1", "w", "b")
# one arm at a time at the rack (R4); both hold sd from tick 5
SD_BY_BOTH = "r,rel(n1),1; r,acq(sd),2; l,rel(n2),3; l,acq(sd),4; r,x1,4; l,w1,6"


def test_one_tool_is_held_by_one_arm_at_a_time() -> None:
    assert not accepts(BOTH_SD, SD_BY_BOTH, 7, left_at="rack")


def test_a_tool_with_two_copies_is_held_by_two_arms_at_once() -> None:
    assert accepts(BOTH_SD + "tool_copies(sd,2).", SD_BY_BOTH, 7, left_at="rack")


def test_a_tool_with_two_copies_is_held_by_no_more() -> None:
    three = "arm(c,3). bare_tool(c,n3). init_at(c,rack). init_holds(c,n3).\n"
    three += "may_act(v,c,1). part_tool(v,sd).\n" + step("v1", "v", "d")
    starts = SD_BY_BOTH + "; c,rel(n3),5; c,acq(sd),6; c,v1,8"
    assert not accepts(BOTH_SD + three + "tool_copies(sd,2).", starts, 9, left_at="rack")
    assert accepts(BOTH_SD + three + "tool_copies(sd,3).", starts, 9, left_at="rack")


# handing.lp alone


def test_a_carried_part_may_be_handed_over_at_its_take_or_its_put() -> None:
    facts = "hand_over. carry(t,u). place_of(t,a). place_of(u,b). kind_duration(hand_over,2)."
    expect_atoms(
        facts,
        "hand_place",
        "companion",
        "dur",
        files=("handing.lp",),
        equal=[
            "hand_place(u,a)",
            "hand_place(u,b)",
            "companion(recv(u,a))",
            "companion(recv(u,b))",
            "dur(hand(u,a),2)",
            "dur(hand(u,b),2)",
            "dur(recv(u,a),2)",
            "dur(recv(u,b),2)",
        ],
    )


def test_no_hand_over_without_the_robot_saying_so() -> None:
    facts = "carry(t,u). place_of(t,a). place_of(u,b)."
    expect_atoms(facts, "hand_place", "dur", files=("handing.lp",), equal=[])


def test_no_hand_over_in_first_choice_mode() -> None:
    # only the part's first arm is allowed its put, so no other arm may take it
    assert run(CARRIED + "hand_over.\n", PASS, 4) is not None
    assert run(CARRIED + "hand_over.\n", PASS, 4, consts={"first_choice": 1}) is None


# carrying.lp and handover.lp

CARRIED = step("y1", "y", "p") + step("y2", "y", "q") + "prec(y1,y2). carry(y1,y2).\n"
PASS = "l,y1,0; l,hand(y2,p),1; r,recv(y2,p),1; r,y2,3"


def test_the_taking_arm_puts_down_what_was_handed_over() -> None:
    answer = run(CARRIED + "hand_over.\n", PASS, 4)
    assert answer is not None
    assert "carrying(r,y2,2)" in answer.of("carrying")
    assert "carrying(l,y2,2)" not in answer.of("carrying")


def test_no_hand_over_when_the_robot_has_none() -> None:
    assert not accepts(CARRIED, PASS, 4)
    assert accepts(CARRIED, "l,y1,0; l,y2,2", 4)


def test_the_giving_arm_cannot_put_down_after_handing_over() -> None:
    assert not accepts(
        CARRIED + "hand_over.\n", "l,y1,0; l,hand(y2,p),1; r,recv(y2,p),1; l,y2,3", 4
    )


def test_the_taking_arm_holds_the_tool_of_the_put() -> None:
    facts = step("x1", "x", "p") + step("x2", "x", "q") + "prec(x1,x2). carry(x1,x2). hand_over.\n"
    facts += "init_holds(l,sd).\n"
    # the right arm holds its bare tool, not sd: it may not take the part
    starts = "l,x1,0; l,hand(x2,p),1; r,recv(x2,p),1; r,x2,3"
    answer = solve_one(
        FILES,
        WORLD.replace("init_holds(l,n2).", "")
        + facts
        + "init_at(l,p).\n"
        + "".join(f"fixed({s.strip()}).\n" for s in starts.split(";")),
        step_program=FIX_STARTS,
        horizon=4,
    )
    assert answer is None


def test_a_hand_over_is_the_one_time_two_arms_share_a_place() -> None:
    # the right arm receives at p while the left arm hands over there (R4 allows it) ...
    assert accepts(CARRIED + "hand_over.\n", PASS, 4)
    # ... but works nowhere else at p then
    other = CARRIED + "hand_over.\n" + step("z1", "z", "p") + "part_bare(z). may_act(z,r,1).\n"
    assert not accepts(other, "l,y1,0; l,hand(y2,p),1; r,z1,1; r,recv(y2,p),2; r,y2,4", 5)
