"""Controller synthesis and replay: turn a PAA* path into inputs and run them in the simulator.

A path (``PathResult.fine_path``: states in search cells) is cut into *walks* (grounded
steps along a platform) and *air times* (take-off cell, the air cells, landing cell; a
jump when the air time starts with ``v0y < 0``, a walk-off otherwise). The control script
is produced online, one input per simulator step, by a closed-loop controller that reads
only the simulator's state, the path and the profile — never the search code:

* walk: run toward the next cell at full speed, with a fraction of the run speed on the
  last step so the box ends aligned with it;
* jump: stand aligned with the take-off cell, press jump; then each step steer toward the
  next air cell of the path (a *waypoint*): the speed that brings the box to the waypoint's
  column at the moment its bottom edge crosses the waypoint's row (rising waypoints on the
  way up, falling ones on the way down), capped at the run speed, and never against the
  air direction (no reversal in the air, as in the model). PAA*'s air cells are not
  time-consistent (each is checked against the take-off alone, so two consecutive ones
  can need more than the run speed), so a second tracker (``eager``) reaches each
  waypoint's column as early as it can and waits there;
* walk-off: walk to the cell beside the ledge (the box just clear of it: it drops), then
  steer as above.

An air time succeeds when the box comes to rest on the platform of the path's landing cell
(an overhanging touch-down counts: it is physical; but the replay prefers a schedule
that lands with the box over the platform's ground positions, and reports the
``overhang`` when none does); the controller
then walks to the landing cell. When the waypoint-tracking controller (``track``) does not
land there, the replay tries a family of simple open-loop schedules from the same take-off
— hold still for ``s`` seconds, then run at full speed toward the landing column and stop
on it (``late``, ``s`` on a grid of the air time), and run at a constant fraction of the
run speed (``even``) — and keeps the first that lands. Every attempt is a full simulation;
the one kept is what the replay continues from. If none lands, the replay stops there and
reports the divergence of the tracking attempt: where (cell, time) and why — the first
unplanned contact (``hit a wall at``, ``bonked on``) and what followed (``fell past the
landing``, ``landed at ... instead of ...``, ``touched a hazard``, ``fell out of the level``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..physics import BALLISTIC_SPEEDS
from ..search.state import GROUNDED, JUMPING, State
from .groundtruth import find_gt_platforms
from .moves import DOWN, UP
from .simulator import DEFAULT_DT, Event, SimState, Simulator, simulator_for
from .world import EPS, SUPPORTED

AIR_TIMEOUT = 20.0  # seconds of simulated time per air time before giving up
LATE_STEPS = 24  # hold times tried by the ``late`` schedules
EVEN_STEPS = 12  # speed fractions tried by the ``even`` schedules


@dataclass(frozen=True)
class Waypoint:
    """One cell of a PAA* path, in search cells, and whether the agent is rising there."""

    x: int
    y: int
    rising: bool
    bounce: bool = False  # a spring's bounce starts here: a new air time (it may turn back)


@dataclass(frozen=True)
class Walk:
    """A walk along the ground to column ``x`` (search cells)."""

    x: int  # target column (search cells)
    y: int


@dataclass(frozen=True)
class Climb:
    """A climb along a ladder to ``(x, y)`` (search cells): up, down, or down and sideways."""

    x: int
    y: int


@dataclass(frozen=True)
class Air:
    """One air time of the path: a jump, a fall or a drop, its take-off and landing cells."""

    kind: str  # jump | fall | drop (placed in mid-air) | drop-through (down + jump on a one-way top)
    take_off: tuple[int, int]
    landing: tuple[int, int]
    waypoints: tuple[Waypoint, ...]
    index: int  # position of the take-off state on the path
    speed: float | None = None  # a jump's take-off speed |v0y| (search cells/s), from the path
    # a coyote jump: the path's first air cell is level with the take-off (the jump starts
    # after walking off the ledge); its replay tries the late presses first
    coyote: bool = False
    # mid-air launches (sim/launch.py): (waypoint index of the state launched from, kind:
    # air-jump | wall-jump | wall-slide), in path order
    launches: tuple[tuple[int, str], ...] = ()
    # a spring throws the agent somewhere in this air time (a walk onto one starts it, or a
    # landing on one bounces it on): its height is the spring's, not the jump's
    spring: bool = False


@dataclass
class Divergence:
    """Where and when the replay left the path, and why."""

    cell: tuple[int, int]  # file cells
    time: float  # seconds since the start of the replay
    reason: str

    def to_json(self) -> dict:
        """The record as JSON-ready data (cells as lists, time rounded to 0.1 ms)."""
        return {"cell": list(self.cell), "time": round(self.time, 4), "reason": self.reason}


@dataclass
class JumpReplay:
    """The replay of one air time: whether it landed where the path did, and how."""

    kind: str
    take_off: tuple[int, int]  # file cells
    landing: tuple[int, int]
    executed: bool
    strategy: str | None = None  # track | eager | late | even: the schedule that landed
    overhang: float = 0.0  # file cells the box overhung the landing platform's edge by
    landed_at: tuple[float, float] | None = None  # file cell units, box bottom-left
    events: list[str] = field(default_factory=list)

    def to_json(self) -> dict:
        """The record as JSON-ready data."""
        out = {
            "kind": self.kind,
            "from": list(self.take_off),
            "to": list(self.landing),
            "executed": self.executed,
            "strategy": self.strategy,
        }
        if self.overhang > 1e-9:
            out["overhang"] = round(self.overhang, 4)
        return out


@dataclass
class VerifyResult:
    """The replay of one whole path: executed or not, where it diverged, the trajectory and inputs."""

    executed: bool
    divergence: Divergence | None
    time: float
    steps: int
    dt: float
    jumps: list[JumpReplay]
    trajectory: list[tuple[float, float, float]]  # (t, x, y), file cell units, box bottom-left
    # The input of every simulated step, ``(move, jump)`` as given to ``Simulator.step``:
    # ``inputs[k]`` took the box from ``trajectory[k]`` to ``trajectory[k + 1]``
    # (:mod:`paastar_cli.sim.inputs_script` turns them into a replayable script).
    # ``climb`` is the vertical input (-1 up .. +1 down; ladders, drop-through).
    inputs: list[tuple[float, bool | float, float]] = field(default_factory=list)

    @property
    def aligned(self) -> bool:
        """Executed with every landing over the landing platform's ground positions (the
        model's reading; False when a touch-down needed the box to overhang an edge)."""
        return self.executed and all(j.overhang <= 1e-9 for j in self.jumps)

    def to_json(self, trajectory: bool = False) -> dict:
        """The record as JSON-ready data (with the trajectory only when asked)."""
        out: dict = {
            "executed": self.executed,
            "aligned": self.aligned,
            "simulated_s": round(self.time, 4),
            "dt": self.dt,
            "jumps": [j.to_json() for j in self.jumps],
        }
        if self.divergence is not None:
            out["divergence"] = self.divergence.to_json()
        if trajectory:
            out["trajectory"] = [
                [round(t, 4), round(x, 4), round(y, 4)] for t, x, y in self.trajectory
            ]
        return out


# Plans ------------------------------------------------------------------------------------


def plan(states: list[State], on_ladder=None, launches=None) -> list[Walk | Climb | Air]:
    """Cut a PAA* path (search-cell states) into walks, climbs and air times.
    ``on_ladder(x, y)``: the box aligned with search cell ``(x, y)`` overlaps a ladder (a
    Grounded step up or down from or onto one is a climb, as the ``ladder`` filter rules:
    straight up, or down in any direction); None on a level without ladders. ``launches``:
    path index of the state a mid-air launch leaves -> its kind (``sim/air_moves.py``)."""
    out = _plan(states, on_ladder)
    if not launches:
        return out
    done: list[Walk | Climb | Air] = []
    for item in out:
        if isinstance(item, Air):
            first = item.index + 1 if item.kind != "drop" else 1
            mine = tuple(
                (m - first, kind) for m, kind in sorted(launches.items())
                if first <= m < first + len(item.waypoints)
            )
            if mine:
                from dataclasses import replace

                item = replace(item, launches=mine)
        done.append(item)
    return done


def _plan(states: list[State], on_ladder=None) -> list[Walk | Climb | Air]:
    out: list[Walk | Climb | Air] = []
    if not states:
        return out
    i = 0
    first = states[0]
    if first.mode != GROUNDED:  # placed in mid-air
        j = next((k for k in range(1, len(states)) if states[k].mode == GROUNDED), None)
        wps = tuple(
            Waypoint(s.x, s.y, s.mode == JUMPING)
            for s in states[1 : (j if j is not None else len(states))]
        )
        land = (states[j].x, states[j].y) if j is not None else (states[-1].x, states[-1].y)
        out.append(Air("drop", (first.x, first.y), land, wps, 0))
        if j is None:
            return out
        i = j
    while i + 1 < len(states):
        s, n = states[i], states[i + 1]
        if n.mode == GROUNDED and n.y == s.y:
            out.append(Walk(n.x, n.y))
            i += 1
            continue
        if (
            n.mode == GROUNDED
            and on_ladder is not None
            and (n.y > s.y or n.x == s.x)
            and (on_ladder(s.x, s.y) or on_ladder(n.x, n.y))
        ):
            out.append(Climb(n.x, n.y))
            i += 1
            continue
        # an air time from s: up to the next grounded state
        j = i + 1
        while j < len(states) and states[j].mode != GROUNDED:
            j += 1
        kind = "jump" if (n.v0y < 0 if n.mode != GROUNDED else n.y < s.y) else "fall"
        walked_onto_spring = False
        if n.mode != GROUNDED and (n.gx, n.gy) == (n.x, n.y) != (s.x, s.y):
            # The air time starts at its first cell, not at the take-off: a drop through the
            # one-way top underfoot, or a walk onto a spring (the bounce is the take-off).
            drop = n.mode != JUMPING and n.x == s.x and n.y == s.y + 1
            # onto a spring by a step up is a jump (its speed is not on the path: a full one)
            kind = "drop-through" if drop else "jump" if n.y < s.y else "fall"
            walked_onto_spring = not drop
        # a bounce's cell is reached coming down onto the spring
        bounces = [k > i + 1 and (st.gx, st.gy) == (st.x, st.y) for k, st in enumerate(states[i + 1 : j], start=i + 1)]
        wps = tuple(
            Waypoint(st.x, st.y, st.mode == JUMPING and not b, b)
            for st, b in zip(states[i + 1 : j], bounces, strict=True)
        )
        land = (states[j].x, states[j].y) if j < len(states) else (states[-1].x, states[-1].y)
        speed = -n.v0y if (kind == "jump" and n.mode != GROUNDED and n.v0y < 0 and (n.gx, n.gy) == (s.x, s.y)) else None
        coyote = kind == "jump" and n.mode == JUMPING and n.y == s.y
        out.append(Air(kind, (s.x, s.y), land, wps, i, speed, coyote, spring=walked_onto_spring or any(bounces)))
        i = j
    return out


# Replay -----------------------------------------------------------------------------------


class Replayer:
    """Replays plans in ``sim``; ``factor`` converts search cells to file cells in reports."""

    def __init__(self, sim: Simulator, factor: int = 1, top_rows: int = 0) -> None:
        self.sim = sim
        self.factor = factor
        self.top_rows = top_rows  # sky rows above the map (``top = open``): reports subtract them
        self.platforms = find_gt_platforms(sim.world, sim.agent)
        self.trajectory: list[tuple[float, float, float]] = []
        # one (move, jump, climb) per step, aligned with trajectory[1:]
        self.inputs: list[tuple[float, bool | float, float]] = []
        w = sim.world
        self.period_x = w.width if w.wrap_x else 0  # a map that wraps: its period (search cells)
        self.period_y = w.height if w.wrap_y else 0

    # helpers
    def fold(self, x: float, y: float) -> tuple[float, float]:
        """A position on a map that wraps, brought into the map (identity otherwise)."""
        if self.period_x:
            x %= self.period_x
        if self.period_y:
            y %= self.period_y
        return x, y

    def coarse(self, c: tuple[int, int]) -> tuple[int, int]:
        """A search cell -> the file cell holding it."""
        n = self.factor
        x, y = self.fold(c[0], c[1])
        return (int(x) // n, int(y) // n - self.top_rows)

    def _record(self, s: SimState) -> None:
        n = self.factor
        x, y = self.fold(s.x, s.y)
        self.trajectory.append((s.t, x / n, y / n - self.top_rows))

    def on_ladder(self, x: int, y: int) -> bool:
        """The box aligned with search cell ``(x, y)`` overlaps a ladder."""
        w, h = self.sim.agent
        return self.sim.world.box_on_ladder(float(x), y + 1.0, w, h)

    def hangs(self, x: int, y: int) -> bool:
        """The box aligned with ``(x, y)`` holds on to a ladder with nothing to stand on."""
        world, (w, h) = self.sim.world, self.sim.agent
        return self.on_ladder(x, y) and world.support(float(x), y + 1.0, w, h) not in SUPPORTED

    def unfold(self, states: list[State]) -> list[State]:
        """On a map that wraps, the path with every state moved by whole periods next to
        the one before it (the search folds each landing back into the middle copy): one
        continuous route through the repeating world. Unchanged otherwise."""
        if not (self.period_x or self.period_y) or not states:
            return states
        out = [states[0]]
        for st in states[1:]:
            prev = out[-1]
            kx = round((st.x - prev.x) / self.period_x) if self.period_x else 0
            ky = round((st.y - prev.y) / self.period_y) if self.period_y else 0
            if kx or ky:
                dx, dy = kx * self.period_x, ky * self.period_y
                st = st._replace(x=st.x - dx, y=st.y - dy, gx=st.gx - dx, gy=st.gy - dy)
            out.append(st)
        return out

    def nearest(self, s: SimState, x: float, y: float | None = None) -> None:
        """On a map that wraps, move ``s`` by whole periods to the copy nearest ``(x, y)``
        (the same place: the world repeats)."""
        if self.period_x:
            s.x -= round((s.x - x) / self.period_x) * self.period_x
        if self.period_y and y is not None:
            s.y -= round((s.y - y) / self.period_y) * self.period_y

    def platform_at(self, cell: tuple[int, int]):
        """The platform containing ``cell`` (file cells), or None."""
        fx, fy = self.fold(*cell)
        x, y = int(fx), int(fy)
        for p in self.platforms:
            if p.y == y and p.x0 <= x <= p.x1:
                return p
        return None

    def on_platform(self, s: SimState, cell: tuple[int, int]) -> tuple[bool, float]:
        """(the grounded box stands on the platform holding ``cell``, how far it overhangs
        the platform's ground positions, in search cells: 0 when it is over them)."""
        p = self.platform_at(cell)
        x, y = self.fold(s.x, s.y)
        if self.period_x and x > p.hi + EPS if p is not None else False:
            x -= self.period_x  # a platform across the wrapping edge
        if p is None or not s.grounded or abs(y - (p.y + 1)) > 1e-6:
            return False, 0.0
        if p.lo - EPS <= x <= p.hi + EPS:
            return True, max(p.x0 - x, x - p.x1, 0.0)
        return False, 0.0

    def describe_cell(self, s: SimState) -> tuple[int, int]:
        """The file cell the simulated agent's feet are in."""
        n = self.factor
        x, y = self.fold(s.x, s.y)
        return (math.floor(x / n + 1e-9), math.ceil(y / n - 1e-9) - 1 - self.top_rows)

    def walk_to(self, s: SimState, x: int, limit: float = 60.0, grab: bool = False) -> str | None:
        """Walk (grounded, or sideways along a ladder) until aligned with column ``x``; None
        on success, else a reason. ``grab``: hold up to catch the ladder on the way (the
        walk ends hanging on it)."""
        sim = self.sim
        speed = sim.physics.run_speed * sim.dt
        t_end = s.t + limit
        stuck = 0
        self.nearest(s, x)
        while abs(s.x - x) > 1e-9:
            if not (s.grounded or s.climbing):
                return f"walked off the ground at {self.describe_cell(s)}"
            before = s.x
            move = max(-1.0, min(1.0, (x - s.x) / speed))
            climb = UP if grab and not s.climbing else 0
            ev = sim.step(s, move, False, climb)
            self.inputs.append((move, False, climb))
            self._record(s)
            if abs(s.x - x) <= 1e-7:
                s.x = float(x)  # floating noise of the last fractional step
            for e in ev:
                if e.kind in ("hazard", "pit"):
                    return _death(e, self)
                if e.kind in ("leave", "bounce"):
                    if abs(s.x - x) <= 1e-9:
                        return None  # the walk-off itself: the caller expects it
                    return f"walked off the ground at {self.describe_cell(s)}"
            if abs(s.x - before) < 1e-12 and not any(e.kind == "grab" for e in ev):
                stuck += 1
                if stuck > 2:
                    return f"blocked at {self.describe_cell(s)} walking toward column {x // self.factor}"
            if s.t > t_end:
                return "timed out walking"
        return None

    def run_up(self, s: SimState, x: int, side: int, off: bool = False) -> str | None:
        """``run_acceleration``: walk back to the far end of the platform behind column ``x``
        (away from ``side``), then run toward ``side`` at full input and stop stepping at the
        first step that starts at or past ``x`` (``off``: at the step that leaves the ledge),
        so the agent takes off with all the speed its run-up gives. None on success."""
        sim = self.sim
        row = round(s.y) - 1
        p = self.platform_at((x, row))
        back = x if p is None else (p.x0 if side > 0 else p.x1)
        why = self.walk_to(s, back)
        if why is not None:
            return why
        t_end = s.t + 60.0
        while (s.x - x) * side < -1e-9 or off:
            if not s.grounded:
                return None if off else f"walked off the ground at {self.describe_cell(s)}"
            ev = sim.step(s, float(side), False)
            self.inputs.append((float(side), False, 0))
            self._record(s)
            for e in ev:
                if e.kind in ("hazard", "pit"):
                    return _death(e, self)
                if e.kind == "wall":
                    return f"blocked at {self.describe_cell(s)} running toward column {x // self.factor}"
            if s.t > t_end:
                return "timed out running"
        return None

    # air times
    def fly(
        self, s: SimState, air: Air, policy, delay: float | None = None
    ) -> tuple[SimState, list[Event], list[tuple[float, float, float]], list[tuple[float, bool | float, float]]]:
        """Simulate one air time from ``s`` (aligned at the take-off, or just walked off)
        under ``policy(state, ctx) -> move``; returns the end state, events, trajectory and
        the inputs of its steps. From a ladder the first step lets go (a fresh jump
        press); a drop-through's first step is down + jump; an air time that ends hanging
        on a ladder holds up near its landing cell to grab it. ``delay`` (a jump, coyote
        time): run off the ledge toward the path's side first and press jump ``delay``
        seconds after leaving it."""
        sim = self.sim
        st = s.copy()
        events: list[Event] = []
        traj: list[tuple[float, float, float]] = []
        inputs: list[tuple[float, bool | float, float]] = []
        n = self.factor
        ctx = {"k": 0, "dir": 0, "t0": st.t}
        first = True
        reverse = sim.physics.air_control == "full"
        press = True if air.speed is None else air.speed
        airborne = not st.grounded
        lx, ly = air.landing
        grab = sim.world.has_ladders and self.hangs(lx, ly)
        release = st.climbing
        pending = list(air.launches)  # mid-air launches still to make (sim/launch.py)
        if pending:
            ctx["limit"] = pending[0][0] + 1
        coyote = delay is not None
        side = _sign((air.waypoints[0].x if air.waypoints else air.landing[0]) - air.take_off[0]) or 1
        left_at: float | None = None  # coyote: when the box left the ledge
        pressed_once = False
        while st.alive and st.t - ctx["t0"] < AIR_TIMEOUT:
            move = float(side) if coyote and left_at is None else policy(st, ctx)
            launch = False
            if pending and ctx["k"] > pending[0][0]:  # the box is at the launch's cell
                move, launch = self._launch_input(st, air, pending, ctx)
            if ctx["dir"] == 0 and abs(move) > 1e-12:
                ctx["dir"] = 1 if move > 0 else -1
            if ctx["dir"] and move * ctx["dir"] < 0 and not reverse:
                move = 0.0
            if coyote:
                assert delay is not None
                jump = not pressed_once and left_at is not None and st.t - left_at >= delay - 1e-9
            else:
                jump = first and (air.kind in ("jump", "drop-through") or release)
            # a variable jump's press carries its take-off speed (search cells/s)
            pressed = press if (jump and air.kind == "jump") else bool(jump)
            if launch:
                pressed = True
            climb = 0
            if first and air.kind == "drop-through":
                climb = DOWN
            elif grab and not first and round(st.x) == lx and abs(st.y - (ly + 1)) <= 1.0:
                climb = UP
            ev = sim.step(st, move, pressed, climb)
            inputs.append((move, pressed, climb))
            first = False
            pressed_once = pressed_once or bool(jump)
            events.extend(ev)
            if any(e.kind == "bounce" for e in ev):
                ctx["dir"] = 0  # a bounce is a new air time: it may head either way
            if coyote and left_at is None and any(e.kind == "leave" for e in ev):
                left_at = st.t
            x, y = self.fold(st.x, st.y)
            traj.append((st.t, x / n, y / n - self.top_rows))
            if st.climbing:  # caught the ladder
                break
            if not st.grounded:
                airborne = True
            elif airborne or (not jump and air.kind != "fall" and not coyote):
                break
            elif st.t - ctx["t0"] > 2.0:  # a (ballistic) walk-off that never left the ground
                break
        return st, events, traj, inputs

    def _launch_input(self, st: SimState, air: Air, pending: list, ctx) -> tuple[float, bool]:
        """The input of a step at which the next mid-air launch is due: ``(move, press)``.
        An air jump is a fresh press (the button is let go for a step first if held); a
        kick first pushes the box flush against its wall, then presses and heads away; a
        slide's release needs no button (the wall brakes the fall): the new air time only
        frees the heading."""
        from .launch import touching

        at, kind = pending[0]
        wps = air.waypoints
        after = wps[at + 1] if at + 1 < len(wps) else Waypoint(air.landing[0], air.landing[1], False)
        away = _sign(after.x - wps[at].x)
        if kind == "wall-slide":
            self._launched(pending, ctx)
            return float(away), False
        if kind == "wall-jump" and away and not touching(self.sim, st, -away):
            ctx["dir"] = 0
            return float(-away), False  # to the wall first
        if st.jump_held:
            return 0.0, False  # a fresh press needs the button up for a step
        self._launched(pending, ctx)
        return float(away), True

    @staticmethod
    def _launched(pending: list, ctx) -> None:
        """The next launch is made: a new air time (no heading yet); the tracker may go on
        to the waypoint after the following one."""
        pending.pop(0)
        ctx["dir"] = 0
        ctx["limit"] = pending[0][0] + 1 if pending else 1 << 30

    def run_up_fractions(self, s: SimState) -> list[float]:
        """Ballistic with ``run_acceleration``: the model's take-off speeds are eighths of the
        run-up's speed (at the take-off, and one cell on for a walk-off), as fractions of
        the run speed."""
        p = self.sim.physics
        if p.run_acceleration is None or p.air_control != "none":
            return []
        v0x = p.run_speed
        caps = {abs(s.vx), min(v0x, math.sqrt(s.vx * s.vx + 2.0 * p.run_acceleration))}
        return sorted({c / v0x * k / BALLISTIC_SPEEDS for c in caps for k in range(BALLISTIC_SPEEDS + 1)}, reverse=True)

    def attempts(self, air: Air, fractions: list[float] | None = None):
        """``(name, air time, policy, delay)``: the strategies of :meth:`strategies`, and with coyote
        time (a jump) each again pressed at each of the search's late instants — first for
        a coyote jump of the path, after the plain jump otherwise (the search's jump from a
        ledge includes the late ones)."""
        p = self.sim.physics
        for flown in self.speed_variants(air):
            late = () if flown.kind != "jump" else p.coyote_delays
            extra = [("run-up", self.even_policy(flown, f)) for f in fractions or ()]
            plain = [(name, flown, policy, None) for name, policy in [*extra, *self.strategies(flown)]]
            coyote = [
                (f"coyote {delay:g} s {name}", flown, policy, delay)
                for delay in late
                for name, policy in [*extra, *self.strategies(flown)]
            ]
            yield from (coyote + plain) if flown.coyote else (plain + coyote)

    # ladders
    def climb_to(self, s: SimState, y: int, limit: float = 60.0) -> str | None:
        """Climb (grabbing the ladder first if need be) until aligned with row ``y``; None
        on success, else a reason."""
        sim = self.sim
        speed = sim.moves.climb_speed * sim.dt
        line = y + 1.0
        t_end = s.t + limit
        stuck = 0
        while abs(s.y - line) > 1e-9:
            before = s.y
            c = max(-1.0, min(1.0, (line - s.y) / speed))
            if not s.climbing:
                c = UP if c < 0 else DOWN  # hold on first
            ev = sim.step(s, 0.0, False, c)
            self.inputs.append((0.0, False, c))
            self._record(s)
            if abs(s.y - line) <= 1e-7 and (s.climbing or s.grounded):
                s.y = line  # floating noise of the last fractional step
            for e in ev:
                if e.kind in ("hazard", "pit"):
                    return _death(e, self)
                if e.kind in ("leave", "bounce"):
                    return f"let go of the ladder at {_fmt(self.describe_cell(s))}"
            if not (s.climbing or s.grounded):
                return f"fell off the ladder at {_fmt(self.describe_cell(s))}"
            if abs(s.y - before) < 1e-12 and not any(e.kind == "grab" for e in ev):
                stuck += 1
                if stuck > 2:
                    what = "no ladder to climb" if not s.climbing else "blocked"
                    return f"{what} at {_fmt(self.describe_cell(s))} climbing toward row {self.coarse((0, y))[1]}"
            if s.t > t_end:
                return "timed out climbing"
        return None

    def climb_segment(self, s: SimState, item: Climb) -> str | None:
        """A climb step of the path: straight up or down, or down and sideways (the sideways
        part first, else the climb first: whichever reaches the cell)."""
        if s.x == item.x:
            return self.climb_to(s, item.y)
        orders = (
            (lambda: self.walk_to(s, item.x, grab=self.hangs(item.x, round(s.y) - 1)), lambda: self.climb_to(s, item.y)),
            (lambda: self.climb_to(s, item.y), lambda: self.walk_to(s, item.x, grab=self.hangs(item.x, item.y))),
        )
        saved, n_traj, n_in = s.copy(), len(self.trajectory), len(self.inputs)
        why = None
        for first, second in orders:
            why = first() or second()
            if why is None:
                return None
            del self.trajectory[n_traj:], self.inputs[n_in:]
            s.__dict__.update(saved.__dict__)
        return why

    def tracking_policy(self, air: Air, eager: bool = False):
        """Steer toward the next waypoint: arriving as its row is crossed (``eager`` False:
        the path's own timing), or as soon as possible and waiting there (``eager``)."""
        sim = self.sim
        p = sim.physics
        g, v0x, dt = p.gravity, p.run_speed, sim.dt
        wps = list(air.waypoints)
        if not wps or (wps[-1].x, wps[-1].y) != air.landing:
            wps.append(Waypoint(air.landing[0], air.landing[1], False))
        # the side each waypoint's stretch of the air time heads to (a bounce starts a new one)
        headings = []
        if p.air_control != "full" and not air.launches:  # an air jump or kick may turn back
            start, first = air.take_off[0], 0
            for k in range(len(wps) + 1):
                if k == len(wps) or (wps[k].bounce and k > first):
                    end = wps[k - 1].x if k > first else start
                    headings.extend([_sign(end - start)] * (k - first))
                    if k < len(wps):
                        start, first = wps[k].x, k
        else:
            headings = [0] * len(wps)

        take_off = p.jump_speed if air.speed is None else air.speed
        from .launch import air_run_speed

        def policy(st: SimState, ctx) -> float:
            vy = (
                -take_off
                if (ctx.get("fresh", True) and air.kind == "jump" and st.grounded)
                else st.vy
            )
            ctx["fresh"] = False
            k = ctx["k"]
            # not past the waypoint after a launch still to make: the rise it starts has
            # not begun, so its rising waypoints are not missed yet
            limit = min(len(wps), ctx.get("limit", len(wps)))
            while k < limit:
                w = wps[k]
                line = w.y + 1.0
                if w.rising:
                    if st.y <= line + 1e-9:
                        k += 1
                        continue
                    if vy >= 0:  # no longer rising: the waypoint was missed
                        k += 1
                        continue
                elif st.y >= line - 1e-9 and vy >= 0:
                    k += 1
                    continue
                break
            ctx["k"] = k
            w = wps[min(k, len(wps) - 1)]
            t_rem = dt if eager else _time_to_line(st.y, vy, g, w.y + 1.0, w.rising)
            u = (w.x - st.x) / max(t_rem, dt)
            heading = headings[min(k, len(wps) - 1)]
            if heading and u * heading < 0:
                u = 0.0
            top = air_run_speed(sim, st) if air.launches else v0x
            return max(-1.0, min(1.0, u / top))

        return policy

    def detour_policy(self, air: Air, via: int):
        """``full`` air control: run to column ``via`` first, and once there and no lower
        than the landing (or already falling), run to the landing column."""
        v0x, dt = self.sim.physics.run_speed, self.sim.dt
        line = air.landing[1] + 1.0

        def policy(st: SimState, ctx) -> float:
            if not ctx.get("back"):
                if abs(st.x - via) < 1e-9 and (st.y <= line + 1e-9 or st.vy > 0):
                    ctx["back"] = True
                else:
                    return max(-1.0, min(1.0, (via - st.x) / (v0x * dt)))
            return max(-1.0, min(1.0, (air.landing[0] - st.x) / (v0x * dt)))

        return policy

    def late_policy(self, air: Air, hold: float):
        """An air-control policy that holds still for ``hold`` seconds, then steers to the landing."""
        v0x, dt = self.sim.physics.run_speed, self.sim.dt
        target = float(air.landing[0])

        def policy(st: SimState, ctx) -> float:
            if st.t - ctx["t0"] < hold - 1e-12:
                return 0.0
            return max(-1.0, min(1.0, (target - st.x) / (v0x * dt)))

        return policy

    def even_policy(self, air: Air, frac: float):
        """An air-control policy that steers to the landing at ``frac`` of full air speed."""
        v0x, dt = self.sim.physics.run_speed, self.sim.dt
        target = float(air.landing[0])

        def policy(st: SimState, ctx) -> float:
            u = (target - st.x) / (v0x * dt)
            return max(-frac, min(frac, u))

        return policy

    def speed_variants(self, air: Air):
        """The air time as the path gives it, then, for a jump whose speed the path does not
        carry (a one-move hop lands at once, so its state has none), with each lower
        take-off speed of a variable jump."""
        yield air
        p = self.sim.physics
        if air.kind == "jump" and air.speed is None and not air.waypoints:
            for v in sorted((v for v in p.jump_speeds if v < p.jump_speed - 1e-12), reverse=True):
                yield replace(air, speed=v)

    def strategies(self, air: Air):
        """The ``(name, policy)`` pairs tried, in order, to fly one air time."""
        p = self.sim.physics
        if p.air_control == "none":  # ballistic: only the take-off speed can be chosen
            fracs = sorted({k / BALLISTIC_SPEEDS for k in range(BALLISTIC_SPEEDS + 1)}
                           | {i / EVEN_STEPS for i in range(EVEN_STEPS + 1)}, reverse=True)
            for f in fracs:
                yield "even", self.even_policy(air, f)
            return
        yield "track", self.tracking_policy(air)
        yield "eager", self.tracking_policy(air, eager=True)
        if air.launches:  # the schedules below do not press a launch's button
            return
        if p.air_control == "full":  # out round an obstacle and back: via each column first
            cols = {w.x for w in air.waypoints} | {air.take_off[0] + k for k in (-2, -1, 1, 2)}
            for c in sorted(cols - {air.landing[0]}, key=lambda c: abs(c - air.landing[0])):
                yield "detour", self.detour_policy(air, c)
        speed = p.jump_speed if air.speed is None else air.speed
        horizon = 2.0 * speed / p.gravity if air.kind == "jump" else math.sqrt(2.0 * 2 / p.gravity)
        # hold times up to the moment the box comes down to the landing's row (a long fall
        # down a shaft steers only at its end)
        y0, v0 = air.take_off[1] + 1.0, (-speed if air.kind == "jump" else 0.0)
        horizon = max(horizon, _time_to_line(y0, v0, p.gravity, air.landing[1] + 1.0, False))
        for i in range(LATE_STEPS):
            yield "late", self.late_policy(air, horizon * i / LATE_STEPS)
        for i in range(EVEN_STEPS, 0, -1):
            yield "even", self.even_policy(air, i / EVEN_STEPS)

    def explain(self, air: Air, s0: SimState, st: SimState, events: list[Event]) -> Divergence:
        """Why an air time did not end on its landing platform."""
        land = self.coarse(air.landing)
        first = next((e for e in events if e.kind in ("wall", "bonk")), None)
        end = events[-1] if events else None
        parts = []
        if first is not None:
            parts.append(self._contact(first))
        if not st.alive:
            death = next(e for e in events if e.kind in ("hazard", "pit"))
            parts.append(_death(death, self))
        elif not st.grounded:
            parts.append("still in the air when the replay gave up")
        else:
            at = self.describe_cell(st)
            if at[1] > land[1]:
                parts.append(f"fell past the landing {_fmt(land)} and landed at {_fmt(at)}")
            elif at[1] < land[1]:
                parts.append(f"landed early at {_fmt(at)}, above the landing {_fmt(land)}")
            else:
                short = (st.x / self.factor) - land[0]
                parts.append(
                    f"landed at {_fmt(at)} instead of {_fmt(land)} ({abs(short):.2f} cells {'short' if _sign(short) != _sign(land[0] - self.coarse(air.take_off)[0]) else 'long'})"
                )
        at_event = first if first is not None else end
        if at_event is not None:
            n = self.factor
            cell = (
                math.floor(at_event.x / n + 1e-9),
                math.ceil(at_event.y / n - 1e-9) - 1 - self.top_rows,
            )
            t = at_event.t
        else:
            cell, t = self.describe_cell(st), st.t
        return Divergence(cell, t, "; ".join(parts))

    def _contact(self, e: Event) -> str:
        """'hit a wall at 12,5' / 'bonked on 7,3', naming the level's edges as such."""
        world = self.sim.world
        assert e.cell is not None, "wall and bonk events name their tile"
        c, r = e.cell
        cell = self.coarse(e.cell)
        if e.kind == "bonk":
            if r < 0:
                return f"bonked on the top edge of the level above column {cell[0]}"
            return f"bonked on {_fmt(cell)}"
        if c < 0 or c >= world.width:
            side = "left" if c < 0 else "right"
            return f"hit the {side} edge of the level"
        return f"hit a wall at {_fmt(cell)}"

    def replay(self, states: list[State], launches: dict[int, str] | None = None) -> VerifyResult:
        """Fly the PAA* path ``states`` in the simulator and say whether it executes
        (``launches``: path index -> kind of its mid-air launches, ``sim/air_moves.py``)."""
        sim = self.sim
        states = self.unfold(states)
        steps = plan(states, self.on_ladder if sim.world.has_ladders else None, launches)
        jumps: list[JumpReplay] = []
        if not states:
            return VerifyResult(
                False, Divergence((0, 0), 0.0, "empty path"), 0.0, 0, sim.dt, [], []
            )
        s = sim.spawn((states[0].x, states[0].y))
        self._record(s)

        def fail(reason: str, cell=None, t=None) -> VerifyResult:
            d = Divergence(
                cell if cell is not None else self.describe_cell(s), s.t if t is None else t, reason
            )
            return VerifyResult(False, d, s.t, s.steps, sim.dt, jumps, self.trajectory, self.inputs)

        if not s.alive:
            return fail("the start touches a hazard")
        for item in steps:
            if isinstance(item, Walk):
                self.nearest(s, item.x, item.y + 1.0)
                why = self.walk_to(s, item.x, grab=self.hangs(item.x, item.y))
                if why is not None:
                    return fail(why)
                continue
            if isinstance(item, Climb):
                self.nearest(s, item.x, item.y + 1.0)
                why = self.climb_segment(s, item)
                if why is not None:
                    return fail(why)
                continue
            air = item
            gx, gy = air.take_off
            self.nearest(s, gx, gy + 1.0)
            first = air.waypoints[0] if air.waypoints else Waypoint(*air.landing, False)
            # run_acceleration: the air speed is what the run-up gives (steer, none)
            run_up = (
                sim.physics.run_acceleration is not None and sim.physics.air_control != "full"
                and not s.climbing
            )
            ahead = _sign(first.x - gx) or _sign(air.landing[0] - gx) or 1
            if air.kind in ("jump", "drop-through"):
                why = self.run_up(s, gx, ahead) if run_up and air.kind == "jump" else self.walk_to(s, gx)
                if why is not None:
                    return fail(why)
            elif air.kind == "fall":
                side = _sign(first.x - gx)
                if run_up and sim.physics.air_control == "none":
                    # ballistic: the walk-off speed is the air speed, a fraction of what the
                    # run-up gives; the policy walks it off (fractions: run_up_fractions())
                    why = self.run_up(s, gx, side or 1)
                elif run_up:
                    why = self.run_up(s, gx, side or 1, off=True)
                else:
                    why = self.walk_to(s, gx)
                    if s.climbing and (side == 0 or first.y > gy):
                        # let go (down, or down and sideways): the air time's first step releases
                        pass
                    elif why is None and sim.physics.air_control != "none":
                        side = side or 1
                        # (ballistic: the walk-off speed is the air speed, so the policy walks it)
                        why = self.walk_to(s, gx + side)
                if why is not None:
                    return fail(why)
            report = JumpReplay(
                air.kind, self.coarse(air.take_off), self.coarse(air.landing), False
            )
            jumps.append(report)
            tracked = None
            edge = None  # the first landing that overhangs the edge, kept if none is aligned
            for name, flown, policy, delay in self.attempts(air, self.run_up_fractions(s)):
                st, events, traj, ins = self.fly(s, flown, policy, delay)
                ok, over = self.on_platform(st, air.landing) if st.alive else (False, 0.0)
                if st.alive and st.climbing and round(st.x) == air.landing[0]:
                    ok, over = True, 0.0  # caught the ladder at the landing's column
                if tracked is None:
                    tracked = (st, events, traj, ins)
                if ok and over <= 1e-9:
                    edge = (name, over, st, events, traj, ins)
                    break
                if ok and edge is None:
                    edge = (name, over, st, events, traj, ins)
            if edge is not None:
                name, over, st, events, traj, ins = edge
                report.executed, report.strategy = True, name
                report.overhang = over / self.factor
                report.landed_at = (st.x / self.factor, st.y / self.factor)
                report.events = [e.kind for e in events]
                self.trajectory.extend(traj)
                self.inputs.extend(ins)
                s = st
            else:
                assert tracked is not None, "strategies() yields at least one policy"
                st, events, traj, ins = tracked
                self.trajectory.extend(traj)
                self.inputs.extend(ins)
                d = self.explain(air, s, st, events)
                return VerifyResult(
                    False, d, st.t, st.steps, sim.dt, jumps, self.trajectory, self.inputs
                )
            if s.climbing:
                why = self.climb_to(s, air.landing[1])
                if why is not None:
                    return fail(why)
            why = self.walk_to(s, air.landing[0])
            if why is not None:
                return fail(why)
        end = (states[-1].x, states[-1].y)
        self.nearest(s, end[0], end[1] + 1.0)
        if not (
            s.alive
            and (s.grounded or s.climbing)
            and abs(s.x - end[0]) < 1e-6
            and abs(s.y - (end[1] + 1)) < 1e-6
        ):
            return fail(f"ended at {self.describe_cell(s)}, not at {_fmt(self.coarse(end))}")
        return VerifyResult(True, None, s.t, s.steps, sim.dt, jumps, self.trajectory, self.inputs)


def verify_path(problem, result, dt: float = DEFAULT_DT) -> VerifyResult:
    """Replay a PAA* ``result`` (a :class:`~paastar_cli.search.problem.PathResult`) of
    ``problem`` in the simulator. ``executed`` is False with a divergence when some air
    time of the path could not be flown onto its landing platform."""
    from .air_moves import launches_of

    sim = simulator_for(problem, dt)
    states = list(result.fine_path)
    launches = dict(launches_of(problem, states))
    return Replayer(sim, problem.factor, getattr(problem, "top_rows", 0)).replay(states, launches)


def _time_to_line(y: float, vy: float, g: float, line: float, rising: bool) -> float:
    """Seconds until the bottom edge at ``y`` moving at ``vy`` (gravity ``g``) is on
    ``line``: the first crossing when ``rising``, the descending one otherwise; when the
    line is out of reach, the time of the apex."""
    d = line - y  # y(t) = y + vy t + g t^2 / 2
    disc = vy * vy + 2.0 * g * d
    if disc < 0:
        return max(-vy / g, 0.0)
    r = math.sqrt(disc)
    t1, t2 = (-vy - r) / g, (-vy + r) / g
    if rising:
        return t1 if t1 >= 0 else max(t2, 0.0)
    return max(t2, 0.0)


def _sign(v: float) -> int:
    return (v > 0) - (v < 0)


def _fmt(c: tuple[int, int]) -> str:
    return f"{c[0]},{c[1]}"


def _death(e: Event, r: Replayer) -> str:
    if e.kind == "pit":
        return "fell out of the level"
    cell = r.coarse(e.cell) if e.cell is not None else r.describe_cell(SimState(e.x, e.y))
    return f"touched a hazard at {_fmt(cell)}"


__all__ = [
    "Air",
    "Divergence",
    "JumpReplay",
    "Replayer",
    "VerifyResult",
    "Walk",
    "plan",
    "verify_path",
]
