"""Jumping and falling chains ``jump-trajectory`` (paper, Section 3, Figure 5e).

The paper's approximation: the parabola from the take-off cell is replaced by grid lines
(Bresenham) through a few key points, and every cell on them must fit the agent's body.

* Rising (Jumping): one line, take-off -> candidate.
* Falling after a jump: take-off -> apex -> candidate (the paper's "two line segments,
  start -> peak, peak -> goal"). The impulse is fixed, so the apex is always ``floor(H)``
  rows up. The paper does not say at which column; the agent steers freely in the air (no
  reversal, at most ``v0x``), so we try first the column it reaches at apex time moving at
  the uniform speed that brings it to the candidate, then every other column it can be at
  by apex time and still make the candidate in time, nearest first. The arc is free when
  one of these pairs of lines is. Otherwise, if the uniform plan's first line hits a
  ceiling, the agent stops rising at the last free cell and falls from rest from there; the
  fall must still cover the horizontal travel (paper: "the fall from the collision point is
  evaluated for reachability") and its line to the candidate must be free. Trying other
  apex columns is our addition: with the uniform column alone, "jump straight up beside a
  wall, then step over it" is rejected whenever the line to the apex clips the wall's top.
* Falling off a ledge (``v0y = 0``): take-off -> the first cell beside it -> candidate: the
  agent steps off before it drops, so the line never cuts through its own ledge.

Tile classes: a cell on the lines is free when the body fits there and touches no hazard
(``ctx.clear``). A hazard on the line to the apex is not a ceiling to bonk on (touching it
is death): only a solid cell there starts the fall from rest. One-way platforms do not
block the lines at all, in either direction: this is an approximation (the lines are not
the agent's path; every state of the path itself is still held to ``one-way-platform``, so
no state passes down through one), and a line may cut down through a one-way platform that
the real arc would land on.

The geometry of a jump does not depend on where it starts (translation invariance), so
:func:`plan` computes it once per offset from take-off and both the scalar check and the
batch check (all take-off cells at once, for the jump graph) decide from the same plan.

FAIL (a ceiling over the take-off cuts the jump short of the far ledge)::

    # # # # # # .
    G . . . . . X
    # . . . . . #
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ...physics import EPS, PhysicsProfile
from ..context import FilterContext
from ..geometry import line_offsets
from ..state import JUMPING, State
from .base import Filter, Reject, sign
from .jump_reachability import adjusted_run

_MISSING = object()

Offset = tuple[int, int]


@dataclass(frozen=True)
class Plan:
    """The approximated arc to the candidate ``end`` (offsets from the take-off cell).

    ``kind`` is ``"line"`` (rise or ledge fall: every cell of ``cells`` must be free) or
    ``"arc"`` (a jump past its apex: ``rise_cells`` up to the apex, then ``fall_cells``;
    ``others`` holds the alternative apex columns as ``(rise_cells, fall_cells)`` pairs).
    """

    kind: str
    end: Offset
    cells: tuple[Offset, ...] = ()
    rise_cells: tuple[Offset, ...] = ()
    fall_cells: tuple[Offset, ...] = ()
    apex: Offset = (0, 0)
    others: tuple[tuple[tuple[Offset, ...], tuple[Offset, ...]], ...] = ()
    unreachable: bool = False  # the end is above the apex (jump-reachability rejects it first)


def _polyline(points: list[Offset]) -> tuple[Offset, ...]:
    cells: list[Offset] = []
    for (x0, y0), (x1, y1) in zip(points, points[1:], strict=False):
        for i, (ox, oy) in enumerate(line_offsets(x1 - x0, y1 - y0)):
            if i or not cells:
                cells.append((x0 + ox, y0 + oy))
    return tuple(cells)


@lru_cache(maxsize=200_000)
def plan(physics: PhysicsProfile, dx: int, dy: int, v0y: float, rising: bool) -> Plan:
    """The cells the paper's two-segment approximation of the arc to ``(dx, dy)`` sweeps (cached
    per profile and offset)."""
    end = (dx, dy)
    if v0y >= 0:  # walked off a ledge (or dropped in mid-air): step aside, then fall
        points = [(0, 0), (sign(dx), 0), end] if dx else [(0, 0), end]
        return Plan("line", end, cells=_polyline(points))
    if rising:
        return Plan("line", end, cells=_polyline([(0, 0), end]))
    times = physics.times_at_drop(v0y, float(dy))
    if times is None:
        return Plan("arc", end, unreachable=True)
    t_apex = -v0y / physics.gravity
    apex_rise = math.floor(physics.rise_limit(v0y) + EPS)
    frac = t_apex / times[1] if times[1] > 0 else 1.0
    s, adx = sign(dx), abs(dx)
    uniform = int(round(adx * min(frac, 1.0)))
    apex = (s * uniform, -apex_rise)
    # Columns the agent can be at by apex time and still reach the end in time.
    v0x = physics.run_speed
    lo = max(0, adx - math.floor(v0x * max(times[1] - t_apex, 0.0) + EPS))
    hi = min(adx, math.floor(v0x * t_apex + EPS))
    columns = sorted((c for c in range(lo, hi + 1) if c != uniform), key=lambda c: (abs(c - uniform), c))
    others = tuple(
        (_polyline([(0, 0), (s * c, -apex_rise)]), _polyline([(s * c, -apex_rise), end])) for c in columns
    )
    return Plan(
        "arc",
        end,
        rise_cells=_polyline([(0, 0), apex]),
        fall_cells=_polyline([apex, end]),
        apex=apex,
        others=others,
    )


@dataclass(frozen=True)
class Bonk:
    """What happens when the rise stops at ``rise_cells[index - 1]`` because
    ``rise_cells[index]`` is blocked. ``reason`` is None when the fall from there still
    reaches the end, provided ``fall_cells`` (bonk -> end) are free."""

    bonk: Offset
    ceiling: Offset
    fall_cells: tuple[Offset, ...]
    reason: str | None  # a Reject template, or None
    values: tuple = ()


@lru_cache(maxsize=200_000)
def bonk(physics: PhysicsProfile, p: Plan, v0y: float, index: int) -> Bonk:
    """Where a rising arc that hits the ceiling at ``p.rise_cells[index]`` falls from, and whether
    it still lands (cached)."""
    ceiling, at = p.rise_cells[index], p.rise_cells[index - 1]
    end = p.end
    rise = float(-at[1])
    drop = float(end[1] - at[1])
    if drop < 0:
        return Bonk(
            at, ceiling, (),
            "a ceiling at {ceiling} stops the rise at {rise:.1f} cells, below the "
            "{need:.1f} cells needed",
            (("rise", rise), ("need", float(-end[1]))),
        )
    rise_times = physics.times_at_drop(v0y, -rise)
    t_bonk = rise_times[0] if rise_times else 0.0
    covered = physics.run_speed * (t_bonk + physics.fall_time(0.0, drop))
    need = float(adjusted_run(end[0], v0y))
    if need > covered + EPS:
        return Bonk(
            at, ceiling, (),
            "a ceiling at {ceiling} stops the rise at {rise:.1f} cells; the fall from "
            "there covers {covered:.1f} of the {need:.1f} cells of horizontal travel needed",
            (("rise", rise), ("covered", covered), ("need", need)),
        )
    return Bonk(at, ceiling, _polyline([at, end]), None)


def _first_blocked(ctx: FilterContext, gx: int, gy: int, cells: tuple[Offset, ...]) -> int:
    """The index of the first cell on ``cells`` (offsets from (gx, gy)) that is not clear
    (the body does not fit, or touches a hazard), or -1."""
    clear, w, h = ctx.clear, ctx.width, ctx.height
    for i, (ox, oy) in enumerate(cells):
        x, y = gx + ox, gy + oy
        if not (0 <= x < w and 0 <= y < h and clear[y][x]):
            return i
    return -1


def _how_blocked(ctx: FilterContext, cell: tuple[int, int]) -> tuple[str, dict]:
    """The end of a "blocked" message for a cell that is not clear, and its values."""
    if ctx.is_valid(*cell):  # the body fits: it touches a hazard
        return "touches the hazard at {hazard}", {"hazard": ctx.body.first_hazard(*cell)}
    return "is blocked at {cell}", {}


def trajectory(
    ctx: FilterContext, gx: int, gy: int, x: int, y: int, v0y: float, rising: bool, kick: int = 0
) -> Reject | None:
    """None when the approximated arc from take-off (gx, gy) to (x, y) is free (``kick``: a
    wall jump's air time, at the kick's horizontal speed)."""
    origin, end = (gx, gy), (x, y)
    physics = ctx.air_physics(kick)
    p = plan(physics, x - gx, y - gy, v0y, rising)

    def at(o: Offset) -> tuple[int, int]:
        return (gx + o[0], gy + o[1])

    if p.kind == "line":
        i = _first_blocked(ctx, gx, gy, p.cells)
        if i < 0:
            return None
        what = "rise" if v0y < 0 else "fall"
        how, extra = _how_blocked(ctx, at(p.cells[i]))
        return Reject(
            f"the {what} from {{origin}} to {{end}} {how}",
            origin=origin, end=end, cell=at(p.cells[i]), **extra,
        )
    if p.unreachable:  # jump-reachability runs first; keep the filter safe on its own
        return Reject("{end} is above the apex of the jump from {origin}", origin=origin, end=end)
    for rise_cells, fall_cells in p.others:
        if _first_blocked(ctx, gx, gy, rise_cells) < 0 and _first_blocked(ctx, gx, gy, fall_cells) < 0:
            return None
    i = _first_blocked(ctx, gx, gy, p.rise_cells)
    if i < 0:
        j = _first_blocked(ctx, gx, gy, p.fall_cells)
        if j < 0:
            return None
        how, extra = _how_blocked(ctx, at(p.fall_cells[j]))
        return Reject(
            "the arc from {origin} over {apex} to {end} " + how,
            origin=origin, apex=at(p.apex), end=end, cell=at(p.fall_cells[j]), **extra,
        )
    if ctx.is_valid(*at(p.rise_cells[i])):  # a hazard, not a ceiling: no bonk
        how, extra = _how_blocked(ctx, at(p.rise_cells[i]))
        return Reject(
            "the rise from {origin} to the apex {apex} " + how,
            origin=origin, apex=at(p.apex), end=end, cell=at(p.rise_cells[i]), **extra,
        )
    b = bonk(physics, p, v0y, i)
    if b.reason is not None:
        return Reject(b.reason, ceiling=at(b.ceiling), **dict(b.values))
    j = _first_blocked(ctx, gx, gy, b.fall_cells)
    if j < 0:
        return None
    how, extra = _how_blocked(ctx, at(b.fall_cells[j]))
    return Reject(
        "a ceiling at {ceiling} stops the rise; the fall from {bonk} to {end} " + how,
        ceiling=at(b.ceiling), bonk=at(b.bonk), end=end, cell=at(b.fall_cells[j]), **extra,
    )


class JumpTrajectory(Filter):
    """Rejects a jump whose approximated arc crosses a blocked cell (paper, Section 3, Figure 5e)."""

    id = "jump-trajectory"

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        rising = cand.mode == JUMPING
        key = (cand.gx, cand.gy, cand.x, cand.y, cand.v0y, rising, cand.kick)
        verdict = ctx.caches.trajectory.get(key, _MISSING)
        if verdict is _MISSING:
            verdict = ctx.caches.trajectory[key] = trajectory(
                ctx, cand.gx, cand.gy, cand.x, cand.y, cand.v0y, rising, cand.kick
            )
        return cand if verdict is None else verdict

    def batch(self, state: State, cand: State, grid, origins: np.ndarray) -> list:
        """The same decision for every take-off cell in ``origins`` at once (``cand`` is
        relative to take-off (0, 0)); see :mod:`paastar_cli.search.jumpgraph`."""
        p = plan(grid.physics, cand.x, cand.y, cand.v0y, cand.mode == JUMPING)
        if p.kind == "line":
            return [(cand, origins[grid.all_clear(origins, p.cells)])]
        if p.unreachable:
            return []
        free = np.zeros(len(origins), dtype=bool)
        for rise_cells, fall_cells in p.others:
            free |= grid.all_clear(origins, rise_cells) & grid.all_clear(origins, fall_cells)
        keep = [origins[free]]
        origins = origins[~free]
        first = grid.first_blocked(origins, p.rise_cells)
        keep.append(origins[first < 0][grid.all_clear(origins[first < 0], p.fall_cells)])
        for i in np.unique(first[first > 0]).tolist():
            b = bonk(grid.physics, p, cand.v0y, int(i))
            if b.reason is None:
                group = origins[first == i]
                group = group[~grid.valid_at(group, *p.rise_cells[i])]  # a ceiling, not a hazard
                keep.append(group[grid.all_clear(group, b.fall_cells)])
        return [(cand, np.concatenate(keep))]
