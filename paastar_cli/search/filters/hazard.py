"""Universal filter ``hazard``: the agent's body must never touch a hazard cell (``^``).

Hazards are a tile class beyond the paper's solid/non-solid grid (spikes, lava): they do not
block the body and hold nothing up, but a position whose body overlaps one is death, so the
candidate is rejected (``BodyGrid.hazard``). It runs right after ``valid-cell`` in every
chain. A diagonal move also passes one of the two cardinal neighbours it cuts between
(``blocked-diagonal``'s reading of Figure 5a); when neither of them is clear and at least one
touches a hazard, the body must brush that hazard to get past the corner, and the move is
rejected too. (Both neighbours solid is ``blocked-diagonal``'s rejection, not this one.)

Air paths are held to the same rule by ``jump-trajectory``, whose lines must be clear of
hazards as well as of solid cells.

PASS (walking on the floor beside the spikes)::

    A B ^
    # # #

FAIL (a step right onto the spikes: "the agent's body touches the hazard at (1, 0)")::

    A ^
    # #

FAIL (the only way round the corner is through the spikes at (1, 1))::

    # B
    A ^
    # #
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject


class Hazard(Filter):
    id = "hazard"

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """False on a level without a hazard: every candidate passes (see ``ChainSet``)."""
        return ctx.has_hazard

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if not ctx.has_hazard:
            return cand
        x, y = cand.x, cand.y
        if ctx.is_hazard(x, y):
            return Reject(
                "the agent's body touches the hazard at {hazard}",
                hazard=ctx.body.first_hazard(x, y),
                cell=(x, y),
            )
        dx, dy = x - state.x, y - state.y
        if dx and dy:
            side_a, side_b = (state.x + dx, state.y), (state.x, state.y + dy)
            if not (ctx.is_clear(*side_a) or ctx.is_clear(*side_b)):
                side = side_a if ctx.is_hazard(*side_a) else side_b if ctx.is_hazard(*side_b) else None
                if side is not None:
                    return Reject(
                        "diagonal move from {start} to {end} passes {side}, where the agent's "
                        "body touches the hazard at {hazard} (the other side is no way round either)",
                        start=(state.x, state.y),
                        end=(x, y),
                        side=side,
                        hazard=ctx.body.first_hazard(*side),
                        cell=(x, y),
                    )
        return cand

    def batch(self, state: State, cand: State, grid, origins):
        """Every take-off cell in ``origins`` at once (see search/jumpgraph.py)."""
        if not grid.ctx.has_hazard:
            return [(cand, origins)]
        keep = ~grid.hazard_at(origins, cand.x, cand.y)
        dx, dy = cand.x - state.x, cand.y - state.y
        if dx and dy:
            a, b = (state.x + dx, state.y), (state.x, state.y + dy)
            no_clear_side = ~(grid.clear_at(origins, *a) | grid.clear_at(origins, *b))
            keep &= ~(no_clear_side & (grid.hazard_at(origins, *a) | grid.hazard_at(origins, *b)))
        return [(cand, origins[keep])]
