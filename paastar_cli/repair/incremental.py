"""The incremental re-check: the ground graph of an edited level from the original's, with
only the take-offs an edit can affect rebuilt.

The edges out of a take-off ``o`` (:mod:`paastar_cli.search.jumpgraph`) come from its walk
steps and air times, and an air time from ``o`` reads the collision grids only at the
states it visits and the candidates one move from them. The batch builder records the box
holding every relative state it visited and every landing (``GroundGraph.extent``); grown
by :data:`MARGIN` search cells it holds everything any take-off reads. So a take-off whose
box, placed at ``o``, contains no cell where an edit changed a collision grid (``valid``,
``ground``, ``hazard``, one-way, ladder or spring grids, or the edited tiles themselves)
reads exactly what it read before and keeps exactly its edges. Those edges are copied; the
other take-offs (and every new ground position) are rebuilt with the same builder, and the
whole-level check then runs on the merged graph as it would on a fresh one.

Where that reasoning does not hold, :meth:`BaseGraph.engine` returns None and the caller
re-checks the level whole: a chain without a batch form (the scalar builder records no
box), a map that wraps (its take-offs are folded onto one copy), and an edit that changes
which filters or moves apply (the first one-way tile or hazard of a level).
``tests/repair/test_incremental.py`` holds the merged graph and the check on it to a full
re-check on random edits.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis.engines import GraphEngine, Target, as_cell, flat
from ..body import BodyGrid
from ..goals import Region
from ..search import jumpgraph
from ..search.problem import Problem
from ..search.regions import fine_flats

# Search cells added around the recorded box: a candidate is one move (one cell) from a
# visited state, and the exact sweep's "near" sets hold cells within one cell of the box.
MARGIN = 2

# The collision grids a filter may read (paastar_cli/body.py); a change in any of them at a
# cell makes that cell "changed".
GRIDS = ("valid", "ground", "hazard", "one_way_below", "clear", "hazard_cells", "one_way_cells", "climb", "hang", "spring_below")


def changed_cells(a: BodyGrid, b: BodyGrid) -> np.ndarray:
    """Where any collision grid of ``a`` and ``b`` differs (a boolean mask)."""
    out = np.zeros(a.valid.shape, dtype=bool)
    for name in GRIDS:
        out |= np.asarray(getattr(a, name)) != np.asarray(getattr(b, name))
    return out


def affected(changed: np.ndarray, extent: tuple[int, int, int, int], margin: int = MARGIN) -> np.ndarray:
    """The take-off positions ``o`` whose box ``o + extent`` (grown by ``margin``) holds a
    changed cell: ``o.x`` in ``[c.x - x_max - m, c.x - x_min + m]``, likewise for y."""
    x_min, x_max, y_min, y_max = extent
    h, w = changed.shape
    out = np.zeros_like(changed)
    ys, xs = np.nonzero(changed)
    if not len(xs):
        return out
    # A rectangle per changed cell; the changed cells of a few tile edits are few.
    diff = np.zeros((h + 1, w + 1), dtype=np.int32)
    for y, x in zip(ys.tolist(), xs.tolist(), strict=True):
        x0, x1 = max(0, x - x_max - margin), min(w - 1, x - x_min + margin)
        y0, y1 = max(0, y - y_max - margin), min(h - 1, y - y_min + margin)
        if x0 > x1 or y0 > y1:
            continue
        diff[y0, x0] += 1
        diff[y0, x1 + 1] -= 1
        diff[y1 + 1, x0] -= 1
        diff[y1 + 1, x1 + 1] += 1
    return diff.cumsum(0).cumsum(1)[:h, :w] > 0


class PrebuiltGraphEngine(GraphEngine):
    """The fast engine on a ground graph built elsewhere (the merged one)."""

    def __init__(self, problem: Problem, graph: jumpgraph.GroundGraph) -> None:
        self.problem = problem
        self.graph = graph
        self.adj = graph.adjacency()
        self._radj = None
        self.ground = set(graph.nodes.tolist())
        self._paths = {}


def _watch_flats(problem: Problem, watch: Sequence[Target]) -> list[int]:
    cells: list[int] = []
    for t in watch:
        c = as_cell(t)
        if c is not None:
            cells.append(flat(problem, c))
        else:
            assert isinstance(t, Region)
            cells.extend(fine_flats(problem, t).tolist())
    return sorted(set(cells))


def _signature(problem: Problem) -> tuple:
    """What decides which filters and moves run (``Filter.applies`` reads the grids)."""
    return (problem.moves, tuple(tuple(type(f) for f in chain) for chain in problem.live_filters))


class BaseGraph:
    """The original level's ground graph, kept to rebuild edited levels' incrementally.

    ``watch``: the mid-air cells (the goal) the graph tracks, as the check's engine does.
    Built on first use (the first re-check), so a search that never re-checks pays nothing.
    """

    def __init__(self, problem: Problem, watch: Sequence[Target], graph: jumpgraph.GroundGraph | None = None) -> None:
        self.problem = problem
        self.watch = watch
        # A graph the caller built (the check's) is used when it watches the same cells.
        # (Another engine's graph, a stepped profile's, is not the ground graph: not used.)
        if graph is not None and (
            not isinstance(graph, jumpgraph.GroundGraph) or sorted(graph.watched) != _watch_flats(problem, watch)
        ):
            graph = None
        self._graph: jumpgraph.GroundGraph | None = graph
        self.usable = type(problem) is Problem and jumpgraph.batchable(problem)
        self.rebuilt = 0  # take-offs rebuilt over every incremental re-check
        self.copied = 0  # take-offs whose edges were copied

    @property
    def graph(self) -> jumpgraph.GroundGraph:
        if self._graph is None:
            self._graph = jumpgraph.build(self.problem, _watch_flats(self.problem, self.watch))
            if self._graph.extent is None:
                self.usable = False
        return self._graph

    def merged(self, edited: Problem) -> jumpgraph.GroundGraph | None:
        """The ground graph of ``edited`` (the same level with some tiles changed, same
        settings), or None when it cannot be built incrementally."""
        if not self.usable or type(edited) is not Problem or edited.body.valid.shape != self.problem.body.valid.shape:
            return None
        if _signature(edited) != _signature(self.problem):
            return None
        base = self.graph
        if not self.usable or base.extent is None:
            return None
        changed = changed_cells(self.problem.body, edited.body)
        hit = affected(changed, base.extent)
        mask = hit & edited.body.ground
        watch = _watch_flats(edited, self.watch)
        # The builder (and the exact filter's index) start air times only from the masked
        # take-offs, the mechanism a wrapped map uses for its middle copy.
        edited.take_off_mask = mask  # type: ignore[attr-defined]
        edited.ctx.take_off_mask = mask  # type: ignore[attr-defined]
        try:
            part = jumpgraph.build_batch(edited, watch)
        finally:
            del edited.take_off_mask  # type: ignore[attr-defined]
            del edited.ctx.take_off_mask  # type: ignore[attr-defined]
            exact = edited.caches.exact
            if exact is not None:  # its index was built for the masked take-offs only
                exact.index.clear()
        hit_flat = hit.ravel()
        keep = ~hit_flat[base.src] if len(base.src) else np.zeros(0, dtype=bool)
        src = np.concatenate([base.src[keep], part.src])
        dst = np.concatenate([base.dst[keep], part.dst])
        if len(src):
            pairs = np.unique(np.stack([src, dst], axis=1), axis=0)
            src, dst = pairs[:, 0].copy(), pairs[:, 1].copy()
        watched: dict[int, set[int]] = {}
        for c in watch:
            old = {o for o in base.watched.get(c, ()) if not hit_flat[o]}
            watched[c] = old | part.watched.get(c, set())
        nodes = np.flatnonzero(edited.body.ground.ravel())
        self.rebuilt += int(mask.sum())
        self.copied += int(len(nodes) - mask.sum())
        return jumpgraph.GroundGraph(
            width=base.width, height=base.height, nodes=nodes, src=src, dst=dst, watched=watched,
            build_ms=part.build_ms, builder="incremental", relative_states=part.relative_states,
            extent=None,
        )

    def engine(self, edited: Problem) -> GraphEngine | None:
        """The fast engine for ``edited`` on the merged graph, or None (re-check whole)."""
        graph = self.merged(edited)
        return None if graph is None else PrebuiltGraphEngine(edited, graph)
