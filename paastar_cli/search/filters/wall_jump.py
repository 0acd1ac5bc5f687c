"""Launch chain ``wall-jump`` (settings ``wall_jump``, ``wall_jump_height``,
``wall_jump_speed``, ``wall_slide_speed``): kicking off a wall, and sliding down one.

*Touching a wall* means that the agent is airborne and a solid tile is right beside its
body: the body does not fit one column over (``valid`` is False there, inside the map — the
map's own side edge is no wall to kick off; a hazard or one-way tile is no wall).

* **Kick.** Touching a wall on side ``s`` (rising or falling), the agent may kick off it:
  a new air time starts at its cell with ``v0y = -sqrt(2 g wall_jump_height)`` and a first
  move diagonally up *away* from the wall (``dx = -s``); ``momentum-preservation`` then
  keeps it from turning back toward that wall (with ``air_control = "full"`` it may turn).
  The kick's air time moves at up to ``wall_jump_speed`` cells/s horizontally (the arc
  filters judge it with that speed: ``FilterContext.air_physics``) until it lands, kicks
  again or air-jumps. Kicks are unlimited (each needs a wall) and do not give back spent
  air jumps. A shaft one column wider than the body is climbed by kicking from wall to wall.
* **Slide.** With ``wall_slide_speed`` set, a falling agent touching a wall on either side
  falls no faster than that while it does. The search lets it let go of the wall, one
  cell down, as the start of a fall from there already moving down at
  ``wall_slide_speed`` (take-off at the cell it let go from, ``v0y = +wall_slide_speed``):
  a slower fall than the arc's drifts farther for the same drop. A release is always at
  the slide's full speed, never slower, so it can only miss a route the game has, never
  add one. Unset (the default), the wall does not slow a fall and nothing is added.

The moves are candidates of their own (:meth:`WallJump.launches`); this filter refuses a
kick with no wall to push off and a release with no wall to slide on. With air jumps too,
the jump button while touching a wall is the kick, as in most games (and in the
simulator): an air jump there is refused.

PASS (``wall_jump``, jump height 2, a 2-column shaft 6 cells deep: A jumps, kicks off the
right wall, then off the left one, and so on up to B)::

    B . . .
    # . . #
    # . . #
    # . . #
    # . . #
    # A . #
    # # # #

FAIL without ``wall_jump`` (the shaft is 5 cells deep and a jump rises 2), and a kick in
the open: "no wall to kick off at (2, 1): the body does not touch a solid tile on its
right".
"""

from __future__ import annotations

import math

from ..context import FilterContext
from ..state import FALLING, GROUNDED, State
from .air_jump import SQRT2, check_height, launch_speed
from .base import Filter, Reject


def check_speed(value: float | None, name: str) -> float | None:
    """A speed in cells/s: positive and finite, or None (unset)."""
    if value is not None and not (
        isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value > 0
    ):
        raise ValueError(f"{name} must be a positive number of cells/s, got {value!r}")
    return None if value is None else float(value)


def touches_wall(ctx: FilterContext, x: int, y: int, side: int) -> bool:
    """Whether a solid tile is right beside the body at ``(x, y)`` on ``side`` (-1 left, 1
    right): the body does not fit one column over, inside the map."""
    nx = x + side
    return 0 <= nx < ctx.width and 0 <= y < ctx.height and not ctx.valid[y][nx]


class WallJump(Filter):
    """Launch filter: a kick needs a wall on the side it pushes off, a slide's release a wall
    beside the agent."""

    id = "wall-jump"

    def __init__(
        self,
        enabled: bool = False,
        height: float | None = None,
        speed: float | None = None,
        slide_speed: float | None = None,
    ) -> None:
        self.enabled = bool(enabled)
        self.height = check_height(height, "wall_jump_height")
        self.speed = check_speed(speed, "wall_jump_speed")
        self.slide_speed = check_speed(slide_speed, "wall_slide_speed")

    def applies(self, ctx: FilterContext) -> bool:  # type: ignore[override]
        """Only with ``wall_jump`` on."""
        return self.enabled

    def launches(self, ctx: FilterContext) -> tuple[tuple[int, int, float, float, int, int], ...]:
        if not self.enabled:
            return ()
        v = launch_speed(ctx, self.height)
        out = [(dx, -1, SQRT2, -v, 0, 1) for dx in (1, -1)]
        if self.slide_speed is not None:
            out.append((0, 1, 1.0, self.slide_speed * ctx.factor, 0, 0))
        return tuple(out)

    def launch_physics(self, ctx: FilterContext):
        """The profile (search cells) a kick's air time is judged with, or None when the
        kick flies at the run speed."""
        if self.speed is None:
            return None
        speed = self.speed * ctx.factor
        if abs(speed - ctx.physics.run_speed) <= 1e-12 * speed:
            return None
        return ctx.physics.with_mechanics(run_speed=speed)

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if state.mode == GROUNDED:
            return cand
        if cand.air_used > state.air_used:  # an air jump: the button kicks off a wall here
            if touches_wall(ctx, state.x, state.y, -1) or touches_wall(ctx, state.x, state.y, 1):
                return Reject(
                    "the agent at {cell} touches a wall: the jump button kicks off it (no air jump there)",
                    cell=(state.x, state.y),
                )
            return cand
        if cand.kick and cand.v0y < 0:
            side = -(cand.x - state.x)  # the wall is opposite the kick's heading
            if touches_wall(ctx, state.x, state.y, side):
                return cand
            return Reject(
                "no wall to kick off at {cell}: the body does not touch a solid tile on its {way}",
                cell=(state.x, state.y),
                way="left" if side < 0 else "right",
            )
        if cand.v0y > 0:  # a slide's release
            if state.mode != FALLING:
                return Reject("the agent at {cell} is rising: it slides only while falling", cell=(state.x, state.y))
            if touches_wall(ctx, state.x, state.y, -1) or touches_wall(ctx, state.x, state.y, 1):
                return cand
            return Reject("no wall to slide on at {cell}", cell=(state.x, state.y))
        return cand
