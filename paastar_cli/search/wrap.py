"""Maps that wrap around (``wrap = horizontal | vertical | both``): the search problem on the
level repeated around itself, with Grounded states folded into the middle copy by the
``wrap`` post-filter (:mod:`paastar_cli.search.filters.wrap`).

Callers see the level's own cells: :meth:`WrappedProblem.to_fine` maps a cell into the
middle copy and :meth:`WrappedProblem.to_coarse` maps any search cell back into the level.
The number of copies on each side covers the longest single air time (a jump's rise plus a
fall through the whole map at the run speed, terminal velocity included), so an arc never
leaves the repeated grid. Vertically one copy is kept on each side: an air time that wraps
top-to-bottom more than once (a bottomless shaft) is not followed; that can only lose a
route, never invent one.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..body import BodyGrid
from ..levels.model import BottomEdge, Level, TopEdge
from ..physics import PhysicsProfile
from .chains import ChainSet
from .context import SearchCaches
from .filters.wrap import WRAPS, WrapContext, WrapGeometry
from .problem import Problem, expanded_moves

MAX_COPIES = 8  # each side, horizontally: bounds memory on narrow maps with long falls


def copies_needed(physics: PhysicsProfile, width: int, height: int) -> int:
    """Copies of a ``width``-cell map on each side that the longest air time cannot leave.

    >>> copies_needed(PhysicsProfile.from_jump(3.5, 6.5), 16, 10)
    1
    """
    t = physics.apex_time + physics.fall_time(0.0, physics.jump_height + height + 1)
    reach = physics.run_speed * t + 2
    return max(1, min(MAX_COPIES, math.ceil(reach / width)))


def tiled(level: Level, nx: int, ny: int) -> Level:
    """``level`` repeated ``2 nx + 1`` times across and ``2 ny + 1`` times down (no markers)."""
    tiles = np.tile(level.tiles, (2 * ny + 1, 2 * nx + 1))
    return Level(tiles=tiles, source=level.source, warnings=level.warnings)


def _window(body: BodyGrid, x0: int, y0: int, w: int, h: int) -> BodyGrid:
    """The part of a body grid at ``x0, y0`` of size ``w`` x ``h`` (the middle copy)."""
    changes: dict[str, Any] = {}  # field name -> its cut-out array (replace() takes any field)
    for f in dataclasses.fields(body):
        v = getattr(body, f.name)
        if isinstance(v, np.ndarray) and v.ndim == 2 and v.shape == body.valid.shape:
            part = v[y0 : y0 + h, x0 : x0 + w].copy()
            part.setflags(write=False)
            changes[f.name] = part
    return dataclasses.replace(body, **changes)


class WrappedProblem(Problem):
    """A :class:`Problem` whose map wraps around. ``wrap`` is ``horizontal``, ``vertical`` or
    ``both``; the chains must include the ``wrap`` post-filter (``search/moves.py`` adds it)."""

    def __init__(
        self,
        level: Level,
        physics: PhysicsProfile,
        agent: tuple[int, int] = (1, 1),
        factor: int = 1,
        bottom: str = BottomEdge.FLOOR,
        chains: ChainSet | None = None,
        top: str = TopEdge.SOLID,
        wrap: str = "horizontal",
    ) -> None:
        if wrap not in WRAPS or wrap == "none":
            raise ValueError(f"wrap must be one of horizontal, vertical, both, got {wrap!r}")
        across = wrap in ("horizontal", "both")
        down = wrap in ("vertical", "both")
        if down:
            top, bottom = TopEdge.SOLID, BottomEdge.PIT  # no edges: the copies above and below
        kwargs = {} if chains is None else {"chains": chains}
        super().__init__(level, physics, agent, factor, bottom, top=top, **kwargs)
        self.wrap = wrap
        nx = copies_needed(physics, level.width, level.height) if across else 0
        ny = 1 if down else 0
        w, h, n = level.width, level.height, factor
        self.copy_x = nx * w  # file columns before the middle copy
        self.copy_y = ny * h
        big = tiled(self.grid_level, nx, ny)
        coarse = BodyGrid.build(big, agent, bottom)
        rows = self.grid_level.height
        self.coarse_body = _window(coarse, self.copy_x, ny * rows + self.top_rows, w, h)
        self.body = BodyGrid.build(big.subdivided(n), (agent[0] * n, agent[1] * n), bottom)
        self.caches = SearchCaches()
        geo = WrapGeometry(
            period_x=w * n if across else 0,
            x0=self.copy_x * n,
            period_y=rows * n if down else 0,
            y0=ny * rows * n,
        )
        self.ctx = WrapContext(self.body, physics.scaled(n), n, caches=self.caches, wrap=geo)
        self.moves = expanded_moves(self.chains, self.ctx)
        # The filters that apply, asked again of the wrapped context (Problem asked its own,
        # where the wrap post-filter does not apply): the jump graph's batch builder runs these.
        self.live_filters = tuple(
            tuple(f for f in (*chain, *self.chains.post) if f.applies(self.ctx))
            for chain in self.chains.chains
        )
        self.prepare_launches()
        # The jump graph's take-offs: the middle copy's ground positions (search/jumpgraph.py).
        mask = np.zeros_like(self.body.ground)
        ys = slice(geo.y0, geo.y0 + geo.period_y) if geo.period_y else slice(None)
        xs = slice(geo.x0, geo.x0 + geo.period_x) if geo.period_x else slice(None)
        mask[ys, xs] = self.body.ground[ys, xs]
        self.take_off_mask = mask
        self.ctx.take_off_mask = mask

    def to_fine(self, cell):
        n = self.factor
        return (
            (cell[0] + self.copy_x) * n,
            (cell[1] + self.top_rows + self.copy_y) * n + n - 1,
        )

    def to_coarse(self, fine):
        n = self.factor
        x = fine[0] // n - self.copy_x
        y = fine[1] // n - self.top_rows - self.copy_y
        w = self.level.width
        if self.wrap in ("horizontal", "both"):
            x %= w
        if self.wrap in ("vertical", "both"):
            y %= self.level.height
        return (x, y)


__all__ = ["MAX_COPIES", "WrappedProblem", "copies_needed", "tiled"]
