"""The simulator's moves beyond walk, jump and fall (issue 11): ladders, drop-through and
springs, one function each, called from :meth:`paastar_cli.sim.simulator.Simulator.step`.
(Wrap-around maps need no step of their own: the world repeats itself, see
:class:`paastar_cli.sim.world.World`.)

The rules, in continuous cell units (y down):

* **springs** (tile class ``spring``, solid): a box whose bottom edge comes to rest on
  springs only — by landing on one or walking onto one — is thrown up at
  ``sqrt(2 g spring_height)``: its next apex is ``spring_height`` cells higher. The bounce
  keeps the horizontal input (it is an air time like any other).
* **drop-through** (``drop_through`` on): ``down`` + ``jump`` while standing on one-way tops
  only drops through them: the agent leaves the ground from rest and its first move down
  ignores the one-way top it stood on.
* **ladders** (tile class ``ladder``): holding ``up`` or ``down`` while the box overlaps a
  ladder grabs it — the box snaps to the nearest whole column, which must still overlap the
  ladder and be free (a Mega Man grab); ``up`` under a ladder that starts just above the head
  reaches it, and ``down`` while standing on a ladder's top grabs it from above. The step of a
  grab is the snap alone. While climbing there is no gravity: ``up``/``down`` move the box at ``climb_speed``
  (cells/s), ``left``/``right`` at the run speed. Climbing up past the top row leaves the box
  standing on the ladder's top; climbing down onto a floor stands on it; moving so that the
  box overlaps no ladder any more lets go (it falls from rest), and so does pressing ``jump``
  (a fresh press: holding it from before does nothing) — the model's "let go" and "step off
  sideways". There is no jump from a ladder: the agent climbs to the top and jumps there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .world import BLOCKING, EPS, LADDER, ONE_WAY, SOLID, SPRING, SUPPORTED, cols_of

if TYPE_CHECKING:  # pragma: no cover
    from .simulator import Event, SimState, Simulator

DEFAULT_CLIMB_SPEED = 4.0  # cells/s (the profile's default climb_speed)
DEFAULT_SPRING_HEIGHT = 7.0  # cells (the profile's default spring_height)
UP, DOWN = -1, 1  # the vertical input: ``climb`` in Simulator.step


@dataclass(frozen=True)
class SimMoves:
    """The move settings the simulator plays (the profile's, in the simulator's cells)."""

    climb_speed: float = DEFAULT_CLIMB_SPEED  # cells/s up and down a ladder
    spring_height: float = DEFAULT_SPRING_HEIGHT  # cells a spring throws the agent up
    drop_through: bool = False  # down + jump falls through a one-way top


# Springs ----------------------------------------------------------------------------------


def spring_speed(sim: Simulator) -> float:
    """The take-off speed of a bounce (cells/s, upward): its apex is ``spring_height`` up."""
    return math.sqrt(2.0 * sim.physics.gravity * sim.moves.spring_height)


def bounce(sim: Simulator, s: SimState, t: float, ev: list[Event], cell=None) -> None:
    """Throw ``s`` up off the spring it is on (it leaves the ground)."""
    from .simulator import Event

    s.grounded = False
    s.vy = -spring_speed(sim)
    ev.append(Event("bounce", t, s.x, s.y, cell))


# Drop-through -----------------------------------------------------------------------------


def try_drop(sim: Simulator, s: SimState, ev: list[Event]) -> bool:
    """``down`` + ``jump`` on one-way tops: drop through them (True when it did)."""
    from .simulator import Event

    if not (sim.moves.drop_through and s.grounded):
        return False
    if sim.world.support(s.x, s.y, *sim.agent) != ONE_WAY:
        return False
    s.grounded = False
    s.vy = 0.0
    s.drop_row = round(s.y)
    ev.append(Event("drop", s.t, s.x, s.y))
    return True


# Ladders ----------------------------------------------------------------------------------


def try_grab(sim: Simulator, s: SimState, climb: float, ev: list[Event]) -> bool:
    """``up``/``down`` held on a ladder (or ``down`` on a ladder's top): hold on (True when
    the agent is climbing after it)."""
    from .simulator import Event

    world, (w, h) = sim.world, sim.agent
    if not world.has_ladders or climb == 0:
        return False
    x = float(round(s.x))
    if world.box_on_ladder(x, s.y, w, h) and world.box_free(x, s.y, w, h):
        pass
    elif climb < 0 and world.box_on_ladder(x, s.y - 0.5, w, h) and world.box_free(x, s.y, w, h):
        pass  # the ladder starts just above the head: reach up to it
    elif (
        climb > 0
        and s.grounded
        and world.support(x, s.y, w, h) == LADDER
        and world.box_on_ladder(x, s.y + 0.5, w, h)
    ):
        pass  # on the ladder's top: climb down into it
    else:
        return False
    s.x, s.vx, s.vy = x, 0.0, 0.0
    s.grounded, s.climbing = False, True
    ev.append(Event("grab", s.t, s.x, s.y))
    return True


def climb_step(sim: Simulator, s: SimState, move: float, jump: bool, climb: float, ev: list[Event]) -> bool:
    """One step of a climbing agent (``climb`` in [-1, 1]: the fraction of the climb speed,
    up negative). Returns False when it let go at the start of the step (a fresh ``jump``):
    the step then goes on as an airborne one, from rest."""
    from .simulator import Event

    world, (w, h), dt = sim.world, sim.agent, sim.dt
    if jump and not s.jump_held:
        s.climbing = False
        s.vx = s.vy = 0.0
        ev.append(Event("release", s.t, s.x, s.y))
        return False
    s.vx = move * sim.physics.run_speed
    s.vy = 0.0
    if s.vx:
        sim._move_x(s, s.vx * dt, ev)
        if not s.alive:
            return True
        if not world.box_on_ladder(s.x, s.y, w, h):
            _off_ladder(sim, s, ev)
            return True
    if climb < 0:
        sim._move_up(s, climb * sim.moves.climb_speed * dt, ev)
        if s.alive and not world.box_on_ladder(s.x, s.y, w, h):
            # Climbed out over the top row: stand on the ladder's top (the grid line the
            # box's bottom edge just crossed), or hold on where the ceiling stopped it.
            line = float(math.ceil(s.y - EPS))
            if world.support(s.x, line, w, h) in SUPPORTED:
                s.y = line
                s.climbing, s.grounded = False, True
                ev.append(Event("land", s.t + dt, s.x, s.y, None))
            else:
                _off_ladder(sim, s, ev)
    elif climb > 0:
        before = len(ev)
        sim._move_down(s, climb * sim.moves.climb_speed * dt, ev)
        landed = any(e.kind in ("land", "bounce") for e in ev[before:])
        if not landed and s.alive and abs(s.y - round(s.y)) <= EPS and world.support(s.x, s.y, w, h) in SUPPORTED:
            # down to within floating noise of a floor: stand on it (the sweep above lands
            # only on a line it crosses)
            s.y = float(round(s.y))
            s.grounded = landed = True
            ev.append(Event("land", s.t + dt, s.x, s.y, None))
        if landed:
            s.climbing = False
        elif s.alive and not world.box_on_ladder(s.x, s.y, w, h):
            _off_ladder(sim, s, ev)
    return True


def _off_ladder(sim: Simulator, s: SimState, ev: list[Event]) -> None:
    """The box overlaps no ladder any more: it stands if something holds it up, else falls
    from rest (a walk off a ledge)."""
    from .simulator import Event

    s.climbing = False
    s.vy = 0.0
    sup = sim.world.support(s.x, s.y, *sim.agent)
    if sup in SUPPORTED:
        s.grounded = True
    elif sup == SPRING:
        bounce(sim, s, s.t + sim.dt, ev)
    else:
        s.grounded = False
        ev.append(Event("leave", s.t + sim.dt, s.x, s.y))


def landing_kind(sim: Simulator, s: SimState, j: int) -> tuple[int, int] | None:
    """What a box moving down stops on when its bottom edge crosses row ``j``'s top:
    ``(kind, column)`` — SOLID or ONE_WAY (a landing), LADDER (a ladder's top: a landing,
    not while climbing), SPRING (a bounce) — or None (it goes on; hazards are the caller's)."""
    world, (w, h) = sim.world, sim.agent
    best = None
    for c in cols_of(s.x, w):
        k = world.kind(c, j)
        if k == SOLID or (k == ONE_WAY and s.drop_row != j):
            return (k, c)
        if k == LADDER and best is None and not s.climbing and not world.box_on_ladder(s.x, float(j), w, h):
            best = (LADDER, c)
        elif k == SPRING and (best is None or best[0] == SPRING):
            best = (SPRING, c) if best is None else best
    if best is not None and best[0] == SPRING:
        # a spring beside a ladder's top: the ladder holds the box up
        for c in cols_of(s.x, w):
            if world.kind(c, j) == LADDER and not s.climbing and not world.box_on_ladder(s.x, float(j), w, h):
                return (LADDER, c)
    return best


__all__ = [
    "BLOCKING",
    "DEFAULT_CLIMB_SPEED",
    "DEFAULT_SPRING_HEIGHT",
    "DOWN",
    "UP",
    "SimMoves",
    "bounce",
    "climb_step",
    "landing_kind",
    "spring_speed",
    "try_drop",
    "try_grab",
]
