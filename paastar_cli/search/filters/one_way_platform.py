"""Filter ``one-way-platform``: a one-way platform (``=``) is solid from above only.

One-way platforms are a tile class beyond the paper's solid/non-solid grid. They never
block the body (``valid-cell`` lets it overlap them, so the agent jumps up through them and
walks or drifts sideways inside them), and a position with one directly under the body is
ground (``BodyGrid.ground``), so the agent lands and stands on them. This filter supplies
the other half: the body's feet may not move down into a one-way cell from above.

A move with ``dy = +1`` takes the feet from row ``y`` into row ``y + 1``; it is rejected
when row ``y + 1`` has a one-way cell under the body's columns before the move (the
platform the agent stands on, or would be falling onto) or after it (a diagonal step or fall
onto the platform's end, which would cut into it from above where a solid cell would have
stopped the move). That is the cells ``min(x, x') .. max(x, x') + width - 1`` of row
``y + 1``, ``BodyGrid.one_way_below`` at ``(x, y)`` and ``(x', y)``. Moves up and sideways
are never rejected. Feet already inside a one-way row (the body is still on its way up
through it) may go down again: they are below the platform's top.

The filter runs in all three chains: on the ground (stepping or dropping down from a
platform), while jumping (the first move past the apex may be down or diagonally down) and
while falling (every move is down). In the air a state directly above a one-way cell is
already Grounded (``transition-to-ground``), so there only the diagonal case can fire.

Not modelled: dropping through a one-way platform on purpose (holding down, as many games
allow). Each one-way cell is solid from above, so a platform two cells thick also holds a
body whose feet are inside its top row.

PASS (A, standing on the platform, walks along it to B)::

    A B
    = =

PASS (A jumps up through the platform, into the ``=`` cell and on to B, where it lands)::

    B .
    = .
    A .
    # #

FAIL (A, standing on the platform, moves down into it: dropping through is not modelled)::

    A .
    = =

FAIL (A, falling, moves diagonally into the platform's end: "the move down from (0, 0) to
(1, 1) would take the agent's feet down through the one-way platform at (1, 1), which is
solid from above")::

    A . .
    . = =
    . . .
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject


class OneWayPlatform(Filter):
    id = "one-way-platform"

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """False on a level without a one-way cell: every candidate passes (see ``ChainSet``)."""
        return ctx.has_one_way

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if cand.y - state.y != 1 or not ctx.has_one_way:
            return cand
        x, y = state.x, state.y
        if not 0 <= y < ctx.height:
            return cand
        below = ctx.one_way_below[y]
        if (0 <= x < ctx.width and below[x]) or (0 <= cand.x < ctx.width and below[cand.x]):
            lo, hi = min(x, cand.x), max(x, cand.x) + ctx.body.width - 1
            return Reject(
                "the move down from {start} to {end} would take the agent's feet down "
                "through the one-way platform at {cell}, which is solid from above",
                start=(x, y),
                end=(cand.x, cand.y),
                cell=ctx.body.first_one_way(y + 1, lo, hi),
            )
        return cand

    def batch(self, state: State, cand: State, grid, origins):
        """Every take-off cell in ``origins`` at once (see search/jumpgraph.py)."""
        if cand.y - state.y != 1 or not grid.ctx.has_one_way:
            return [(cand, origins)]
        through = grid.one_way_below_at(origins, state.x, state.y)
        if cand.x != state.x:
            through |= grid.one_way_below_at(origins, cand.x, state.y)
        return [(cand, origins[~through])]
