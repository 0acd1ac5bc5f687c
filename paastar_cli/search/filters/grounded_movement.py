"""Grounded chain ``grounded-movement`` (paper, Figure 4a): a move from the ground becomes a
jump, a walk or the start of a fall. It always transforms and never rejects.

* ``dy = -1`` -> Jumping, take-off here, ``v0 = (v0x, v0y)`` (the candidate's ``v0y``: the
  take-off speed the search chose among a variable jump's, see ``Problem.successors``);
* ``dy = 0`` -> Grounded if the destination is ground, else Falling with ``v0y = 0``
  (walking off a ledge);
* ``dy = +1`` -> Falling with ``v0y = 0``.

Example: from A, moving right onto the ledge's edge starts a fall::

    A .
    # .
"""

from __future__ import annotations

from ..context import FilterContext
from .base import Filter
from ..state import FALLING, GROUNDED, JUMPING, State


class GroundedMovement(Filter):
    id = "grounded-movement"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State:
        dy = cand.y - state.y
        x, y = cand.x, cand.y
        if dy < 0:  # the candidate carries the take-off speed chosen (a variable jump)
            return State(x, y, JUMPING, state.x, state.y, cand.v0y if cand.v0y < 0 else ctx.jump_v0y)
        if dy == 0 and ctx.is_ground(x, y):
            return State(x, y, GROUNDED, x, y, 0.0)
        return State(x, y, FALLING, state.x, state.y, 0.0)

    def batch(self, state: State, cand: State, grid, origins):
        dy = cand.y - state.y
        x, y = cand.x, cand.y
        if dy < 0:
            v0y = cand.v0y if cand.v0y < 0 else grid.jump_v0y
            return [(State(x, y, JUMPING, state.x, state.y, v0y), origins)]
        falling = State(x, y, FALLING, state.x, state.y, 0.0)
        if dy > 0:
            return [(falling, origins)]
        on_ground = grid.ground_at(origins, x, y)
        return [(State(x, y, GROUNDED, x, y, 0.0), origins[on_ground]), (falling, origins[~on_ground])]
