"""The stepped profile ``mario-ai-small`` against the Mario AI Framework's engine-verified
facts (../shared/specs/mario-ai-framework-physics.md): the jump heights by ticks held, the
top speed, the largest gap crossed at every height difference with a long run-up, and the
full-height wall crossed from a ledge in row 3 but not row 4. Every answer comes from the
stepped search (:func:`paastar_cli.stepped.ground_graph`), which plays the rules tick by tick;
nothing here is fitted to the table."""

from __future__ import annotations

import numpy as np
import pytest

from paastar_cli.levels.model import Level, Tile
from paastar_cli.stepped import MARIO_AI_SMALL, ground_graph, jump_heights, platforms

TILE = 16.0

# The framework's table: largest gap (whole empty columns) crossed, by how many tiles the
# landing ground is higher (+) or lower (-) than the take-off ground; 5 higher: none.
GAPS = {4: 7, 3: 8, 2: 10, 1: 10, 0: 11, -1: 12, -2: 12, -3: 13, -4: 14, -5: 14, -6: 15, -7: 16, -8: 16}
RUN_UP = 40  # tiles of flat ground before the gap: a full running start


def gap_level(gap: int, rise: int) -> Level:
    """16 rows: take-off ground standing on row 6, ``gap`` empty columns (a pit to the
    bottom), landing ground ``rise`` tiles higher."""
    tiles = np.zeros((16, RUN_UP + gap + 6), dtype=np.uint8)
    tiles[7:, :RUN_UP] = Tile.SOLID
    tiles[7 - rise :, RUN_UP + gap :] = Tile.SOLID
    return Level(tiles=tiles)


def crosses(gap: int, rise: int) -> bool:
    graph = ground_graph(gap_level(gap, rise), MARIO_AI_SMALL)
    return graph.reaches((0, 6), (RUN_UP + gap + 2, 6 - rise))


def test_jump_heights_by_ticks_held_are_the_frameworks():
    tiles = [round(h / TILE, 2) for h in jump_heights(MARIO_AI_SMALL)]
    assert tiles == [1.63, 2.46, 2.96, 3.37, 3.66, 3.92, 4.05, 4.16]


def test_top_speed_is_the_fixed_point_of_the_update():
    r = MARIO_AI_SMALL
    assert r.top_speed == pytest.approx(10.909, abs=1e-3)  # px per tick
    assert r.top_speed / TILE * r.tick_rate == pytest.approx(22.7, abs=0.05)  # tiles/s


@pytest.mark.parametrize("rise", sorted(GAPS, reverse=True))
def test_the_largest_gap_crossed_at_each_height_difference(rise):
    gap = GAPS[rise]
    assert crosses(gap, rise), f"{gap} columns, landing {rise:+d}: the framework crosses it"
    assert not crosses(gap + 1, rise), f"{gap + 1} columns, landing {rise:+d}: it does not"


def test_nothing_five_tiles_higher_is_reached():
    assert not crosses(1, 5)
    assert not crosses(3, 5)


def wall_level(ledge_row: int) -> Level:
    """A wall over all 16 rows in column 10; the ledge (a solid tile in ``ledge_row``,
    solid below) left of it; low ground beyond."""
    tiles = np.zeros((16, 30), dtype=np.uint8)
    tiles[ledge_row:, :10] = Tile.SOLID
    tiles[:, 10] = Tile.SOLID
    tiles[12:, 11:] = Tile.SOLID
    return Level(tiles=tiles)


@pytest.mark.parametrize("row, over", [(1, True), (2, True), (3, True), (4, False), (5, False)])
def test_a_full_height_wall_is_crossed_from_row_3_not_row_4(row, over):
    """Rows above the map are open sky, and a foot in y in (-16, 0) is still in row 0
    (Java's truncation): Mario is over the wall only once his feet reach y <= -16."""
    graph = ground_graph(wall_level(row), MARIO_AI_SMALL)
    assert graph.reaches((2, row - 1), (15, 11)) is over


def test_platforms_include_the_tops_of_row_zero():
    tiles = np.zeros((4, 5), dtype=np.uint8)
    tiles[0, 2] = Tile.SOLID
    tiles[3, :] = Tile.SOLID
    rows = {(p.y, p.x0, p.x1) for p in platforms(Level(tiles=tiles))}
    assert (-1, 2, 2) in rows and (2, 0, 4) in rows
