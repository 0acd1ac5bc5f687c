"""Grounded chain ``ladder``: climbing a ladder (tile class ``ladder``, text ``|``).

A position whose body overlaps a ladder cell is a ground position (``BodyGrid.climb``): the
agent holds on there, so an air path that enters a ladder catches it (Mega Man's press-up
grab), and the top of a ladder is a floor (a ladder cell directly under the body holds it up).
This filter runs after ``grounded-movement``, which has turned a move up into a jump:

* straight up, or down in any direction, from or onto a ladder position is a *climb*: the
  candidate stays Grounded (at ``climb_speed``; the speed only matters to the simulator's
  clock);
* any other move up from a position where the agent only hangs on the ladder (``BodyGrid.hang``:
  nothing to stand on) is rejected: there is no jumping off the middle of a ladder; the agent
  climbs to the top and jumps from there, or steps off sideways (a walk off a ledge: it falls
  from rest) or lets go downward;

Moves from a position where the agent stands (on a floor, or on the ladder's top) are jumps
as usual, except straight up onto the ladder, which is a climb.

PASS (A, at the foot of the ladder, climbs to B, then steps up to C on the ladder's top)::

    C .
    | .
    B .
    | .
    A .
    # #

FAIL (A, hanging in the middle of the ladder, jumps up and to the right: "cannot jump from
the ladder at (0, 2)"; the ceiling over the ladder leaves no top to jump from)::

    # .
    | B
    A .
    | .
    # #
"""

from __future__ import annotations

import numpy as np

from ..context import FilterContext
from ..state import GROUNDED, State
from .base import Filter, Reject


def _padded_grids(grid) -> tuple[np.ndarray, np.ndarray]:
    """``climb`` and ``hang`` in the jump graph's padded layout (see ``BatchGrid``), built
    once per grid (the grid lives for one graph build)."""
    cached = getattr(grid, "_ladder_grids", None)
    if cached is None:
        body = grid.ctx.body
        h, w = body.climb.shape
        ph = len(grid.valid) // grid.pw

        def padded(a: np.ndarray) -> np.ndarray:
            out = np.zeros((ph, grid.pw), dtype=bool)
            out[grid.pad_y : grid.pad_y + h, grid.pad_x : grid.pad_x + w] = a
            return out.ravel()

        cached = (padded(body.climb), padded(body.hang))
        grid._ladder_grids = cached
    return cached


class Ladder(Filter):
    """Climbing: moves on and off ladder cells for a Grounded agent holding on (tile class
    ``ladder``)."""

    id = "ladder"

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """False on a level without ladders: every candidate passes unchanged."""
        return bool(ctx.body.climb.any())

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if state.mode != GROUNDED or cand.mode == GROUNDED:
            return cand
        climb = ctx.body.climb
        on = climb[state.y, state.x] or climb[cand.y, cand.x]
        dy = cand.y - state.y
        if on and ctx.ground[cand.y][cand.x] and (dy > 0 or (dy < 0 and cand.x == state.x)):
            return State(cand.x, cand.y, GROUNDED, cand.x, cand.y, 0.0)
        if dy < 0 and ctx.body.hang[state.y, state.x]:
            return Reject(
                "cannot jump from the ladder at {cell}: climb to its top or step off sideways",
                cell=(state.x, state.y),
            )
        return cand

    def batch(self, state: State, cand: State, grid, origins: np.ndarray) -> list:
        """Every take-off cell in ``origins`` at once (see search/jumpgraph.py)."""
        dy = cand.y - state.y
        if state.mode != GROUNDED or cand.mode == GROUNDED or dy == 0:
            return [(cand, origins)]
        climb, hang = _padded_grids(grid)
        here = origins + (state.y * grid.pw + state.x)
        there = origins + (cand.y * grid.pw + cand.x)
        if dy > 0 or cand.x == state.x:
            moved = (climb[here] | climb[there]) & grid.ground[there]
        else:
            moved = np.zeros(len(origins), dtype=bool)
        rest = ~moved & ~hang[here] if dy < 0 else ~moved
        return [
            (State(cand.x, cand.y, GROUNDED, cand.x, cand.y, 0.0), origins[moved]),
            (cand, origins[rest]),
        ]
