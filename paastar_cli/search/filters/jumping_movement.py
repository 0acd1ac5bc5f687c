"""Jumping chain ``jumping-movement`` (paper, Figure 4b): an upward move keeps the agent
Jumping; any other move starts the fall, keeping the take-off cell and ``v0``.

Example: J rises to J, then the move right turns the state to F::

    J F
    J .
    # .
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import FALLING, JUMPING, State
from .base import Filter


class JumpingMovement(Filter):
    """Keeps an upward move Jumping; any other move starts the fall (paper, Figure 4b)."""

    id = "jumping-movement"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    def check(self, state: State, cand: State, ctx: FilterContext) -> State:
        mode = JUMPING if cand.y < state.y else FALLING
        if mode == cand.mode:
            return cand
        return State(cand.x, cand.y, mode, state.gx, state.gy, state.v0y, state.air_used, state.kick)
