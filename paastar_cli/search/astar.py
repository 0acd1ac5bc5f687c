"""A stateless A* core. It knows nothing about physics: the caller supplies successors,
a goal test and a heuristic. Heap entries are ``(f, h, counter, node)`` so nodes are never
compared (as in networkx's ``astar_path``); all search state lives in this call's locals.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Hashable, Iterable
from dataclasses import dataclass, field
from itertools import count
from typing import Generic, TypeVar

N = TypeVar("N", bound=Hashable)

FOUND = "found"
EXHAUSTED = "exhausted"  # every reachable node was expanded: proved unreachable
LIMIT = "limit"  # the expansion budget ran out: unknown


@dataclass(frozen=True)
class SearchOutcome(Generic[N]):
    """What one A* run ended with: its status, the path and its cost, and how many nodes it
    expanded."""

    status: str  # FOUND | EXHAUSTED | LIMIT
    path: list[N] = field(default_factory=list)
    cost: float = 0.0
    expanded: int = 0
    generated: int = 0
    time_ms: float = 0.0

    @property
    def found(self) -> bool:
        """Whether a path to the goal was found."""
        return self.status == FOUND


def astar(
    start: N,
    is_goal: Callable[[N], bool],
    successors: Callable[[N], Iterable[tuple[N, float]]],
    heuristic: Callable[[N], float],
    max_expansions: int | None = None,
) -> SearchOutcome[N]:
    """Shortest path from ``start`` to any node satisfying ``is_goal``.

    The heuristic must be consistent (Euclidean distance with Euclidean step costs is), so a
    node is final once popped. With ``max_expansions`` the search stops with status
    ``LIMIT`` instead of claiming that no path exists.
    """
    t0 = time.perf_counter()
    push, pop = heapq.heappush, heapq.heappop
    tie = count()
    h0 = heuristic(start)
    heap: list[tuple[float, float, int, N]] = [(h0, h0, next(tie), start)]
    best: dict[N, float] = {start: 0.0}
    parent: dict[N, N | None] = {start: None}
    closed: set[N] = set()
    expanded = generated = 0
    while heap:
        _, _, _, node = pop(heap)
        if node in closed:
            continue
        if is_goal(node):
            path = [node]
            while (prev := parent[path[-1]]) is not None:
                path.append(prev)
            path.reverse()
            return SearchOutcome(
                FOUND, path, best[node], expanded, generated, (time.perf_counter() - t0) * 1e3
            )
        if max_expansions is not None and expanded >= max_expansions:
            return SearchOutcome(LIMIT, [], 0.0, expanded, generated, (time.perf_counter() - t0) * 1e3)
        closed.add(node)
        expanded += 1
        g = best[node]
        for nxt, step in successors(node):
            generated += 1
            ng = g + step
            if ng < best.get(nxt, float("inf")):
                best[nxt] = ng
                parent[nxt] = node
                h = heuristic(nxt)
                push(heap, (ng + h, h, next(tie), nxt))
    return SearchOutcome(EXHAUSTED, [], 0.0, expanded, generated, (time.perf_counter() - t0) * 1e3)


def grid_astar(
    start: tuple[int, int],
    goal: tuple[int, int],
    width: int,
    moves_at: Callable[[int, int], Iterable[tuple[int, int, float]]],
    max_expansions: int | None = None,
) -> SearchOutcome[tuple[int, int]]:
    """:func:`astar` on grid cells with the Euclidean heuristic to ``goal``: the same heap
    entries pushed in the same order (so the same path, cost and counts), with cells keyed
    as ``y * width + x`` and ``moves_at(x, y)`` giving the ``(dx, dy, cost)`` moves from a
    cell. Plain A*'s explanations run it: tuples and a goal-test call per node were most of
    their cost (issue 13)."""
    t0 = time.perf_counter()
    push, pop = heapq.heappush, heapq.heappop
    hypot = math.hypot
    tie = count()
    tx, ty = goal
    sx, sy = start
    k0 = sy * width + sx
    h0 = hypot(sx - tx, sy - ty)
    heap: list[tuple[float, float, int, int]] = [(h0, h0, next(tie), k0)]
    best: dict[int, float] = {k0: 0.0}
    parent: dict[int, int] = {k0: -1}
    closed: set[int] = set()
    goal_key = ty * width + tx
    expanded = generated = 0
    inf = float("inf")
    while heap:
        _, _, _, k = pop(heap)
        if k in closed:
            continue
        if k == goal_key:
            keys = [k]
            while (prev := parent[keys[-1]]) != -1:
                keys.append(prev)
            keys.reverse()
            path = [(q % width, q // width) for q in keys]
            return SearchOutcome(FOUND, path, best[k], expanded, generated, (time.perf_counter() - t0) * 1e3)
        if max_expansions is not None and expanded >= max_expansions:
            return SearchOutcome(LIMIT, [], 0.0, expanded, generated, (time.perf_counter() - t0) * 1e3)
        closed.add(k)
        expanded += 1
        g = best[k]
        y, x = divmod(k, width)
        for dx, dy, step in moves_at(x, y):
            generated += 1
            ng = g + step
            nk = k + dy * width + dx
            if ng < best.get(nk, inf):
                best[nk] = ng
                parent[nk] = k
                h = hypot(x + dx - tx, y + dy - ty)
                push(heap, (ng + h, h, next(tie), nk))
    return SearchOutcome(EXHAUSTED, [], 0.0, expanded, generated, (time.perf_counter() - t0) * 1e3)
