"""``jump-trajectory`` (paper, Section 3, Figure 5e): the arc from the take-off cell,
approximated by grid lines, must be free; a ceiling hit on the way up turns the rest into a
fall from rest that must still cover the horizontal travel.

Physics H = 3.5, D = 6.5 (g = 50): |v0y| = 18.708, v0x = 8.686 cells/s; a full jump's apex
is floor(3.5) = 3 rows above take-off.
"""

from __future__ import annotations

import math

import pytest
from helpers import (
    FALLING,
    D,
    H,
    Reject,
    assert_reaches,
    candidate,
    check,
    ctx_for,
    falling,
    jumping,
    marks,
    problem_for,
)

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.filters import PAPER_CHAINS, ChainSet
from paastar_cli.search.geometry import line_offsets

# Take-off S = (1, 3) on a two-cell ledge; landing G = (6, 7): a 4-wide pit (columns 2..5)
# and 4 rows lower. Nothing under the pit (bottom="pit"), so G is the only way on.
OPEN = """
........
........
........
.S......
##......
........
........
......G.
......##
"""
# The same with a roof 2 rows above the ledge: the agent can rise only 1 cell.
ROOF = """
........
########
........
.S......
##......
........
........
......G.
......##
"""


def landing(text: str, state_cell=None, **physics):
    """The jump-trajectory verdict for the Falling candidate at G of a jump from S."""
    ctx = ctx_for(text, bottom="pit", **physics)
    take_off, goal = marks(text)
    at = state_cell or (goal[0], goal[1] - 1)
    state = falling(*at, origin=take_off, v0y=ctx.jump_v0y)
    cand = candidate(state, *goal)
    return cand, check("jump-trajectory", state, cand, ctx)


def test_open_jump_is_clear():
    cand, out = landing(OPEN)
    assert out is cand


def test_ceiling_cuts_the_jump_short_of_the_far_ledge():
    # Figure 5e. The line to the apex (3, 0) is (1, 3) (2, 2) (2, 1) (3, 0): the roof at (2, 1)
    # stops the rise at (2, 2), 1 cell up. Rising 1 cell takes
    # t1 = (18.708 - sqrt(350 - 100)) / 50 = 0.0580 s; falling from rest 5 rows to G takes
    # sqrt(2 * 5 / 50) = 0.4472 s; 8.686 * (0.0580 + 0.4472) = 4.39 < 5 cells needed.
    # The numbers come from the profile the filter uses, not pasted from a run.
    assert line_offsets(2, -3) == ((0, 0), (1, -1), (1, -2), (2, -3))
    physics = PhysicsProfile.from_jump(H, D)
    g, v0y, v0x = physics.gravity, physics.jump_speed, physics.run_speed
    # The module docstring's figures: v0y = sqrt(2 g H), v0x = D / (2 v0y / g).
    assert v0y == pytest.approx(math.sqrt(2 * g * H)) and v0x == pytest.approx(D * g / (2 * v0y))
    rise, fall = 1.0, 5.0  # rows: take-off row 3 up to row 2, then down to row 7 (G's row)
    t1 = (v0y - math.sqrt(v0y**2 - 2 * g * rise)) / g  # earliest time at 1 cell up
    assert t1 == pytest.approx(physics.times_at_drop(-v0y, -rise)[0])
    covered = v0x * (t1 + math.sqrt(2 * fall / g))
    assert 4.35 < covered < 4.45  # "4.4 of the 5.0 cells" below
    _, out = landing(ROOF)
    assert isinstance(out, Reject)
    assert out.message == (
        "a ceiling at (2, 1) stops the rise at 1.0 cells; the fall from there covers "
        "4.4 of the 5.0 cells of horizontal travel needed"
    )
    assert out.values["covered"] == pytest.approx(covered)
    assert out.values["need"] == 5.0


def test_only_jump_trajectory_stands_between_the_roofed_ledges():
    assert_reaches(OPEN, None, None, True, bottom="pit")
    assert_reaches(ROOF, None, None, False, bottom="pit")
    # Without the trajectory filter the roofed jump passes every other filter.
    chains = ChainSet.from_ids(
        {m: tuple(i for i in ids if i != "jump-trajectory") for m, ids in PAPER_CHAINS.items()}
    )
    assert_reaches(ROOF, None, None, True, bottom="pit", chains=chains)
    # And the walk off the ledge is too short anyway (that one is jump-reachability's).
    problem = problem_for(ROOF, bottom="pit")
    ctx = problem.ctx
    state = falling(5, 6, origin=(1, 3), v0y=0.0)
    out = problem.chains.step(state, candidate(state, 6, 7), ctx)
    assert isinstance(out, Reject) and out.filter == "jump-reachability"
    state = falling(5, 6, origin=(1, 3), v0y=ctx.jump_v0y)
    out = problem.chains.step(state, candidate(state, 6, 7), ctx)
    assert isinstance(out, Reject) and out.filter == "jump-trajectory"


def test_ceiling_below_the_target_height():
    # Roof at row 1 over columns 0..2; target (3, 1) is 2 rows up, the rise stops at 1.
    text = """
    ....
    ###G
    ....
    .S..
    ####
    """
    ctx = ctx_for(text)
    take_off, goal = marks(text)
    state = jumping(2, 2, origin=take_off, ctx=ctx)
    cand = candidate(state, *goal)
    cand = cand._replace(mode=FALLING)  # the sideways move made it Falling
    out = check("jump-trajectory", state, cand, ctx)
    assert isinstance(out, Reject)
    assert out.message == (
        "a ceiling at (2, 1) stops the rise at 1.0 cells, below the 2.0 cells needed"
    )


def test_ceiling_then_the_fall_line_is_blocked():
    # The roof stops the rise at (1, 2); from there to G = (3, 7) the fall covers enough
    # (4.39 >= 2) but its line (1, 2) (1, 3) (2, 4) (2, 5) ... meets the block at (2, 5).
    text = """
    ........
    ########
    ........
    .S......
    ##......
    ..#.....
    ........
    ...G....
    ...#....
    """
    assert line_offsets(2, 5)[3:5] == ((1, 3), (2, 4)) and line_offsets(2, 5)[5] == (2, 5)
    _, out = landing(text)
    assert isinstance(out, Reject)
    assert out.message == (
        "a ceiling at (2, 1) stops the rise; the fall from (1, 2) to (3, 7) is blocked at (2, 5)"
    )


def test_arc_blocked_on_the_way_down():
    # Apex (3, 0); the line from the apex to G passes (5, 5), which is solid here.
    text = """
    ........
    ........
    ........
    .S......
    ##......
    .....#..
    ........
    ......G.
    ......##
    """
    _, out = landing(text)
    assert isinstance(out, Reject)
    assert out.message == "the arc from (1, 3) over (3, 0) to (6, 7) is blocked at (5, 5)"


def test_rising_line_blocked():
    text = """
    ...
    .#G
    S..
    ###
    """
    ctx = ctx_for(text)
    take_off, _ = marks(text)
    state = jumping(0, 2, origin=take_off, ctx=ctx)
    # Rising straight to (2, 0) two columns over: the line (0, 2) (1, 1) (2, 0) hits (1, 1).
    cand = candidate(state, 2, 0)
    out = check("jump-trajectory", state, cand, ctx)
    assert isinstance(out, Reject)
    assert out.message == "the rise from (0, 2) to (2, 0) is blocked at (1, 1)"
    clear = candidate(state, 0, 0)
    assert check("jump-trajectory", state, clear, ctx) is clear


def test_walk_off_steps_aside_before_it_drops():
    # Off the ledge at S the fall goes S -> the cell beside it -> G; it never cuts through
    # its own ledge, but a block under that first cell is in the way.
    clear = """
    S....
    #....
    #....
    ..G..
    ..#..
    """
    blocked = """
    S....
    #....
    ##...
    .G...
    .#...
    """
    blocked_msg = "the fall from (0, 0) to (1, 3) is blocked at (1, 2)"
    for text, expect in ((clear, None), (blocked, blocked_msg)):
        ctx = ctx_for(text, bottom="pit")
        take_off, goal = marks(text)
        state = falling(goal[0], goal[1] - 1, origin=take_off, v0y=0.0)
        cand = candidate(state, *goal)
        out = check("jump-trajectory", state, cand, ctx)
        if expect is None:
            assert out is cand
        else:
            assert isinstance(out, Reject) and out.message == expect


def test_safe_on_its_own_above_the_apex():
    ctx = ctx_for(OPEN)
    state = falling(1, 1, origin=(1, 5), v0y=ctx.jump_v0y)
    out = check("jump-trajectory", state, candidate(state, 1, 0), ctx)
    assert isinstance(out, Reject)
    assert out.message == "(1, 0) is above the apex of the jump from (1, 5)"


def test_jump_straight_up_beside_a_wall_then_over_it():
    # The uniform-speed apex column for (0, 4) -> (1, 1) is 1, and the line to it clips the
    # wall's top (1, 2); apex column 0 (rise first, then step across) is free and in time.
    text = """
    ....
    .G..
    .#..
    .#..
    S#..
    ####
    """
    ctx = ctx_for(text)
    take_off, goal = marks(text)
    state = jumping(0, 1, origin=take_off, ctx=ctx)
    cand = candidate(state, *goal)._replace(mode=FALLING)
    assert check("jump-trajectory", state, cand, ctx) is cand
