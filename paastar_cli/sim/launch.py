"""The simulator's moves that start a new air time in mid-air (issue 11): air jumps, wall
kicks and the wall slide, called from :meth:`paastar_cli.sim.simulator.Simulator.step`.
The rules match the search's (``search/filters/air_jump.py``, ``wall_jump.py``), in
continuous cell units (y down):

* **touching a wall**: airborne, the box's left (right) side flush with a whole column
  whose tile in one of the rows the box spans is solid (or a spring), inside the map (the
  map's side edge is no wall);
* **air jump** (``air_jumps`` > 0): a fresh jump press while airborne and not touching a
  wall (with ``wall_jump`` on, the press there is the kick), with air jumps left: ``vy =
  -sqrt(2 g air_jump_height)``; the count comes back on landing and on a spring's bounce;
* **kick** (``wall_jump``): a fresh jump press while touching a wall: ``vy = -sqrt(2 g
  wall_jump_height)``, ``vx`` away from the wall at the kick speed; until the next landing
  or launch the horizontal input moves the box at up to the kick speed
  (``wall_jump_speed``) instead of the run speed;
* **slide** (``wall_slide_speed`` set, with ``wall_jump``): while falling and touching a
  wall the downward speed is at most the slide speed, at once (a faster fall is braked to
  it in the step it touches).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from .world import BLOCKING, EPS, rows_of

if TYPE_CHECKING:  # pragma: no cover
    from .simulator import Event, SimState, Simulator


@dataclass(frozen=True)
class SimLaunches:
    """The mid-air move settings the simulator plays, in the simulator's cells (cells/s)."""

    air_jumps: int = 0
    air_jump_speed: float | None = None  # |vy| of an air jump; None: the jump speed
    wall_jump: bool = False
    kick_speed: float | None = None  # |vy| of a kick; None: the jump speed
    kick_run_speed: float | None = None  # the kick's top horizontal speed; None: the run speed
    slide_speed: float | None = None  # the fastest fall along a wall; None: no slide

    @property
    def any(self) -> bool:
        """Whether any of these moves is on."""
        return self.air_jumps > 0 or self.wall_jump


def launches_of(problem) -> SimLaunches:
    """The settings of ``problem``'s launch chain, in its search cells (``--factor``)."""
    from ..search.filters.air_jump import AirJump, launch_speed
    from ..search.filters.wall_jump import WallJump

    chains = getattr(problem, "chains", None)
    ctx = problem.ctx
    out: dict = {}
    for f in getattr(chains, "launch", ()):
        if isinstance(f, AirJump) and f.count:
            out.update(air_jumps=f.count, air_jump_speed=launch_speed(ctx, f.height))
        if isinstance(f, WallJump) and f.enabled:
            out.update(
                wall_jump=True,
                kick_speed=launch_speed(ctx, f.height),
                kick_run_speed=None if f.speed is None else f.speed * ctx.factor,
                slide_speed=None if f.slide_speed is None else f.slide_speed * ctx.factor,
            )
    return SimLaunches(**out)


def touching(sim: Simulator, s: SimState, side: int) -> bool:
    """Whether the airborne box touches a wall on ``side`` (-1 left, 1 right)."""
    w, h = sim.agent
    edge = s.x if side < 0 else s.x + w
    if abs(edge - round(edge)) > 1e-6:
        return False
    c = round(edge) - 1 if side < 0 else round(edge)
    world = sim.world
    if not world.wrap_x and not 0 <= c < world.width:
        return False
    return any(world.kind(c, r) in BLOCKING for r in rows_of(s.y, h))


def wall_side(sim: Simulator, s: SimState) -> int:
    """The side of a wall the box touches (-1, 1), or 0."""
    if touching(sim, s, -1):
        return -1
    if touching(sim, s, 1):
        return 1
    return 0


def air_run_speed(sim: Simulator, s: SimState) -> float:
    """The top horizontal speed of the air time ``s`` is in (the kick's after a kick)."""
    kick = sim.launches.kick_run_speed
    return kick if (s.kick and kick is not None) else sim.physics.run_speed


def try_launch(sim: Simulator, s: SimState, t: float, ev: list[Event]) -> bool:
    """A fresh jump press while airborne: a kick off the wall the box touches, else an air
    jump if one is left (True when either happened)."""
    from .simulator import Event

    cfg = sim.launches
    side = wall_side(sim, s) if cfg.wall_jump else 0
    if side:
        s.vy = -(cfg.kick_speed or sim.physics.jump_speed)
        s.kick = True
        s.vx = -side * air_run_speed(sim, s)
        ev.append(Event("kick", t, s.x, s.y))
        return True
    if s.air_used < cfg.air_jumps:
        s.vy = -(cfg.air_jump_speed or sim.physics.jump_speed)
        s.air_used += 1
        s.kick = False
        ev.append(Event("air-jump", t, s.x, s.y))
        return True
    return False


def slide_cap(sim: Simulator, s: SimState, vmax: float | None) -> float | None:
    """The terminal velocity of this step: the slide speed while falling along a wall."""
    slide = sim.launches.slide_speed
    if slide is None or not sim.launches.wall_jump or s.vy < -EPS or not wall_side(sim, s):
        return vmax
    return slide if vmax is None else min(vmax, slide)


def landed(s: SimState) -> None:
    """On the ground (or bounced off a spring): the air jumps come back, no kick."""
    s.air_used = 0
    s.kick = False


__all__ = ["SimLaunches", "air_run_speed", "landed", "launches_of", "slide_cap", "touching", "try_launch", "wall_side"]
