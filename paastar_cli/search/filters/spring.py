"""Post-filter ``spring`` (tile class ``spring``, setting ``spring_height``): landing on a
spring, or walking onto one, bounces the agent up to ``spring_height`` cells.

A spring is solid (the body never enters it) but holds nothing up: a position whose only
support is springs is no ground position (``BodyGrid.spring_below``), so the agent never
stands there. This filter turns every candidate that arrives there — the end of a fall or
a jump, or a walk off a ledge onto the spring — into the start of a new air time: Jumping,
take-off at the candidate, ``v0y = -sqrt(2 g spring_height)``. The bounce always rises to
``spring_height`` (a game whose spring adds the jump button's boost is not modelled), and
from its apex the air time goes on as any jump's, so the arc filters judge it.

It runs only on levels with a spring (``search/moves.py`` adds it then) and has no batch
form: its air time starts away from the jump graph's take-off cell, which the arc filters'
batch forms cannot express, so the graph of such a level is built by the scalar builder.

PASS (``spring_height = 3``: A walks right onto the spring ``*`` and is thrown up to the
ledge B, 3 cells above, that a 1.5-cell jump never reaches)::

    . . . B
    . . . #
    . . . #
    A . . #
    # * # #

FAIL without the spring (the same cell solid ground: the ledge is 3 cells up).
"""

from __future__ import annotations

import math

from ..context import FilterContext
from ..state import JUMPING, State
from .base import Filter, Reject

DEFAULT_SPRING_HEIGHT = 7.0  # cells: twice the default jump height (3.5), a typical spring


class Spring(Filter):
    """Post-filter: landing on or walking onto a spring bounces the agent up ``spring_height``
    cells."""

    id = "spring"

    def __init__(self, height: float = DEFAULT_SPRING_HEIGHT) -> None:
        if not (math.isfinite(height) and height > 0):
            raise ValueError(f"spring_height must be a positive number of cells, got {height!r}")
        self.height = height

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        below = getattr(ctx.body, "spring_below", None)
        return below is not None and bool(below.any())

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        x, y = cand.x, cand.y
        if not ctx.body.spring_below[y, x] or (cand.mode == JUMPING and cand.gx == x and cand.gy == y):
            return cand
        # In search cells: gravity is scaled by the factor, and so is the height.
        v = math.sqrt(2.0 * ctx.physics.gravity * self.height * ctx.factor)
        return State(x, y, JUMPING, x, y, -v)
