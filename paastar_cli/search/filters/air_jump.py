"""Launch chain ``air-jump`` (settings ``air_jumps``, ``air_jump_height``): a double jump,
or more. While airborne — rising or falling, after a jump, a walk off a ledge, a spring or
a wall kick — the agent may jump again from where it is, up to ``air_jumps`` times before
it next stands on ground (landing resets the count; the state's ``air_used`` holds how many
are spent).

An air jump starts a new air time at the agent's cell: take-off there, ``v0y =
-sqrt(2 g air_jump_height)``, and a first move up (straight or diagonal, either way: the
new air time has no heading yet, so ``momentum-preservation`` lets it turn, as most games
let a double jump change direction). From there the arc filters judge it as any jump's.
It has one height: a shorter air jump (releasing the button early) is not tried; a ceiling
still cuts it (a bonk). A spring's bounce is a landing and resets the count too. An air
jump starts when the body is aligned with a cell (the search's positions), so the part of
the rise above the last whole cell before it is not used: a 1.5-cell jump and a 1.5-cell air
jump reach 2.5 cells, not 3. That can only miss a route, never add one.

The moves are candidates of their own (:meth:`AirJump.launches`); this filter refuses one
when no air jump is left.

PASS (``air_jumps = 1``, jump height 1.5: A jumps, jumps again one cell up and lands on
the ledge B, 2 cells up, that a single 1.5-cell jump never reaches)::

    . . . . B .
    . . . . # .
    . A . . # .
    # # # # # #

FAIL with ``air_jumps = 0`` ("needs 2.0 cells of height, a jump reaches 1.5"), and a
second air jump with ``air_jumps = 1`` ("no air jump left at (x, y): 1 of 1 spent since
the last landing").
"""

from __future__ import annotations

import math

from ..context import FilterContext
from ..state import State
from .base import Filter, Reject

MAX_AIR_JUMPS = 8  # each spent count is a copy of the air states: bounded, as a game's are


def check_air_jumps(value: object) -> int:
    """``air_jumps`` as given: a whole number from 0 to :data:`MAX_AIR_JUMPS`.

    >>> check_air_jumps(1)
    1
    >>> check_air_jumps(-1)
    Traceback (most recent call last):
    ...
    ValueError: must be a whole number from 0 to 8, got -1
    """
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_AIR_JUMPS:
        raise ValueError(f"must be a whole number from 0 to {MAX_AIR_JUMPS}, got {value!r}")
    return value


def check_height(value: float | None, name: str) -> float | None:
    """A move's height in cells: positive and finite, or None (the jump height)."""
    if value is not None and not (
        isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value > 0
    ):
        raise ValueError(f"{name} must be a positive number of cells, got {value!r}")
    return None if value is None else float(value)


def launch_speed(ctx: FilterContext, height: float | None) -> float:
    """|v0y| in search cells/s of a move rising ``height`` file cells (None: the profile's jump
    height): ``sqrt(2 g h)`` with g and h both in search cells."""
    if height is None:
        return ctx.physics.jump_speed
    return math.sqrt(2.0 * ctx.physics.gravity * height * ctx.factor)


SQRT2 = 2.0**0.5


class AirJump(Filter):
    """Launch filter: refuses an air jump when all ``count`` are spent; its moves start a new air
    time ``height`` cells high where the agent is."""

    id = "air-jump"

    def __init__(self, count: int = 0, height: float | None = None) -> None:
        self.count = check_air_jumps(count)
        self.height = check_height(height, "air_jump_height")

    def applies(self, ctx: FilterContext) -> bool:  # type: ignore[override]
        """Only with at least one air jump."""
        return self.count > 0

    def launches(self, ctx: FilterContext) -> tuple[tuple[int, int, float, float, int, int], ...]:
        if not self.count:
            return ()
        v = launch_speed(ctx, self.height)
        return tuple((dx, -1, SQRT2 if dx else 1.0, -v, 1, 0) for dx in (0, 1, -1))

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if cand.air_used <= state.air_used:  # another launch (a wall kick): not ours
            return cand
        if cand.air_used > self.count:
            return Reject(
                "no air jump left at {cell}: {count} of {count} spent since the last landing",
                cell=(state.x, state.y),
                count=self.count,
            )
        return cand
