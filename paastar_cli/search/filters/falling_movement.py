"""Falling chain ``falling-movement`` (paper, Figure 4c): the candidate stays Falling, with
the take-off cell and ``v0`` of the air time it belongs to."""

from __future__ import annotations

from ..context import FilterContext
from ..state import FALLING, State
from .base import Filter


class FallingMovement(Filter):
    """Keeps a falling candidate Falling, with its air time's take-off cell and ``v0`` (paper,
    Figure 4c)."""

    id = "falling-movement"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    def check(self, state: State, cand: State, ctx: FilterContext) -> State:
        if cand.mode == FALLING and cand.gx == state.gx and cand.gy == state.gy:
            return cand
        return State(cand.x, cand.y, FALLING, state.gx, state.gy, state.v0y, state.air_used, state.kick)
