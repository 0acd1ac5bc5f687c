"""Post-filter ``wrap`` (setting ``wrap = horizontal | vertical | both``): leaving one side
of the map enters the opposite side, as Kid Icarus's screens do horizontally.

The search runs on the level repeated around itself (:class:`paastar_cli.search.wrap.WrappedProblem`:
enough copies on each side that no single air time leaves them), and this filter folds
every Grounded state back into the middle copy. An air state keeps the coordinates of its
own air time (its take-off is always in the middle copy), so the arc filters see an ordinary
unwrapped arc; where it lands is folded. Two states that differ by a whole number of map
widths are then one state, and reachability on the repeated map equals reachability on
the wrapped one.

PASS (``wrap = horizontal``: A walks off the left edge and comes in on the right at B)::

    . . . .
    A # # B
    # # # #

FAIL without wrap (the same move leaves the map: "the agent's body does not fit")::

    A # # B
    # # # #
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..context import FilterContext
from ..state import GROUNDED, State
from .base import Filter, Reject

WRAPS = ("none", "horizontal", "vertical", "both")


@dataclass(frozen=True)
class WrapGeometry:
    """The middle copy on the search grid: columns ``x0 .. x0 + period_x - 1`` (period 0: no
    horizontal wrap) and rows ``y0 .. y0 + period_y - 1``, in search (fine) cells."""

    period_x: int = 0
    x0: int = 0
    period_y: int = 0
    y0: int = 0

    def fold(self, x: int, y: int) -> tuple[int, int]:
        """The middle copy's cell of the same place.

        >>> WrapGeometry(10, 20).fold(33, 4), WrapGeometry(10, 20).fold(19, 4)
        ((23, 4), (29, 4))
        """
        if self.period_x:
            x -= ((x - self.x0) // self.period_x) * self.period_x
        if self.period_y:
            y -= ((y - self.y0) // self.period_y) * self.period_y
        return x, y


@dataclass(eq=False)
class WrapContext(FilterContext):
    """A filter context that knows its map wraps around (built by ``WrappedProblem``)."""

    wrap: WrapGeometry = field(default_factory=WrapGeometry)
    # The ground positions of the middle copy: the only take-offs the jump graph starts air
    # times from (every landing is folded there).
    take_off_mask: np.ndarray | None = None


class Wrap(Filter):
    """Post-filter: folds every Grounded state back into the middle copy of a wrapped map."""

    id = "wrap"

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """Only on a wrapped problem's context."""
        return isinstance(ctx, WrapContext) and bool(ctx.wrap.period_x or ctx.wrap.period_y)

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if cand.mode != GROUNDED or not isinstance(ctx, WrapContext):
            return cand
        x, y = ctx.wrap.fold(cand.x, cand.y)
        if x == cand.x and y == cand.y:
            return cand
        return State(x, y, GROUNDED, x, y, 0.0)

    def batch(self, state: State, cand: State, grid, origins: np.ndarray) -> list:
        """Every take-off cell in ``origins`` at once: the landing is folded per origin, so
        the relative state shifts by whole periods (see search/jumpgraph.py)."""
        ctx = grid.ctx
        if cand.mode != GROUNDED or not isinstance(ctx, WrapContext) or not len(origins):
            return [(cand, origins)]
        geo = ctx.wrap
        oy, ox = np.divmod(origins, grid.pw)
        ax, ay = ox - grid.pad_x + cand.x, oy - grid.pad_y + cand.y
        kx = (ax - geo.x0) // geo.period_x if geo.period_x else np.zeros_like(ax)
        ky = (ay - geo.y0) // geo.period_y if geo.period_y else np.zeros_like(ay)
        out = []
        for a, b in set(zip(kx.tolist(), ky.tolist(), strict=False)):
            sel = (kx == a) & (ky == b)
            x, y = cand.x - a * geo.period_x, cand.y - b * geo.period_y
            out.append((State(x, y, GROUNDED, x, y, 0.0), origins[sel]))
        return out
