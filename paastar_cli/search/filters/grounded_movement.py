"""Grounded chain ``grounded-movement`` (paper, Figure 4a): a move from the ground becomes a
jump, a walk or the start of a fall. It transforms every move (only a coyote candidate onto ground, a duplicate of the walk, is rejected).

* ``dy = -1`` -> Jumping, take-off here, ``v0 = (v0x, v0y)`` (the candidate's ``v0y``: the
  take-off speed the search chose among a variable jump's, see ``Problem.successors``);
* ``dy = 0`` -> Grounded if the destination is ground, else Falling with ``v0y = 0``
  (walking off a ledge);
* ``dy = +1`` -> Falling with ``v0y = 0``;
* with coyote time, a sideways move that carries a take-off speed (``Problem.successors``
  builds one per speed) -> Jumping from here when it steps off the ledge (a jump started
  after walking off: its arcs are the exact filter's coyote arcs), rejected onto ground
  (that is the walk).

Example: from A, moving right onto the ledge's edge starts a fall::

    A .
    # .
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import FALLING, GROUNDED, JUMPING, State
from .base import Filter, Reject

# A coyote candidate (a sideways move carrying a take-off speed) onto ground is the walk
# itself, which the move's plain candidate already gives.
_NOT_OFF_A_LEDGE = Reject("a coyote jump starts off a ledge, not on the ground")


class GroundedMovement(Filter):
    """Turns a move from the ground into a jump, a walk or the start of a fall (paper, Figure
    4a); rejects only a coyote candidate onto ground."""

    id = "grounded-movement"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        dy = cand.y - state.y
        x, y = cand.x, cand.y
        if dy < 0:  # the candidate carries the take-off speed chosen (a variable jump)
            return State(x, y, JUMPING, state.x, state.y, cand.v0y if cand.v0y < 0 else ctx.jump_v0y)
        if dy == 0 and cand.v0y < 0:  # a coyote jump: off the ledge, then the jump
            if ctx.is_ground(x, y):
                return _NOT_OFF_A_LEDGE
            return State(x, y, JUMPING, state.x, state.y, cand.v0y)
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
        if cand.v0y < 0:  # a coyote jump, only where the step leaves the ledge
            return [(State(x, y, JUMPING, state.x, state.y, cand.v0y), origins[~on_ground])]
        return [(State(x, y, GROUNDED, x, y, 0.0), origins[on_ground]), (falling, origins[~on_ground])]
