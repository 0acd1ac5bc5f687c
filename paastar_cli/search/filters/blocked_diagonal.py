"""Universal filter ``blocked-diagonal``: a diagonal move is rejected when both cardinal
neighbours it passes between are blocked for the agent's body (paper, Figure 5a).

PASS (one side open)::

    . B
    A #

FAIL (squeezing between two corners)::

    # B
    A #
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject


class BlockedDiagonal(Filter):
    id = "blocked-diagonal"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        dx, dy = cand.x - state.x, cand.y - state.y
        if dx == 0 or dy == 0:
            return cand
        if ctx.is_valid(state.x + dx, state.y) or ctx.is_valid(state.x, state.y + dy):
            return cand
        return Reject(
            "diagonal move from {start} to {end} squeezes between the blocked cells "
            "{side_a} and {side_b}",
            start=(state.x, state.y),
            end=(cand.x, cand.y),
            side_a=(state.x + dx, state.y),
            side_b=(state.x, state.y + dy),
        )

    def batch(self, state: State, cand: State, grid, origins):
        dx, dy = cand.x - state.x, cand.y - state.y
        if dx == 0 or dy == 0:
            return [(cand, origins)]
        open_side = grid.valid_at(origins, state.x + dx, state.y) | grid.valid_at(origins, state.x, state.y + dy)
        return [(cand, origins[open_side])]
