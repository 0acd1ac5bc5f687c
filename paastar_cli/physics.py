"""The physics profile: designer numbers (cells, seconds) <-> g, v0x, v0y, and kinematics.

Motion follows the paper (Section 3): uniformly accelerated motion on y (gravity ``g``, jump
impulse ``v0y < 0`` because y grows downward) and uniform motion on x at up to ``v0x``.

A designer states the shape of a full jump:

* ``jump_height`` H — the apex of a full jump above take-off, in cells;
* ``jump_distance`` D — how far a full-speed jump travels before it lands back at take-off
  height, in cells.

Gravity only sets the time scale, so ``g`` defaults to a round number and the speeds follow:
``|v0y| = sqrt(2 g H)``, air time ``T = 2 |v0y| / g``, ``v0x = D / T``.

Defaults (``DEFAULT_*``): H = 4 cells, D = 6 cells, g = 50 cells/s^2, so a full jump lasts
0.8 s. They are a round, deliberately modest profile — the sample profile of the project's
configuration design, and of the order of small Mario's jump in Super Mario Bros (about four
tiles high); they are not measured from a game. Game presets with sourced numbers live apart.

Mechanics beyond the paper's (issue 10), each a setting with a unit, its default and why:

* ``jump_speed_min`` (``jump_height_min``, cells): a *variable jump*. The jump's take-off
  speed is any value from ``jump_speed_min`` to ``jump_speed`` (a short press gives a low
  arc), so the apex is anywhere from ``jump_height_min`` to ``jump_height``; the search
  chooses. It tries the apexes in :attr:`PhysicsProfile.jump_speeds`: ``jump_height``,
  ``jump_height_min`` and every whole cell of the level between (at ``--factor 2`` still
  every whole level cell, not every fine cell) — a whole-cell apex is the highest arc under
  a ceiling that many cells up, which is what a grid of that level tells apart. Unset (the
  library's profile, and the paper's) is the fixed impulse; the command line's default
  profile sets 1 cell (``DEFAULT_JUMP_HEIGHT_MIN``: nearly every platformer has a short hop;
  small Mario's shortest is 1.63 of 4.16 tiles, ../specs/mario-ai-framework-physics.md).
  The arc is a parabola with the chosen take-off speed: a game whose rise is cut when the
  button is released is described exactly by a stepped profile (``paastar_cli.stepped``).
* ``air_control`` (``none | steer | full``): ``steer`` is the paper's (any horizontal speed
  up to the run speed, never reversing in the air); ``full`` also lets the agent turn back
  in the air; ``none`` is ballistic (the horizontal speed of the take-off is kept: the
  search tries :data:`BALLISTIC_SPEEDS` fractions of the run speed, so every arc it accepts
  is a real one). Default ``steer``: the paper's, and the most conservative of the two
  that steer (a path found with ``steer`` exists with ``full``).
* ``max_fall_speed`` (cells/s, unset = none): terminal velocity. Falls are a parabola until
  the downward speed reaches it, then uniform.
* ``coyote_time`` (s, default 0): a jump may still start up to this long after walking off
  a ledge (the grace many platformers give: Celeste's is 0.1 s, ``JumpGraceTime = 0.1f``
  in the ``Player.cs`` its makers published, github.com/NoelFB/Celeste; Super Mario Bros.
  has none, so 0 keeps the paper's and that game's rule). The search tries the jump every :data:`COYOTE_STEP` (a frame of a 60 Hz game)
  after leaving the ledge and at the window's end ``c`` (every take-off speed of a variable
  jump at each), the way ballistic air control tries a few take-off speeds: every coyote
  jump it accepts is a real one, one pressed between those instants may be missed, and a
  longer window only adds instants (so raising ``coyote_time`` never takes a target away).
  At most :data:`MAX_COYOTE_TIME`. It needs ``--trajectory exact`` (the paper's grid-line
  arcs have no such jump: an error in paper mode, never silently ignored).

* ``run_acceleration`` (cells/s², unset = instant top speed, the paper's): on the ground the
  agent speeds up from rest at this rate to the run speed (it may stop at once). A jump,
  or a walk-off, leaves at most at the speed its run-up gives, ``min(v0x, sqrt(2 a s))``,
  where the run-up ``s`` is the flat ground behind the take-off: the cells of its row's
  run of ground positions from the far end to the take-off (the agent can always walk
  back there first); speed carried in from a landing is not counted. Under ``steer`` and
  ``none`` the air speed never exceeds the take-off speed (a jump from a short run-up is
  shorter); under ``full`` the air speed changes at once (no air acceleration is
  modelled), so the run-up does not limit it. Unset by default: most of paastar's
  profiles, and the paper's model, run at top speed at once. It needs ``--trajectory
  exact`` (an error in paper mode).

Units: speeds in cells/s, accelerations in cells/s², times in seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

DEFAULT_JUMP_HEIGHT = 4.0  # cells
DEFAULT_JUMP_DISTANCE = 6.0  # cells
DEFAULT_GRAVITY = 50.0  # cells / s^2; sets the time scale only
DEFAULT_JUMP_HEIGHT_MIN = 1.0  # cells; the command line's default profile (see above)
AIR_CONTROLS = ("none", "steer", "full")
DEFAULT_AIR_CONTROL = "steer"
BALLISTIC_SPEEDS = 8  # air_control "none": take-off speeds tried, v0x * k / 8 for k = 0..8
COYOTE_STEP = 1.0 / 60.0  # s: a late jump is tried every frame of a 60 Hz game, and at c
MAX_COYOTE_TIME = 1.0  # s: a longer grace is no platformer's (Celeste's: 0.1 s)

EPS = 1e-9  # slack for float comparisons of distances in cells

# Bounds on what a profile derives (see derived_error and level_bound_error). The inputs are
# checked finite and positive where they are read; what follows from them may still overflow
# or underflow (--jump-speed 1e200 squares to inf, 5e-324 divides by zero), and a jump far
# larger than the level sizes the search's padded grids and air-time tables by itself.
MIN_JUMP = 1e-6  # cells: a smaller jump height or distance is rounding noise, not a jump
MAX_SPEED = 1e12  # cells/s (and cells/s^2 for gravity): beyond it times lose their precision
MIN_TIME = 1e-9  # s: the shortest air time; shorter ones divide by numbers that underflow
JUMP_SPAN_LEVELS = 16  # a jump is at most 16 times the level's height tall (width long) ...
JUMP_SPAN_SLACK = 256  # ... plus 256 cells, so that tiny levels accept any sensible profile


@dataclass(frozen=True)
class PhysicsProfile:
    """Kinematic constants in cells and seconds. ``jump_speed`` is |v0y| (positive)."""

    gravity: float  # cells / s^2, downward
    run_speed: float  # v0x, cells / s
    jump_speed: float  # |v0y|, cells / s
    jump_speed_min: float | None = None  # cells / s; None: the fixed impulse (jump_speed)
    air_control: str = DEFAULT_AIR_CONTROL  # none | steer | full
    max_fall_speed: float | None = None  # cells / s; None: no terminal velocity
    coyote_time: float = 0.0  # s
    run_acceleration: float | None = None  # cells / s^2; None: instant top speed
    # the variable jump's apexes are tried every ``apex_step`` cells (whole cells of the
    # level file: ``scaled`` keeps the step in file cells, so a finer --factor does not
    # multiply the jumps tried)
    apex_step: float = 1.0

    def __post_init__(self) -> None:
        for name in ("gravity", "run_speed", "jump_speed"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number of cells/s, got {value!r}")
        problem = derived_error(self.gravity, self.run_speed, self.jump_speed)
        if problem is not None:
            raise ValueError(problem)
        for name in ("jump_speed_min", "max_fall_speed", "run_acceleration"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number of cells/s, got {value!r}")
        if self.jump_speed_min is not None and self.jump_speed_min > self.jump_speed + EPS:
            raise ValueError(
                f"jump_height_min ({self.jump_speed_min**2 / (2 * self.gravity):.3g} cells) must "
                f"not exceed jump_height ({self.jump_height:.3g} cells)"
            )
        if self.air_control not in AIR_CONTROLS:
            raise ValueError(
                f"air_control must be one of {', '.join(AIR_CONTROLS)}, got {self.air_control!r}"
            )
        if not (math.isfinite(self.coyote_time) and 0 <= self.coyote_time <= MAX_COYOTE_TIME):
            raise ValueError(
                f"coyote_time must be a number of seconds from 0 to {MAX_COYOTE_TIME:g}, got "
                f"{self.coyote_time!r}"
            )

    @classmethod
    def from_jump(
        cls,
        jump_height: float = DEFAULT_JUMP_HEIGHT,
        jump_distance: float = DEFAULT_JUMP_DISTANCE,
        gravity: float = DEFAULT_GRAVITY,
    ) -> PhysicsProfile:
        """From the designer's numbers.

        >>> p = PhysicsProfile.from_jump(4.0, 6.0, 50.0)
        >>> round(p.jump_speed, 6), round(p.run_speed, 6), round(p.air_time, 6)
        (20.0, 7.5, 0.8)
        """
        for name, value in (("jump_height", jump_height), ("jump_distance", jump_distance)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number of cells, got {value!r}")
        if not (math.isfinite(gravity) and gravity > 0):
            raise ValueError(f"gravity must be a positive number of cells/s^2, got {gravity!r}")
        jump_speed = math.sqrt(2.0 * gravity * jump_height)
        air_time = 2.0 * jump_speed / gravity
        if not (math.isfinite(air_time) and air_time >= MIN_TIME):
            raise ValueError(_air_time_error(air_time))
        return cls(gravity=gravity, run_speed=jump_distance / air_time, jump_speed=jump_speed)

    # Derived designer numbers -------------------------------------------------------------

    @property
    def jump_height(self) -> float:
        """Apex above take-off, cells."""
        return self.jump_speed**2 / (2.0 * self.gravity)

    @property
    def air_time(self) -> float:
        """Seconds from take-off to landing back at take-off height."""
        return 2.0 * self.jump_speed / self.gravity

    @property
    def apex_time(self) -> float:
        """Seconds from take-off to the apex of a full jump (``jump_speed / gravity``)."""
        return self.jump_speed / self.gravity

    @property
    def jump_distance(self) -> float:
        """Horizontal cells covered by a full-speed jump landing at take-off height."""
        return self.run_speed * self.air_time

    @property
    def jump_height_min(self) -> float:
        """Apex of the lowest jump, cells (``jump_height`` for a fixed impulse)."""
        v = self.jump_speed if self.jump_speed_min is None else self.jump_speed_min
        return v * v / (2.0 * self.gravity)

    @property
    def variable_jump(self) -> bool:
        """Whether the jump height depends on how long the button is held (a lowest jump below the
        full one)."""
        return self.jump_speed_min is not None and self.jump_speed_min < self.jump_speed - EPS

    @property
    def jump_speeds(self) -> tuple[float, ...]:
        """The take-off speeds (|v0y|, highest first) the search tries: the full jump, the
        lowest, and every whole-cell apex between (see the module docstring).

        >>> p = PhysicsProfile.from_jump(4.5, 6.0, 50.0)
        >>> [round(v * v / 100, 6) for v in PhysicsProfile(50.0, p.run_speed, p.jump_speed, 10.0).jump_speeds]
        [4.5, 4.0, 3.0, 2.0, 1.0]
        """
        if not self.variable_jump:
            return (self.jump_speed,)
        lo, hi, step = self.jump_height_min, self.jump_height, self.apex_step
        apexes = [hi]
        k = math.ceil(hi / step - EPS) - 1
        while k * step > lo + EPS:
            apexes.append(k * step)
            k -= 1
        apexes.append(lo)
        return tuple(math.sqrt(2.0 * self.gravity * a) for a in apexes)

    @property
    def coyote_delays(self) -> tuple[float, ...]:
        """The instants after walking off a ledge at which the search tries a late (coyote)
        jump, seconds; empty without coyote time.

        >>> [round(t, 4) for t in PhysicsProfile(50.0, 7.5, 20.0, coyote_time=0.05).coyote_delays]
        [0.0167, 0.0333, 0.05]
        """
        c = self.coyote_time
        if c <= 0:
            return ()
        out = [k * COYOTE_STEP for k in range(1, int(c / COYOTE_STEP + 1e-9) + 1)]
        if not out or c - out[-1] > 1e-9:
            out.append(c)  # the end of the window (a longer window only adds instants)
        return tuple(out)

    def run_up_speed(self, cells: float) -> float:
        """The horizontal speed after a run-up of ``cells`` from rest (cells/s): the run
        speed without ``run_acceleration``.

        >>> p = PhysicsProfile(50.0, 8.0, 20.0, run_acceleration=32.0)
        >>> p.run_up_speed(0.25), p.run_up_speed(1.0), p.run_up_speed(5.0)
        (4.0, 8.0, 8.0)
        """
        a = self.run_acceleration
        if a is None:
            return self.run_speed
        return min(self.run_speed, math.sqrt(2.0 * a * max(cells, 0.0)))

    def fall_distance(self, t: float) -> float:
        """Cells fallen from rest in ``t`` seconds (terminal velocity included)."""
        g, vmax = self.gravity, self.max_fall_speed
        if vmax is not None and g * t > vmax:
            t_c = vmax / g
            return 0.5 * g * t_c * t_c + vmax * (t - t_c)
        return 0.5 * g * t * t

    @property
    def air_speeds(self) -> tuple[float, ...]:
        """``air_control = "none"``: the horizontal take-off speeds tried (cells/s)."""
        return tuple(self.run_speed * k / BALLISTIC_SPEEDS for k in range(BALLISTIC_SPEEDS, -1, -1))

    def scaled(self, factor: int) -> PhysicsProfile:
        """The same motion measured in cells ``factor`` times smaller (``--factor``)."""
        return PhysicsProfile(
            gravity=self.gravity * factor,
            run_speed=self.run_speed * factor,
            jump_speed=self.jump_speed * factor,
            jump_speed_min=None if self.jump_speed_min is None else self.jump_speed_min * factor,
            air_control=self.air_control,
            max_fall_speed=None if self.max_fall_speed is None else self.max_fall_speed * factor,
            coyote_time=self.coyote_time,
            run_acceleration=None if self.run_acceleration is None else self.run_acceleration * factor,
            apex_step=self.apex_step * factor,
        )

    def with_mechanics(self, **changes) -> PhysicsProfile:
        """This profile with some mechanics changed (``dataclasses.replace``)."""
        from dataclasses import replace

        return replace(self, **changes)

    # Kinematics ---------------------------------------------------------------------------

    def times_at_drop(self, v0y: float, drop: float) -> tuple[float, float] | None:
        """Times ``t >= 0`` at which ``y(t) = v0y t + g t^2 / 2`` equals ``drop`` (cells,
        positive downward), earliest first; ``None`` when the height is never reached.

        >>> p = PhysicsProfile.from_jump(4.0, 6.0, 50.0)
        >>> [round(t, 3) for t in p.times_at_drop(-p.jump_speed, -3.0)]
        [0.2, 0.6]
        >>> p.times_at_drop(-p.jump_speed, -4.5) is None
        True
        """
        g = self.gravity
        disc = v0y * v0y + 2.0 * g * drop
        # EPS is in cells (the slack of rise_limit's callers); in disc's units, speed^2, it is
        # 2 g EPS. A fixed -EPS made a height within EPS of the apex "never reached" when g is
        # large (--gravity 1000000 --factor 3 tripped jump-reachability's assertion).
        if disc < -2.0 * g * EPS:
            return None
        root = math.sqrt(max(disc, 0.0))
        late = (-v0y + root) / g
        early = (-v0y - root) / g
        if late < 0:
            return None
        vmax = self.max_fall_speed
        if vmax is not None and late * g + v0y > vmax:
            # terminal velocity reached before this height on the way down: uniform from there
            t_c = (vmax - v0y) / g
            y_c = v0y * t_c + 0.5 * g * t_c * t_c
            late = t_c + (drop - y_c) / vmax
        return (max(early, 0.0), late)

    def fall_time(self, v: float, distance: float) -> float:
        """Seconds to fall ``distance`` cells starting downward at ``v`` >= 0 (terminal
        velocity included)."""
        g, vmax = self.gravity, self.max_fall_speed
        if vmax is not None and v >= vmax:
            return distance / vmax
        t = (-v + math.sqrt(v * v + 2.0 * g * distance)) / g
        if vmax is not None and v + g * t > vmax:
            t_c = (vmax - v) / g
            d_c = v * t_c + 0.5 * g * t_c * t_c
            return t_c + (distance - d_c) / vmax
        return t

    def rise_limit(self, v0y: float) -> float:
        """Highest point above the origin reachable with initial vertical speed ``v0y``."""
        return v0y * v0y / (2.0 * self.gravity) if v0y < 0 else 0.0

    def describe(self) -> str:
        """The profile in one line of designer numbers (cells, seconds), for reports."""
        extra = ""
        if self.variable_jump:
            extra += f", lowest jump {self.jump_height_min:.2f} cells"
        if self.air_control != DEFAULT_AIR_CONTROL:
            extra += f", air control {self.air_control}"
        if self.max_fall_speed is not None:
            extra += f", max fall speed {self.max_fall_speed:.3g} cells/s"
        if self.coyote_time:
            extra += f", coyote time {self.coyote_time:g} s"
        if self.run_acceleration is not None:
            extra += f", run acceleration {self.run_acceleration:g} cells/s²"
        return (
            f"jump height {self.jump_height:.2f} cells, jump distance "
            f"{self.jump_distance:.2f} cells (g {self.gravity:g} cells/s², run "
            f"{self.run_speed:.3g} cells/s, jump {self.jump_speed:.3g} cells/s){extra}"
        )


def resolve_profile(
    jump_height: float | None = None,
    jump_distance: float | None = None,
    gravity: float | None = None,
    run_speed: float | None = None,
    jump_speed: float | None = None,
    jump_height_min: float | None = None,
    air_control: str | None = None,
    max_fall_speed: float | None = None,
    coyote_time: float | None = None,
    run_acceleration: float | None = None,
) -> PhysicsProfile:
    """Combine the designer flags and the advanced flags into one profile.

    ``--jump-speed`` replaces ``--jump-height`` and ``--run-speed`` replaces
    ``--jump-distance``; giving both of a pair is an error. Unset values take the defaults.

    >>> round(resolve_profile(jump_height=2.0).jump_height, 9)
    2.0
    >>> round(resolve_profile(gravity=50.0, run_speed=5.0, jump_speed=20.0).jump_distance, 9)
    4.0
    """
    if jump_height is not None and jump_speed is not None:
        raise ValueError("give --jump-height or --jump-speed, not both")
    if jump_distance is not None and run_speed is not None:
        raise ValueError("give --jump-distance or --run-speed, not both")
    g = DEFAULT_GRAVITY if gravity is None else gravity
    if not (math.isfinite(g) and g > 0):
        raise ValueError(f"gravity must be a positive number of cells/s^2, got {g!r}")
    if jump_speed is None:
        h = DEFAULT_JUMP_HEIGHT if jump_height is None else jump_height
        if not (math.isfinite(h) and h > 0):
            raise ValueError(f"jump_height must be a positive number of cells, got {h!r}")
        jump_speed = math.sqrt(2.0 * g * h)
    if run_speed is None:
        d = DEFAULT_JUMP_DISTANCE if jump_distance is None else jump_distance
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"jump_distance must be a positive number of cells, got {d!r}")
        air_time = 2.0 * jump_speed / g
        if not (math.isfinite(air_time) and air_time >= MIN_TIME):
            raise ValueError(_air_time_error(air_time))
        run_speed = d / air_time
    speed_min = None
    if jump_height_min is not None:
        if not (math.isfinite(jump_height_min) and jump_height_min > 0):
            raise ValueError(
                f"jump_height_min must be a positive number of cells, got {jump_height_min!r}"
            )
        speed_min = math.sqrt(2.0 * g * jump_height_min)
        if speed_min > jump_speed:  # a lowest jump above the full one: the fixed impulse
            speed_min = jump_speed
    return PhysicsProfile(
        gravity=g,
        run_speed=run_speed,
        jump_speed=jump_speed,
        jump_speed_min=speed_min,
        air_control=DEFAULT_AIR_CONTROL if air_control is None else air_control,
        max_fall_speed=max_fall_speed,
        coyote_time=0.0 if coyote_time is None else coyote_time,
        run_acceleration=run_acceleration,
    )


def _air_time_error(air_time: float) -> str:
    return (
        f"the profile's air time 2 * jump_speed / gravity is {air_time:.3g} s; it must be "
        f"finite and at least {MIN_TIME:g} s"
    )


def derived_error(gravity: float, run_speed: float, jump_speed: float) -> str | None:
    """Why speeds that are each finite and positive still give no usable profile, or
    ``None``: each speed at most :data:`MAX_SPEED`, the air time ``2 v0y / g`` at least
    :data:`MIN_TIME` seconds, and the jump height ``v0y^2 / 2g`` and distance ``v0x T`` finite
    and at least :data:`MIN_JUMP` cells. The message names the configuration keys.

    >>> derived_error(50.0, 7.5, 20.0) is None
    True
    >>> derived_error(50.0, 7.5, 1e200)
    'jump_speed is 1e+200 cells/s; paastar takes at most 1e+12'
    >>> derived_error(50.0, 1e-300, 20.0)
    'the jump distance run_speed * air time is 8e-301 cells; it must be at least 1e-06'
    """
    for name, value in (("gravity", gravity), ("run_speed", run_speed), ("jump_speed", jump_speed)):
        if not value <= MAX_SPEED:
            unit = "cells/s^2" if name == "gravity" else "cells/s"
            return f"{name} is {value:.3g} {unit}; paastar takes at most {MAX_SPEED:.0e}"
    air_time = 2.0 * jump_speed / gravity
    if not (math.isfinite(air_time) and air_time >= MIN_TIME):
        return _air_time_error(air_time)
    height = jump_speed * jump_speed / (2.0 * gravity)
    if not (math.isfinite(height) and height >= MIN_JUMP):
        return (
            f"the jump height jump_speed^2 / (2 gravity) is {height:.3g} cells; it must be at "
            f"least {MIN_JUMP:g}"
        )
    distance = run_speed * air_time
    if not (math.isfinite(distance) and distance >= MIN_JUMP):
        return (
            f"the jump distance run_speed * air time is {distance:.3g} cells; it must be at "
            f"least {MIN_JUMP:g}"
        )
    return None


def level_bound_error(physics: PhysicsProfile, rows: int, cols: int) -> str | None:
    """Why ``physics`` is too large for a level of ``rows`` x ``cols`` cells (before
    ``--factor``), or ``None``: its jump height at most ``JUMP_SPAN_LEVELS * rows +
    JUMP_SPAN_SLACK`` cells and its jump distance at most ``JUMP_SPAN_LEVELS * cols +
    JUMP_SPAN_SLACK``. A larger jump reaches nothing a bounded one does not in practice, and
    the search would size its padded grids by it (``--jump-height 1e9``: 41 GiB).

    >>> level_bound_error(PhysicsProfile.from_jump(4.0, 6.0), 6, 6) is None
    True
    >>> level_bound_error(PhysicsProfile.from_jump(1e9, 6.0), 6, 6)
    'jump height 1e+09 cells is more than this 6-row level allows (16 x 6 + 256 = 352 cells)'
    """
    for what, value, size, dim in (
        ("jump height", physics.jump_height, rows, "row"),
        ("jump distance", physics.jump_distance, cols, "column"),
    ):
        bound = JUMP_SPAN_LEVELS * size + JUMP_SPAN_SLACK
        if not value <= bound:
            return (
                f"{what} {value:.3g} cells is more than this {size}-{dim} level allows "
                f"({JUMP_SPAN_LEVELS} x {size} + {JUMP_SPAN_SLACK} = {bound} cells)"
            )
    return None

