"""The ground graph: which ground positions reach which in one walk step or one air time.

Every PAA* path alternates grounded states and air times, and an air state hangs off its
take-off cell: from a grounded state at ``o`` the air states reachable before landing depend
on ``o`` alone. So reachability between ground positions in PAA*'s state space equals
reachability in a graph whose edges are "``o`` walks to ``c``" and "an air time from ``o``
lands on ``c``" — built once, from the same filter chains, then queried with plain graph
search for all pairs, soft-locks and strongly connected components.

Two builders give the same edges (a test holds them to it):

* :func:`build_scalar` runs the scalar chain per take-off cell (a breadth-first search over
  its air states). Every filter works here.
* :func:`build_batch` uses translation invariance: a jump is the same shape wherever it
  starts, so it walks the tree of air states *relative to take-off* once and carries, for
  every relative state, the array of take-off cells for which it is reachable. Filters that
  read no grid (``grid_free``) run once per relative state; the others decide for all
  take-off cells at once with a ``batch`` method. A chain with a filter that has neither
  falls back to the scalar builder.
"""

from __future__ import annotations

import heapq
import math
import time
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from .filters import NoBatch, Reject
from .problem import Problem
from .state import FALLING, GROUNDED, JUMPING, State


@dataclass
class GroundGraph:
    """Edges between ground positions, as flat indices ``y * width + x`` of the search grid
    (fine cells when ``--factor`` > 1). ``watched`` maps each watched (mid-air) cell to the
    take-off cells whose air time passes through it."""

    width: int
    height: int
    nodes: np.ndarray  # flat indices of ground positions, sorted
    src: np.ndarray
    dst: np.ndarray
    watched: dict[int, set[int]] = field(default_factory=dict)
    build_ms: float = 0.0
    builder: str = ""
    relative_states: int = 0  # batch builder: relative air states visited
    # Batch builder: the box ``(x_min, x_max, y_min, y_max)`` (search cells, relative to
    # take-off) holding every relative air state visited and every landing. A take-off's
    # air times read the grid only within it grown by one move: the repair's incremental
    # re-check (paastar_cli/repair/incremental.py) rebuilds only the take-offs whose box
    # meets an edit.
    extent: tuple[int, int, int, int] | None = None

    def adjacency(self) -> dict[int, list[int]]:
        """Node -> the nodes its edges lead to."""
        adj: dict[int, list[int]] = {int(n): [] for n in self.nodes.tolist()}
        for s, d in zip(self.src.tolist(), self.dst.tolist(), strict=False):
            adj[s].append(d)
        return adj

    def reverse_adjacency(self) -> dict[int, list[int]]:
        """Node -> the nodes with an edge into it."""
        radj: dict[int, list[int]] = {int(n): [] for n in self.nodes.tolist()}
        for s, d in zip(self.src.tolist(), self.dst.tolist(), strict=False):
            radj[d].append(s)
        return radj

    def edge_set(self) -> set[tuple[int, int]]:
        """Every edge as a ``(source, destination)`` pair of flat cell indices."""
        return set(zip(self.src.tolist(), self.dst.tolist(), strict=False))


def take_offs(problem: Problem) -> np.ndarray:
    """Flat indices of the ground positions the graph starts air times from: every one, or on
    a map that wraps only those of the middle copy (``WrappedProblem.take_off_mask``: every
    landing is folded there, so the other copies' nodes could never be reached)."""
    mask = getattr(problem, "take_off_mask", None)
    return np.flatnonzero((problem.body.ground if mask is None else mask).ravel())


def reach_from(adj: dict[int, list[int]], sources: Iterable[int]) -> set[int]:
    """Every node reachable from ``sources`` (included) in the graph ``adj`` (breadth-first)."""
    seen = set(sources)
    todo = deque(seen)
    while todo:
        n = todo.popleft()
        for m in adj.get(n, ()):
            if m not in seen:
                seen.add(m)
                todo.append(m)
    return seen


def _edges(pairs: set[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    if not pairs:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    arr = np.array(sorted(pairs), dtype=np.int64)
    return arr[:, 0].copy(), arr[:, 1].copy()


def air_time(problem: Problem, start: State, watch: frozenset[int] | set[int] = frozenset()) -> tuple[set[int], set[int], int]:
    """Breadth-first search over the air states that follow ``start`` (grounded or not)
    until each lands. Returns the landing cells and the watched cells passed (both flat)
    and how many air states were visited."""
    w = problem.ctx.width
    landings: set[int] = set()
    passed: set[int] = set()
    if start.mode != GROUNDED and start.y * w + start.x in watch:
        passed.add(start.y * w + start.x)
    seen = {start}
    todo = deque([start])
    while todo:
        s = todo.popleft()
        for nxt, _ in problem.successors(s):
            if nxt.mode == GROUNDED:
                landings.add(nxt.y * w + nxt.x)
            elif nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
                c = nxt.y * w + nxt.x
                if c in watch:
                    passed.add(c)
    return landings, passed, len(seen) - 1


class Segments:
    """Air times cut where a new one starts in mid-air (an air jump, a wall kick or slide, a
    spring's bounce, a drop through a platform: an air state whose take-off differs from
    its parent's). What follows such a *root* state depends on that state alone, not on
    the ground cell the agent first left, so each root's segment is searched once and
    shared by every take-off that reaches it (:meth:`landings`): the same landings as one
    search per take-off over all its air states, without searching a double jump's second
    arc again for every take-off cell."""

    def __init__(self, problem: Problem, watch: set[int]) -> None:
        self.problem = problem
        self.watch = watch
        self.w = problem.ctx.width
        self.memo: dict[State, tuple[set[int], set[State], set[int]]] = {}

    def segment(self, root: State) -> tuple[set[int], set[State], set[int]]:
        """The landings, child roots and watched cells of the air states that follow
        ``root`` with its own take-off (breadth-first, memoised)."""
        got = self.memo.get(root)
        if got is not None:
            return got
        w, watch = self.w, self.watch
        origin = (root.gx, root.gy) if root.mode != GROUNDED else (root.x, root.y)
        landings: set[int] = set()
        children: set[State] = set()
        passed: set[int] = set()
        if root.mode != GROUNDED and root.y * w + root.x in watch:
            passed.add(root.y * w + root.x)
        seen = {root}
        todo = deque([root])
        successors = self.problem.successors
        while todo:
            s = todo.popleft()
            for nxt, _ in successors(s):
                if nxt.mode == GROUNDED:
                    landings.add(nxt.y * w + nxt.x)
                elif (nxt.gx, nxt.gy) != origin:
                    children.add(nxt)
                elif nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
                    c = nxt.y * w + nxt.x
                    if c in watch:
                        passed.add(c)
        got = (landings, children, passed)
        self.memo[root] = got
        return got

    def landings(self, start: State) -> tuple[set[int], set[int]]:
        """Every landing and watched cell of the air time(s) that follow ``start``."""
        landings, children, passed = self.segment(start)
        landings, passed = set(landings), set(passed)
        seen = set(children)
        todo = deque(children)
        while todo:
            more, kids, cells = self.segment(todo.popleft())
            landings |= more
            passed |= cells
            for k in kids:
                if k not in seen:
                    seen.add(k)
                    todo.append(k)
        return landings, passed


def build_scalar(problem: Problem, watch: Iterable[int] = ()) -> GroundGraph:
    """One search per take-off cell, through the scalar filter chains (air times that start
    in mid-air searched once each: :class:`Segments`)."""
    t0 = time.perf_counter()
    ctx = problem.ctx
    w = ctx.width
    ground = take_offs(problem)
    watch_set = {int(c) for c in watch}
    pairs: set[tuple[int, int]] = set()
    watched: dict[int, set[int]] = {c: set() for c in watch_set}
    segments = Segments(problem, watch_set)
    for o in ground.tolist():
        y, x = divmod(o, w)
        landings, passed = segments.landings(State(x, y, GROUNDED, x, y, 0.0))
        pairs.update((o, d) for d in landings)
        for c in passed:
            watched[c].add(o)
    src, dst = _edges(pairs)
    return GroundGraph(
        width=w, height=ctx.height, nodes=ground, src=src, dst=dst, watched=watched,
        build_ms=(time.perf_counter() - t0) * 1e3, builder="scalar",
    )


class BatchGrid:
    """The collision grids flattened with a margin of blocked cells, so a look-up at an
    offset from many take-off cells is one fancy-indexing operation with no bounds checks.
    Take-off cells are flat indices into the padded grid. Besides ``valid`` and ``ground``
    it holds the body grids of the other tile classes (``hazard``, ``one_way_below`` and
    ``clear``, see :class:`paastar_cli.body.BodyGrid`); the margin is False in all of them,
    as the scalar ``ctx.is_*`` look-ups are outside the grid."""

    def __init__(self, problem: Problem) -> None:
        ctx = problem.ctx
        self.ctx = ctx
        self.physics = ctx.physics
        self.jump_v0y = ctx.jump_v0y
        h, w = ctx.height, ctx.width
        self.pad_x = w + 2
        self.pad_y = h + int(math.ceil(ctx.physics.jump_height)) + 2
        self.pw = w + 2 * self.pad_x
        ph = h + 2 * self.pad_y
        body = problem.body

        def padded(a: np.ndarray) -> np.ndarray:
            out = np.zeros((ph, self.pw), dtype=bool)
            out[self.pad_y : self.pad_y + h, self.pad_x : self.pad_x + w] = a
            return out.ravel()

        self.valid = padded(body.valid)
        self.ground = padded(body.ground)
        self.hazard = padded(body.hazard)
        self.one_way_below = padded(body.one_way_below)
        self.clear = padded(body.clear) if ctx.has_hazard else self.valid
        self.w = w

    def to_padded(self, flat: np.ndarray) -> np.ndarray:
        """Flat cell indices of the level -> indices into the padded arrays."""
        y, x = np.divmod(flat, self.w)
        return (y + self.pad_y) * self.pw + x + self.pad_x

    def to_flat(self, padded: np.ndarray) -> np.ndarray:
        """Indices into the padded arrays -> flat cell indices of the level."""
        y, x = np.divmod(padded, self.pw)
        return (y - self.pad_y) * self.w + (x - self.pad_x)

    def valid_at(self, origins: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """For each origin, whether the body fits at the offset ``(dx, dy)`` from it."""
        return self.valid[origins + (dy * self.pw + dx)]

    def ground_at(self, origins: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """For each origin, whether the offset ``(dx, dy)`` from it is ground."""
        return self.ground[origins + (dy * self.pw + dx)]

    def hazard_at(self, origins: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """For each origin, whether the body touches a hazard at the offset ``(dx, dy)``."""
        return self.hazard[origins + (dy * self.pw + dx)]

    def clear_at(self, origins: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """For each origin, whether the offset ``(dx, dy)`` is free of solid tiles."""
        return self.clear[origins + (dy * self.pw + dx)]

    def one_way_below_at(self, origins: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """For each origin, whether a one-way platform is under the body at ``(dx, dy)``."""
        return self.one_way_below[origins + (dy * self.pw + dx)]

    def all_valid(self, origins: np.ndarray, cells) -> np.ndarray:
        """For each origin, whether the body fits at every offset of ``cells``."""
        ok = np.ones(len(origins), dtype=bool)
        for dx, dy in cells:
            ok &= self.valid[origins + (dy * self.pw + dx)]
        return ok

    def all_clear(self, origins: np.ndarray, cells) -> np.ndarray:
        """Per take-off cell, whether every cell on ``cells`` is clear (fits, no hazard)."""
        ok = np.ones(len(origins), dtype=bool)
        for dx, dy in cells:
            ok &= self.clear[origins + (dy * self.pw + dx)]
        return ok

    def first_blocked(self, origins: np.ndarray, cells) -> np.ndarray:
        """Per take-off cell, the index of the first cell on ``cells`` that an air path may
        not pass (not clear: solid or a hazard), or -1."""
        first = np.full(len(origins), -1, dtype=np.int64)
        for i, (dx, dy) in enumerate(cells):
            blocked = (first < 0) & ~self.clear[origins + (dy * self.pw + dx)]
            first[blocked] = i
        return first


def _run_batch(problem: Problem, grid: BatchGrid, state: State, cand: State, origins: np.ndarray):
    branches = [(cand, origins)]
    for f in problem.live_filters[state.mode]:
        out: list[tuple[State, np.ndarray]] = []
        for c, org in branches:
            if not len(org):
                continue
            if f.grid_free:
                r = f.check(state, c, grid.ctx)
                if not isinstance(r, Reject):
                    out.append((r, org))
            else:
                out.extend(f.batch(state, c, grid, org))
        branches = out
    return [(c, org) for c, org in branches if len(org)]


def build_batch(problem: Problem, watch: Iterable[int] = ()) -> GroundGraph:
    """All take-off cells at once, walking the air states relative to take-off."""
    t0 = time.perf_counter()
    grid = BatchGrid(problem)
    ctx = problem.ctx
    ground_flat = take_offs(problem)
    watch_flat = sorted(int(c) for c in watch)
    watch_padded = grid.to_padded(np.array(watch_flat, dtype=np.int64)) if watch_flat else None
    # watched cells as a mask of the padded grid: one look-up per origin (np.isin sorts)
    watch_mask = None
    if watch_padded is not None:
        watch_mask = np.zeros(len(grid.valid), dtype=bool)
        watch_mask[watch_padded] = True
    watched: dict[int, set[int]] = {c: set() for c in watch_flat}

    src_parts: list[np.ndarray] = []
    dst_parts: list[np.ndarray] = []
    pw = grid.pw

    root = State(0, 0, GROUNDED, 0, 0, 0.0)
    root_origins = grid.to_padded(ground_flat)  # sorted: flat order is padded order
    pending: dict[State, list[np.ndarray]] = {root: [root_origins]}
    # Air states only move forward in time: rising states by rise, then falling states by
    # depth. Processing in that order means every parent is done before its children.
    heap: list[tuple[int, int, int, State]] = [(-1, 0, 0, root)]
    tie = 0
    visited = 0
    x_min = x_max = y_min = y_max = 0
    while heap:
        _, _, _, rel = heapq.heappop(heap)
        parts = pending.pop(rel)
        # One parent's origins are a subset of the root's sorted unique array: sorted and
        # unique already. Several: their union, marked in a mask over the root's take-offs
        # (np.unique's hashing cost more than the rest of the walk, issue 13).
        if len(parts) == 1:
            origins = parts[0]
        else:
            mark = np.zeros(len(root_origins), dtype=bool)
            for part in parts:
                mark[np.searchsorted(root_origins, part)] = True
            origins = root_origins[mark]
        visited += 1
        x_min, x_max = min(x_min, rel.x), max(x_max, rel.x)
        y_min, y_max = min(y_min, rel.y), max(y_max, rel.y)
        if watch_mask is not None and rel.mode != GROUNDED:
            hits = watch_mask[origins + (rel.y * pw + rel.x)]
            if hits.any():
                cells = grid.to_flat(origins[hits] + (rel.y * pw + rel.x)).tolist()
                for c, o in zip(cells, grid.to_flat(origins[hits]).tolist(), strict=False):
                    watched[c].add(o)
        x, y, mode, gx, gy, v0y, air, kick = rel
        for dx, dy, _, v in problem.moves[mode][(x > gx) - (x < gx) + 1]:
            cand = State(x + dx, y + dy, mode, gx, gy, v0y if v is None else v, air, kick)
            for nxt, org in _run_batch(problem, grid, rel, cand, origins):
                if nxt.mode == GROUNDED:
                    src_parts.append(org)
                    dst_parts.append(org + (nxt.y * pw + nxt.x))
                    x_min, x_max = min(x_min, nxt.x), max(x_max, nxt.x)
                    y_min, y_max = min(y_min, nxt.y), max(y_max, nxt.y)
                    continue
                if nxt in pending:
                    pending[nxt].append(org)
                else:
                    pending[nxt] = [org]
                    tie += 1
                    key = (0, -nxt.y) if nxt.mode == JUMPING else (1, nxt.y)
                    heapq.heappush(heap, (*key, tie, nxt))
    if src_parts:
        src = grid.to_flat(np.concatenate(src_parts))
        dst = grid.to_flat(np.concatenate(dst_parts))
        pairs = np.unique(np.stack([src, dst], axis=1), axis=0)
        src, dst = pairs[:, 0].copy(), pairs[:, 1].copy()
    else:
        src = dst = np.zeros(0, np.int64)
    return GroundGraph(
        width=ctx.width, height=ctx.height, nodes=ground_flat, src=src, dst=dst,
        watched=watched, build_ms=(time.perf_counter() - t0) * 1e3, builder="batch",
        relative_states=visited, extent=(x_min, x_max, y_min, y_max),
    )


def batchable(problem: Problem) -> bool:
    """Every filter of the problem's chains is grid-free or has a batch form, and no move
    starts an air time in the air (an air jump, a wall kick or slide: those air times start
    away from the graph's take-off cell, which the batch walk cannot express)."""
    if problem.launches:
        return False
    return all(
        f.grid_free or f.has_batch for chain in (*problem.chains.chains, problem.chains.post) for f in chain
    )


def build(problem: Problem, watch: Iterable[int] = ()) -> GroundGraph:
    """The batch builder when every filter supports it, else the scalar one."""
    if not batchable(problem):
        return build_scalar(problem, watch)
    return build_batch(problem, watch)


__all__ = ["NoBatch", "batchable", "GroundGraph", "air_time", "build", "build_batch", "build_scalar", "reach_from", "FALLING"]
