"""The generic A* core on small explicit graphs: it knows nothing about levels or physics."""

from __future__ import annotations

import math

import pytest

from paastar_cli.search import astar as core

# A weighted digraph where the greedy first edge (A -> B, cost 1) is not on the shortest
# path A -> C -> D -> E (cost 4); A -> B -> E costs 6.
GRAPH = {
    "A": [("B", 1.0), ("C", 2.0)],
    "B": [("E", 5.0)],
    "C": [("D", 1.0)],
    "D": [("E", 1.0)],
    "E": [],
    "F": [("A", 1.0)],  # not reachable from A
}


def succ(node):
    return GRAPH[node]


def zero(_node):
    return 0.0


@pytest.mark.parametrize(
    "heuristic",
    [zero, {"A": 3.0, "B": 4.0, "C": 2.0, "D": 1.0, "E": 0.0, "F": 0.0}.get],
    ids=["dijkstra", "consistent"],
)
def test_shortest_path(heuristic):
    out = core.astar("A", lambda n: n == "E", succ, heuristic)
    assert out.status == core.FOUND and out.found
    assert out.path == ["A", "C", "D", "E"]
    assert out.cost == 4.0


def test_start_is_goal():
    out = core.astar("A", lambda n: n == "A", succ, zero)
    assert (out.status, out.path, out.cost, out.expanded) == (core.FOUND, ["A"], 0.0, 0)


def test_unreachable_goal_exhausts_exactly_the_reachable_nodes():
    out = core.astar("A", lambda n: n == "F", succ, zero)
    assert out.status == core.EXHAUSTED and not out.found
    assert out.path == [] and out.expanded == 5  # A, B, C, D, E


def test_the_limit_is_reported_as_limit_never_as_exhausted():
    for limit in range(0, 5):
        out = core.astar("A", lambda n: n == "F", succ, zero, max_expansions=limit)
        assert out.status == core.LIMIT, limit
        assert out.expanded == limit and out.path == []
    # A budget that lets the whole reachable graph be expanded proves unreachability.
    out = core.astar("A", lambda n: n == "F", succ, zero, max_expansions=5)
    assert out.status == core.EXHAUSTED


def test_goal_found_within_the_budget():
    out = core.astar("A", lambda n: n == "E", succ, zero, max_expansions=4)
    assert out.status == core.FOUND and out.cost == 4.0
    out = core.astar("A", lambda n: n == "E", succ, zero, max_expansions=2)
    assert out.status == core.LIMIT


def grid_successors(walls, size):
    def succ(node):
        x, y = node
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                n = (x + dx, y + dy)
                if (dx or dy) and 0 <= n[0] < size and 0 <= n[1] < size and n not in walls:
                    yield n, math.hypot(dx, dy)

    return succ


def test_grid_with_euclidean_heuristic_matches_dijkstra():
    walls = {(2, y) for y in range(0, 5)} | {(4, y) for y in range(1, 6)}
    succ = grid_successors(walls, 6)
    goal = (5, 0)
    h = lambda n: math.hypot(n[0] - goal[0], n[1] - goal[1])  # noqa: E731
    a = core.astar((0, 0), lambda n: n == goal, succ, h)
    d = core.astar((0, 0), lambda n: n == goal, succ, zero)
    assert a.found and d.found
    assert a.cost == pytest.approx(d.cost)
    assert a.expanded <= d.expanded
    # The path is connected, uses only successor edges and its cost is their sum.
    total = 0.0
    for u, v in zip(a.path, a.path[1:], strict=False):
        step = dict(succ(u))
        assert v in step
        total += step[v]
    assert total == pytest.approx(a.cost)
    assert a.path[0] == (0, 0) and a.path[-1] == goal


class Opaque:
    """A hashable node type with no ordering: the heap must never compare nodes."""

    def __init__(self, name):
        self.name = name

    def __hash__(self):
        return hash(self.name)

    def __eq__(self, other):
        return isinstance(other, Opaque) and other.name == self.name


def test_nodes_are_never_compared():
    a, b, c, d = (Opaque(n) for n in "abcd")
    edges = {a: [(b, 1.0), (c, 1.0)], b: [(d, 1.0)], c: [(d, 1.0)], d: []}
    out = core.astar(a, lambda n: n == d, lambda n: edges[n], zero)
    assert out.found and out.cost == 2.0 and len(out.path) == 3


def test_a_cheaper_route_found_later_replaces_the_first():
    # B is first reached at cost 10, then at cost 2 via C; the path must use the cheaper one.
    edges = {"A": [("B", 10.0), ("C", 1.0)], "C": [("B", 1.0)], "B": [("G", 1.0)], "G": []}
    out = core.astar("A", lambda n: n == "G", lambda n: edges[n], zero)
    assert out.path == ["A", "C", "B", "G"] and out.cost == 3.0
