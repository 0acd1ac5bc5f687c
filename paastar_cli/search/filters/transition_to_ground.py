"""Post-filter ``transition-to-ground`` (paper, Section 3): a candidate on a ground cell
becomes Grounded there, with the jump origin reset to it and ``v0 = (0, 0)``."""

from __future__ import annotations

from ..context import FilterContext
from .base import Filter
from ..state import GROUNDED, State


class TransitionToGround(Filter):
    id = "transition-to-ground"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State:
        if cand.mode == GROUNDED or not ctx.is_ground(cand.x, cand.y):
            return cand
        return State(cand.x, cand.y, GROUNDED, cand.x, cand.y, 0.0)

    def batch(self, state: State, cand: State, grid, origins):
        if cand.mode == GROUNDED:
            return [(cand, origins)]
        on_ground = grid.ground_at(origins, cand.x, cand.y)
        landed = State(cand.x, cand.y, GROUNDED, cand.x, cand.y, 0.0)
        return [(landed, origins[on_ground]), (cand, origins[~on_ground])]
