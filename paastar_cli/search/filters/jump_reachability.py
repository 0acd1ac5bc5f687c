"""Jumping and falling chains ``jump-reachability`` (paper, Section 3, Figure 5b).

Uniformly accelerated motion on y and uniform motion on x: the candidate, ``dx`` across and
``dy`` down from the take-off cell, is reachable when some ``t > 0`` has
``dy = v0y t + g t^2 / 2`` and ``v0x t >= |dx|_adjusted``.

``|dx|_adjusted`` is the horizontal travel the move needs, in cells. A position is the cell
the body is aligned with, so a jump travels ``|dx|``: from aligned over the take-off cell to
aligned over the target. Walking off a ledge (``v0y = 0``) the body stays supported until it
has cleared the edge, so the first cell is walked on the ground and the fall itself needs
``|dx| - 1``. With jump distance D a full jump on flat ground therefore goes from x to x + D
and clears a pit of D - 1 cells. Heights need no adjustment: on the ground the feet are at
the bottom of the take-off cell, and a cell ``k`` rows up is entered by rising ``k`` cells.
The latest root of the quadratic is the one that leaves the most horizontal time.

PASS (H = 3.5: J stands on a 3-cell step)::

    J .
    # .
    # .
    # G

FAIL (a 4-cell step: "needs 4.0 cells of height, a jump reaches 3.5")::

    X .
    # .
    # .
    # .
    # G
"""

from __future__ import annotations

from ...physics import EPS, PhysicsProfile
from ..context import FilterContext
from ..state import State
from .base import Filter, Reject

_MISSING = object()


def adjusted_run(dx: int, v0y: float) -> int:
    """Horizontal travel, in cells, that an air move ``dx`` columns from take-off needs. A
    wall slide's release (``v0y > 0``, ``filters/wall_jump.py``) starts in the air beside the
    wall: no ledge to clear, so it travels ``|dx|`` as a jump does.

    >>> adjusted_run(5, -20.0), adjusted_run(-1, -20.0), adjusted_run(1, 0.0), adjusted_run(3, 0.0)
    (5, 1, 0, 2)
    >>> adjusted_run(3, 2.0)
    3
    """
    return abs(dx) if v0y != 0 else max(abs(dx) - 1, 0)


def reach(physics: PhysicsProfile, dx: int, dy: int, v0y: float) -> Reject | None:
    """None when (dx, dy) from the take-off cell is reachable with initial ``v0y``."""
    rise = float(-dy)
    limit = physics.rise_limit(v0y)
    if rise > limit + EPS:
        if v0y < 0:
            return Reject(
                "needs {need:.1f} cells of height, a jump reaches {limit:.1f}",
                need=rise,
                limit=limit,
            )
        return Reject(
            "needs {need:.1f} cells of height, a fall from a ledge cannot rise", need=rise
        )
    times = physics.times_at_drop(v0y, float(dy))
    assert times is not None  # guaranteed by the height test above
    run = float(adjusted_run(dx, v0y))
    late = 0.0
    if v0y < 0 and physics.coyote_time > 0:
        # A coyote jump starts up to 1 + v0x c cells out (off the ledge, then up to c s of
        # the walk-off) and lower, which only shortens its time to any height: a bound
        # that keeps every arc the exact filter's coyote jumps can fly.
        late = 1.0 + physics.run_speed * physics.coyote_time
    covered = physics.run_speed * times[1]
    if run > covered + late + EPS:
        where = "above" if dy < 0 else "below" if dy > 0 else "level with"
        return Reject(
            "needs {need:.1f} cells of horizontal travel, a {kind} covers {covered:.1f} "
            "by the time it is {height:.1f} cells {where} the take-off"
            + (" (a late jump off the ledge at most {late:.1f} more)" if late else ""),
            need=run,
            covered=covered,
            height=float(abs(dy)),
            where=where,
            kind="jump" if v0y < 0 else "fall",
            **({"late": late} if late else {}),
        )
    return None


class JumpReachability(Filter):
    """Rejects air cells beyond the reach of the jump's parabola (paper, Section 3, Figure 5b)."""

    id = "jump-reachability"
    # Reads no grid: the jump graph may run it once on a state relative to take-off.
    grid_free = True

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        key = (cand.x - cand.gx, cand.y - cand.gy, cand.v0y, cand.kick)
        verdict = ctx.caches.reach.get(key, _MISSING)
        if verdict is _MISSING:
            verdict = ctx.caches.reach[key] = reach(ctx.air_physics(cand.kick), *key[:3])
        return cand if verdict is None else verdict
