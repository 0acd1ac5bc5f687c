"""The level model: an immutable grid of tile classes, with spawn and goal markers.

Coordinates: ``(x, y)`` with ``(0, 0)`` the top-left cell and y growing downward, as in the
paper (Section 3). Arrays are indexed ``[y, x]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

Cell = tuple[int, int]


class Tile(IntEnum):
    """Tile classes. Each class beyond ``SOLID`` has a filter of its own (``one-way-platform``,
    ``hazard``); the search only ever sees the derived boolean grids
    (:class:`paastar_cli.body.BodyGrid`)."""

    EMPTY = 0
    SOLID = 1
    ONE_WAY = 2  # solid only from above: jump up through it, land on it
    HAZARD = 3  # the agent must never touch it
    LADDER = 4  # climbable: the agent holds on anywhere its body overlaps one (filter ``ladder``)
    SPRING = 5  # solid; standing on it bounces the agent to ``spring_height`` (filter ``spring``)


class BottomEdge:
    """What the row below the grid means (the ``--bottom`` setting)."""

    FLOOR = "floor"  # the paper's reading: a cell on the bottom row stands on the edge
    PIT = "pit"  # falling out of the map is death: the bottom row is not ground

    ALL = (FLOOR, PIT)


class TopEdge:
    """What the rows above the grid mean (the ``--top`` setting)."""

    SOLID = "solid"  # the paper's reading: the edge of the map is a ceiling
    OPEN = "open"  # sky: arcs may rise above the map (and come down on top of it)
    ALL = (SOLID, OPEN)


@dataclass(frozen=True, eq=False)
class Level:
    """A loaded level. ``tiles`` is a read-only ``uint8`` array of :class:`Tile` values."""

    tiles: np.ndarray
    source: str = "<level>"
    spawn: Cell | None = None
    goal: Cell | None = None
    warnings: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        tiles = np.asarray(self.tiles, dtype=np.uint8)
        if tiles.ndim != 2 or tiles.size == 0:
            raise ValueError("a level needs a non-empty 2-D tile array")
        tiles = tiles.copy()
        tiles.setflags(write=False)
        object.__setattr__(self, "tiles", tiles)

    @property
    def width(self) -> int:
        """Columns, in cells."""
        return int(self.tiles.shape[1])

    @property
    def height(self) -> int:
        """Rows, in cells."""
        return int(self.tiles.shape[0])

    @property
    def solid(self) -> np.ndarray:
        """Cells that block movement from every side (a spring is solid too)."""
        return (self.tiles == Tile.SOLID) | (self.tiles == Tile.SPRING)

    @property
    def one_way(self) -> np.ndarray:
        """One-way platform cells: passable, but they hold up a body standing on them."""
        return self.tiles == Tile.ONE_WAY

    @property
    def hazard(self) -> np.ndarray:
        """Hazard cells: passable for the geometry, deadly to touch."""
        return self.tiles == Tile.HAZARD

    @property
    def ladder(self) -> np.ndarray:
        """Ladder cells: passable; the agent climbs where its body overlaps one."""
        return self.tiles == Tile.LADDER

    @property
    def spring(self) -> np.ndarray:
        """Spring cells: solid (they block like a wall), and they bounce what lands on them."""
        return self.tiles == Tile.SPRING

    def in_bounds(self, cell: Cell) -> bool:
        """Whether ``cell`` = ``(x, y)`` lies inside the map."""
        x, y = cell
        return 0 <= x < self.width and 0 <= y < self.height

    def ground_cells(self, bottom: str = BottomEdge.FLOOR) -> np.ndarray:
        """Non-solid, non-hazard cells with a solid or one-way cell (or, with ``floor``, the
        grid's edge) below. On a level of solid and empty cells only this is the paper's
        definition."""
        solid = self.solid
        support = solid | self.one_way
        below = np.zeros_like(solid)
        below[:-1] = support[1:]
        below[-1] = bottom == BottomEdge.FLOOR
        return ~solid & ~self.hazard & below

    def suspended_cells(self, bottom: str = BottomEdge.FLOOR) -> np.ndarray:
        """Non-solid cells that are not ground cells (the paper's definition; a hazard cell is
        one too: nothing stands there)."""
        return ~self.solid & ~self.ground_cells(bottom)

    def subdivided(self, factor: int) -> Level:
        """The same level with every cell split ``factor`` x ``factor`` (markers dropped: the
        caller maps coordinates, see :mod:`paastar_cli.search.problem`)."""
        if factor == 1:
            return self
        tiles = np.repeat(np.repeat(self.tiles, factor, axis=0), factor, axis=1)
        # A one-way tile is solid only at its top surface: keep it in the top fine row of
        # each tile, or at factor >= 2 the agent could stand half-way down a plank.
        one_way = tiles == Tile.ONE_WAY
        not_top = (np.arange(tiles.shape[0]) % factor) != 0
        tiles[one_way & not_top[:, None]] = Tile.EMPTY
        return Level(tiles=tiles, source=self.source, warnings=self.warnings)

    def padded_top(self, rows: int) -> Level:
        """The level with ``rows`` empty rows added above it (markers moved with it)."""
        if rows <= 0:
            return self
        tiles = np.concatenate([np.zeros((rows, self.width), dtype=np.uint8), self.tiles])

        def down(c: Cell | None) -> Cell | None:
            return None if c is None else (c[0], c[1] + rows)

        return Level(
            tiles=tiles, source=self.source, spawn=down(self.spawn), goal=down(self.goal),
            warnings=self.warnings,
        )

    def mirrored(self) -> Level:
        """Left-right mirror image (used by the symmetry property tests)."""

        def flip(c: Cell | None) -> Cell | None:
            return None if c is None else (self.width - 1 - c[0], c[1])

        return Level(
            tiles=self.tiles[:, ::-1],
            source=self.source,
            spawn=flip(self.spawn),
            goal=flip(self.goal),
            warnings=self.warnings,
        )
