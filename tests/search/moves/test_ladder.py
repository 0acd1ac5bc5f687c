"""Ladders (``|``, filter ``ladder``): climb up and down, grab one in mid-air, step off
sideways, jump off at the top, never jump from the middle."""

from __future__ import annotations

import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.search.state import GROUNDED, JUMPING, State

# The goal is on the floor above, through a gap only the ladder reaches (H = 1.5).
CLIMB = """
....G...
####|###
....|...
....|...
....|...
S...|...
########
"""


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_a_ladder_reaches_the_floor_above(trajectory: str) -> None:
    p = problem(CLIMB, trajectory=trajectory)
    assert reaches(p)
    steps = p.paastar(p.level.spawn, p.level.goal).steps
    climb = [s for s in steps if s.x == 4 and 1 <= s.y <= 4]
    assert climb and all(s.state == "grounded" for s in climb)
    # Without the ladder (the same cells empty) the floor above is out of reach.
    assert not reaches(problem(CLIMB.replace("|", "."), trajectory=trajectory))
    # And down again: the spawn is reachable from the goal.
    assert reaches(p, p.level.goal, p.level.spawn)


def test_no_jump_from_the_middle_of_a_ladder() -> None:
    p = problem(CLIMB)
    hang = State(4, 3, GROUNDED, 4, 3, 0.0)
    assert p.ctx.body.hang[3, 4] and not p.ctx.body.hang[0, 4]  # the top stands on the ladder
    for dx in (-1, 1):
        out = p.step(hang, dx, -1)
        assert out.__class__.__name__ == "Reject" and out.filter == "ladder", out
        assert "cannot jump from the ladder at (4, 3)" in out.message
    assert p.step(hang, 0, -1) == State(4, 2, GROUNDED, 4, 2, 0.0)  # a climb
    # Stepping off sideways is a fall from rest.
    off = p.step(hang, 1, 0)
    assert off.mode != GROUNDED and off.v0y == 0.0


# The goal's ledge is reachable by a jump from the middle of the ladder, which is not
# allowed; the ceiling over the ladder leaves no top to stand on (H = 2.5, D = 5).
NO_JUMP_OFF = """
........
........
#.......
|.......
|...G...
|...#...
|.......
S.......
########
"""


def test_the_ladder_does_not_let_the_agent_jump_higher() -> None:
    p = problem(NO_JUMP_OFF, H=2.5, D=5.0)
    assert not p.ctx.body.hang[7, 0] and p.ctx.body.hang[4, 0]
    assert not reaches(p)  # hanging at (0, 4) a 2.5-cell jump would reach (4, 4)
    # Without the ceiling the agent climbs out on top of the ladder and jumps from there.
    open_top = problem(NO_JUMP_OFF.replace("#.......", "........", 1), H=2.5, D=5.0)
    assert reaches(open_top)
    top = State(0, 2, GROUNDED, 0, 2, 0.0)
    assert open_top.ctx.is_ground(0, 2) and not open_top.ctx.body.hang[2, 0]
    jump = open_top.step(top, 1, -1)
    assert jump.__class__ is State and jump.mode == JUMPING


def test_a_fall_past_a_ladder_grabs_it() -> None:
    # Falling from the ledge down the shaft, the agent catches the ladder and climbs out
    # on the right at G, which a fall alone never reaches.
    level = """
    S......
    #......
    #.|....
    #.|..G.
    #.|###.
    #.|....
    #######
    """
    assert reaches(problem(level, H=0.5, D=1.0))
    assert not reaches(problem(level.replace("|", "."), H=0.5, D=1.0))


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
@pytest.mark.parametrize("level", [CLIMB, NO_JUMP_OFF], ids=["climb", "no-jump-off"])
def test_fast_engine_and_batch_builder_agree_with_ladders(level: str, trajectory: str) -> None:
    assert graph_agrees(problem(level, H=2.5, D=5.0, trajectory=trajectory)) > 10


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_letting_go_at_the_bottom_of_a_ladder_in_a_shaft(trajectory: str) -> None:
    # The ladder ends in a one-wide shaft: the only way down is to let go and drop
    # straight down from the last rung (a fall from rest, no step sideways possible).
    level = """
    ...S...
    ###|###
    ###|###
    ###.###
    ###.###
    ...G...
    #######
    """
    p = problem(level, H=1.5, D=3.0, trajectory=trajectory)
    assert reaches(p)
    assert graph_agrees(p) > 5
