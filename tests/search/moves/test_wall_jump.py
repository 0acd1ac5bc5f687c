"""Wall jumps (``wall_jump``, ``wall_jump_height``, ``wall_jump_speed``,
``wall_slide_speed``): kicking off a wall away from it, sliding down one; PAA* and the fast
engine agree."""

from __future__ import annotations

import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.search.filters import Reject
from paastar_cli.search.moves import Moves
from paastar_cli.search.state import FALLING, JUMPING, State

# A shaft one column wider than the body, 6 cells deep; a 2-cell jump never leaves it.
SHAFT = """
......
......
G.....
#..#..
#..#..
#..#..
#..#..
#..#..
#S.#..
######
"""

# A pit 5 cells deep on the way to the goal: a 2-cell jump cannot climb out (a soft-lock)
# unless it kicks from wall to wall.
PIT = """
..........
..........
S........G
###..#####
###..#####
###..#####
###..#####
###..#####
##########
"""

# A corridor the agent drops down, then a drift to G over a pit (``--bottom pit``): the
# plain fall is too fast by the time it leaves the corridor; a slow slide, let go at the
# corridor's end, drifts far enough.
CORRIDOR = """
S.#......
#.#......
#.#......
#.#......
#.#......
#........
#........
#........
#..G.....
#..######
"""

# A pit to cross after kicking off the wall on the left (``--bottom pit``): 6 cells, more
# than a jump (4) or a kick at the run speed covers.
GAP = """
.........
.........
#........
#........
#........
#S.....G.
##.....##
"""


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_a_shaft_climbable_only_by_wall_jumps(trajectory: str) -> None:
    assert not reaches(problem(SHAFT, H=2.0, D=3.0, trajectory=trajectory))
    p = problem(SHAFT, H=2.0, D=3.0, trajectory=trajectory, moves=Moves(wall_jump=True))
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found
    kicks = [b for a, b in zip(r.fine_path, r.fine_path[1:], strict=False) if b.kick and (b.gx, b.gy) == (a.x, a.y)]
    assert len(kicks) >= 2 and {b.x - b.gx for b in kicks} == {-1, 1}  # off both walls
    # a kick too low to gain a cell per kick climbs nothing
    assert not reaches(problem(SHAFT, H=2.0, D=3.0, trajectory=trajectory, moves=Moves(wall_jump=True, wall_jump_height=0.9)))


@pytest.mark.parametrize("engine", ["fast", "pairwise"])
def test_a_soft_lock_pit_escapable_only_by_wall_jumps(engine: str) -> None:
    def findings(moves: Moves):
        p = problem(PIT, H=2.0, D=4.0, moves=moves)
        report = check_level(p, p.level.spawn, p.level.goal, engine=engine, explain=False)
        assert report.goal_status == "reachable"
        return sorted((f.rule.id, f.cell) for f in report.findings)

    assert ("PAA002", (3, 7)) in findings(Moves())  # soft-lock at the pit's floor
    assert findings(Moves(wall_jump=True)) == []


def test_the_kick_pushes_away_from_a_solid_wall_only() -> None:
    p = problem(SHAFT, H=2.0, D=3.0, moves=Moves(wall_jump=True))
    rising = State(1, 6, JUMPING, 1, 8, p.ctx.jump_v0y)  # left wall at x = 0
    right, left = (next(e for e in p.launches if e[0] == d) for d in (1, -1))
    kick = p.launch(rising, right)
    assert kick == State(2, 5, JUMPING, 1, 6, kick.v0y, 0, 1)
    toward = p.launch(rising, left)  # into the wall: the body does not fit there
    assert isinstance(toward, Reject)
    open_air = problem("......\n......\n......\n......\n......\n......\n", H=2.0, D=3.0, moves=Moves(wall_jump=True))
    midair = State(2, 2, FALLING, 2, 5, 0.0)
    out = open_air.launch(midair, right)
    assert isinstance(out, Reject) and out.filter == "wall-jump" and "no wall to kick off" in out.message
    # after a kick the agent cannot turn back toward the wall it left (steer)
    assert all(s.x >= kick.x for s, _ in p.successors(kick) if s.gx == kick.gx)


def test_the_kick_speed_is_its_own() -> None:
    def crosses(speed):
        return reaches(problem(GAP, H=2.0, D=4.0, bottom="pit", moves=Moves(wall_jump=True, wall_jump_speed=speed)))

    assert not reaches(problem(GAP, H=2.0, D=4.0, bottom="pit"))
    assert not crosses(None)  # the run speed, 7.1 cells/s
    assert crosses(14.0)


def test_a_slow_slide_drifts_farther() -> None:
    def lands(**kw):
        return reaches(problem(CORRIDOR, H=2.0, D=4.0, bottom="pit", moves=Moves(wall_jump_height=0.5, **kw)))

    assert not lands()
    assert not lands(wall_jump=True)  # no slide: the wall does not slow the fall
    assert lands(wall_jump=True, wall_slide_speed=1.0)
    assert lands(wall_jump=True, wall_slide_speed=3.0)
    assert not lands(wall_jump=True, wall_slide_speed=10.0)  # barely slowed


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_fast_engine_agrees_with_wall_jumps(trajectory: str) -> None:
    moves = Moves(wall_jump=True, wall_slide_speed=2.0)
    assert graph_agrees(problem(SHAFT, H=2.0, D=3.0, trajectory=trajectory, moves=moves)) >= 20
    assert graph_agrees(problem(PIT, H=2.0, D=4.0, trajectory=trajectory, moves=moves)) >= 40


def test_both_moves_at_once() -> None:
    moves = Moves(wall_jump=True, air_jumps=1, wall_jump_speed=10.0, wall_slide_speed=2.0)
    assert graph_agrees(problem(GAP, H=2.0, D=4.0, bottom="pit", moves=moves)) >= 5


def test_bad_settings_are_errors() -> None:
    with pytest.raises(ValueError, match="wall_jump_speed"):
        Moves(wall_jump=True, wall_jump_speed=0.0)
    with pytest.raises(ValueError, match="wall_slide_speed"):
        Moves(wall_jump=True, wall_slide_speed=float("nan"))
