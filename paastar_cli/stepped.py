"""Profiles stepped like the game: a character given by its game's own per-tick rules.

A closed-form profile (:mod:`paastar_cli.physics`) is a parabola fitted to a jump. A game
that steps its physics per tick — drag on both axes, a jump whose rise is *set* while the
button is held, acceleration on the ground and in the air — is described here by those
rules (:class:`TickRules`), in the game's units (pixels, ticks), and nothing is fitted:
every arc is produced by stepping the rules, in one function (:meth:`TickSim.step`) that
both the search (:func:`ground_graph`) and the replay use.

Built in: ``mario-ai-small``, small Mario of the Mario AI Framework (the simulator that
level-generation research plays its levels in), restated from its ``Mario.java``
(``update()``, ``move()``, ``isBlocking()``) in ../shared/specs/mario-ai-framework-physics.md
(framework commit b0f01f22). Order of one tick: jump logic sets ``ya`` (take-off ``ya =
-jump_ticks * jump_speed``; while the button stays held ``ya = -jump_time * jump_speed``
with ``jump_time`` counting down, gravity ignored); ``xa += accel`` toward the input;
``move(xa, 0)`` then ``move(0, ya)``, each split into steps of at most 8 px and checked
against the tiles at the box's corner points; then ``ya *= drag_y``, ``xa *= drag_x`` and,
airborne, ``ya += gravity``. Tiles are looked up with Java's truncation toward zero, so a
foot in ``y`` in (-16, 0) is still in row 0, and rows above the map are empty (open sky);
columns beyond the edges repeat the edge column; below the map is a pit (death 32 px
down).

The search (:func:`ground_graph`): from each platform (a run of ground the box can stand on)
it plays a family of input programs in :class:`TickSim` and records the platforms they
land on: run from a standstill at either end (or from any tile, standing) toward an edge
with the run button held, press jump on any tick while still on the platform (or never:
run off the edge), hold it for 1 to ``jump_ticks + 1`` ticks, and in the air keep running,
let go, or turn back from a few ticks on. Each recorded edge is a trajectory the rules
really produce, so the graph claims nothing the game forbids (no false positive by
construction against these rules); programs outside the family are not tried (false
negatives are possible). Every speed and height comes from stepping: a short run-up gives
a short jump, as in the game.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from .levels.model import Level, Tile


@dataclass(frozen=True)
class TickRules:
    """A character's per-tick movement rules, in the game's units (px, ticks)."""

    name: str
    tick_rate: float  # ticks per second of game time
    tile_px: int  # pixels per tile (one level cell)
    gravity: float  # px/tick², added to ya every airborne tick (after the drag)
    drag_y: float  # ya *= drag_y every tick
    jump_speed: float  # px/tick per jump-time unit: ya = -jump_time * jump_speed
    jump_ticks: int  # jump time at take-off; the rise is sustained while held
    accel_ground: float  # px/tick added to xa per tick of input on the ground (run button held)
    accel_air: float  # the same in the air
    drag_ground: float  # xa *= this per tick on the ground
    drag_air: float  # ... and in the air
    half_width: int  # px: the box is x - half_width .. x + half_width
    height: int  # px: the box is y - height .. y (y: the feet)
    max_step: int = 8  # px: a move is split into steps of at most this
    death_below: int = 32  # px below the map's bottom edge: dead
    source: str = ""

    @property
    def top_speed(self) -> float:
        """px moved per tick at full run on the ground (the fixed point of the update)."""
        return self.accel_ground / (1.0 - self.drag_ground)


MARIO_AI_SMALL = TickRules(
    name="mario-ai-small",
    tick_rate=1000.0 / 30.0,  # the level timer loses 30 ms per tick
    tile_px=16,
    gravity=3.0,
    drag_y=0.85,
    jump_speed=1.9,
    jump_ticks=7,
    accel_ground=1.2,  # SPEED held (0.6 walking)
    accel_air=1.2,  # full air control, same as the ground
    drag_ground=0.89,
    drag_air=0.89,
    half_width=4,  # width = 4 is a half-width: an 8 px (0.5 tile) box
    height=12,  # 0.75 tile
    source="Mario AI Framework b0f01f22 Mario.java; ../shared/specs/mario-ai-framework-physics.md",
)

RULES: dict[str, TickRules] = {MARIO_AI_SMALL.name: MARIO_AI_SMALL}


def rules(name: str) -> TickRules:
    try:
        return RULES[name]
    except KeyError:
        raise KeyError(f"unknown stepped rules {name!r} (built-in: {', '.join(RULES)})") from None


# The tile world, as the game looks tiles up ---------------------------------------------

BLOCK_ALL, BLOCK_UPPER = 1, 2  # solid; one-way (blocks downward motion only)


class TickWorld:
    """Tile look-ups with the game's rules: truncation toward zero, empty above and below
    the map, edge columns repeated beyond the sides."""

    def __init__(self, level: Level, tile_px: int) -> None:
        t = np.asarray(level.tiles)
        self.h, self.w = t.shape
        self.px = tile_px
        flags = np.zeros(t.shape, dtype=np.int8)
        flags[t == Tile.SOLID] = BLOCK_ALL
        flags[t == Tile.ONE_WAY] = BLOCK_UPPER
        # numpy's stubs cannot know the array is 2-D: tolist() of it is a list of rows
        self.flags = cast("list[list[int]]", flags.tolist())
        self.hazard = (t == Tile.HAZARD).tolist()
        self.has_hazard = bool((t == Tile.HAZARD).any())

    def cell(self, px: float) -> int:
        return int(px / self.px)  # Java's (int): toward zero

    def blocking(self, cx: int, cy: int, ya: float) -> bool:
        if cy < 0 or cy >= self.h:
            return False
        cx = 0 if cx < 0 else self.w - 1 if cx >= self.w else cx
        f = self.flags[cy][cx]
        return f == BLOCK_ALL or (f == BLOCK_UPPER and ya > 0)


@dataclass
class TickState:
    x: float  # px, the feet's centre
    y: float  # px, the feet
    xa: float = 0.0
    ya: float = 0.0
    jump_time: int = 0
    on_ground: bool = False
    alive: bool = True
    ticks: int = 0

    def copy(self) -> TickState:
        return TickState(self.x, self.y, self.xa, self.ya, self.jump_time, self.on_ground, self.alive, self.ticks)

    def key(self) -> tuple:
        return (round(self.x, 6), round(self.y, 6), round(self.xa, 6), round(self.ya, 6), self.jump_time, self.on_ground)


class TickSim:
    """One tick of the rules (Mario.java's ``update()`` and ``move()``)."""

    _direct = True  # moves within one step skip the split (ReferenceTickSim: never)

    def __init__(self, world: TickWorld, rules: TickRules) -> None:
        self.world = world
        self.r = rules

    def spawn(self, cell: tuple[int, int]) -> TickState:
        """Standing in ``cell`` (feet on its bottom edge, centred), at rest, on the ground
        when something is under it."""
        px = self.r.tile_px
        s = TickState(cell[0] * px + px / 2.0, cell[1] * px + px - 1.0)
        self.step(s, 0, False)  # settle: the first tick finds the ground
        return s

    def step(self, s: TickState, move: int, jump: bool, was_jump: bool = False) -> None:
        """Advance one tick with ``move`` in {-1, 0, 1} (run button held) and the jump
        button ``jump`` (``was_jump``: held on the previous tick, so no new take-off)."""
        if not s.alive:
            return
        r = self.r
        if jump:
            if s.on_ground and not was_jump:
                s.jump_time = r.jump_ticks
                s.ya = -s.jump_time * r.jump_speed
                s.on_ground = False
            elif s.jump_time > 0:
                s.ya = -s.jump_time * r.jump_speed
                s.jump_time -= 1
        else:
            s.jump_time = 0
        accel = r.accel_ground if s.on_ground else r.accel_air
        s.xa += accel * move
        s.on_ground = False
        if self._direct:  # a move within one step needs no split (the common case)
            xa, ya, step = s.xa, s.ya, r.max_step
            if xa != 0.0:
                if -step <= xa <= step:
                    self._step_x(s, xa)
                else:
                    self._move(s, xa, 0.0)
            if ya != 0.0:
                if -step <= ya <= step:
                    self._step_y(s, ya)
                else:
                    self._move(s, 0.0, ya)
        else:
            self._move(s, s.xa, 0.0)
            self._move(s, 0.0, s.ya)
        if s.y > self.world.h * r.tile_px + r.death_below:
            s.alive = False
        if s.x < 0:
            s.x, s.xa = 0.0, 0.0
        if self._touches_hazard(s):
            s.alive = False
        s.ya *= r.drag_y
        s.xa *= r.drag_ground if s.on_ground else r.drag_air
        if not s.on_ground:
            s.ya += r.gravity
        s.ticks += 1

    def _touches_hazard(self, s: TickState) -> bool:
        w = self.world
        if not w.has_hazard:
            return False
        r = self.r
        for px in (s.x - r.half_width, s.x + r.half_width - 1e-6):
            for py in (s.y - r.height + 1e-6, s.y - 1e-6):
                cx, cy = w.cell(px), w.cell(py)
                if 0 <= cy < w.h and 0 <= cx < w.w and w.hazard[cy][cx]:
                    return True
        return False

    def _blocking(self, s: TickState, px: float, py: float, ya: float) -> bool:
        w = self.world
        size = w.px
        cy = int(py / size)
        if cy < 0 or cy >= w.h:
            return False
        cx = int(px / size)
        if cx == int(s.x / size) and cy == int(s.y / size):  # the feet's own tile never blocks
            return False
        cx = 0 if cx < 0 else w.w - 1 if cx >= w.w else cx
        f = w.flags[cy][cx]
        return f == BLOCK_ALL or (f == BLOCK_UPPER and ya > 0)

    def _move(self, s: TickState, xa: float, ya: float) -> bool:
        """``Mario.move``: split into steps of at most ``max_step`` px, each checked at the
        box's corner points (the same checks, in the same order, as
        :meth:`ReferenceTickSim._move`, written without a call per point: the graph's hot
        loop; tests/sim/test_stepped_speed.py holds them equal)."""
        step = self.r.max_step
        while xa > step:
            if not self._step_x(s, step):
                return False
            xa -= step
        while xa < -step:
            if not self._step_x(s, -step):
                return False
            xa += step
        while ya > step:
            if not self._step_y(s, step):
                return False
            ya -= step
        while ya < -step:
            if not self._step_y(s, -step):
                return False
            ya += step
        if xa != 0.0:
            return self._step_x(s, xa) if ya == 0.0 else _reference_move(self, s, xa, ya)
        if ya != 0.0:
            return self._step_y(s, ya)
        s.x += xa
        s.y += ya
        return True

    def _step_x(self, s: TickState, xa: float) -> bool:
        """One horizontal step (``ya`` = 0): the leading side at the head, the middle and
        the feet."""
        w = self.world
        size, hgt, wid, flags = w.px, w.h, w.w, w.flags
        r = self.r
        x, y = s.x, s.y
        fx, fy = int(x / size), int(y / size)
        px = x + xa + r.half_width if xa > 0 else x + xa - r.half_width
        cx0 = int(px / size)
        for py in (y - r.height, y - r.height / 2, y):
            cy = int(py / size)
            if cy < 0 or cy >= hgt or (cx0 == fx and cy == fy):
                continue
            cx = 0 if cx0 < 0 else wid - 1 if cx0 >= wid else cx0
            if flags[cy][cx] == BLOCK_ALL:  # ya = 0: a one-way tile never blocks sideways
                tile = r.tile_px
                if xa < 0:
                    s.x = int((x - r.half_width) / tile) * tile + r.half_width
                else:
                    s.x = int((x + r.half_width) / tile + 1) * tile - r.half_width - 1
                s.xa = 0.0
                return False
        s.x = x + xa
        return True

    def _step_y(self, s: TickState, ya: float) -> bool:
        """One vertical step (``xa`` = 0): falling, the feet's corners (and one pixel
        below them, where a one-way tile blocks); rising, the head's centre and corners."""
        w = self.world
        size, hgt, wid, flags = w.px, w.h, w.w, w.flags
        r = self.r
        x, y = s.x, s.y
        fx, fy = int(x / size), int(y / size)
        hw = r.half_width
        hit = False
        if ya > 0:
            # the feet's corners in the row below (solid only), then one pixel lower (a
            # one-way tile too), in the framework's order
            cl, cr = int((x - hw) / size), int((x + hw) / size)
            kl = 0 if cl < 0 else wid - 1 if cl >= wid else cl
            kr = 0 if cr < 0 else wid - 1 if cr >= wid else cr
            for cy, upper in ((int((y + ya) / size), False), (int((y + ya + 1) / size), True)):
                if cy < 0 or cy >= hgt:
                    continue
                row = flags[cy]
                if not (cl == fx and cy == fy):
                    f = row[kl]
                    if f == BLOCK_ALL or (upper and f == BLOCK_UPPER):
                        hit = True
                        break
                if not (cr == fx and cy == fy):
                    f = row[kr]
                    if f == BLOCK_ALL or (upper and f == BLOCK_UPPER):
                        hit = True
                        break
        else:
            cy = int((y + ya - r.height) / size)
            if 0 <= cy < hgt:
                row = flags[cy]
                for px in (x, x - hw, x + hw):
                    cx = int(px / size)
                    if cx == fx and cy == fy:
                        continue
                    if row[0 if cx < 0 else wid - 1 if cx >= wid else cx] == BLOCK_ALL:
                        hit = True
                        break
        if hit:
            tile = r.tile_px
            if ya < 0:
                s.y = int((y - r.height) / tile) * tile + r.height
                s.jump_time = 0
                s.ya = 0.0
            else:
                s.y = int((y - 1) / tile + 1) * tile - 1
                s.on_ground = True
            return False
        s.y = y + ya
        return True


class ReferenceTickSim(TickSim):
    """:class:`TickSim` with ``move`` written as the framework's code reads (one
    ``isBlocking`` call per corner point, recursion for the split): the simple version the
    fast one is tested against."""

    _direct = False

    def _move(self, s: TickState, xa: float, ya: float) -> bool:
        return _reference_move(self, s, xa, ya)


def _reference_move(self: TickSim, s: TickState, xa: float, ya: float) -> bool:
    step = self.r.max_step
    while xa > step:
        if not self._move(s, step, 0.0):
            return False
        xa -= step
    while xa < -step:
        if not self._move(s, -step, 0.0):
            return False
        xa += step
    while ya > step:
        if not self._move(s, 0.0, step):
            return False
        ya -= step
    while ya < -step:
        if not self._move(s, 0.0, -step):
            return False
        ya += step
    w, h = self.r.half_width, self.r.height
    x, y = s.x, s.y
    blk = self._blocking
    collide = False
    if ya > 0:
        if (
            blk(s, x + xa - w, y + ya, 0.0)
            or blk(s, x + xa + w, y + ya, 0.0)
            or blk(s, x + xa - w, y + ya + 1, ya)
            or blk(s, x + xa + w, y + ya + 1, ya)
        ):
            collide = True
    if ya < 0:
        if (
            blk(s, x + xa, y + ya - h, ya)
            or blk(s, x + xa - w, y + ya - h, ya)
            or blk(s, x + xa + w, y + ya - h, ya)
        ):
            collide = True
    if xa > 0:
        if (
            blk(s, x + xa + w, y + ya - h, ya)
            or blk(s, x + xa + w, y + ya - h / 2, ya)
            or blk(s, x + xa + w, y + ya, ya)
        ):
            collide = True
    if xa < 0:
        if (
            blk(s, x + xa - w, y + ya - h, ya)
            or blk(s, x + xa - w, y + ya - h / 2, ya)
            or blk(s, x + xa - w, y + ya, ya)
        ):
            collide = True
    if collide:
        px = self.r.tile_px
        if xa < 0:
            s.x = int((x - w) / px) * px + w
            s.xa = 0.0
        if xa > 0:
            s.x = int((x + w) / px + 1) * px - w - 1
            s.xa = 0.0
        if ya < 0:
            s.y = int((y - h) / px) * px + h
            s.jump_time = 0
            s.ya = 0.0
        if ya > 0:
            s.y = int((y - 1) / px + 1) * px - 1
            s.on_ground = True
        return False
    s.x += xa
    s.y += ya
    return True


# Tables -----------------------------------------------------------------------------------


def jump_heights(r: TickRules) -> list[float]:
    """Rise of the feet (px) by how many ticks jump is held, 1 .. jump_ticks + 1, stepped
    in free air (the table of the spec: 26.1 px for one tick ... 66.5 px)."""
    out = []
    for hold in range(1, r.jump_ticks + 2):
        world = TickWorld(Level(tiles=np.zeros((1, 1), dtype=np.uint8)), r.tile_px)
        sim = TickSim(world, r)
        s = TickState(0.0, 0.0, on_ground=True)
        top, t = 0.0, 0
        while True:
            sim.step(s, 0, t < hold, was_jump=t > 0)
            top = min(top, s.y)
            t += 1
            if s.ya > 0 and t > hold:
                break
        out.append(-top)
    return out


# The ground graph of a stepped profile ----------------------------------------------------


@dataclass(frozen=True)
class Platform:
    """A run of ground columns ``x0..x1`` in row ``y`` (tiles) where the box stands."""

    index: int
    y: int
    x0: int
    x1: int


def platforms(level: Level) -> list[Platform]:
    """Standing rows: a non-solid cell over a solid or one-way one (the box is shorter than
    a tile, so a cell that is not solid holds it)."""
    t = np.asarray(level.tiles)
    h, w = t.shape
    stand = np.zeros((h, w), dtype=bool)
    support = (t == Tile.SOLID) | (t == Tile.ONE_WAY)
    stand[:-1] = (t[:-1] != Tile.SOLID) & (t[:-1] != Tile.HAZARD) & support[1:]
    # rows above the map: standing on row 0's solid tops (open sky)
    out: list[Platform] = []
    top = support[0] & True
    rows = [(-1, top)] + [(y, stand[y]) for y in range(h)]
    for y, row in rows:
        x = 0
        while x < w:
            if row[x]:
                x0 = x
                while x + 1 < w and row[x + 1]:
                    x += 1
                out.append(Platform(len(out), y, x0, x))
            x += 1
    return out


@dataclass(frozen=True)
class Program:
    """An input program that the graph played: from Mario at rest with his feet's centre at
    ``start_x`` px on the row ``row`` (or, for a fall-in, at the spawn), the ``(move, jump)``
    of every tick (``move`` in {-1, 0, 1} with the run button held) up to the tick it lands
    (or reaches the goal). ``was_jump`` of a tick is the previous tick's ``jump``."""

    start_x: float
    row: int
    ticks: tuple[tuple[int, bool], ...]


PROGRAMS_PER_EDGE = 4  # programs kept per platform pair, for routes (paths need only one)


@dataclass
class SteppedGraph:
    """The ground graph of a stepped profile, built lazily: a platform's out-edges are
    computed the first time a search leaves it.

    ``goal`` (optional, a boolean ``[y, x]`` grid of file cells): the flights and walks
    from a platform that pass through it are recorded (:attr:`hits`); the point tested is
    the game's own reference point, the feet's centre, in the cell ``(int(x / 16),
    int(y / 16))``, with a point above the map in row 0 and beyond a side in the edge
    column (so ``column:X`` is the framework's win: passing the left edge of column X at
    any height)."""

    level: Level
    rules: TickRules
    goal: np.ndarray | None = None
    platforms: list[Platform] = field(init=False)
    edges: dict[int, set[int]] = field(init=False, default_factory=dict)
    ticks: int = 0  # ticks simulated

    def __post_init__(self) -> None:
        self.platforms = platforms(self.level)
        self.sim = TickSim(TickWorld(self.level, self.rules.tile_px), self.rules)
        self.by_cell = {
            (x, p.y): p.index for p in self.platforms for x in range(p.x0, p.x1 + 1)
        }
        # (p, q) -> programs from p that land on q; p -> a program from p reaching the goal
        self.programs: dict[tuple[int, int], list[Program]] = {}
        self.hits: dict[int, Program] = {}
        self._goal_rows = None if self.goal is None else cast("list[list[bool]]", self.goal.tolist())
        self._from: Platform | None = None
        self._origin: tuple[float, int, int] = (0.0, 0, 0)

    def in_goal(self, x: float, y: float) -> bool:
        """Whether the feet's centre at ``(x, y)`` px is in the goal region."""
        g = self._goal_rows
        if g is None:
            return False
        px = self.rules.tile_px
        cy = int(y / px) if y > 0 else 0
        cx = int(x / px) if x > 0 else 0
        if cy >= len(g):
            return False
        row = g[cy]
        return row[cx if cx < len(row) else len(row) - 1]

    def platform_in_goal(self, p: Platform) -> bool:
        """Some cell Mario stands in on ``p`` is in the goal region."""
        if self._goal_rows is None:
            return False
        row = self._goal_rows[max(p.y, 0)]
        return any(row[x] for x in range(p.x0, p.x1 + 1))

    def fall_in(self, cell: tuple[int, int]) -> tuple[set[int], Program | None, dict[int, Program]]:
        """Where Mario placed in mid-air at ``cell`` (a spawn above the floor, or in row -1:
        falling in from above the map) lands, steering left, right or not at all: the
        platforms, a program reaching the goal on the way (or None), and one program per
        platform landed on."""
        px = self.rules.tile_px
        x0, y0 = cell[0] * px + px / 2.0, cell[1] * px + px - 1.0
        landed: set[int] = set()
        before = dict(self.hits)
        saved = dict(self.programs)
        self._from = Platform(-1, cell[1], cell[0], cell[0])
        self._origin = (x0, 0, 0)
        for d in (1, -1):
            for moves in [[0] * FLIGHT, *_air_inputs(d)]:
                self._fly(TickState(x0, y0), moves, 0, landed, walked=True)
        got = {q: progs[0] for (p, q), progs in self.programs.items() if p == -1}
        hit = self.hits.get(-1)
        self.hits, self.programs = before, saved
        self._from = None
        return landed, hit, got

    def platform_of(self, cell: tuple[int, int]) -> Platform | None:
        i = self.by_cell.get((cell[0], cell[1]))
        return None if i is None else self.platforms[i]

    def out_edges(self, index: int, stop: int | None = None) -> set[int]:
        got = self.edges.get(index)
        if got is None:
            got = self._out_edges(self.platforms[index], stop)
            if stop is None or stop not in got:
                self.edges[index] = got  # complete (an early stop leaves it uncached)
        return got

    def reachable_from(self, index: int, stop: int | None = None) -> set[int]:
        seen = {index}
        todo = deque([index])
        while todo:
            for q in self.out_edges(todo.popleft(), stop):
                if q not in seen:
                    seen.add(q)
                    todo.append(q)
                    if q == stop:
                        return seen
        return seen

    def reaches(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        pa, pb = self.platform_of(a), self.platform_of(b)
        if pa is None or pb is None:
            raise ValueError(f"{a if pa is None else b} is not on a platform")
        return pb.index in self.reachable_from(pa.index, stop=pb.index)

    # The program family (module docstring) ------------------------------------------------

    def _out_edges(self, p: Platform, stop: int | None) -> set[int]:
        self._from = p
        try:
            return self._family(p, stop)
        finally:
            self._from = None

    def _family(self, p: Platform, stop: int | None) -> set[int]:
        sim, r = self.sim, self.rules
        px = r.tile_px
        landed: set[int] = set()
        full = r.jump_ticks + 1
        near_edge = 3 * px  # launch every tick this close to the edge (or the run's start)
        for d in (1, -1):
            edge = (p.x1 + 1) * px if d > 0 else p.x0 * px
            back = p.x0 if d > 0 else p.x1
            for c in range(p.x0, p.x1 + 1):
                s0 = _standing(sim, c, p.y)
                # B: from standing on each tile, the whole family, and jumps after a
                # short run-up (the first ticks of running)
                self._origin = (s0.x, d, 0)
                for hold in HOLDS:
                    for moves in _air_inputs(d):
                        self._fly(s0.copy(), moves, hold, landed)
                s = s0.copy()
                for k in range(4):
                    sim.step(s, d, False)
                    self.ticks += 1
                    if not s.on_ground or not s.alive:
                        break
                    self._origin = (s0.x, d, k + 1)
                    self._fly(s.copy(), [d] * FLIGHT, full, landed)
                if stop in landed:
                    return landed
            # A: the longest run-up, from a standstill at the back end at every pixel of its
            # tile (every phase of the run against the grid, as the spec's engine check),
            # taking the full jump and a hop on the way (every tick near the edge, every
            # fourth tick before); C: running off the edge, then each air input
            for offset in range(px):
                s = _standing(sim, back, p.y)
                s.x += offset - px // 2
                if not _fits(sim, s):
                    continue
                start_x = s.x
                t = 0
                while s.alive and t < 8 * (p.x1 - p.x0 + 2) * px:
                    if s.on_ground and t and (abs(edge - s.x) < near_edge or t % 4 == 0):
                        self._origin = (start_x, d, t)
                        self._fly(s.copy(), [d] * FLIGHT, full, landed)
                        self._fly(s.copy(), [d] * FLIGHT, 1, landed)
                    prev_x = s.x
                    sim.step(s, d, False)
                    t += 1
                    self.ticks += 1
                    if not s.on_ground:
                        self._origin = (start_x, d, t)
                        for moves in _air_inputs(d):
                            self._fly(s.copy(), moves, 0, landed, walked=True)
                        break
                    if abs(s.x - prev_x) < 1e-9 and t > 2:
                        break  # against a wall
                if stop in landed:
                    return landed
        landed.discard(p.index)
        return landed

    def _fly(self, s: TickState, moves: list[int], hold: int, landed: set[int], walked: bool = False) -> None:
        """One air time: ``hold`` ticks of jump from the ground (0: already falling)."""
        sim, px = self.sim, self.rules.tile_px
        airborne = walked
        bottom = (self.sim.world.h + 1) * px
        watch = self._goal_rows is not None and self._from is not None and self._from.index not in self.hits
        for t, move in enumerate(moves):
            sim.step(s, move, t < hold, was_jump=0 < t < hold + 1 and t > 0)
            self.ticks += 1
            if not s.alive or s.y > bottom:
                return
            if watch and self.in_goal(s.x, s.y):
                assert self._from is not None
                self.hits[self._from.index] = self._program(moves, hold, t)
                watch = False
            if not s.on_ground:
                airborne = True
            elif airborne:
                # standing on whatever is under either foot corner (an overhanging landing)
                row, w = _row(s.y, px), self.rules.half_width
                for x in (s.x, s.x - w, s.x + w):
                    q = self.by_cell.get((sim.world.cell(x), row))
                    if q is not None:
                        landed.add(q)
                        if self._from is not None:
                            kept = self.programs.setdefault((self._from.index, q), [])
                            if len(kept) < PROGRAMS_PER_EDGE:
                                kept.append(self._program(moves, hold, t))
                        break
                return
            elif t > 1:
                return  # the jump never left the ground (a ceiling on the head)


    def _program(self, moves: list[int], hold: int, last: int) -> Program:
        """The program of the current origin's run-up and a flight of ``moves`` (jump
        held ``hold`` ticks) up to tick ``last`` of the flight."""
        start_x, d, run = self._origin
        assert self._from is not None
        ticks = ((d, False),) * run + tuple((moves[i], i < hold) for i in range(last + 1))
        return Program(start_x, self._from.y, ticks)


FLIGHT = 240  # ticks (7.2 s of game time) before an air time is abandoned
HOLDS = (1, 3, 5, 8)  # jump held this many ticks (8 = the full rise of mario-ai-small)
AIR_FROM = (4, 8)  # ticks after take-off at which the air input may change


def _air_inputs(d: int) -> list[list[int]]:
    """Horizontal inputs in the air: keep running toward ``d``, or from a few ticks on let
    go or turn back."""
    out = [[d] * FLIGHT]
    for t0 in AIR_FROM:
        out.append([d] * t0 + [0] * (FLIGHT - t0))
        out.append([d] * t0 + [-d] * (FLIGHT - t0))
    return out


def ground_graph(level: Level, r: TickRules, goal: np.ndarray | None = None) -> SteppedGraph:
    """The (lazy) ground graph of ``level`` under the stepped rules ``r`` (``goal``: a
    boolean grid of the goal region's file cells, whose crossings are recorded)."""
    return SteppedGraph(level, r, goal)


def _fits(sim: TickSim, s: TickState) -> bool:
    """The box at ``s`` overlaps no blocking tile (a shifted start is a real position)."""
    r, w = sim.r, sim.world
    for px in (s.x - r.half_width, s.x + r.half_width):
        for py in (s.y, s.y - r.height / 2, s.y - r.height):
            if w.blocking(w.cell(px), w.cell(py), 0.0):
                return False
    return True


def _standing(sim: TickSim, x: int, y: int) -> TickState:
    s = sim.spawn((x, y))
    for _ in range(3):
        sim.step(s, 0, False)
    s.xa = 0.0
    return s


def _row(y: float, px: int) -> int:
    """The standing row of feet at ``y`` (px): feet rest at the bottom pixel of a row."""
    return math.floor(y / px)


__all__ = [
    "MARIO_AI_SMALL",
    "RULES",
    "Platform",
    "Program",
    "SteppedGraph",
    "ReferenceTickSim",
    "TickRules",
    "TickSim",
    "TickState",
    "TickWorld",
    "ground_graph",
    "jump_heights",
    "platforms",
    "rules",
]
