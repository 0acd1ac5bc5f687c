"""The tile world the simulator and the ground truth move a box through.

Independent of the search code on purpose (it reads ``Level.tiles`` only, never the
agent-body grids or the filters), so that it can judge them.

Coordinates are continuous cell units, ``(0, 0)`` the top-left corner of the grid, y growing
downward. Cell ``(c, r)`` is the square ``[c, c+1] x [r, r+1]``. The agent is a ``W x H`` box
given by its bottom-left corner ``(x, y)``: it covers ``[x, x+W] x [y-H, y]``. An agent
*aligned with cell (c, r)* — paastar's position (c, r) — has ``x = c`` and ``y = r + 1``.

A box touches a cell when their interiors overlap (touching edges do not count), with a
slack of :data:`EPS` so that exact grid-line contacts survive floating point.

Tile semantics:

* solid — blocks from every side;
* one-way — blocks only a box whose bottom edge crosses its top edge moving down (it can be
  jumped through, walked through and landed on);
* hazard — does not block; a box that overlaps one, or stands on one, dies;
* spring — solid from every side; a box whose only support is springs is thrown up
  (the simulator's bounce, :mod:`paastar_cli.sim.moves`);
* ladder — does not block; a box that overlaps one may hold on and climb (the simulator's
  climbing, :mod:`paastar_cli.sim.moves`), and a ladder cell directly under a box that
  overlaps no ladder holds it up like a one-way top (the top of a ladder is a floor);
* outside the grid — solid on the left, right and top; below the bottom row solid with
  ``bottom = "floor"``, and with ``bottom = "pit"`` empty, a box whose bottom edge passes
  the grid's bottom edge dies. A map that wraps (``wrap_x``, ``wrap_y``) has no edge that
  way: column ``c`` is column ``c mod width`` (row ``r mod height``).
"""

from __future__ import annotations

import math

import numpy as np

from ..levels.model import Level, Tile

EPS = 1e-9

EMPTY, SOLID, ONE_WAY, HAZARD, LADDER, SPRING = (
    int(Tile.EMPTY),
    int(Tile.SOLID),
    int(Tile.ONE_WAY),
    int(Tile.HAZARD),
    int(Tile.LADDER),
    int(Tile.SPRING),
)
BLOCKING = (SOLID, SPRING)  # tile classes that stop a box from every side
# What ``World.support`` answers when the box is held up: a solid or one-way top, or the
# top of a ladder.
SUPPORTED = (SOLID, ONE_WAY, LADDER)


def cols_of(x: float, w: int) -> range:
    """Columns whose interior the box ``[x, x+w]`` overlaps.

    >>> list(cols_of(2.0, 1)), list(cols_of(2.5, 1)), list(cols_of(2.0, 2))
    ([2], [2, 3], [2, 3])
    """
    return range(math.floor(x + EPS), math.ceil(x + w - EPS))


def rows_of(y: float, h: int) -> range:
    """Rows whose interior the box with bottom edge ``y`` and height ``h`` overlaps.

    >>> list(rows_of(5.0, 1)), list(rows_of(5.5, 1)), list(rows_of(5.0, 2))
    ([4], [4, 5], [3, 4])
    """
    return range(math.floor(y - h + EPS), math.ceil(y - EPS))


class World:
    """Tile look-ups with the edge rules above. ``kind(c, r)`` is one of the module's
    ``EMPTY``, ``SOLID``, ``ONE_WAY``, ``HAZARD``, ``LADDER``, ``SPRING``."""

    def __init__(
        self, tiles: np.ndarray, bottom: str = "floor", wrap_x: bool = False, wrap_y: bool = False
    ) -> None:
        if bottom not in ("floor", "pit"):
            raise ValueError(f"bottom must be floor or pit, got {bottom!r}")
        tiles = np.asarray(tiles, dtype=np.uint8)
        self.height, self.width = tiles.shape
        self.bottom = bottom
        self.wrap_x = wrap_x
        self.wrap_y = wrap_y
        self.rows = tiles.tolist()  # python lists: scalar look-ups in hot loops
        self.has_ladders = bool((tiles == LADDER).any())
        self.has_springs = bool((tiles == SPRING).any())

    @classmethod
    def of(cls, level: Level, bottom: str = "floor", factor: int = 1, wrap: str = "none") -> World:
        """The world of ``level`` measured in cells ``factor`` times smaller; ``wrap`` is
        ``none``, ``horizontal``, ``vertical`` or ``both``."""
        return cls(
            subdivide(level.tiles, factor),
            bottom,
            wrap_x=wrap in ("horizontal", "both"),
            wrap_y=wrap in ("vertical", "both"),
        )

    def kind(self, c: int, r: int) -> int:
        """The tile class at column ``c``, row ``r``: solid beyond the sides and above, per the
        bottom edge below (a wrapping map repeats itself instead)."""
        if self.wrap_x:
            c %= self.width
        if self.wrap_y:
            r %= self.height
        if c < 0 or c >= self.width or r < 0:
            return SOLID
        if r >= self.height:
            return SOLID if self.bottom == "floor" else EMPTY
        return self.rows[r][c]

    def blocks_side(self, c: int, r: int) -> bool:
        """Whether the tile at ``(c, r)`` stops horizontal motion."""
        return self.kind(c, r) in BLOCKING

    def box_on_ladder(self, x: float, y: float, w: int, h: int) -> bool:
        """The box overlaps a ladder cell (it can hold on)."""
        return self.has_ladders and any(self.kind(c, r) == LADDER for c, r in self.box_cells(x, y, w, h))

    # Static box tests ---------------------------------------------------------------------

    def box_cells(self, x: float, y: float, w: int, h: int):
        """Every cell the box of ``w`` x ``h`` cells at ``(x, y)`` overlaps."""
        for r in rows_of(y, h):
            for c in cols_of(x, w):
                yield c, r

    def box_free(self, x: float, y: float, w: int, h: int) -> bool:
        """The box overlaps no solid and no hazard cell."""
        return all(
            self.kind(c, r) not in (SOLID, HAZARD, SPRING) for c, r in self.box_cells(x, y, w, h)
        )

    def box_hazard(self, x: float, y: float, w: int, h: int) -> tuple[int, int] | None:
        """The first hazard cell the box overlaps, or None."""
        for c, r in self.box_cells(x, y, w, h):
            if self.kind(c, r) == HAZARD:
                return (c, r)
        return None

    def support(self, x: float, y: float, w: int, h: int = 1) -> int:
        """What the box (``w`` x ``h``) with bottom edge exactly on the grid line ``y`` stands
        on: SOLID, ONE_WAY or LADDER (a ladder's top, when the box overlaps no ladder: it is
        supported), SPRING (springs only: it bounces), HAZARD (it dies), EMPTY (nothing: it
        falls). Solid wins over one-way over a ladder's top over a spring over a hazard when
        the box spans several."""
        if abs(y - round(y)) > EPS:
            return EMPTY
        r = round(y)
        rank = {ONE_WAY: 4, LADDER: 3, SPRING: 2, HAZARD: 1}
        found = EMPTY
        for c in cols_of(x, w):
            k = self.kind(c, r)
            if k == SOLID:
                return SOLID
            if k == LADDER and self.box_on_ladder(x, y, w, h):
                continue  # holding on to the ladder is climbing, not standing on its top
            if rank.get(k, 0) > rank.get(found, 0):
                found = k
        return found

    def ground_positions(self, w: int, h: int) -> np.ndarray:
        """``out[r, c]``: the box aligned with cell (c, r) fits (no solid, no hazard, inside
        the grid) and stands on a solid or one-way cell (or on the floor edge)."""
        out = np.zeros((self.height, self.width), dtype=bool)
        for r in range(self.height):
            for c in range(self.width if self.wrap_x else self.width - w + 1):
                if r - h + 1 < 0 and not self.wrap_y:
                    continue
                y = r + 1.0
                if self.box_free(c, y, w, h) and self.support(c, y, w, h) in SUPPORTED:
                    out[r, c] = True
        return out

    def fits(self, c: int, r: int, w: int, h: int) -> bool:
        """The box aligned with cell (c, r) is inside the grid and touches nothing."""
        return (
            (self.wrap_x or (0 <= c and c + w <= self.width))
            and (self.wrap_y or (r - h + 1 >= 0 and r < self.height))
            and self.box_free(c, r + 1.0, w, h)
        )


def subdivide(tiles: np.ndarray, factor: int) -> np.ndarray:
    """``tiles`` with every cell split ``factor`` x ``factor``, the same world in smaller
    cells. A one-way tile keeps its one-way top only: its lower fine rows are empty (a
    plain repeat would stack ``factor`` one-way tops inside the tile, and a box could stand
    half-way down it).

    >>> subdivide(np.array([[ONE_WAY]], dtype=np.uint8), 2).tolist()
    [[2, 2], [0, 0]]
    """
    tiles = np.asarray(tiles, dtype=np.uint8)
    if factor == 1:
        return tiles
    fine = np.repeat(np.repeat(tiles, factor, axis=0), factor, axis=1)
    lower = np.ones(fine.shape[0], dtype=bool)
    lower[::factor] = False  # the top fine row of every file row
    fine[lower[:, None] & (fine == ONE_WAY)] = EMPTY
    return fine
