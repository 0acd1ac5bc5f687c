"""Jumping, falling (and grounded) chains ``jump-trajectory-exact``: the agent's box swept
along the true parabola against the grid, with no two-segment approximation and no
Bresenham lines (``--trajectory exact``; the paper's approximation is ``jump-trajectory``).

From a take-off ``(gx, gy)`` with ``v0y`` the vertical motion is the exact one (``y(t) = v0y
t + g t^2 / 2``; after a bonk, a fall from rest from the ceiling), the horizontal one any
schedule at speeds up to ``v0x`` that never reverses (the freedom the paper mode gives its
apex column, taken all the way), and the box — swept continuously, every intermediate
position, not just cells on lines — must never overlap a position where the agent's body
does not fit. A candidate ``(x, y)`` passes when some such motion

* for a ground cell (a landing): has the box *aligned* with it, coming down (or at rest
  after a bonk), at an instant its bottom edge is on the cell's bottom grid line — the
  model's notion of a position, so a landing this filter accepts is one the box really
  makes, with no overhang. Passing a one-way cell's top on the way up is not a landing; an
  apex exactly on a one-way top (the bottom edge only touches it, at zero speed) is
  ambiguous — it stays or falls back through depending on the game's step — and counts as
  neither;
* for an air cell: has the box within one cell of that aligned position, in both axes, at
  some instant. PAA*'s cell paths move at most one column per row (one sideways move at
  the top), which a fast arc outruns, so air cells only have to be near the arc; the
  landing, which decides reachability, is exact.

How it is decided. Between two instants at which the bottom edge crosses a grid line the
box spans two fixed rows, so the positions where it fits form fixed closed intervals (runs
of columns where the body fits in both rows). The set of ``x`` the agent can be at is a
union of intervals; over a stretch of ``s`` seconds each grows by ``v0x s`` toward the air
direction, inside its run. At a grid-line instant the set is matched against the next band:
rising, the part that no longer fits is the part whose top hits a ceiling — it bonks and
falls from rest from there (a new piece with its own instants); falling, the part standing
over something (``ground``) lands and the part that does not fit is gone. A walk-off
(``v0y = 0`` from a ground cell) leaves the ledge with the box just clear of it
(``x = gx +- 1``), as in the model.

It reads only the body grids (``clear`` — or ``valid`` —, ``ground``), so one-way tiles and hazards count the
way the body grid counts them (a box crossing the top of a ground cell while falling lands
there). Each take-off cell's reachable sets are computed once and cached; ``batch`` answers
for many take-off cells from the same sets (see :mod:`paastar_cli.search.jumpgraph`), so
scalar and batch decisions are identical by construction (tests hold them to it).

The exact chains (:func:`paastar_cli.search.chains.exact_chain_ids`) also run it in the grounded chain: there the
paper never checks the first cell of an air time, so a one-move hop onto a ledge under a low
ceiling passes.

FAIL here, PASS in paper mode (H = 3.5, D = 6.5, ``--bottom pit``): the cell path
``S (1,3) (2,2) G`` threads the one-cell gap diagonally, but a box moving diagonally
overlaps the gap's sides; it would have to be over the gap before its top reaches it::

    . . . . .
    . . . G .
    # # . # #
    . . . . .
    S . . . .
    # . . . .

FAIL here, PASS in paper mode (H = 4: the ledge is exactly H above the take-off, so the box
is level with it only at the apex instant and cannot move onto it)::

    . . . . . .
    . . . . . G
    . . . . # #
    . . . . # #
    . . . . # #
    S . . . # #
    # # # # # #
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from ...physics import BALLISTIC_SPEEDS, EPS
from ..context import FilterContext
from ..state import GROUNDED, State
from .base import Filter, Reject
from .exact_sweep import sweep_all

DELTA = 1e-7  # open ends of x intervals are stored this far inside

Interval = tuple[float, float]


class _Runs:
    """Closed runs of integer columns, with bisect look-ups."""

    __slots__ = ("_np", "ends", "starts")

    def __init__(self, mask: np.ndarray) -> None:
        padded = np.concatenate([[False], mask, [False]]).astype(np.int8)
        diff = np.diff(padded)
        self.starts = np.flatnonzero(diff == 1).tolist()
        self.ends = (np.flatnonzero(diff == -1) - 1).tolist()
        self._np = None  # (starts, ends) as float arrays, for exact_sweep.py

    def containing(self, lo: float, hi: float) -> tuple[int, int] | None:
        i = bisect.bisect_right(self.starts, lo + EPS) - 1
        if i >= 0 and hi <= self.ends[i] + EPS:
            return self.starts[i], self.ends[i]
        return None

    def intersect(self, ivs: list[Interval]) -> list[Interval]:
        out = []
        starts, ends = self.starts, self.ends
        for lo, hi in ivs:
            i = max(bisect.bisect_right(starts, lo + EPS) - 1, 0)
            while i < len(starts) and starts[i] <= hi + EPS:
                a, b = max(lo, starts[i]), min(hi, ends[i])
                if b >= a - EPS:
                    out.append((a, max(a, b)))
                i += 1
        return out

    def subtract(self, ivs: list[Interval]) -> list[Interval]:
        """The parts of ``ivs`` outside every run (open gaps, pulled in by DELTA)."""
        out = []
        starts, ends = self.starts, self.ends
        for lo, hi in ivs:
            cur = lo
            cur_closed = True
            i = max(bisect.bisect_right(starts, lo + EPS) - 1, 0)
            while i < len(starts) and starts[i] <= hi + EPS:
                a, b = starts[i], ends[i]
                if b < cur - EPS:
                    i += 1
                    continue
                if a > cur + EPS:
                    left = cur if cur_closed else cur + DELTA
                    right = a - DELTA
                    if right >= left:
                        out.append((left, right))
                cur = max(cur, b)
                cur_closed = False
                i += 1
            if hi > cur + EPS or (cur_closed and hi >= cur):
                left = cur if cur_closed else cur + DELTA
                if hi >= left:
                    out.append((left, hi))
        return out


class _Exact:
    """Per-context tables: for each band of two rows ``{r, r+1}``, the runs where the body
    fits in both, and the runs where it fits and stands on nothing at row ``r``."""

    def __init__(self, ctx: FilterContext) -> None:
        self.ctx = ctx
        self.physics = ctx.physics
        # Where the swept box may be: ``clear`` (fits and touches no hazard) when the body
        # grid has hazards, else ``valid``.
        clear = getattr(ctx.body, "clear", None)
        valid = np.asarray(ctx.body.valid if clear is None else clear, dtype=bool)
        ground = np.asarray(ctx.body.ground, dtype=bool)
        # Ladder positions with nothing underfoot (filters/ladder.py) are ground (the agent
        # holds on there) but hold nothing up: the box moves down through them.
        hang = getattr(ctx.body, "hang", None)
        hang = np.zeros_like(ground) if hang is None else np.asarray(hang, dtype=bool)
        supported = ground & ~hang
        self.h, self.w = valid.shape
        h = self.h
        self.pair: dict[int, _Runs] = {}
        self.down: dict[int, _Runs] = {}
        # Rising, only solid stops the box (a bonk: it falls from rest); where the body fits
        # but touches a hazard it dies. ``solid_pair`` is ``pair`` without the hazards.
        solid_free = np.asarray(ctx.body.valid, dtype=bool)
        self.solid_pair: dict[int, _Runs] = {}
        empty = np.zeros(self.w, dtype=bool)
        for r in range(-1, h):
            a = valid[r] if 0 <= r < h else empty
            b = valid[r + 1] if 0 <= r + 1 < h else empty
            both = a & b
            self.pair[r] = _Runs(both)
            if clear is not None and ctx.has_hazard:
                sa = solid_free[r] if 0 <= r < h else empty
                sb = solid_free[r + 1] if 0 <= r + 1 < h else empty
                self.solid_pair[r] = _Runs(sa & sb)
            else:
                self.solid_pair[r] = self.pair[r]
            gr = supported[r] if 0 <= r < h else empty
            self.down[r] = _Runs(both & ~gr)
        self._none = _Runs(empty)
        # Per row, the columns that are ground, sorted: a landing sweep finds the ground under
        # an x interval with two bisections instead of a test per column.
        self.ground_cols = [np.flatnonzero(ground[r]).tolist() for r in range(h)]
        self.ground = ground.tolist()
        self.valid = valid.tolist()
        self.hang = hang.tolist()
        self.cache: dict[tuple, tuple[frozenset, dict]] = {}  # (gx, gy, v0y[, run_speed])
        self.cache_cells = 0  # relative cells held by ``cache``; bounded by REACH_CACHE_CELLS
        # v0y -> the batch index of every take-off's sets (see :func:`_build_index`)
        self.index: dict[float, _Index] = {}

    def pair_runs(self, r: int) -> _Runs:
        return self.pair.get(r, self._none)

    def solid_pair_runs(self, r: int) -> _Runs:
        return self.solid_pair.get(r, self._none)

    def down_runs(self, r: int) -> _Runs:
        return self.down.get(r, self._none)

    def is_valid(self, x: int, y: int) -> bool:
        return 0 <= x < self.w and 0 <= y < self.h and self.valid[y][x]

    def is_ground(self, x: int, y: int) -> bool:
        return 0 <= x < self.w and 0 <= y < self.h and self.ground[y][x]

    # The reachable set of one take-off ----------------------------------------------------

    def reach(
        self, gx: int, gy: int, v0y: float, run_speed: float | None = None
    ) -> tuple[frozenset, dict[int, tuple[tuple[int, int], ...]]]:
        """Ground cells (relative to take-off) the box lands on aligned, and the cells it is
        within one cell of at some instant (air cells), as closed column runs per relative
        row: ``{dy: ((dx0, dx1), ...)}``. ``run_speed``: the air time's top horizontal speed
        when it is not the profile's (a wall jump's kick)."""
        key = (gx, gy, v0y) if run_speed is None else (gx, gy, v0y, run_speed)
        got = self.cache.get(key)
        if got is None:
            aligned, near = self._reach(gx, gy, v0y, run_speed)
            got = (frozenset(aligned), _rows(near))
            self._remember(key, got)
        return got

    def near_cells(self, gx: int, gy: int, v0y: float) -> set[tuple[int, int]]:
        """The air cells of :meth:`reach` as a set of relative cells (for tests)."""
        return {(dx, dy) for dy, runs in self.reach(gx, gy, v0y)[1].items() for a, b in runs for dx in range(a, b + 1)}

    def _remember(self, key: tuple, got: tuple[frozenset, dict]) -> None:
        """Cache one take-off's sets, evicting the oldest take-offs first once the cache holds
        more than :data:`REACH_CACHE_CELLS` cells (issue 17: unbounded, it reached 3.9 GB on a
        2000 x 2000 level); a take-off whose sets alone are larger is kept alone. An evicted
        take-off is recomputed when asked again: same answer."""
        size = len(got[0]) + sum(map(len, got[1].values())) + 1
        while self.cache and self.cache_cells + size > REACH_CACHE_CELLS:
            old = self.cache.pop(next(iter(self.cache)))
            self.cache_cells -= len(old[0]) + sum(map(len, old[1].values())) + 1
        self.cache[key] = got
        self.cache_cells += size

    def accepts(self, gx: int, gy: int, x: int, y: int, v0y: float, run_speed: float | None = None) -> bool:
        aligned, near = self.reach(gx, gy, v0y, run_speed)
        dx, dy = x - gx, y - gy
        if self.is_ground(x, y):
            return (dx, dy) in aligned
        for a, b in near.get(dy, ()):
            if a <= dx <= b:
                return True
        return False

    def lands(self, gx: int, gy: int, x: int, y: int, v0y: float, run_speed: float) -> bool:
        """Uncached: does an air time with these speeds reach ground cell ``(x, y)``
        aligned? (Jump margins try other speeds than the profile's.)"""
        return (x - gx, y - gy) in self._reach(gx, gy, v0y, run_speed)[0]

    def extent(self, gx: int, gy: int, v0y: float) -> dict[int, tuple[float, float]]:
        """Uncached: per row (relative to take-off), the lowest and highest ``x`` (relative)
        the box has at a grid-line instant — for explanations."""
        self._extent = {}
        try:
            self._reach(gx, gy, v0y)
            return self._extent
        finally:
            self._extent = None

    _extent: dict | None = None

    def _reach(self, gx: int, gy: int, v0y: float, run_speed: float | None = None):
        """The landing cells (a set of relative cells) and the air cells, as a list of
        ``(dy, dx0, dx1)`` closed column runs (overlapping: merged by the callers)."""
        cells: set[tuple[int, int]] = set()
        near: list[tuple[int, int, int]] = []
        p = self.physics
        top = p.run_speed if run_speed is None else run_speed
        # The horizontal motion: ``steer`` (any speed up to v0x, one way: the x set grows
        # toward the air direction ``d``), ``full`` (either way: it grows both ways, d = 0),
        # ``none`` (a constant take-off speed: the x set shifts, once per speed tried).
        # ``run_acceleration``: under steer and none the air speed is at most the take-off
        # speed, which the run-up behind the take-off gives (a walk-off has one cell more).
        caps = {1: top, -1: top}
        if p.run_acceleration is not None and run_speed is None and p.air_control != "full":
            if self.is_ground(gx, gy) and not self.hang[gy][gx]:
                extra = 0 if v0y < 0 else 1
                caps = {d: p.run_up_speed(self.run_up(gx, gy, d) + extra) for d in (1, -1)}
        if p.air_control == "none":
            self._shift = True
            n = BALLISTIC_SPEEDS
            plans = [(d, caps[d] * k / n) for d in (1, -1) for k in range(n, -1, -1)]
        else:
            self._shift = False
            plans = [(d, caps[d] if d else top) for d in ((0,) if p.air_control == "full" else (1, -1))]
        for d, speed in plans:
            self._v0x = speed
            starts: list[tuple[int, list[Interval]]] = []
            if v0y < 0 or (v0y > 0 and not self.is_ground(gx, gy)):
                # a jump, or a wall slide's release (a fall already moving down at v0y)
                starts.append((d, [(float(gx), float(gx))]))
            elif self.is_ground(gx, gy):
                for side in ((1, -1) if d == 0 else (d,)):
                    x = gx + side
                    if self.is_valid(x, gy) and not self.is_ground(x, gy):
                        starts.append((d, [(float(x), float(x))]))
                if self.hang[gy][gx]:
                    # Holding a ladder with nothing underfoot (filters/ladder.py): letting
                    # go drops from rest where it is, as a box placed in mid-air does.
                    starts.append((d, [(float(gx), float(gx))]))
            else:  # placed in mid-air: drops from rest where it is
                starts.append((d, [(float(gx), float(gx))]))
            for dd, ivs in starts:
                pieces = [(gy, 0.0, 0.0 if v0y == 0 or (v0y > 0 and self.is_ground(gx, gy)) else v0y, ivs)]
                while pieces:
                    level, t0, v, piece = pieces.pop()
                    self._piece(level, t0, v, piece, dd, gx, gy, cells, near, pieces)
            if v0y < 0 and p.coyote_time > 0 and self.is_ground(gx, gy) and not self.hang[gy][gx]:
                self._coyote(gx, gy, -v0y, d, cells, near)
        return cells, near

    def _coyote(self, gx: int, gy: int, speed: float, d: int, cells, near) -> None:
        """Coyote time: the jump (take-off speed ``speed``) started ``tau`` seconds after
        walking off the ledge at ``(gx, gy)``, for each ``tau`` of ``coyote_delays``. The
        walk-off is flown as a fall (its x set grows, it narrows at each row it passes and
        the part over ground lands) until ``tau``; from the bottom edge's height then, the
        rise back to the row's grid line is one more stretch of the same band, and from that
        line on it is a rising piece like any jump's."""
        p = self.physics
        g, v0x = p.gravity, self._v0x
        for side in ((1, -1) if d == 0 else (d,)):
            x0 = gx + side
            if not (self.is_valid(x0, gy) and not self.is_ground(x0, gy)):
                continue
            for tau in p.coyote_delays:
                ivs: list[Interval] = [(float(x0), float(x0))]
                prev = None  # (time, band runs, row) of the stretch being flown
                for t, row, _phase in self._instants(gy, 0.0, 0.0):
                    if t > tau:
                        break
                    if prev is not None:
                        ivs = _expand(ivs, prev[1], v0x * (t - prev[0]), d, self._shift)
                    ivs = _merge(self.down_runs(row).intersect(ivs))  # the rest has landed
                    if not ivs:
                        break
                    prev = (t, self.pair_runs(row), row)
                if not ivs or prev is None:
                    continue
                ivs = _expand(ivs, prev[1], v0x * (tau - prev[0]), d, self._shift)
                row = prev[2]
                off = gy + p.fall_distance(tau) - row  # the bottom edge is this far below row
                disc = speed * speed - 2.0 * g * off
                if disc <= 0.0:
                    continue  # never rises back to the line: a fall, which the walk-off has
                t1 = (speed - math.sqrt(disc)) / g
                ivs = _expand(ivs, prev[1], v0x * t1, d, self._shift)
                for lo, hi in ivs:  # the stretch before and after the press, rows row, row + 1
                    a, b = math.floor(lo - 1 + EPS) + 1 - gx, math.ceil(hi + 1 - EPS) - 1 - gx
                    if b >= a:
                        near.append((row - gy, a, b))
                        near.append((row + 1 - gy, a, b))
                pieces = [(row, tau + t1, -math.sqrt(disc), ivs)]
                while pieces:
                    level, t0, v, piece = pieces.pop()
                    self._piece(level, t0, v, piece, d, gx, gy, cells, near, pieces)

    _shift = False

    def run_up(self, gx: int, gy: int, d: int) -> int:
        """Cells of flat run-up behind ``(gx, gy)`` for an air time toward ``d``: from the far
        end of the row's run of (supported) ground positions containing it, to it."""
        x = gx
        while self.is_ground(x - d, gy) and not self.hang[gy][x - d]:
            x -= d
        return abs(gx - x)

    def _instants(self, level: int, t0: float, v: float):
        """(time, row, phase) of every grid-line instant from ``level`` on: phase "up" when
        the box goes on rising after it, "down" when it goes on falling, "apex" when the apex
        is exactly on the line."""
        g = self.physics.gravity
        yield (t0, level, "up" if v < 0 else "down")
        rise = v * v / (2.0 * g) if v < 0 else 0.0
        n = math.floor(rise + EPS)
        apex_on_line = v < 0 and n >= 1 and abs(rise - n) <= 1e-9
        for k in range(1, n + 1):
            disc = max(v * v - 2.0 * g * k, 0.0)
            t = t0 + (-v - math.sqrt(disc)) / g
            yield (t, level - k, "apex" if (apex_on_line and k == n) else "up")
        apex = level - rise
        t_apex = t0 + (-v / g if v < 0 else 0.0)
        m = math.floor(apex + EPS) + 1
        fall_time = self.physics.fall_time
        while m <= self.h:
            # from the apex at rest; a release already falling (v > 0) at its own speed
            yield (t_apex + fall_time(max(v, 0.0), max(m - apex, 0.0)), m, "down")
            m += 1

    def _piece(self, level, t0, v, ivs, d, gx, gy, cells, near, pieces) -> None:
        v0x = self._v0x
        prev = None  # (time, band runs) of the stretch being flown
        floor, ceil = math.floor, math.ceil
        add_near = near.append
        h = self.h
        for t, row, phase in self._instants(level, t0, v):
            if prev is not None:
                # the stretch just flown: x sets only grow, so ``ivs`` now holds every x
                # the box had in it, between levels prev[2] and prev[2] + 1
                ivs = _expand(ivs, prev[1], v0x * (t - prev[0]), d, self._shift)
                r0 = prev[2] - gy
                for lo, hi in ivs:
                    a, b = floor(lo - 1 + EPS) + 1 - gx, ceil(hi + 1 - EPS) - 1 - gx
                    if b >= a:
                        add_near((r0, a, b))
                        add_near((r0 + 1, a, b))
            ry = row - gy
            if self._extent is not None and ivs:
                lo0, hi0 = ivs[0][0] - gx, ivs[-1][1] - gx
                old = self._extent.get(ry)
                self._extent[ry] = (
                    (lo0, hi0) if old is None else (min(old[0], lo0), max(old[1], hi0))
                )
            # landings: aligned over a ground position while coming down
            cols = self.ground_cols[row] if phase == "down" and 0 <= row < h else None
            for lo, hi in ivs:
                if cols:
                    i = bisect.bisect_left(cols, ceil(lo - EPS))
                    j = bisect.bisect_right(cols, floor(hi + EPS))
                    for c in cols[i:j]:
                        cells.add((c - gx, ry))
                a, b = floor(lo - 1 + EPS) + 1 - gx, ceil(hi + 1 - EPS) - 1 - gx
                if b >= a:
                    add_near((ry, a, b))
            if phase == "down":
                band, top = self.pair_runs(row), row
                ivs = _merge(self.down_runs(row).intersect(ivs))
            elif phase == "apex":
                # The apex exactly on a grid line: the bottom edge only touches it, at zero
                # speed, for an instant. Over a one-way top (the only ground the box can
                # reach from below) whether it stays there or falls back through depends on
                # the game's step, so neither is counted: those x are dropped. Elsewhere the
                # box turns and falls on.
                band, top = self.pair_runs(row), row
                ivs = _merge(self.down_runs(row).intersect(ivs))
            else:
                band, top = self.pair_runs(row - 1), row - 1
                # the part whose top hits solid bonks and falls from rest; the part that
                # fits but touches a hazard dies (a hazard is no ceiling to bounce off)
                bonked = _merge(self.solid_pair_runs(row - 1).subtract(ivs))
                if bonked:
                    pieces.append((row, t, 0.0, bonked))
                ivs = _merge(band.intersect(ivs))
            if not ivs:
                return
            prev = (t, band, top)


def _merge(ivs: list[Interval]) -> list[Interval]:
    if len(ivs) <= 1:
        return ivs
    ivs = sorted(ivs)
    out = [ivs[0]]
    for lo, hi in ivs[1:]:
        if lo <= out[-1][1] + EPS * 0.01:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def _expand(ivs: list[Interval], runs: _Runs, reach: float, d: int, shift: bool = False) -> list[Interval]:
    """The x set after ``reach`` cells of horizontal motion inside its run: grown toward
    ``d`` (both ways when ``d`` is 0), or, ``shift``, moved by ``reach`` toward ``d`` and
    stopped at the run's end (a ballistic box stops at a wall)."""
    out = []
    for lo, hi in ivs:
        run = runs.containing(lo, hi)
        if run is None:
            out.append((lo, hi))
            continue
        a, b = run
        if shift:
            if d > 0:
                out.append((min(float(b), lo + reach), min(float(b), hi + reach)))
            else:
                out.append((max(float(a), lo - reach), max(float(a), hi - reach)))
        elif d > 0:
            out.append((lo, min(float(b), hi + reach)))
        elif d < 0:
            out.append((max(float(a), lo - reach), hi))
        else:
            out.append((max(float(a), lo - reach), min(float(b), hi + reach)))
    return _merge(out)


# At most this many relative cells in one level's reach cache (about 100 bytes each as
# frozensets of tuples: ~200 MB), oldest take-offs evicted first.
REACH_CACHE_CELLS = 2_000_000


def tables(ctx: FilterContext) -> _Exact:
    """The sweep tables of ``ctx``, built on first use and kept in the problem's caches."""
    t = ctx.caches.exact
    if t is None:
        t = ctx.caches.exact = _Exact(ctx)
    return t


def exact_trajectory(
    ctx: FilterContext, gx: int, gy: int, x: int, y: int, v0y: float
) -> Reject | None:
    """None when some swept motion of the box from take-off ``(gx, gy)`` with ``v0y``
    reaches ``(x, y)``; otherwise a (cheap, generic) rejection. The search's hot loop uses
    this; :func:`exact_verdict` explains a rejection with numbers."""
    if tables(ctx).accepts(gx, gy, x, y, v0y):
        return None
    return Reject(
        "no collision-free {kind} from {origin} reaches {end} (the agent's box swept along the "
        "exact arc)",
        origin=(gx, gy),
        end=(x, y),
        kind="jump" if v0y < 0 else "fall",
    )


_MORE_STEPS = 20  # explanations try up to 2 cells more jump height, in 0.1-cell steps


def _height_that_lands(ctx: FilterContext, t, gx: int, gy: int, x: int, y: int, rise: float) -> float | None:
    """The smallest jump height above ``rise`` (0.1 file-cell steps; search cells) at which
    a jump from ``(gx, gy)`` lands on ``(x, y)`` with the profile's jump distance and
    gravity, as ``--jump-height`` would set it; None within :data:`_MORE_STEPS` steps."""
    g, distance = ctx.physics.gravity, ctx.physics.jump_distance
    step = 0.1 * ctx.factor
    for i in range(1, _MORE_STEPS + 1):
        h = rise + i * step
        vy = math.sqrt(2.0 * g * h)
        if t.lands(gx, gy, x, y, -vy, distance * g / (2.0 * vy)):
            return h
    return None


def exact_verdict(
    ctx: FilterContext, gx: int, gy: int, x: int, y: int, v0y: float
) -> Reject | None:
    """Like :func:`exact_trajectory`, with the reason in numbers (for impossible-jump
    findings): the landing level with the apex, or how close the swept box gets to it at
    its height, or that it never gets to that height."""
    t = tables(ctx)
    if t.accepts(gx, gy, x, y, v0y):
        return None
    origin, end = (gx, gy), (x, y)
    kind = "jump" if v0y < 0 else "fall"
    rise = float(gy - y)
    more = None
    if v0y < 0 and abs(rise - ctx.physics.rise_limit(v0y)) < 1e-9:
        more = _height_that_lands(ctx, t, gx, gy, x, y, rise)
    if more is not None:  # else something else (a ceiling, the ledge's side) is in the way
        # Physical, but a designer reads "jump height 4 cannot climb 4" as a bug: say why,
        # and the smallest --jump-height (0.1-cell steps, same --jump-distance) that lands it.
        return Reject(
            "a jump of {limit:.1f} reaches exactly the {rise:.1f} cells from {origin} up to {end}, "
            "level with it only at the apex instant, and landing needs more than the apex: "
            "try a jump height of {more:.1f}",
            origin=origin,
            end=end,
            rise=rise,
            limit=float(ctx.physics.rise_limit(v0y)),
            more=more,
        )
    ext = t.extent(gx, gy, v0y).get(y - gy)
    if ext is None:
        # Below the take-off, the arc always gets that low unless something stops it first
        # (a one-way tile or floor it lands on, a wall); above it, a ceiling or the apex.
        return Reject(
            "the swept box of the {kind} from {origin} never gets to the height of {end} "
            + ("(a ceiling or the arc's top is in the way)" if y < gy else
               "(it lands on a floor or one-way tile, or hits a wall, before it gets that low)"),
            origin=origin,
            end=end,
            kind=kind,
        )
    dx = x - gx
    gap = max(ext[0] - dx, dx - ext[1], 0.0)
    if gap > EPS:
        return Reject(
            "at the height of {end} the swept box of the {kind} from {origin} gets no nearer "
            "than {gap:.1f} cells to it",
            origin=origin,
            end=end,
            kind=kind,
            gap=float(gap),
        )
    return Reject(
        "the swept box of the {kind} from {origin} passes the height of {end} only where it "
        "cannot stop on it",
        origin=origin,
        end=end,
        kind=kind,
    )


class JumpTrajectoryExact(Filter):
    """Rejects air cells the agent's box cannot reach along the true parabola (``--trajectory
    exact``)."""

    id = "jump-trajectory-exact"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        if cand.mode == GROUNDED:  # a walk (in the grounded chain): nothing to sweep
            return cand
        speed = ctx.air_physics(cand.kick).run_speed if cand.kick else None
        if tables(ctx).accepts(cand.gx, cand.gy, cand.x, cand.y, cand.v0y, speed):
            return cand
        return exact_trajectory(ctx, cand.gx, cand.gy, cand.x, cand.y, cand.v0y)  # type: ignore[return-value]

    def batch(self, state: State, cand: State, grid, origins: np.ndarray) -> list:
        """The same decision for every take-off cell in ``origins`` (padded flat indices of
        ``grid``, a :class:`~paastar_cli.search.jumpgraph.BatchGrid`; ``cand`` relative to
        take-off)."""
        if cand.mode == GROUNDED:
            return [(cand, origins)]
        t = tables(grid.ctx)
        index = t.index.get(cand.v0y)
        if index is None:
            index = t.index[cand.v0y] = _build_index(t, grid, cand.v0y)
        keys = index.keys(cand.x, cand.y, origins)
        on_ground = grid.ground_at(origins, cand.x, cand.y)
        keep = np.where(on_ground, _member(index.aligned, keys), _member(index.near, keys))
        return [(cand, origins[keep])]


def _member(sorted_keys: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """Per key, whether it is in ``sorted_keys`` (np.isin would sort both sides every call)."""
    if not len(sorted_keys):
        return np.zeros(len(keys), dtype=bool)
    at = np.searchsorted(sorted_keys, keys)
    at[at == len(sorted_keys)] = 0
    return sorted_keys[at] == keys


def _rows(near: list[tuple[int, int, int]]) -> dict[int, tuple[tuple[int, int], ...]]:
    """Column runs ``(dy, dx0, dx1)`` -> per row ``dy`` the merged runs, left to right."""
    by: dict[int, list[tuple[int, int]]] = {}
    for dy, a, b in near:
        by.setdefault(dy, []).append((a, b))
    out = {}
    for dy, runs in by.items():
        runs.sort()
        merged = [runs[0]]
        for a, b in runs[1:]:
            if a <= merged[-1][1] + 1:
                if b > merged[-1][1]:
                    merged[-1] = (merged[-1][0], b)
            else:
                merged.append((a, b))
        out[dy] = tuple(merged)
    return out


class _Index:
    """Every take-off's sets for one ``v0y``, as sorted int64 keys ``code(dx, dy) * P +
    take-off`` (P: the padded grid's size; take-offs as padded flat indices): whether a
    relative cell is in a take-off's set is one binary search, for all take-offs at once."""

    def __init__(self, grid, aligned: np.ndarray, near: np.ndarray) -> None:
        self.size = len(grid.valid)
        self.ox, self.oy = grid.pad_x + grid.w, grid.pad_y + grid.ctx.height
        self.sx = 2 * self.ox + 1
        self.aligned = aligned
        self.near = near

    def code(self, dx: np.ndarray | int, dy: np.ndarray | int):
        """The relative cell ``(dx, dy)`` as one non-negative integer."""
        return (dy + self.oy) * self.sx + (dx + self.ox)

    def keys(self, dx: int, dy: int, origins: np.ndarray) -> np.ndarray:
        """The keys of relative cell ``(dx, dy)`` for each take-off of ``origins``."""
        return self.code(dx, dy) * self.size + origins


def _build_index(t: _Exact, grid, v0y: float) -> _Index:
    """For every ground cell as take-off, its aligned (landing) and overlap (air) sets, as
    the keys of an :class:`_Index`: the runs of air cells are expanded into cells with
    numpy, not one Python set insertion per cell."""
    # The graph's take-offs (on a wrapped map only the middle copy's: WrapContext).
    mask = getattr(t.ctx, "take_off_mask", None)
    ground = np.flatnonzero(np.asarray(t.ctx.body.ground if mask is None else mask, dtype=bool).ravel())
    padded = grid.to_padded(ground)
    index = _Index(grid, np.zeros(0, np.int64), np.zeros(0, np.int64))
    gy, gx = np.divmod(ground, t.w)
    # Every take-off's sweep at once (exact_sweep.py: the scalar sweep step for step on arrays).
    (c_take, c_dx, c_dy), (r_take, r_dy, r_a, r_b) = sweep_all(t, gx, gy, v0y)
    if len(c_take):
        index.aligned = np.unique(index.code(c_dx, c_dy) * index.size + padded[c_take])
    if len(r_take):
        lengths = r_b - r_a + 1
        which = np.repeat(np.arange(len(r_take)), lengths)
        offsets = np.arange(len(which)) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        codes = index.code(r_a[which] + offsets, r_dy[which])
        index.near = np.unique(codes * index.size + padded[r_take][which])
    return index


def __getattr__(name: str):
    """``exact_chain_ids`` and ``exact_chain_set()`` moved to :mod:`paastar_cli.search.chains`
    (chain construction lives there, not in filter modules); old imports still work."""
    if name == "exact_chain_ids":
        from ..chains import exact_chain_ids

        return exact_chain_ids
    if name == "exact_chain_set":
        from ..chains import EXACT

        return lambda: EXACT
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
