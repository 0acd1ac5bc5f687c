"""Shared checks for the move tests: a problem with the moves, PAA*'s verdict, and the
fast engine held to PAA*'s answers and the batch graph builder to the scalar one."""

from __future__ import annotations

from helpers import level_of

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import EXACT, PAPER
from paastar_cli.search.moves import Moves, make_problem

CHAINS = {"paper": PAPER, "exact": EXACT}


def problem(text, H=1.5, D=3.0, moves=None, trajectory="exact", **kw):
    return make_problem(level_of(text), PhysicsProfile.from_jump(H, D), chains=CHAINS[trajectory], moves=moves or Moves(), **kw)


def reaches(p, start=None, goal=None) -> bool:
    level = p.level
    r = p.paastar(start or level.spawn, goal or level.goal)
    assert r.status in ("found", "unreachable"), r.status
    return r.found


def graph_agrees(p) -> int:
    """The graph the fast engine builds (batch when every filter has a batch form) and the
    scalar one have the same edges, and graph reachability from every
    ground position equals PAA*'s verdict to every other; returns the reachable pairs."""
    batch, scalar = jumpgraph.build(p), jumpgraph.build_scalar(p)
    assert batch.edge_set() == scalar.edge_set()
    adj = batch.adjacency()
    w = p.ctx.width
    coarse = sorted({p.to_coarse((int(n) % w, int(n) // w)) for n in batch.nodes.tolist()})
    coarse = [c for c in coarse if p.coarse_body.ground[c[1], c[0]]]
    pairs = 0
    for a in coarse:
        fa = p.to_fine(a)
        reach = jumpgraph.reach_from(adj, {fa[1] * w + fa[0]})
        for b in coarse:
            fb = p.to_fine(b)
            fast = (fb[1] * w + fb[0]) in reach
            assert fast == p.paastar(a, b).found, (a, b, fast)
            pairs += fast
    return pairs
