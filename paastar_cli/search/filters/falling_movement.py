"""Falling chain ``falling-movement`` (paper, Figure 4c): the candidate stays Falling, with
the take-off cell and ``v0`` of the air time it belongs to."""

from __future__ import annotations

from ..context import FilterContext
from .base import Filter
from ..state import FALLING, State


class FallingMovement(Filter):
    id = "falling-movement"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    def check(self, state: State, cand: State, ctx: FilterContext) -> State:
        if cand.mode == FALLING and cand.gx == state.gx and cand.gy == state.gy:
            return cand
        return State(cand.x, cand.y, FALLING, state.gx, state.gy, state.v0y)
