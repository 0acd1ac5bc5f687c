"""Ground truth: which ledges a character can really reach, by exhaustive search over the
simulator's own state space.

The search runs the fixed-step game of :mod:`paastar_cli.sim.simulator` — same ``dt``,
same order of operations (x-move, then y-move, swept per axis), same tile rules — for
*every* input sequence at once. Its states are:

* grounded on a platform. Walking along a platform is always possible (the box fits
  everywhere between two adjacent ground positions), so one node per platform suffices;
* airborne: the vertical state is exact and discrete — ``(start height, start velocity,
  steps since start)`` with the start a take-off (``-jump_speed``), a walk-off or a bonk
  (both from rest), so every height and velocity is one the fixed-step dynamics produce —
  and the horizontal position is kept as the exact *set* of reachable ``x``: a union of
  intervals. Inputs are any ``move`` in ``[-1, 1]`` each step (keyboard inputs ``-1, 0, 1``
  reach the same sets up to one step of travel), so a set grows by ``v0x dt`` per step
  toward the air direction and is cut by walls; at a step where the box crosses a grid
  line, the set is split into pieces that cover the same columns and each piece lands,
  bonks (and goes on falling from rest), dies or flies on, exactly as the simulator does
  for any ``x`` in it. This replaces quantising ``x`` (to 1/8 cell, say): quantisation
  errs both ways, since ``v0x dt`` is not a multiple of the quantum.

Air control follows the profile's ``air_control`` unless given: ``steer`` is
``"no-reverse"`` (a jump picks a side and never reverses; a walk-off keeps the direction it
walked), ``full`` is ``"free"`` (reversing in the air allowed), ``none`` is ``"ballistic"``
(the take-off speed is kept: every fraction ``k / 16`` of the run speed is tried, a superset
of the model's eighths). A variable jump tries every take-off speed of the model
(``physics.jump_speeds``) and the apexes at every quarter cell between, so the truth
allows at least what the model may claim. ``max_fall_speed`` caps the falling speed
exactly as the simulator does.

**What "reaching ledge (x, y)" means.** paastar's position (x, y) is the box aligned with
the cell, feet on its bottom edge. Two readings of the continuous game:

* ``strict`` — the aligned-position model of the README: a jump takes off with the box
  over the platform's ground positions (``x0 <= x <= x1``, no overhang), and a landing
  counts only with the box over the landing platform's ground positions (a touch-down
  overhanging the edge ends that branch). Walking off a ledge is the physical walk: the
  box is supported until it has cleared the edge. A ledge is reached when its platform is.
* ``lenient`` — plain physics: the box is supported whenever it overlaps what is under it,
  so it may take off overhanging a ledge by up to a cell and land overlapping the far
  ledge by a sliver. A jump of distance D then crosses a pit of up to D + 1 cells, where
  the model (and ``strict``) allow D - 1.

Both readings are reported; they differ materially (see docs/verification.md).

**The moves of issue 11** (``moves``, ``wrap``; the simulator's rules in
:mod:`paastar_cli.sim.moves`):

* springs — a landing on a spring is a bounce: a new branch from the spring's top at the
  bounce speed, a new air time that picks its side again under ``no-reverse`` (walking onto
  one is the same, the walk-off's first step lands on it);
* drop-through — from every part of a platform that stands on one-way tops only, a fall from
  rest through them, in each air direction;
* wrap — the world repeats (``World.wrap_x``/``wrap_y``); an arc is followed across the edge
  and its landing read in the map; the two ends of a platform cut by the edge are joined by a
  walk. A vertical wrap follows a fall at most three map heights;
* ladders — each connected set of climb positions (aligned cells where the box overlaps a
  ladder and fits) is one node, the climb itself being free along it. Its edges: climbing out
  on top (a ladder's top is a platform), onto a floor at its foot, stepping off sideways onto
  ground; and from each of its aligned cells a let-go (a fall from rest, each air direction)
  and a step off sideways (the box moves along at that height until clear of the ladder, then
  falls from rest). Every air time grabs a ladder wherever its box, snapped to the nearest
  column, overlaps one (``up`` may be held at any step). Releases are tried at whole-cell
  heights only — every release the model can claim — so on ladders the truth is exhaustive
  for false positives, and its false negatives are a lower bound.
* air jumps (``launches.air_jumps``, :mod:`paastar_cli.sim.launch`) — at every airborne step
  after the coyote window (from the second step after a jump press, the press released in
  between) while jumps are left, a new branch from the whole x set at ``air_jump_speed``,
  picking its side again under ``no-reverse``; the count travels through bonks and comes back
  on landing (a new node) and on a spring's bounce. It is tried at a wall too, where the
  simulator would kick instead: a superset there;
* wall kicks (``launches.wall_jump``) — at every airborne step, from each end of the x set
  whose box is flush with a solid column beside it (``launch.wall_side``): a branch away from
  the wall at ``kick_speed``, its first x-move exactly the kick's speed, then up to the kick's
  horizontal speed (ballistic: kept). Kicks off one wall whose heights are within
  :data:`KICK_QUANTUM` of one already tried are not tried again (else kicks up a shaft
  chain without end), so here the truth is a lower bound (a false positive it reports may be
  a kick it skipped: replay it). The wall *slide* (``slide_speed``) is not in the truth
  yet: its FP/FN rows are measured without it.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

from ..levels.model import Level
from ..physics import PhysicsProfile
from .launch import SimLaunches, wall_side
from .moves import SimMoves, spring_speed
from .simulator import DEFAULT_DT, SimState, Simulator, fall_step
from .world import EPS, ONE_WAY, SUPPORTED, World

DELTA = 1e-7  # an open end of an x interval is stored this far inside its bound
READINGS = ("strict", "lenient")
RUN_UP_PART = 0.25  # run_acceleration: take-off intervals are cut in parts this long (cells)
AIR_CONTROL = ("no-reverse", "free", "ballistic")
_FROM_PROFILE = {"steer": "no-reverse", "full": "free", "none": "ballistic"}
BALLISTIC_TRUTH = 16
KICK_QUANTUM = 1 / 32  # cells: wall kicks from the same wall closer in height count as one  # air_control "none": take-off speed fractions k / 16 tried


@dataclass(frozen=True)
class GTPlatform:
    """A maximal run of aligned ground positions ``x0..x1`` on row ``y`` (cells), with the
    continuous range of ``x`` where the box stands on it (``lo..hi``, overhangs included)."""

    index: int
    y: int
    x0: int
    x1: int
    lo: float
    hi: float
    walk_left: bool  # the box fits beside the left end: it can walk off there
    walk_right: bool


@dataclass(frozen=True)
class GTLadder:
    """A connected set of climb positions (aligned cells, the box on a ladder): one node of
    the truth's graph (the agent climbs anywhere along it)."""

    index: int
    cells: frozenset[tuple[int, int]]


@dataclass
class GroundTruth:
    """Exhaustive reachability of a level's platforms in the continuous simulator (the reference
    the search is measured against)."""

    level: Level
    physics: PhysicsProfile
    agent: tuple[int, int] = (1, 1)
    bottom: str = "floor"
    dt: float = DEFAULT_DT
    air_control: str | None = None  # None: from the profile's air_control
    moves: SimMoves = field(default_factory=SimMoves)  # climb speed, spring height, drop-through
    wrap: str = "none"  # none | horizontal | vertical | both
    launches: SimLaunches = field(default_factory=SimLaunches)  # air jumps, wall kicks
    platforms: list[GTPlatform] = field(init=False)
    edges: dict[str, dict[int, set[int]]] = field(init=False, default_factory=dict)
    stats: dict = field(init=False, default_factory=dict)

    def __post_init__(self) -> None:
        if self.air_control is None:
            self.air_control = _FROM_PROFILE[self.physics.air_control]
        if self.air_control not in AIR_CONTROL:
            raise ValueError(f"air_control must be one of {AIR_CONTROL}")
        self.world = World(
            self.level.tiles,
            self.bottom,
            wrap_x=self.wrap in ("horizontal", "both"),
            wrap_y=self.wrap in ("vertical", "both"),
        )
        self.sim = Simulator(self.world, self.physics, self.agent, self.dt, self.moves, launches=self.launches)
        self.platforms = self._find_platforms()
        self._by_row: dict[int, list[GTPlatform]] = {}
        for p in self.platforms:
            self._by_row.setdefault(p.y, []).append(p)
        self.ladders = self._find_ladders()
        self._ladder_of = {c: lad for lad in self.ladders for c in lad.cells}
        self.stats = {"branches": 0, "steps": 0}

    # Platforms ----------------------------------------------------------------------------

    def _find_platforms(self) -> list[GTPlatform]:
        return find_gt_platforms(self.world, self.agent)

    def _find_ladders(self) -> list[GTLadder]:
        """The climb positions, grouped into connected sets (4-neighbours)."""
        world, (w, h) = self.world, self.agent
        if not world.has_ladders:
            return []
        cells = {
            (c, r)
            for r in range(world.height)
            for c in range(world.width)
            if world.box_on_ladder(float(c), r + 1.0, w, h) and world.fits(c, r, w, h)
        }
        out: list[GTLadder] = []
        seen: set[tuple[int, int]] = set()
        for start in sorted(cells, key=lambda c: (c[1], c[0])):
            if start in seen:
                continue
            group, todo = {start}, [start]
            seen.add(start)
            while todo:
                c, r = todo.pop()
                for n in ((c + 1, r), (c - 1, r), (c, r + 1), (c, r - 1)):
                    n = self._fold_cell(n)
                    if n in cells and n not in seen:
                        seen.add(n)
                        group.add(n)
                        todo.append(n)
            out.append(GTLadder(len(self.platforms) + len(out), frozenset(group)))
        return out

    def _fold_cell(self, cell: tuple[int, int]) -> tuple[int, int]:
        x, y = cell
        if self.world.wrap_x:
            x %= self.world.width
        if self.world.wrap_y:
            y %= self.world.height
        return (x, y)

    def node(self, index: int) -> GTPlatform | GTLadder:
        """A node of the truth's graph: a platform, or (indices after them) a ladder."""
        n = len(self.platforms)
        return self.platforms[index] if index < n else self.ladders[index - n]

    def platform_of(self, cell: tuple[int, int]):
        """The platform containing ``cell`` (or, for a position that only hangs on a ladder,
        its ladder node), or None."""
        x, y = cell
        for p in self._by_row.get(y, ()):
            if p.x0 <= x <= p.x1:
                return p
        return self._ladder_of.get(cell)

    # Reachability -------------------------------------------------------------------------

    def out_edges(self, p, reading: str) -> set[int]:
        """Nodes one air time (or climb) from ``p`` reaches (walking needs no edge)."""
        cache = self.edges.setdefault(reading, {})
        if p.index in cache:
            return cache[p.index]
        if isinstance(p, GTLadder):
            cache[p.index] = self._ladder_edges(p, reading)
            return cache[p.index]
        dirs = (0,) if self.air_control == "free" else (1, -1)
        take_off = [(p.x0, p.x1)] if reading == "strict" else [(p.lo, p.hi)]
        base = p.y + 1.0
        landed: set[int] = set()
        fracs = (
            [k / BALLISTIC_TRUTH for k in range(BALLISTIC_TRUTH + 1)]
            if self.air_control == "ballistic"
            else [None]
        )
        phys = self.physics
        accel = phys.run_acceleration if self.air_control != "free" else None
        for vj in self.jump_speeds():
            for d in dirs:
                for part, cap in self._run_ups(take_off[0], d, accel):
                    for f in fracs:
                        self._fly(base, -vj, d, [part], reading, landed, frac=f, cap=cap)
        for f in fracs:
            back = (p.x0, p.x1) if reading == "strict" else (p.lo, p.hi)
            if p.walk_right:
                cap = self._cap(p.x1 + 1.0 - back[0], accel)
                sp = min(phys.run_speed, cap) * self.dt * (1.0 if f is None else f)
                hi = self._probe_x(p.x1 + 1.0, base, sp)
                self._fly(
                    base,
                    0.0,
                    1 if self.air_control != "free" else 0,
                    [(p.x1 + 1.0, hi)],
                    reading,
                    landed,
                    walked=True,
                    frac=f,
                    cap=cap,
                )
            if p.walk_left:
                cap = self._cap(back[1] - (p.x0 - 1.0), accel)
                sp = min(phys.run_speed, cap) * self.dt * (1.0 if f is None else f)
                lo = self._probe_x(p.x0 - 1.0, base, -sp)
                self._fly(
                    base,
                    0.0,
                    -1 if self.air_control != "free" else 0,
                    [(lo, p.x0 - 1.0)],
                    reading,
                    landed,
                    walked=True,
                    frac=f,
                    cap=cap,
                )
        if self.moves.drop_through:
            self._drops(p, reading, landed, dirs)
        if self.world.wrap_x:
            landed |= self._across_the_edge(p)
        landed |= self._ladders_from(p)
        landed.discard(p.index)
        cache[p.index] = landed
        return landed

    def _cap(self, run: float, accel: float | None) -> float:
        """The air speed cap after ``run`` cells of run-up from rest (``run_acceleration``:
        ``sqrt(2 a s)`` and one more step of it, the press's), else unbounded."""
        if accel is None:
            return math.inf
        return math.sqrt(2.0 * accel * max(run, 0.0)) + accel * self.dt

    def _run_ups(self, interval: tuple[float, float], d: int, accel: float | None):
        """The take-off interval with the air speed cap of each part: one part, uncapped,
        without ``run_acceleration``; else parts of :data:`RUN_UP_PART` cells, each with the
        cap of its far end's run-up from the platform's back end (a bound on every x in it)."""
        lo, hi = interval
        if accel is None or d == 0:
            yield (lo, hi), math.inf
            return
        n = max(1, math.ceil((hi - lo) / RUN_UP_PART - 1e-9))
        for k in range(n):
            a, b = lo + (hi - lo) * k / n, lo + (hi - lo) * (k + 1) / n
            yield (a, b), self._cap(b - lo if d > 0 else hi - a, accel)

    # The moves of issue 11 ----------------------------------------------------------------

    def _drops(self, p: GTPlatform, reading: str, landed: set[int], dirs) -> None:
        """down + jump: a fall from rest through the one-way tops under the platform, from
        every part of it that stands on one-way tops only."""
        base = p.y + 1.0
        a, b = (float(p.x0), float(p.x1)) if reading == "strict" else (p.lo, p.hi)
        w, h = self.agent
        for (lo, hi), only_one_way in _pieces(
            a, b, w, lambda x: self.world.support(x, base, w, h) == ONE_WAY
        ):
            if not only_one_way:
                continue
            for d in dirs:
                self._fly(base, 0.0, d, [(lo, hi)], reading, landed, drop_row=p.y + 1)

    def _across_the_edge(self, p: GTPlatform) -> set[int]:
        """On a map that wraps sideways, the platform the walk across the edge reaches."""
        out = set()
        width = self.world.width
        for q in self._by_row.get(p.y, ()):
            if q is p:
                continue
            if (p.x1 == width - 1 and q.x0 == 0) or (p.x0 == 0 and q.x1 == width - 1):
                out.add(q.index)
        return out

    def _ladders_from(self, p: GTPlatform) -> set[int]:
        """Ladders a standing agent grabs: one its box overlaps, one just above its head
        (reach up), one under its feet (down on the ladder's top)."""
        out: set[int] = set()
        if not self.ladders:
            return out
        for x in range(p.x0, p.x1 + 1):
            for cell in ((x, p.y), (x, p.y - 1), (x, p.y + 1)):
                lad = self._ladder_of.get(self._fold_cell(cell))
                if lad is not None:
                    out.add(lad.index)
        return out

    def _ladder_edges(self, lad: GTLadder, reading: str) -> set[int]:
        """From a ladder: the platforms it touches (climbing out on top, onto a floor at its
        foot, sideways onto ground), and from each of its cells a let-go and a step off
        sideways (air times from rest)."""
        out: set[int] = set()
        world, (w, h) = self.world, self.agent
        dirs = (0,) if self.air_control == "free" else (1, -1)
        step = self.physics.run_speed * self.dt
        for c, r in lad.cells:
            for cell in ((c, r), (c, r - 1), (c, r + 1), (c - 1, r), (c + 1, r)):
                q = self._platform_only(self._fold_cell(cell))
                if q is not None:
                    out.add(q.index)
            base = r + 1.0
            if world.support(float(c), base, w, h) in SUPPORTED:
                continue  # standing there: its platform's air times cover it
            for d in dirs:
                self._fly(base, 0.0, d, [(float(c), float(c))], reading, out)  # let go
            for side in (1, -1):
                n = self._fold_cell((c + side, r))
                if n in lad.cells or not world.fits(c + side, r, w, h):
                    continue
                if world.support(float(c + side), base, w, h) in SUPPORTED:
                    continue  # onto ground: the platform edge above
                edge = float(c + side)
                far = self._probe_x(edge, base, side * step)
                d = side if self.air_control != "free" else 0
                self._fly(base, 0.0, d, [(min(edge, far), max(edge, far))], reading, out, walked=True)
        out.discard(lad.index)
        return out

    def _platform_only(self, cell: tuple[int, int]) -> GTPlatform | None:
        x, y = cell
        for p in self._by_row.get(y, ()):
            if p.x0 <= x <= p.x1:
                return p
        return None

    def _grabs(self, ivs, y: float, landed: set[int]) -> None:
        """Ladders an airborne box in ``ivs`` at height ``y`` can grab this step (snapped to
        the nearest column)."""
        world, (w, h) = self.world, self.agent
        for lo, hi in ivs:
            for c in range(math.ceil(lo - 0.5 - EPS), math.floor(hi + 0.5 + EPS) + 1):
                if not (world.box_on_ladder(float(c), y, w, h) and world.box_free(float(c), y, w, h)):
                    continue
                feet = math.ceil(y - EPS) - 1
                for r in (feet, feet + 1, feet - 1):
                    lad = self._ladder_of.get(self._fold_cell((c, r)))
                    if lad is not None:
                        landed.add(lad.index)
                        break

    def jump_speeds(self) -> list[float]:
        """Take-off speeds tried: the model's, and every quarter-cell apex between."""
        p = self.physics
        speeds = set(p.jump_speeds)
        if p.variable_jump:
            g = p.gravity
            a = math.ceil(p.jump_height_min * 4 - 1e-9) / 4
            while a < p.jump_height - 1e-9:
                speeds.add(math.sqrt(2.0 * g * a))
                a += 0.25
        return sorted(speeds, reverse=True)

    def reachable_from(self, p, reading: str = "strict") -> set[int]:
        """The indices of every node (platforms, ladders) reachable from ``p`` under ``reading``."""
        seen = {p.index}
        todo = deque([p.index])
        while todo:
            q = self.node(todo.popleft())
            for r in self.out_edges(q, reading):
                if r not in seen:
                    seen.add(r)
                    todo.append(r)
        return seen

    def reaches(self, a: tuple[int, int], b: tuple[int, int], reading: str = "strict") -> bool:
        """Whether the platform of ``b`` is reachable from that of ``a``; a ValueError when either
        cell is on no platform."""
        pa, pb = self.platform_of(a), self.platform_of(b)
        if pa is None or pb is None:
            raise ValueError(
                f"{a if pa is None else b} is not a ground position of the ground truth"
            )
        return pb.index in self.reachable_from(pa, reading)

    def reachable_pairs(
        self, cells: list[tuple[int, int]], reading: str = "strict"
    ) -> set[tuple[tuple[int, int], tuple[int, int]]]:
        """Ordered pairs ``(a, b)``, ``a != b``, of ``cells`` (ground positions) with ``b``
        reachable from ``a``."""
        plat = {c: self.platform_of(c) for c in cells}
        reach: dict[int, set[int]] = {}
        out = set()
        for a in cells:
            pa = plat[a]
            if pa is None:
                continue
            if pa.index not in reach:
                reach[pa.index] = self.reachable_from(pa, reading)
            for b in cells:
                pb = plat[b]
                if b != a and pb is not None and pb.index in reach[pa.index]:
                    out.add((a, b))
        return out

    # The set-valued game ------------------------------------------------------------------

    def _probe_x(self, x: float, y: float, dx: float) -> float:
        s = SimState(x, y)
        self.sim._move_x(s, dx, [])
        return s.x

    def _fly(
        self,
        base: float,
        v: float,
        d: int,
        intervals,
        reading: str,
        landed: set[int],
        walked: bool = False,
        frac: float | None = None,
        cap: float = math.inf,
        drop_row: int | None = None,
    ) -> None:
        """Every step of one air time: from height ``base`` (bottom edge) with vertical
        speed ``v``, air direction ``d`` (+1 right, -1 left, 0 either way), ``x`` in
        ``intervals``. Landings go into ``landed``; bonks start new branches. ``frac`` (the
        ballistic reading): every x moves by ``frac`` of the run speed each step, toward
        ``d``, instead of anywhere up to it."""
        _sim, g, dt = self.sim, self.physics.gravity, self.dt
        vmax = self.physics.max_fall_speed
        step = min(self.physics.run_speed, cap) * dt  # run_acceleration: the take-off speed
        pit = self.world.bottom == "pit" and not self.world.wrap_y
        height = self.world.height
        deepest = base + 3 * height if self.world.wrap_y else math.inf
        grabs = self.world.has_ladders
        # coyote time: a walk-off may still jump at the start of any step within the window
        # (the simulator's rule), each take-off speed a branch of its own
        window = self.physics.coyote_time if walked else 0.0
        ln = self.launches
        # a branch: (start height, start speed, air direction, x set, drop row, coyote
        # window, air jumps used, x step per step, ballistic fraction, forced first x-move,
        # first step a fresh jump press may come at)
        first_press = 2 if v < 0 else 1  # a take-off's press must be released for a step
        todo = [(base, v, d, _normalise(list(intervals)), drop_row, window, 0, step, frac, 0.0, first_press)]
        launched: dict[tuple, list[tuple[float, float]]] = {}
        while todo:
            b, v0, dd, ivs, through, coyote, used, bstep, bfrac, forced, press_at = todo.pop()
            bshift = 0.0 if bfrac is None else bstep * bfrac
            self.stats["branches"] += 1
            k = 0
            y = b
            vy = v0
            while ivs:
                in_coyote = coyote > 0 and k * dt <= coyote + 1e-9
                if in_coyote:
                    for vj in self.jump_speeds():
                        todo.append((y, -vj, dd, list(ivs), None, 0.0, used, bstep, bfrac, 0.0, 2))
                elif ln.any and k >= press_at:
                    self._launches(y, dd, ivs, used, bstep, bfrac, step, launched, todo)
                # x-move at the current height: each interval widens toward dd, cut by walls
                nxt = []
                for lo, hi in ivs:
                    if k == 0 and forced:  # a kick's own step: away from the wall at its speed
                        lo = self._probe_x(lo, y, forced)
                        hi = self._probe_x(hi, y, forced)
                    elif bfrac is not None:  # ballistic: the whole set moves (walls stop ends)
                        if bshift:
                            lo = self._probe_x(lo, y, bshift * dd)
                            hi = self._probe_x(hi, y, bshift * dd)
                    else:
                        if dd >= 0:
                            hi = self._probe_x(hi, y, bstep)
                        if dd <= 0:
                            lo = self._probe_x(lo, y, -bstep)
                    nxt.append((lo, hi))
                ivs = _normalise(nxt)
                if grabs:
                    self._grabs(ivs, y, landed)
                # y-move: exact sample of the parabola (the simulator's step, capped fall)
                k += 1
                if vmax is None:
                    t = k * dt
                    y_new = b + v0 * t + 0.5 * g * t * t
                    vy_new = v0 + g * t
                else:
                    step_dy, vy_new = fall_step(vy, dt, g, vmax)
                    y_new = y + step_dy
                dy = y_new - y
                if _crosses(y, dy, self.agent[1]):
                    cont = []
                    for lo, hi in ivs:
                        for (plo, phi), outcome in _pieces(
                            lo,
                            hi,
                            self.agent[0],
                            lambda x, y=y, vy=vy, dy=dy, through=through: self._outcome(x, y, vy, dy, through),
                        ):
                            kind = outcome[0]
                            if kind == "free":
                                cont.append((plo, phi))
                            elif kind == "land":
                                self._land(outcome[1], plo, phi, reading, landed)
                            elif kind in ("bonk", "bounce"):
                                # a bonk falls on from rest; a bounce rises at the spring's
                                # speed and is a new air time: under "no-reverse" it picks its
                                # side again, as a jump does (a ballistic one keeps its speed)
                                sides = (1, -1) if kind == "bounce" and self.air_control == "no-reverse" else (dd,)
                                for side in sides:
                                    key = (outcome[1], side, kind)
                                    prev = launched.setdefault(key, [])
                                    if not _covered(prev, plo, phi):
                                        prev.append((plo, phi))
                                        if kind == "bonk":  # the air time goes on: its jumps, its kick speed
                                            todo.append((outcome[1], 0.0, side, [(plo, phi)], None, 0.0, used, bstep, bfrac, 0.0, 1))
                                        else:  # a bounce gives the air jumps back and ends a kick
                                            todo.append((outcome[1], -spring_speed(self.sim), side, [(plo, phi)], None, 0.0, 0, step, frac, 0.0, 1))
                    ivs = _normalise(cont)
                y, vy = y_new, vy_new
                self.stats["steps"] += 1
                if (pit and y > height + EPS) or y > deepest:
                    break
                if k > 100_000:  # cannot happen with a floor or a pit; a guard all the same
                    break

    def _launches(self, y, dd, ivs, used, bstep, bfrac, step, launched, todo) -> None:
        """The fresh jump presses of one airborne step (``sim/launch.py``): a kick from every
        point of the set whose box touches a wall (an end of an interval, flush with it), an
        air jump from the whole set while jumps are left. Each is a new air time, started
        once per height, count and side (``launched`` remembers the x already started)."""
        ln, dt = self.launches, self.dt
        phys = self.physics

        def start(key, pieces, item) -> None:
            prev = launched.setdefault(key, [])
            fresh = [(lo, hi) for lo, hi in pieces if not _covered(prev, lo, hi)]
            if fresh:
                prev.extend(fresh)
                todo.append(item(fresh))

        if ln.wall_jump:
            kick_vy = ln.kick_speed or phys.jump_speed
            kick_step = (ln.kick_run_speed if ln.kick_run_speed is not None else phys.run_speed) * dt
            ends = sorted({e for iv in ivs for e in iv if _is_int(e)})
            for x in ends:
                side = wall_side(self.sim, SimState(float(round(x)), y))
                if not side:
                    continue
                x = float(round(x))
                d = 0 if self.air_control == "free" else -side
                f = None if bfrac is None else 1.0  # ballistic: the kick's speed is kept
                start(  # heights within KICK_QUANTUM of a kick already tried are not tried again
                    ("kick", round(y / KICK_QUANTUM), side, used),
                    [(x, x)],
                    lambda p, d=d, f=f, sh=side: (y, -kick_vy, d, p, None, 0.0, used, kick_step, f, -sh * kick_step, 2),
                )
        if used < ln.air_jumps:
            vj = ln.air_jump_speed or phys.jump_speed
            # a new air time picks its side again under no-reverse (the simulator's steering
            # allows it); a ballistic one keeps its speed and direction
            # (and ends a kick's speed: the air time's own cap again)
            sides = (1, -1) if self.air_control == "no-reverse" else (dd,)
            astep = step if bfrac is None else bstep
            for side in sides:
                start(
                    ("air", round(y, 9), side, used + 1, astep),
                    list(ivs),
                    lambda p, side=side: (y, -vj, side, p, None, 0.0, used + 1, astep, bfrac, 0.0, 2),
                )

    def _outcome(self, x: float, y: float, vy: float, dy: float, drop_row: int | None = None) -> tuple:
        s = SimState(x, y, vy=vy, drop_row=drop_row)
        ev: list = []
        if dy > 0:
            self.sim._move_down(s, dy, ev)
        else:
            self.sim._move_up(s, dy, ev)
        if not s.alive:
            return ("dead",)
        if ev:
            kind = ev[0].kind
            if kind == "land":
                return ("land", s.y)
            if kind == "bonk":
                return ("bonk", s.y)
            if kind == "bounce":
                return ("bounce", s.y)
        return ("free",)

    def _land(self, y: float, lo: float, hi: float, reading: str, landed: set[int]) -> None:
        row = round(y) - 1
        if self.world.wrap_y:
            row %= self.world.height
        period = self.world.width if self.world.wrap_x else 0
        for p in self._by_row.get(row, ()):
            a, b = (p.x0, p.x1) if reading == "strict" else (p.lo, p.hi)
            if not period:
                if lo <= b + EPS and hi >= a - EPS:
                    landed.add(p.index)
                continue
            for k in range(math.floor((lo - b) / period) - 1, math.ceil((hi - a) / period) + 2):
                if lo <= b + k * period + EPS and hi >= a + k * period - EPS:
                    landed.add(p.index)
                    break


def find_gt_platforms(world: World, agent: tuple[int, int]) -> list[GTPlatform]:
    """Platforms of ``world`` for a box of ``agent`` cells, from the tiles alone."""
    w, h = agent
    ground = world.ground_positions(w, h)
    out: list[GTPlatform] = []
    for y in range(world.height):
        x = 0
        while x < world.width:
            if not ground[y, x]:
                x += 1
                continue
            x0 = x
            while x + 1 < world.width and ground[y, x + 1]:
                x += 1
            x1 = x
            left = world.fits(x0 - 1, y, w, h)
            right = world.fits(x1 + 1, y, w, h)
            out.append(
                GTPlatform(
                    len(out),
                    y,
                    x0,
                    x1,
                    lo=x0 - 1 + DELTA if left else float(x0),
                    hi=x1 + 1 - DELTA if right else float(x1),
                    walk_left=left,
                    walk_right=right,
                )
            )
            x += 1
    return out


def _crosses(y: float, dy: float, h: int) -> bool:
    """Does the box's bottom (moving down) or top (moving up) cross or leave a grid line?"""
    if dy > 0:
        return math.ceil(y - EPS) < y + dy - EPS
    top = y - h
    return top + dy < math.ceil(top - EPS) - EPS


def _normalise(ivs):
    ivs = sorted((lo, hi) for lo, hi in ivs if hi >= lo - EPS)
    out: list[tuple[float, float]] = []
    for lo, hi in ivs:
        if out and lo <= out[-1][1] + EPS * 0.01:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, max(lo, hi)))
    return out


def _covered(prev, lo, hi) -> bool:
    return any(a <= lo + EPS and hi <= b + EPS for a, b in prev)


def _is_int(v: float) -> bool:
    return abs(v - round(v)) <= EPS


def _pieces(lo: float, hi: float, w: int, outcome):
    """Split ``[lo, hi]`` into the pieces on which the box covers the same columns (integer
    points and the open spans between them), evaluate ``outcome`` once per piece and merge
    neighbours with the same outcome. Open ends are pulled in by DELTA.

    >>> _pieces(0.5, 2.0, 1, lambda x: x < 1.5)
    [((0.5, 1.0), True), ((1.0000001, 2.0), False)]
    """
    if _is_int(lo):
        lo = float(round(lo))
    if _is_int(hi):
        hi = float(round(hi))
    markers = [lo] + [
        float(c) for c in range(math.floor(lo) + 1, math.ceil(hi)) if lo + EPS < c < hi - EPS
    ]
    if hi > lo:
        markers.append(hi)
    pts = []  # (lo, hi, lo_closed, hi_closed, representative x)
    last = len(markers) - 1
    for i, m in enumerate(markers):
        if _is_int(m) or last == 0:
            pts.append((m, m, True, True, m))
        if i < last:
            n = markers[i + 1]
            pts.append(
                (m, n, i == 0 and not _is_int(m), i + 1 == last and not _is_int(n), 0.5 * (m + n))
            )
    merged: list[tuple[float, float, bool, bool, Any]] = []
    for plo, phi, lc, hc, rep in pts:
        o = outcome(rep)
        if merged and merged[-1][4] == o:
            c = merged[-1]
            merged[-1] = (c[0], phi, c[2], hc, o)
        else:
            merged.append((plo, phi, lc, hc, o))
    res = []
    for plo, phi, lc, hc, o in merged:
        a = plo if lc else plo + DELTA
        b = phi if hc else phi - DELTA
        if b >= a:
            res.append(((a, b), o))
    return res


def ledge_cells(
    level: Level, agent: tuple[int, int] = (1, 1), bottom: str = "floor"
) -> list[tuple[int, int]]:
    """paastar's ledges (platform ends beside open air), from the search's own platform
    finder — the cells the benchmark asks about."""
    from ..analysis.platforms import find_platforms
    from ..body import BodyGrid

    return [c for p in find_platforms(BodyGrid.build(level, agent, bottom)) for c in p.ledges]
