"""Falling chain ``downward-only`` (paper, Figure 5d): while falling, only downward and
diagonal-downward moves are allowed.

PASS (F falls down-right)::

    F .
    . F

FAIL (F cannot move up)::

    . X
    F .
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject


class DownwardOnly(Filter):
    id = "downward-only"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    @staticmethod
    def allows_move(dx: int, dy: int, side: int) -> bool:
        """The verdict depends on the move alone, so searches may skip the other moves
        before building a candidate (see ``ChainSet.moves``)."""
        return dy == 1

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if cand.y - state.y == 1:
            return cand
        way = "up" if cand.y < state.y else "sideways"
        return Reject(
            "cannot move {way} from {start} to {end} while falling",
            way=way,
            start=(state.x, state.y),
            end=(cand.x, cand.y),
        )
