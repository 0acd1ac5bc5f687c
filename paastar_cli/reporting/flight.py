"""The flight a failed jump really makes, for the pictures: the profile's own parabola from
the take-off towards the landing, cut where it fails, and a short caption of the miss.

:func:`flight` launches the agent's box from the take-off cell with the profile's jump speed
(``jump_speed`` cells/s up, ``gravity`` cells/s² down) and the horizontal speed that would
bring it over the landing cell when it comes back down to the landing's height (at most
``run_speed`` cells/s; at the apex when the landing is higher than the jump goes), and
sweeps it in small steps through the level until it first touches something:

* a wall stops its sideways motion (it slides up or down along it, still pushing towards the
  landing, as a game resolves collisions one axis at a time), a ceiling its rise;
* coming down on a solid top, or on a one-way platform: ``"lands"``;
* a hazard cell: ``"hazard"``;
* the grid's sides and top are walls and a ceiling (the body stays inside the grid, as in
  the search), its bottom a floor, or with ``bottom_edge="pit"`` where it ``"leaves"``.

This is a picture of the model's physics, not a search: the verdict itself comes from the
engine (exact or paper mode). Pictures draw the curve up to the cut, so a jump that fails is
never drawn landing on its target. Coordinates are file cells, y down, ``(x, y)`` the box's
centre.

:func:`miss_caption` shortens an impossible jump's ``miss`` (or ``reason``) to a few words
("needs 5 high, reaches 4") to write beside the cut.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..levels.model import Cell, Level, Tile

STEP_CELLS = 0.05  # the box moves at most this far between two collision tests
MAX_FLIGHT_S = 20.0  # a flight longer than this is cut (a level with no floor under it)
EPS = 1e-6


@dataclass(frozen=True)
class Flight:
    """A swept jump: ``points`` are the box centre's positions (file cells, y down) from the
    take-off to where it stops, ``outcome`` is ``lands``, ``hazard``, ``leaves`` or
    ``timeout``, ``apex`` the highest centre position reached."""

    points: list[tuple[float, float]]
    outcome: str
    apex: tuple[float, float]

    @property
    def end(self) -> tuple[float, float]:
        return self.points[-1]


def _touches(tiles: np.ndarray, x: float, top: float, w: int, h: int, kind: int) -> bool:
    """Whether the box with left edge ``x`` and top edge ``top`` overlaps a ``kind`` cell."""
    rows, cols = tiles.shape
    x0, x1 = math.floor(x + EPS), math.ceil(x + w - EPS)
    y0, y1 = math.floor(top + EPS), math.ceil(top + h - EPS)
    x0, y0 = max(x0, 0), max(y0, 0)
    x1, y1 = min(x1, cols), min(y1, rows)
    if x0 >= x1 or y0 >= y1:
        return False
    return bool((tiles[y0:y1, x0:x1] == kind).any())


def _one_way_below(tiles: np.ndarray, x: float, bottom_before: float, bottom: float, w: int) -> bool:
    """Whether the box's bottom edge, falling from ``bottom_before`` to ``bottom``, crossed
    the top edge of a one-way tile (row ``r``'s top edge is at ``y = r``)."""
    rows, cols = tiles.shape
    r = math.floor(bottom - EPS)
    if r < 0 or r >= rows or bottom_before > r + EPS:
        return False
    x0, x1 = max(math.floor(x + EPS), 0), min(math.ceil(x + w - EPS), cols)
    return x0 < x1 and bool((tiles[r, x0:x1] == Tile.ONE_WAY).any())


def flight(
    level: Level,
    physics,
    agent: tuple[int, int],
    take_off: Cell,
    landing: Cell,
    bottom_edge: str = "floor",
) -> Flight:
    """The box's flight from ``take_off`` towards ``landing`` (see the module docstring).
    ``physics`` is a :class:`~paastar_cli.physics.PhysicsProfile` in file cells (or a dict
    with its ``gravity``, ``run_speed`` and ``jump_speed``)."""
    def get(key: str) -> float:
        return float(physics[key] if isinstance(physics, dict) else getattr(physics, key))

    g, v_run, v0 = get("gravity"), get("run_speed"), get("jump_speed")
    w, h = agent
    tiles = level.tiles
    rows, cols = tiles.shape
    gx, gy = take_off
    dx = landing[0] - gx
    rise = float(gy - landing[1])  # cells up to the landing
    # When the box is back at the landing's height on the way down (the apex if it never is).
    disc = v0 * v0 - 2.0 * g * rise
    t_aim = (v0 + math.sqrt(disc)) / g if disc >= 0 else v0 / g
    vx = 0.0 if dx == 0 else math.copysign(min(v_run, abs(dx) / max(t_aim, EPS)), dx)

    x, bottom = float(gx), float(gy + 1)  # the box standing on the take-off cell
    vy = -v0  # cells/s, y down
    dt = STEP_CELLS / math.hypot(max(abs(vx), EPS), v0, g * 0.1)
    points = [(x + w / 2, bottom - h / 2)]
    apex = points[0]
    outcome = "timeout"
    t = 0.0

    floor = bottom_edge != "pit"

    def blocked(left: float, bot: float) -> bool:
        # The grid's sides and top are walls (the body must stay inside the grid); its bottom
        # edge is a floor unless the level's bottom is a pit.
        if left < -EPS or left + w > cols + EPS or bot - h < -EPS or (floor and bot > rows + EPS):
            return True
        return _touches(tiles, left, bot - h, w, h, Tile.SOLID)

    while t < MAX_FLIGHT_S:
        t += dt
        vy_next = vy + g * dt
        nb = bottom + 0.5 * (vy + vy_next) * dt
        nx = x + vx * dt
        if not floor and nb > rows + h:
            outcome = "leaves"
            break
        if blocked(nx, nb) and not blocked(x, nb):
            nx = x  # a wall: the box slides along it, still pushing towards the landing
        if blocked(nx, nb):
            if vy_next > 0:  # came down on a top
                outcome = "lands"
                break
            nb, vy_next = bottom, 0.0  # bonked a ceiling: it starts to fall from here
        if _touches(tiles, nx, nb - h, w, h, Tile.HAZARD):
            x, bottom = nx, nb
            points.append((x + w / 2, bottom - h / 2))
            outcome = "hazard"
            break
        if vy_next > 0 and _one_way_below(tiles, nx, bottom, nb, w):
            outcome = "lands"
            break
        x, bottom, vy = nx, nb, vy_next
        points.append((x + w / 2, bottom - h / 2))
        if points[-1][1] < apex[1] - EPS:
            apex = points[-1]
    return Flight(points=points, outcome=outcome, apex=apex)


def _n(text: str) -> str:
    """``5.0`` -> ``5``, ``4.25`` -> ``4.25``."""
    return f"{float(text):g}"


_CAPTIONS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"needs ([\d.]+) cells? of height, a jump reaches ([\d.]+)"), "needs {0} high, reaches {1}"),
    (
        re.compile(r"needs ([\d.]+) cells? of horizontal travel, a jump covers ([\d.]+)"),
        "needs {0} across, covers {1}",
    ),
    (re.compile(r"exactly as high as the jump .*?goes \(([\d.]+) cells?\)"), "level only at the apex ({0} high)"),
    (re.compile(r"exactly as high as .*?\(([\d.]+) cells?\)"), "level only at the apex ({0} high)"),
    (re.compile(r"gets no nearer than ([\d.]+) cells?"), "misses by {0}"),
    (re.compile(r"never gets to the height of"), "blocked below that height"),
    (re.compile(r"touch\w* (?:a|the) hazard"), "touches a hazard"),
    (re.compile(r"only where it cannot stop"), "cannot stop there"),
    (re.compile(r"needs ([\d.]+) cells?.*?reaches ([\d.]+)"), "needs {0}, reaches {1}"),
]


def miss_caption(text: str | None, limit: int = 56) -> str:
    """A few words for a miss, to write beside its arc.

    >>> miss_caption("needs 6.0 cells of height, a jump reaches 4.0")
    'needs 6 high, reaches 4'
    >>> miss_caption("at the height of 15,7 the swept box of the jump from 18,2 gets no nearer than 4.0 cells to it")
    'misses by 4'
    >>> miss_caption("cannot move sideways from (11, 4) to (12, 4) while falling")
    'cannot move sideways from 11,4 to 12,4 while falling'
    """
    if not text:
        return ""
    for pattern, template in _CAPTIONS:
        m = pattern.search(text)
        if m:
            return template.format(*(_n(v) for v in m.groups()))
    text = re.sub(r"\((-?\d+), (-?\d+)\)", r"\1,\2", text)  # one coordinate style: x,y
    first = re.split(r"[:;]", text, maxsplit=1)[0].strip()
    return first if len(first) <= limit else first[: limit - 1].rstrip() + "…"


__all__ = ["Flight", "flight", "miss_caption"]
