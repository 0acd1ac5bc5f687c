"""Goal regions on a problem's search grid, and PAA* to a region.

A :class:`~paastar_cli.goals.Region` is in file cells; the search runs on fine cells, with
the rows of open sky above the map (``--top open``) and, on a map that wraps, the copies
around it (:mod:`paastar_cli.search.wrap`). :func:`fine_flats` maps a region onto that grid
(the copies included, so an arc that crosses the region in a neighbouring copy counts) and
:func:`paastar_region` searches for the first of its cells, with the heuristic of
:meth:`~paastar_cli.goals.Region.goal_test`. A single-cell region is searched exactly as
:meth:`Problem.paastar` searches for a cell.
"""

from __future__ import annotations

import math

import numpy as np

from ..goals import Rect, Region
from ..levels.model import Cell
from . import astar as core
from .problem import DEFAULT_MAX_EXPANSIONS, PathResult, Problem


def fine_rects(problem: Problem, region: Region) -> tuple[Rect, ...]:
    """The region's rectangles of search cells (a point part: its standing fine cell)."""
    n = problem.factor
    out = []
    for p in region.parts:
        r = p.rect
        x0, y1 = problem.to_fine((r.x0, r.y1))
        if p.point:
            out.append(Rect(x0, y1, x0, y1))
            continue
        x1 = problem.to_fine((r.x1, r.y1))[0] + n - 1
        y0 = problem.to_fine((r.x0, r.y0))[1] - (n - 1)
        out.append(Rect(x0, y0, x1, y1))
    copies = _copies(problem)
    if not copies:
        return tuple(out)
    return tuple(
        Rect(r.x0 + dx, r.y0 + dy, r.x1 + dx, r.y1 + dy) for r in out for dx, dy in copies
    )


def _copies(problem: Problem) -> list[tuple[int, int]]:
    """The shifts of every copy of the map on a wrapped problem's grid ([] when it does not
    wrap)."""
    geo = getattr(problem.ctx, "wrap", None)
    if geo is None:
        return []
    h, w = problem.ctx.height, problem.ctx.width
    xs = range(-(w // geo.period_x), w // geo.period_x + 1) if geo.period_x else range(1)
    ys = range(-(h // geo.period_y), h // geo.period_y + 1) if geo.period_y else range(1)
    return [(i * geo.period_x, j * geo.period_y) for i in xs for j in ys]


def fine_flats(problem: Problem, region: Region) -> np.ndarray:
    """Flat indices ``y * width + x`` of the region's search cells where the agent fits
    (the only ones it can ever occupy), sorted."""
    h, w = problem.ctx.height, problem.ctx.width
    mask = np.zeros((h, w), dtype=bool)
    for r in fine_rects(problem, region):
        x0, x1 = max(r.x0, 0), min(r.x1, w - 1)
        y0, y1 = max(r.y0, 0), min(r.y1, h - 1)
        if x0 <= x1 and y0 <= y1:
            mask[y0 : y1 + 1, x0 : x1 + 1] = True
    return np.flatnonzero((mask & problem.body.valid).ravel())


def paastar_region(
    problem: Problem, start: Cell, region: Region, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS
) -> PathResult:
    """Physics-Aware A* from ``start`` to the nearest-found cell of ``region``."""
    if region.cell is not None:
        return problem.paastar(start, region.cell, max_expansions)
    problem.check_cell(start, "start")
    rects = fine_rects(problem, region)

    def is_goal(node) -> bool:
        x, y = node[0], node[1]
        for r in rects:
            if r.x0 <= x <= r.x1 and r.y0 <= y <= r.y1:
                return True
        return False

    def heuristic(node) -> float:
        x, y = node[0], node[1]
        best = math.inf
        for r in rects:
            dx = max(r.x0 - x, 0, x - r.x1)
            dy = max(r.y0 - y, 0, y - r.y1)
            d = math.hypot(dx, dy)
            if d < best:
                best = d
        return best

    outcome = core.astar(
        problem.start_state(problem.to_fine(start)), is_goal, problem.successors, heuristic, max_expansions
    )
    return problem.path_result(outcome)


__all__ = ["fine_flats", "fine_rects", "paastar_region"]
