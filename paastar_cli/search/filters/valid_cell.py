"""Universal filter ``valid-cell``: the agent's whole body must fit at the candidate.

PASS (1x1 agent, moving right from A to B)::

    A B

FAIL (the 1x2 agent's head would enter the solid cell above B)::

    . #
    A B
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject


class ValidCell(Filter):
    id = "valid-cell"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        x, y = cand.x, cand.y
        if 0 <= x < ctx.width and 0 <= y < ctx.height and ctx.valid[y][x]:
            return cand
        return Reject("the agent's body does not fit at {cell}", cell=(x, y))

    def batch(self, state: State, cand: State, grid, origins):
        """Every take-off cell in ``origins`` at once (see search/jumpgraph.py)."""
        return [(cand, origins[grid.valid_at(origins, cand.x, cand.y)])]
