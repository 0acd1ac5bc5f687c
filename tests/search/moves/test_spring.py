"""Springs (tile class ``spring``): arriving on one throws the agent up to ``spring_height``."""

from __future__ import annotations

import numpy as np
import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.levels.model import Level, Tile
from paastar_cli.search.moves import Moves
from paastar_cli.search.state import JUMPING

# The ledge G is 3 cells above the floor; a 1.5-cell jump never reaches it. The spring is
# the floor cell at (1, 6) (written '#' here and made a spring below).
LEVEL = """
.....
.....
....G
....#
....#
S...#
#####
"""


def with_spring(text: str, cells) -> Level:
    from helpers import level_of

    level = level_of(text)
    tiles = level.tiles.copy()
    for x, y in cells:
        tiles[y, x] = Tile.SPRING
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal)


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_a_spring_throws_the_agent_up_to_the_ledge(trajectory: str) -> None:
    sprung = with_spring(LEVEL, [(1, 6)])
    assert not reaches(problem(LEVEL, H=1.5, D=3.0, trajectory=trajectory), (0, 5), (4, 2))
    p = problem(sprung, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(spring_height=4.0))
    assert reaches(p, (0, 5), (4, 2))
    # Too weak a spring: 2 cells up do not reach a ledge 3 cells up.
    weak = problem(sprung, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(spring_height=2.0))
    assert not reaches(weak, (0, 5), (4, 2))


def test_nobody_stands_on_a_spring() -> None:
    p = problem(with_spring(LEVEL, [(1, 6)]), H=1.5, D=3.0)
    assert p.ctx.body.spring_below[5, 1] and not p.ctx.is_ground(1, 5)
    walk = p.step(p.start_state((0, 5)), 1, 0)
    assert walk.mode == JUMPING and walk.v0y == pytest.approx(-np.sqrt(2 * p.ctx.physics.gravity * 7.0))


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_fast_engine_agrees_with_springs(trajectory: str) -> None:
    level = with_spring(LEVEL, [(1, 6), (2, 6)])
    assert graph_agrees(problem(level, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(spring_height=4.0))) >= 3
