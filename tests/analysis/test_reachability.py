"""The ledge relation as groups and a DAG (analysis/reachability.py) stands for exactly the
pairs a breadth-first search per ledge finds, on random graphs and on the ground graph."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from paastar_cli.analysis.engines import GraphEngine, flat
from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.analysis.platforms import find_platforms
from paastar_cli.analysis.reachability import from_graph, from_pairs
from paastar_cli.levels.generate import generate
from paastar_cli.physics import resolve_profile
from paastar_cli.search import jumpgraph
from paastar_cli.search.problem import Problem


def _bfs_pairs(n: int, adj: dict[int, list[int]], ledges: list[int]) -> set:
    out = set()
    for a in ledges:
        seen = jumpgraph.reach_from(adj, [a])
        out |= {(a, b) for b in ledges if b != a and b in seen}
    return out


def _closure(rel) -> set:
    """The pairs the groups and the reduced edges stand for, closed by a plain search."""
    succ: dict[int, list[int]] = {}
    for i, j in rel.edges:
        succ.setdefault(i, []).append(j)
    out = set()
    for g, members in enumerate(rel.groups):
        seen = jumpgraph.reach_from(succ, [g])
        targets = [rel.ledges[i] for h in seen for i in rel.groups[h]]
        out |= {(rel.ledges[a], b) for a in members for b in targets if b != rel.ledges[a]}
    return out


graphs = st.integers(2, 18).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=3 * n),
        st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True),
    )
)


@settings(max_examples=200, deadline=None)
@given(graphs)
def test_groups_and_edges_stand_for_the_bfs_pairs(case) -> None:
    n, edges, ledges = case
    adj: dict[int, list[int]] = {i: [] for i in range(n)}
    for a, b in edges:
        adj[a].append(b)
    cells = [(i, 0) for i in ledges]
    rel = from_graph(cells, adj, lambda c: c[0], lambda c: [c[0]])
    want = {((a, 0), (b, 0)) for a, b in _bfs_pairs(n, adj, ledges)}
    assert set(rel.pairs()) == want
    assert len(list(rel.pairs())) == len(want) == rel.pair_count
    assert _closure(rel) == want
    # Groups are in topological order, and the edges are a transitive reduction: none of
    # them can go without changing the closure.
    assert all(i < j for i, j in rel.edges)
    for k in range(len(rel.edges)):
        fewer = rel.edges[:k] + rel.edges[k + 1 :]
        succ: dict[int, list[int]] = {}
        for i, j in fewer:
            succ.setdefault(i, []).append(j)
        i, j = rel.edges[k]
        assert j not in jumpgraph.reach_from(succ, [i])
    # Built from its own pairs, the record is the same relation.
    again = from_pairs(cells, want)
    assert set(again.pairs()) == want and len(again.groups) == len(rel.groups)
    # Some other ledge reaches ledge b exactly when some pair ends at b.
    ends = {b for _, b in want}
    assert rel.reached_by_others() == [c in ends for c in cells]


def test_the_fast_engine_condensation_gives_the_per_ledge_search_pairs() -> None:
    """Against the engine's simple answer, a breadth-first search from every ledge over the
    same ground graph, on generated levels where many ledges reach many (non-trivial rate)."""
    reachable = total = 0
    for seed in range(4):
        level = generate(60, 24, seed=seed)
        problem = Problem(level, resolve_profile())
        eng = GraphEngine(problem, [])
        ledges = [c for p in find_platforms(problem.coarse_body) for c in p.ledges]
        rel = eng.ledge_reachability(ledges, None)
        flats = {c: flat(problem, c) for c in ledges}
        want = set()
        for a in ledges:
            seen = jumpgraph.reach_from(eng.adj, eng.sources(a)[0])
            want |= {(a, b) for b in ledges if b != a and flats[b] in seen}
        assert set(rel.pairs()) == want, seed
        reachable += len(want)
        total += len(ledges) * (len(ledges) - 1)
        # platforms reached by another platform: the same per-platform search
        plats = find_platforms(problem.coarse_body)
        by = eng.reached_by_others(plats, rel)
        for p in plats:
            others = [q for q in plats if q is not p]
            hit = any(
                flat(problem, (p.x0, p.y)) in jumpgraph.reach_from(eng.adj, eng.sources((q.x0, q.y))[0]) for q in others
            )
            assert by[p] == hit
    assert reachable > total // 10  # far from empty: the comparison has teeth


def test_report_pairs_match_the_pairwise_engine_on_a_generated_level() -> None:
    level = generate(30, 12, seed=5)
    fast = check_level(Problem(level, resolve_profile()), None, None, engine="fast", explain=False)
    slow = check_level(Problem(level, resolve_profile()), None, None, engine="pairwise", explain=False)
    assert fast.reachable_pairs and sorted(fast.reachable_pairs) == sorted(slow.reachable_pairs)
    assert fast.reachability is not None and slow.reachability is not None
    assert fast.reachability.pair_count == slow.reachability.pair_count
    assert sorted(map(sorted, fast.reachability.groups)) == sorted(map(sorted, slow.reachability.groups))
