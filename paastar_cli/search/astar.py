"""A stateless A* core. It knows nothing about physics: the caller supplies successors,
a goal test and a heuristic. Heap entries are ``(f, h, counter, node)`` so nodes are never
compared (as in networkx's ``astar_path``); all search state lives in this call's locals.
"""

from __future__ import annotations

import heapq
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
