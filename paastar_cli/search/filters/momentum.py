"""Jumping and falling chains ``momentum-preservation`` (paper, Figure 5c): no horizontal
reversal in the air, ``sign(x - x_g) * sign(dx) = -1`` is rejected. Straight above the
take-off cell the agent may still choose either side. With ``air_control = "full"`` the
agent may turn back, and the filter does not apply.

PASS (J drifts further right of take-off G)::

    . J J
    G . .

FAIL (J, right of take-off, turns back left to X)::

    X J .
    . G .    (G took off, J is up and to the right)
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject, sign


class MomentumPreservation(Filter):
    id = "momentum-preservation"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """``air_control = "full"`` lets the agent turn back in the air: nothing to check."""
        return ctx.physics.air_control != "full"

    @staticmethod
    def allows_move(dx: int, dy: int, side: int) -> bool:
        """Decided by the move and the side of take-off alone (see ``ChainSet.moves``)."""
        return side * sign(dx) != -1

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        side = sign(state.x - state.gx)
        step = sign(cand.x - state.x)
        if side * step != -1:
            return cand
        return Reject(
            "cannot turn {way} in the air at {start}: the jump from {origin} is already "
            "heading {heading}",
            way="left" if step < 0 else "right",
            heading="right" if side > 0 else "left",
            start=(state.x, state.y),
            origin=(state.gx, state.gy),
        )
