"""Jump margins: how close each jump of a path is to the limits of the profile.

For a jump from take-off ``o`` to landing ``l`` the *height used* is the smallest jump
height ``H'`` (same gravity and run speed) at which the box, swept along the exact arc,
still lands on ``l`` aligned; the *distance used* is the smallest jump distance ``D'``
(same jump speed; ``D' = v' T`` for the smallest run speed ``v'``) at which it still does.
A jump that uses 3.3 of 3.5 cells of height has 0.2 cells of slack. Both are found by
bisection to :data:`RESOLUTION` cells with the exact sweep of
:mod:`paastar_cli.search.filters.jump_trajectory_exact` (on the search's own grids: the
margins describe the model's jumps; the simulator judges whether they fly). Walk-offs use
no height; their distance is the run speed they need, stated as a jump distance.

``--margin M`` (slack required) is :func:`with_margin`: search with the profile shrunk
by ``M`` cells of height and of distance, so every jump found has at least that slack.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..physics import PhysicsProfile
from ..search.filters.jump_trajectory_exact import tables
from .controller import Air, plan

RESOLUTION = 0.01  # cells


@dataclass(frozen=True)
class JumpMargin:
    """How close one jump of a path comes to the profile's limits (height and distance used against
    the limits)."""

    kind: str  # jump | fall | drop
    take_off: tuple[int, int]  # file cells
    landing: tuple[int, int]
    feasible: bool  # the exact sweep lands it at the profile's own speeds
    height_used: float | None  # cells; None for walk-offs, or when not feasible
    height_limit: float
    distance_used: float | None
    distance_limit: float
    # a spring throws the agent in this air time: the closed-form sweep of a plain jump does
    # not model the bounce, so no margin is measured (``feasible`` then says nothing)
    spring: bool = False

    @property
    def height_slack(self) -> float | None:
        """Cells of jump height left over, or None when the jump needs none."""
        return None if self.height_used is None else self.height_limit - self.height_used

    @property
    def distance_slack(self) -> float | None:
        """Cells of jump distance left over, or None when the jump needs none."""
        return None if self.distance_used is None else self.distance_limit - self.distance_used

    def describe(self) -> str:
        """The margin in one line for reports."""
        if self.spring:
            # reporters print "jump " before it: "jump off a spring: ..."
            return "off a spring: its height is the spring's (spring_height), so no jump margin is measured"
        if not self.feasible:
            return "not feasible with the exact arc at this profile"
        parts = []
        if self.height_used is not None:
            parts.append(f"uses {self.height_used:.2f} of {self.height_limit:.2f} cells of height")
        if self.distance_used is not None:
            parts.append(f"{self.distance_used:.2f} of {self.distance_limit:.2f} cells of distance")
        return ", ".join(parts)

    def to_json(self) -> dict:
        """The record as JSON-ready data (cells rounded to 0.001)."""
        def r(v):
            return None if v is None else round(v, 3)

        return {
            "kind": self.kind,
            "from": list(self.take_off),
            "to": list(self.landing),
            "feasible": self.feasible,
            "spring": self.spring,
            "height": {"used": r(self.height_used), "limit": r(self.height_limit)},
            "distance": {"used": r(self.distance_used), "limit": r(self.distance_limit)},
            "message": self.describe(),
        }


def with_margin(physics: PhysicsProfile, margin: float) -> PhysicsProfile:
    """The profile with ``margin`` cells less jump height and jump distance (same gravity)."""
    if not (math.isfinite(margin) and margin >= 0):
        raise ValueError(f"--margin must be a number of cells >= 0, got {margin!r}")
    if margin == 0:
        return physics
    h, d = physics.jump_height - margin, physics.jump_distance - margin
    if h <= 0 or d <= 0:
        raise ValueError(
            f"--margin {margin:g} leaves no jump (height {physics.jump_height:.2f}, distance "
            f"{physics.jump_distance:.2f} cells)"
        )
    shrunk = PhysicsProfile.from_jump(h, d, physics.gravity)
    low = physics.jump_speed_min
    if low is not None:
        low = min(low, shrunk.jump_speed)
    return physics.with_mechanics(
        run_speed=shrunk.run_speed, jump_speed=shrunk.jump_speed, jump_speed_min=low
    )


def _bisect(ok, hi: float, steps: int) -> float:
    """Smallest x in (0, hi] with ok(x), assuming ok is monotone and ok(hi)."""
    lo = 0.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi


def jump_margins(problem, result) -> list[JumpMargin]:
    """Margins of every air time on a PAA* ``result`` of ``problem`` (file cells)."""
    t = tables(problem.ctx)
    p = problem.ctx.physics  # search cells
    n = problem.factor
    g, vj, v0x = p.gravity, p.jump_speed, p.run_speed
    full_air = 2.0 * vj / g
    h_limit, d_limit = p.jump_height / n, p.jump_distance / n
    steps = max(4, math.ceil(math.log2(max(h_limit, d_limit) / RESOLUTION)) + 1)
    out = []
    for item in plan(list(result.fine_path)):
        if not isinstance(item, Air):
            continue
        (gx, gy), (x, y) = item.take_off, item.landing
        if getattr(item, "spring", False):
            out.append(JumpMargin(item.kind, problem.to_coarse(item.take_off), problem.to_coarse(item.landing),
                                  True, None, h_limit, None, d_limit, spring=True))
            continue
        v0y = -vj if item.kind == "jump" else 0.0
        feasible = t.lands(gx, gy, x, y, v0y, v0x)
        h_used = d_used = None
        if feasible:
            if item.kind == "jump":

                def height_ok(h, o=(gx, gy, x, y)):
                    return t.lands(*o, -math.sqrt(2.0 * g * h * n), v0x)

                h_used = _bisect(height_ok, h_limit, steps)

            def speed_ok(v, o=(gx, gy, x, y, v0y)):
                return t.lands(*o, v)

            v_used = _bisect(speed_ok, v0x, steps)
            d_used = v_used * full_air / n
        out.append(
            JumpMargin(
                item.kind,
                problem.to_coarse(item.take_off),
                problem.to_coarse(item.landing),
                feasible,
                h_used,
                h_limit,
                d_used,
                d_limit,
            )
        )
    return out
