"""The agent-body collision grid (paper, Section 3.1): which positions the agent fits in.

A position is the bottom-left cell of the agent's body, which extends ``width`` cells right
and ``height`` cells up. The grids are built once per level and agent size, vectorised with a
summed-area table, and are independent of the physics profile.

Tile classes (:class:`~paastar_cli.levels.model.Tile`): only ``SOLID`` cells block the body.
A ``ONE_WAY`` cell does not (the body passes up through it) but holds the body up like a
solid one when it is directly under the body. A ``HAZARD`` cell neither blocks nor holds;
the ``hazard`` grid marks the positions whose body touches one, and the filters of the same
names read these grids.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass

import numpy as np

from .levels.model import BottomEdge, Level

_AGENT_RE = re.compile(r"^\s*(\d+)\s*[xX×]\s*(\d+)\s*$")


def parse_agent(text: str) -> tuple[int, int]:
    """``"WxH"`` in cells.

    >>> parse_agent("2x3")
    (2, 3)
    """
    m = _AGENT_RE.match(text)
    if not m or int(m.group(1)) < 1 or int(m.group(2)) < 1:
        raise ValueError(f"agent size must look like WxH with positive whole cells, got {text!r}")
    return int(m.group(1)), int(m.group(2))


def _box_sum(mask: np.ndarray, w: int, h: int) -> np.ndarray:
    """``out[y, x]`` = number of True cells in ``mask[y-h+1 : y+1, x : x+w]`` for every
    position whose box lies inside the grid; positions whose box leaves the grid get -1."""
    rows, cols = mask.shape
    sat = np.zeros((rows + 1, cols + 1), dtype=np.int64)
    sat[1:, 1:] = mask.astype(np.int64).cumsum(0).cumsum(1)
    out = np.full((rows, cols), -1, dtype=np.int64)
    if h > rows or w > cols:
        return out
    # box rows y-h+1 .. y  ->  sat rows (y-h+1) .. (y+1); box cols x .. x+w-1 -> sat cols x .. x+w
    y1 = np.arange(h, rows + 1)  # y + 1
    y0 = y1 - h
    x0 = np.arange(0, cols - w + 1)
    x1 = x0 + w
    total = (
        sat[np.ix_(y1, x1)] - sat[np.ix_(y0, x1)] - sat[np.ix_(y1, x0)] + sat[np.ix_(y0, x0)]
    )
    out[h - 1 : rows, 0 : cols - w + 1] = total
    return out


@dataclass(frozen=True, eq=False)
class BodyGrid:
    """Precomputed, read-only grids for one level, one agent size and one bottom-edge rule.

    * ``valid[y, x]``: the body at (x, y) is inside the grid and overlaps no solid cell
      (one-way and hazard cells do not block it);
    * ``ground[y, x]``: valid, touching no hazard, and something solid or one-way (or, with
      ``floor``, the grid's bottom edge) is directly under at least one column of the body;
    * ``hazard[y, x]``: the body at (x, y) is inside the grid and overlaps a hazard cell;
    * ``one_way_below[y, x]``: a one-way cell is directly under at least one column of the
      body at (x, y) (row y + 1; never on the bottom row);
    * ``clear``: ``valid & ~hazard``, the positions an air path may pass through;
    * ``climb`` / ``hang``: positions on a ladder (ground positions: the agent holds on),
      and those of them with nothing to stand on (see the ``ladder`` filter);
    * ``build_ms``: how long building took.

    On a level of solid and empty cells ``hazard`` and ``one_way_below`` are all False,
    ``clear`` equals ``valid`` and ``valid`` and ``ground`` are the paper's grids.
    """

    width: int
    height: int
    valid: np.ndarray
    ground: np.ndarray
    bottom: str
    build_ms: float
    # Filled in by build(); a grid made by hand from valid and ground alone has no hazard and
    # no one-way cells.
    hazard: np.ndarray = None  # type: ignore[assignment]
    one_way_below: np.ndarray = None  # type: ignore[assignment]
    clear: np.ndarray = None  # type: ignore[assignment]
    hazard_cells: np.ndarray = None  # type: ignore[assignment]  # the level's tiles, [y, x]
    one_way_cells: np.ndarray = None  # type: ignore[assignment]
    # Ladders (filter ``ladder``): ``climb`` = clear positions whose body overlaps a ladder
    # cell (the agent holds on there: they are ground positions too); ``hang`` = the climb
    # positions with nothing to stand on (no jump from there). A ladder cell directly under
    # the body holds it up like a one-way top (the top of a ladder is a floor).
    climb: np.ndarray = None  # type: ignore[assignment]
    hang: np.ndarray = None  # type: ignore[assignment]
    # Springs (filter ``spring``): clear positions whose only support is a spring cell.
    spring_below: np.ndarray = None  # type: ignore[assignment]

    def __post_init__(self) -> None:
        for name in ("hazard", "one_way_below", "hazard_cells", "one_way_cells", "climb", "hang", "spring_below"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros_like(self.valid, dtype=bool))
        if self.clear is None:
            object.__setattr__(self, "clear", self.valid & ~self.hazard)

    def first_hazard(self, x: int, y: int) -> tuple[int, int] | None:
        """The hazard cell the body at (x, y) touches (lowest row first, then leftmost), or
        None.

        >>> from paastar_cli.levels import parse_text
        >>> body = BodyGrid.build(parse_text("..^\\n...\\n###\\n"), (2, 2))
        >>> body.first_hazard(1, 1), body.first_hazard(0, 1), bool(body.hazard[1, 1])
        ((2, 0), None, True)
        """
        rows, cols = self.hazard_cells.shape
        for yy in range(min(y, rows - 1), max(y - self.height, -1), -1):
            for xx in range(max(x, 0), min(x + self.width, cols)):
                if self.hazard_cells[yy, xx]:
                    return (xx, yy)
        return None

    def first_one_way(self, y: int, x0: int, x1: int) -> tuple[int, int] | None:
        """The leftmost one-way cell on row ``y`` between columns ``x0`` and ``x1`` (both
        included), or None."""
        rows, cols = self.one_way_cells.shape
        if not 0 <= y < rows:
            return None
        for xx in range(max(x0, 0), min(x1 + 1, cols)):
            if self.one_way_cells[y, xx]:
                return (xx, y)
        return None

    def below_row(self, rows: int) -> BodyGrid:
        """The grid of the level that starts ``rows`` rows down (the map under the sky rows
        ``top = open`` adds): the same positions, read with the sky above the map."""
        if rows <= 0:
            return self
        return BodyGrid(
            width=self.width, height=self.height, valid=self.valid[rows:], ground=self.ground[rows:],
            bottom=self.bottom, build_ms=self.build_ms, hazard=self.hazard[rows:],
            one_way_below=self.one_way_below[rows:], clear=self.clear[rows:],
            hazard_cells=self.hazard_cells[rows:], one_way_cells=self.one_way_cells[rows:],
        )

    @classmethod
    def build(cls, level: Level, agent: tuple[int, int] = (1, 1), bottom: str = BottomEdge.FLOOR) -> BodyGrid:
        """The grid of ``level`` for an agent of ``agent`` = (width, height) cells, with the map's
        bottom edge read as ``bottom`` (a :class:`BottomEdge`); a ValueError names a bad edge."""
        if bottom not in BottomEdge.ALL:
            raise ValueError(f"bottom edge must be one of {', '.join(BottomEdge.ALL)}, got {bottom!r}")
        start = time.perf_counter()
        w, h = agent
        solid = level.solid
        one_way = level.one_way
        hazard_cells = level.hazard
        valid = _box_sum(solid, w, h) == 0
        hazard = _box_sum(hazard_cells, w, h) > 0 if hazard_cells.any() else np.zeros_like(valid)
        if one_way.any():
            # One-way cells under the body: the row y + 1, columns x .. x+w-1.
            one_way_row = np.zeros_like(one_way)
            one_way_row[:-1] = one_way[1:]
            one_way_below = _box_sum(one_way_row, w, 1) > 0
        else:
            one_way_below = np.zeros_like(valid)
        # Support: the row under the body, y + 1, columns x .. x+w-1.
        # A spring is solid (it blocks the body) but holds nothing up: a body whose only
        # support is springs bounces (``spring_below``, filter ``spring``).
        springs = level.spring
        holds = solid & ~springs if springs.any() else solid
        support_row = np.zeros_like(solid)
        support_row[:-1] = holds[1:]
        support_row[-1] = bottom == BottomEdge.FLOOR
        support = (_box_sum(support_row, w, 1) > 0) | one_way_below
        clear = valid & ~hazard
        ladder = level.ladder
        if ladder.any():
            ladder_row = np.zeros_like(ladder)
            ladder_row[:-1] = ladder[1:]
            on_ladder = _box_sum(ladder, w, h) > 0
            # The top of a ladder is a floor: a ladder cell under a body that is not itself
            # on the ladder holds it up.
            support |= (_box_sum(ladder_row, w, 1) > 0) & ~on_ladder
            climb = clear & on_ladder
        else:
            climb = np.zeros_like(valid)
        ground = clear & support
        hang = climb & ~ground
        ground = ground | climb
        if springs.any():
            spring_row = np.zeros_like(springs)
            spring_row[:-1] = springs[1:]
            spring_below = clear & ~ground & (_box_sum(spring_row, w, 1) > 0)
        else:
            spring_below = np.zeros_like(valid)
        for a in (valid, ground, hazard, one_way_below, clear, hazard_cells, one_way, climb, hang, spring_below):
            a.setflags(write=False)
        build_ms = (time.perf_counter() - start) * 1000.0
        return cls(
            width=w, height=h, valid=valid, ground=ground, bottom=bottom, build_ms=build_ms,
            hazard=hazard, one_way_below=one_way_below, clear=clear,
            hazard_cells=hazard_cells, one_way_cells=one_way, climb=climb, hang=hang,
            spring_below=spring_below,
        )

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` of the grid, in cells."""
        return self.valid.shape


def explain_invalid(level: Level, body: BodyGrid, x: int, y: int) -> str:
    """Why the body does not fit at (x, y): the first solid cell it overlaps, or the edge.
    (Only solid cells keep the body out; hazards: :meth:`BodyGrid.first_hazard`.)"""
    w, h = body.width, body.height
    if x < 0 or y - h + 1 < 0 or x + w > level.width or y >= level.height:
        return f"the {w}x{h} body at ({x}, {y}) leaves the grid"
    solid = level.solid
    for yy in range(y, y - h, -1):
        for xx in range(x, x + w):
            if solid[yy, xx]:
                return f"the {w}x{h} body at ({x}, {y}) overlaps the solid cell ({xx}, {yy})"
    return f"the {w}x{h} body fits at ({x}, {y})"

