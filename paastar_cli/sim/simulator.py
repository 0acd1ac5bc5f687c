"""A fixed-step simulator of the physics profile: the character paastar claims to model.

The agent is an axis-aligned ``W x H`` box (cells), state ``(x, y)`` = its bottom-left
corner (see :mod:`paastar_cli.sim.world` for the coordinates), velocities ``(vx, vy)`` in
cells/s and a ``grounded`` flag. Each step of ``dt`` seconds takes an input ``move`` in
``[-1, 1]`` (fraction of the run speed, left negative: an analog stick; ``-1``, ``0``, ``1``
are the keyboard) and ``jump`` (pressed or not), and does, in this order:

1. ``vx = move * v0x`` — the horizontal speed is instant, no acceleration (as in the model:
   uniform motion at up to ``v0x``). With ``air_control = "none"`` an airborne agent keeps
   the ``vx`` it had when it left the ground (ballistic); ``steer`` and ``full`` differ only
   in what the model allows the input to do (no reversal), not in the simulator. With
   ``run_acceleration`` a, a grounded agent's speed toward ``move * v0x`` grows by at most
   ``a dt`` a step (it slows down or turns at once), and under ``steer`` an airborne one
   moves at ``move`` times the speed it left the ground with (``full``: ``move * v0x``).
2. A grounded agent that presses jump gets ``vy = -jump_speed`` and leaves the ground. A
   variable jump's press carries the take-off speed (``jump`` a number of cells/s, clamped
   to ``[jump_speed_min, jump_speed]``). With ``coyote_time`` c, so does an agent that
   walked off a ledge (not one that jumped) at most c seconds ago — one jump per air time.
3. x-move by ``vx * dt``, swept against the cells beside the box: a solid cell stops it
   flush against the cell (*wall stop*), a hazard kills it, one-way cells do not block.
4. Grounded: if nothing is under the box any more it leaves the ground (walked off a
   ledge; it falls from rest from the next step). Airborne: y-move by
   ``vy dt + g dt^2 / 2`` then ``vy += g dt`` — exact for constant gravity, so every sample
   lies on the true parabola; with ``max_fall_speed`` the downward speed stops growing at
   it, within the step — swept against the cells above or below: moving down, the
   first solid or one-way top the bottom edge crosses stops it (*landing*: grounded,
   ``vy = 0``); moving up, the first solid cell the top edge enters stops it flush below
   the cell (*bonk*: ``vy = 0``, it falls from there); a hazard on the way kills it.
5. ``bottom = "pit"``: a bottom edge below the grid is death (not on a map that wraps
   vertically).

The moves of issue 11 (:mod:`paastar_cli.sim.moves`, one function each): a third input,
``climb`` (``-1`` up, ``+1`` down, ``0`` neither), grabs and climbs ladders and, with
``jump``, drops through one-way tops; springs bounce a box that comes to rest on them; a
wrapping map is a world without edges that way.

``dt`` defaults to 1/240 s; tests/sim/test_simulator.py shows that halving it changes no
outcome on the shipped examples (docs/verification.md has the figures).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import NamedTuple

from ..physics import PhysicsProfile
from . import launch as ln
from . import moves as mv
from .launch import SimLaunches
from .moves import SimMoves
from .world import EPS, HAZARD, SOLID, SPRING, SUPPORTED, World, cols_of, rows_of

DEFAULT_DT = 1.0 / 240.0


class Event(NamedTuple):
    """Something that happened during a step. ``cell`` is the tile involved (the wall, the
    ceiling, what was landed on, the hazard), or None."""

    kind: str  # jump | wall | leave | land | bonk | hazard | pit | bounce | drop | grab | release
    t: float
    x: float
    y: float
    cell: tuple[int, int] | None = None


@dataclass
class SimState:
    """The simulated agent: position, velocity, time and whether it stands on ground."""

    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    grounded: bool = False
    alive: bool = True
    t: float = 0.0
    steps: int = 0
    climbing: bool = False  # holding on to a ladder (no gravity; see sim/moves.py)
    drop_row: int | None = None  # the one-way row a drop-through is falling through
    jump_held: bool = False  # jump was pressed on the previous step (a ladder lets go on a fresh press)
    air_used: int = 0  # air jumps spent since the last landing (sim/launch.py)
    kick: bool = False  # the air time is a wall kick's (its horizontal speed is the kick's)
    # coyote time: until when (simulated seconds) a jump may still start after walking off
    # a ledge; -inf once it jumped, or on the ground
    coyote_until: float = -math.inf
    # run_acceleration: the horizontal speed it left the ground with (steer's air speed cap)
    air_cap: float = math.inf

    def copy(self) -> SimState:
        """An independent copy (steps mutate states in place)."""
        return replace(self)

    def aligned_cell(self) -> tuple[int, int]:
        """The cell the box is nearest to being aligned with (x rounded, row above y)."""
        return (math.floor(self.x + 0.5), math.ceil(self.y - EPS) - 1)

    def cell(self) -> tuple[int, int]:
        """The cell holding the box's bottom-left corner (its feet, leftmost column)."""
        return (math.floor(self.x + EPS), math.ceil(self.y - EPS) - 1)


@dataclass
class Simulator:
    """Continuous physics of the agent's box in a world, stepped at ``dt`` seconds."""

    world: World
    physics: PhysicsProfile
    agent: tuple[int, int] = (1, 1)
    dt: float = DEFAULT_DT
    moves: SimMoves = field(default_factory=SimMoves)
    _events: list = field(default_factory=list, repr=False)
    launches: SimLaunches = field(default_factory=SimLaunches)  # air jumps, wall jumps

    # Set-up -------------------------------------------------------------------------------

    def spawn(self, cell: tuple[int, int]) -> SimState:
        """The agent aligned with ``cell``, at rest; grounded when something is under it."""
        x, y = float(cell[0]), float(cell[1] + 1)
        s = SimState(x, y)
        sup = self.world.support(x, y, *self.agent)
        s.grounded = sup in SUPPORTED
        if self.world.box_hazard(x, y, *self.agent) is not None or sup == HAZARD:
            s.alive = False
        elif not s.grounded and self.world.box_on_ladder(x, y, *self.agent):
            s.climbing = True  # placed on a ladder: holding on
        return s

    # One step -----------------------------------------------------------------------------

    def step(
        self, s: SimState, move: float = 0.0, jump: bool | float = False, climb: float = 0.0
    ) -> list[Event]:
        """Advance ``s`` (in place) by one step; returns what happened. ``jump`` True is
        the full jump; a number is the take-off speed of a variable jump (cells/s);
        ``climb`` is the vertical input in [-1, 1] (up negative: a fraction of the climb
        speed on a ladder; down + jump drops through a one-way top)."""
        ev: list[Event] = []
        if not s.alive:
            return ev
        w, h = self.agent
        p, dt, world = self.physics, self.dt, self.world
        move = -1.0 if move < -1.0 else 1.0 if move > 1.0 else float(move)
        held, s.jump_held = s.jump_held, bool(jump)
        grabbed = bool(climb) and not s.climbing and world.has_ladders and mv.try_grab(self, s, climb, ev)
        if grabbed:  # the step of the grab is the snap onto the ladder, nothing else
            move, climb = 0.0, 0.0
        if s.climbing:
            s.jump_held = held
            done = mv.climb_step(self, s, move, bool(jump), climb, ev)
            s.jump_held = bool(jump)
            if done:
                return self._end_step(s, ev)
            jump = False  # the press let go of the ladder; no jump from it
        if jump and climb > 0 and mv.try_drop(self, s, ev):
            jump = False
        launched = False
        if jump and not held and not s.grounded and self.launches.any and not s.t <= s.coyote_until + 1e-9:
            launched = ln.try_launch(self, s, s.t, ev)  # an air jump or a wall kick (sim/launch.py)
        v_from = None  # speeding up on the ground: the speed the step starts from
        if launched and s.kick:
            pass  # the kick set vx: away from the wall at the kick's speed
        elif not s.grounded and s.kick and p.air_control != "none":
            s.vx = move * ln.air_run_speed(self, s)  # a kick's air time: up to the kick's speed
        elif p.run_acceleration is None:
            if s.grounded or p.air_control != "none":
                s.vx = move * p.run_speed
        elif s.grounded:
            target = move * p.run_speed
            if target * s.vx < 0:  # turning: it stops, then speeds up the other way
                s.vx = 0.0
            if abs(target) <= abs(s.vx):
                s.vx = target  # slows down or stops at once
            else:
                v_from = s.vx
                s.vx = math.copysign(min(abs(target), abs(s.vx) + p.run_acceleration * dt), target)
        elif p.air_control == "steer":
            s.vx = move * min(p.run_speed, s.air_cap)
        elif p.air_control == "full":
            s.vx = move * p.run_speed
        if jump and (s.grounded or s.t <= s.coyote_until + 1e-9):
            s.coyote_until = -math.inf
            speed = p.jump_speed
            if jump is not True:
                lo = p.jump_speed if p.jump_speed_min is None else p.jump_speed_min
                speed = min(max(float(jump), lo), p.jump_speed)
            s.vy = -speed
            if s.grounded:
                s.air_cap = abs(s.vx)
            s.grounded = False
            ev.append(Event("jump", s.t, s.x, s.y))
        # x-move, swept against the columns beside the box; speeding up on the ground it is
        # the mean speed of the step (exact under constant acceleration: v^2 = 2 a d from rest)
        dx = s.vx * dt if v_from is None else 0.5 * (v_from + s.vx) * dt
        if dx:
            self._move_x(s, dx, ev)
        if s.alive:
            if s.grounded:
                sup = world.support(s.x, s.y, w, h)
                if sup == HAZARD:
                    s.alive = False
                    ev.append(Event("hazard", s.t + dt, s.x, s.y, self._hazard_under(s)))
                elif sup == SPRING:
                    mv.bounce(self, s, s.t + dt, ev)  # walked onto a spring
                elif sup not in SUPPORTED:
                    s.grounded = False
                    s.vy = 0.0
                    s.air_cap = abs(s.vx)
                    if p.coyote_time > 0:  # walked off: a jump may still start for a while
                        s.coyote_until = s.t + dt + p.coyote_time
                    ev.append(Event("leave", s.t + dt, s.x, s.y))
            else:
                vmax = ln.slide_cap(self, s, p.max_fall_speed) if self.launches.wall_jump else p.max_fall_speed
                dy, s.vy = fall_step(s.vy, dt, p.gravity, vmax)
                if dy > 0:
                    self._move_down(s, dy, ev)
                    s.drop_row = None
                elif dy < 0:
                    self._move_up(s, dy, ev)
        return self._end_step(s, ev)

    def _end_step(self, s: SimState, ev: list[Event]) -> list[Event]:
        world, dt = self.world, self.dt
        if (s.grounded or s.climbing or any(e.kind == "bounce" for e in ev)) and (s.air_used or s.kick):
            ln.landed(s)
        if s.alive and world.bottom == "pit" and not world.wrap_y and s.y > world.height + EPS:
            s.alive = False
            ev.append(Event("pit", s.t + dt, s.x, s.y))
        s.t += dt
        s.steps += 1
        return ev

    def _hazard_under(self, s: SimState) -> tuple[int, int] | None:
        r = round(s.y)
        for c in cols_of(s.x, self.agent[0]):
            if self.world.kind(c, r) == HAZARD:
                return (c, r)
        return None

    def _move_x(self, s: SimState, dx: float, ev: list[Event]) -> None:
        w, h = self.agent
        world = self.world
        band = rows_of(s.y, h)
        target = s.x + dx
        if dx > 0:
            c = math.ceil(s.x + w - EPS)
            while target + w > c + EPS:
                hit = _column_hit(world, c, band)
                if hit is not None:
                    kind, r = hit
                    s.x = float(c - w)
                    if kind == HAZARD:
                        s.alive = False
                        ev.append(Event("hazard", s.t, s.x, s.y, (c, r)))
                    else:
                        ev.append(Event("wall", s.t, s.x, s.y, (c, r)))
                    return
                c += 1
        else:
            c = math.floor(s.x + EPS) - 1
            while target < c + 1 - EPS:
                hit = _column_hit(world, c, band)
                if hit is not None:
                    kind, r = hit
                    s.x = float(c + 1)
                    if kind == HAZARD:
                        s.alive = False
                        ev.append(Event("hazard", s.t, s.x, s.y, (c, r)))
                    else:
                        ev.append(Event("wall", s.t, s.x, s.y, (c, r)))
                    return
                c -= 1
        s.x = target

    def _move_down(self, s: SimState, dy: float, ev: list[Event]) -> None:
        cols = cols_of(s.x, self.agent[0])
        world = self.world
        j = math.ceil(s.y - EPS)
        while j < s.y + dy - EPS:
            best = mv.landing_kind(self, s, j)
            if best is None:
                for c in cols:
                    if world.kind(c, j) == HAZARD:
                        best = (HAZARD, c)
                        break
            if best is not None:
                kind, c = best
                s.y = float(j)
                s.vy = 0.0
                s.drop_row = None
                if kind == HAZARD:
                    s.alive = False
                    ev.append(Event("hazard", s.t + self.dt, s.x, s.y, (c, j)))
                elif kind == SPRING:
                    mv.bounce(self, s, s.t + self.dt, ev, (c, j))
                else:
                    s.grounded = True
                    s.coyote_until = -math.inf
                    ev.append(Event("land", s.t + self.dt, s.x, s.y, (c, j)))
                return
            j += 1
        s.y += dy

    def _move_up(self, s: SimState, dy: float, ev: list[Event]) -> None:
        w, h = self.agent
        cols = cols_of(s.x, w)
        world = self.world
        head = s.y - h
        k = math.ceil(head - EPS) - 1
        while head + dy < k + 1 - EPS:
            for c in cols:
                kind = world.kind(c, k)
                if kind == SOLID or kind == SPRING:
                    s.y = float(k + 1 + h)
                    s.vy = 0.0
                    ev.append(Event("bonk", s.t + self.dt, s.x, s.y, (c, k)))
                    return
                if kind == HAZARD:
                    s.y = float(k + 1 + h)
                    s.alive = False
                    ev.append(Event("hazard", s.t + self.dt, s.x, s.y, (c, k)))
                    return
            k -= 1
        s.y += dy

    # Convenience --------------------------------------------------------------------------

    def run(self, s: SimState, inputs) -> list[Event]:
        """Apply a sequence of ``(move, jump)`` inputs; returns every event."""
        out: list[Event] = []
        for move, jump, *climb in inputs:
            out.extend(self.step(s, move, jump, *climb))
            if not s.alive:
                break
        return out


def fall_step(vy: float, dt: float, g: float, vmax: float | None) -> tuple[float, float]:
    """(displacement, new vertical speed) over ``dt`` under gravity ``g``, the downward speed
    capped at ``vmax`` (None: no cap).

    >>> fall_step(0.0, 1.0, 2.0, None), fall_step(0.0, 1.0, 2.0, 1.0)
    ((1.0, 2.0), (0.75, 1.0))
    """
    if vmax is None or vy + g * dt <= vmax:
        return vy * dt + 0.5 * g * dt * dt, vy + g * dt
    if vy >= vmax:
        return vmax * dt, vmax
    tau = (vmax - vy) / g
    return vy * tau + 0.5 * g * tau * tau + vmax * (dt - tau), vmax


def _column_hit(world: World, c: int, band: range) -> tuple[int, int] | None:
    """The first solid (or, failing that, hazard) cell of column ``c`` in rows ``band``."""
    hazard = None
    for r in band:
        k = world.kind(c, r)
        if k == SOLID or k == SPRING:
            return (SOLID, r)
        if k == HAZARD and hazard is None:
            hazard = (HAZARD, r)
    return hazard


def simulator_for(problem, dt: float = DEFAULT_DT) -> Simulator:
    """A simulator of ``problem``'s level, agent and physics, in its search cells (fine
    cells when ``factor`` > 1: the same motion, measured in smaller cells)."""
    n = problem.factor
    settings = sim_moves_of(problem)
    # the level the search runs on: with ``top = open`` it has sky rows above the map
    world = World.of(
        getattr(problem, "grid_level", problem.level), problem.bottom, n, getattr(problem, "wrap", "none")
    )
    return Simulator(
        world,
        problem.physics.scaled(n),
        (problem.agent[0] * n, problem.agent[1] * n),
        dt,
        SimMoves(settings.climb_speed * n, settings.spring_height * n, settings.drop_through),
        launches=ln.launches_of(problem),
    )


def sim_moves_of(problem) -> SimMoves:
    """The move settings of ``problem`` (file cells): the climb speed and spring height of
    its profile, whether its chains drop through one-way tops."""
    chains = getattr(problem, "chains", None)
    ids = {f.id for chain in chains.chains for f in chain} if chains is not None else set()
    spring = next((f for f in getattr(chains, "post", ()) if f.id == "spring"), None)
    return SimMoves(
        climb_speed=float(getattr(problem, "climb_speed", mv.DEFAULT_CLIMB_SPEED)),
        spring_height=float(getattr(spring, "height", mv.DEFAULT_SPRING_HEIGHT)),
        drop_through="drop-through" in ids,
    )
