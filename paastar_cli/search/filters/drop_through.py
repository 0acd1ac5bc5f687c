"""Filter ``one-way-drop-through`` (setting ``drop_through``): ``one-way-platform`` with the
drop most games allow: holding down and pressing jump while standing on a one-way platform
falls through it.

It replaces ``one-way-platform`` in the chains when ``drop_through`` is on. The one
difference: a move straight down (``dx = 0``, ``dy = +1``) from a Grounded state is not
rejected: the agent drops into the platform and falls on from rest (``v0y = 0``). A second
filter, ``drop-through``, right after ``grounded-movement``, starts that fall's air time in
the platform's row (take-off there, from rest), so the arc filters sweep it from below the
platform's top instead of landing it back on the platform; starting from rest one cell
lower can only shorten the fall's drift, never lengthen it. That filter has no batch form
(the exact sweep's batch tables only start air times on ground cells), so with
``drop_through`` on, the jump graph is built by its scalar builder: the same edges, slower. Feet
inside the platform's row may go on down (``one-way-platform``'s rule), so the fall
continues below it. Every other move is judged as by ``one-way-platform``: in the air the
platform still holds (the agent lands on it), and a diagonal step down into it is refused.
A platform two cells thick is dropped through one row at a time: the second row is under
feet that stand inside the first, which counts as standing on it again.

PASS (A, standing on the platform, drops through it and lands on the floor at B)::

    A .
    = =
    . .
    B .
    # #

FAIL (A, falling from above, cannot pass the platform: it lands on it)::

    A .
    . .
    = =
"""

from __future__ import annotations

from ..context import FilterContext
from ..state import FALLING, GROUNDED, State
from .base import Filter, Reject
from .one_way_platform import OneWayPlatform


class OneWayDropThrough(OneWayPlatform):
    """``one-way-platform`` that lets a Grounded agent drop straight down through the platform it
    stands on."""

    id = "one-way-drop-through"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if state.mode == GROUNDED and cand.x == state.x and cand.y == state.y + 1:
            return cand
        return super().check(state, cand, ctx)

    def batch(self, state: State, cand: State, grid, origins):
        if state.mode == GROUNDED and cand.x == state.x and cand.y == state.y + 1:
            return [(cand, origins)]
        return super().batch(state, cand, grid, origins)


class DropThroughStart(Filter):
    """A drop through the one-way platform underfoot starts a fall from rest at the cell below (its
    own origin)."""

    id = "drop-through"

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        return ctx.has_one_way

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if (
            state.mode == GROUNDED
            and cand.mode == FALLING
            and cand.x == state.x
            and cand.y == state.y + 1
            and ctx.one_way_below[state.y][state.x]
        ):
            return State(cand.x, cand.y, FALLING, cand.x, cand.y, 0.0)
        return cand
