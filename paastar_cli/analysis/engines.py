"""Reachability engines for ``paastar check``: one protocol, two implementations.

Both answer the same questions about one :class:`~paastar_cli.search.problem.Problem`
(tests hold them to the same answers):

* :class:`GraphEngine` (``--engine fast``, the default): the ground graph of
  :mod:`paastar_cli.search.jumpgraph`, built once, then graph reachability. It is
  exhaustive, so its verdicts are never "unknown". It keeps no paths: :meth:`path` runs
  one PAA* search when a caller (``--verify``) asks for the path behind a verdict.
* :class:`PairwiseEngine` (``--engine pairwise``): the paper's protocol, one PAA* search per
  question. A search that hits ``--max-states`` answers "unknown". It keeps every path it
  found, so ``--verify`` replays those instead of searching again.

The engine answers questions; :mod:`paastar_cli.analysis.levelcheck` decides which to ask
and :mod:`paastar_cli.analysis.findings` turns the answers into findings.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

from ..goals import Region
from ..levels.model import Cell
from ..search import jumpgraph
from ..search.problem import DEFAULT_MAX_EXPANSIONS, PathResult, Problem
from ..search.regions import fine_flats, paastar_region
from .platforms import Platform
from .reachability import Condensation, LedgeReachability, from_graph, from_pairs

ENGINES = ("fast", "pairwise")

Progress = Callable[[int, int], None]  # (done, total)
Pair = tuple[Cell, Cell]
Target = Cell | Region  # a cell, or a goal region (paastar_cli/goals.py)


def as_cell(target: Target) -> Cell | None:
    """The cell of a cell or a one-cell region, else ``None``."""
    return target.cell if isinstance(target, Region) else target


class Engine(Protocol):
    """What :func:`~paastar_cli.analysis.levelcheck.check_level` asks an engine.

    ``None`` in an answer means "unknown" (a search limit was hit), never "unreachable".
    """

    name: str

    def reached_from(self, spawn: Cell) -> Callable[[Target], bool | None]:
        """A function telling whether a cell or a goal region can be reached from ``spawn``."""
        ...

    def reaches(self, a: Cell, b: Target) -> bool | None:
        """Whether ``b`` (a cell or a region) can be reached from ``a`` (one question)."""
        ...

    def softlocks(
        self, spawn: Cell, goal: Target | None, reachable: Sequence[Platform]
    ) -> dict[Platform, bool | None]:
        """For each reachable platform, whether the goal is lost from it (a soft-lock).
        Without a goal there is no soft-lock: the answer is empty."""
        ...

    def ledge_pairs(
        self, ledges: Sequence[Cell], progress: Progress | None
    ) -> tuple[list[Pair], set[Pair]]:
        """The ordered ledge pairs ``(a, b)``, ``a != b``, with ``b`` reachable from ``a``,
        and the pairs left unknown."""
        ...

    def ledge_reachability(self, ledges: Sequence[Cell], progress: Progress | None) -> LedgeReachability:
        """The same relation as :meth:`ledge_pairs`, as groups of mutually reachable ledges
        and the DAG between them (:mod:`paastar_cli.analysis.reachability`)."""
        ...

    def reached_by_others(
        self, platforms: Sequence[Platform], reach: LedgeReachability
    ) -> dict[Platform, bool | None]:
        """For each platform, whether some *other* platform reaches it (all-pairs mode;
        ``reach`` is the ledge relation already found). A platform is one walkable
        run, so "from Q to P" is asked from Q's leftmost cell to P's."""
        ...

    def path(self, a: Cell, b: Target) -> PathResult:
        """The PAA* path behind a "reachable" verdict from ``a`` to ``b``."""
        ...

    def stats(self) -> dict:
        """Counters for the report's ``stats`` (searches, expanded states, ...)."""
        ...


def flat(problem: Problem, cell: Cell) -> int:
    """The search grid's flat index ``y * width + x`` of file cell ``cell``."""
    x, y = problem.to_fine(cell)
    return y * problem.ctx.width + x


class GraphEngine:
    """The fast engine: reachability questions answered on the ground graph."""

    name = "fast"

    def __init__(self, problem: Problem, watch: Sequence[Target]) -> None:
        self.problem = problem
        cells: list[int] = []
        for t in watch:
            cells.extend(self._flats(t))
        self.graph = jumpgraph.build(problem, sorted(set(cells)))
        self.adj = self.graph.adjacency()
        self._radj: dict[int, list[int]] | None = None
        self.ground = set(self.graph.nodes.tolist())
        self._paths: dict[tuple[Cell, Target], PathResult] = {}
        self._condensation: Condensation | None = None

    @property
    def radj(self) -> dict[int, list[int]]:
        """The ground graph's reverse adjacency, built on first use."""
        if self._radj is None:
            self._radj = self.graph.reverse_adjacency()
        return self._radj

    def sources(self, cell: Cell) -> tuple[set[int], set[int]]:
        """Ground nodes where an agent placed at ``cell`` can be (itself, or where it lands
        if placed in the air), and the watched cells its first fall passes."""
        f = flat(self.problem, cell)
        if f in self.ground:
            return {f}, set()
        start = self.problem.start_state(self.problem.to_fine(cell))
        landings, passed, _ = jumpgraph.air_time(self.problem, start, set(self.graph.watched))
        return landings, passed

    def _reach(self, cell: Cell) -> tuple[set[int], set[int]]:
        srcs, passed = self.sources(cell)
        return jumpgraph.reach_from(self.adj, srcs), passed

    def _flats(self, target: Target) -> list[int]:
        """The search cells that reaching ``target`` means: a cell's standing fine cell, a
        region's fine cells where the agent fits."""
        cell = as_cell(target)
        if cell is not None:
            return [flat(self.problem, cell)]
        assert isinstance(target, Region)
        return fine_flats(self.problem, target).tolist()

    def _reaches_cell(self, reach: set[int], passed: set[int], target: Target) -> bool:
        for f in self._flats(target):
            if f in self.ground:
                if f in reach:
                    return True
            elif f in passed or self.graph.watched.get(f, set()) & reach:
                return True
        return False

    def _nodes_reaching(self, target: Target) -> set[int]:
        """Ground nodes from which ``target`` can be reached."""
        targets: set[int] = set()
        for f in self._flats(target):
            if f in self.ground:
                targets.add(f)
            else:
                targets |= self.graph.watched.get(f, set())
        return jumpgraph.reach_from(self.radj, targets)

    def reached_from(self, spawn: Cell) -> Callable[[Target], bool | None]:
        """A test of which cells the ground graph reaches from ``spawn``."""
        reach, passed = self._reach(spawn)
        return lambda target: self._reaches_cell(reach, passed, target)

    def reaches(self, a: Cell, b: Target) -> bool | None:
        """Whether ``b`` is reachable from ``a`` (graph search; never None)."""
        return self.reached_from(a)(b)

    def softlocks(
        self, spawn: Cell, goal: Target | None, reachable: Sequence[Platform]
    ) -> dict[Platform, bool | None]:
        """For each reachable platform, whether standing on it can never lead on to the goal (or
        back to the spawn's landing without one)."""
        if goal is None:
            return {}
        good = self._nodes_reaching(goal)
        return {p: flat(self.problem, (p.x0, p.y)) not in good for p in reachable}

    @property
    def condensation(self) -> Condensation:
        """The ground graph's strongly connected components, built on first use."""
        if self._condensation is None:
            self._condensation = Condensation.of(self.adj)
        return self._condensation

    def _relation(self, cells: Sequence[Cell]) -> LedgeReachability:
        """Which of ``cells`` reach which, read off the ground graph's condensation (linear in
        the graph; a breadth-first search per cell was quadratic, issue 13)."""

        def node_of(c: Cell) -> int | None:
            f = flat(self.problem, c)
            return f if f in self.ground else None

        return from_graph(cells, self.condensation, node_of, lambda c: self.sources(c)[0])

    def ledge_reachability(self, ledges: Sequence[Cell], progress: Progress | None) -> LedgeReachability:
        """The ledge relation as groups and their DAG (never unknown)."""
        rel = self._relation(ledges)
        if progress:
            progress(len(ledges), len(ledges))
        return rel

    def ledge_pairs(
        self, ledges: Sequence[Cell], progress: Progress | None
    ) -> tuple[list[Pair], set[Pair]]:
        """The ordered ledge pairs, and the subset reachable one from the other."""
        return list(self.ledge_reachability(ledges, progress).pairs()), set()

    def reached_by_others(
        self, platforms: Sequence[Platform], reach: LedgeReachability
    ) -> dict[Platform, bool | None]:
        """For each platform, whether another platform's leftmost cell reaches its own."""
        by = self._relation([(p.x0, p.y) for p in platforms]).reached_by_others()
        return {p: bool(b) for p, b in zip(platforms, by, strict=True)}

    def path(self, a: Cell, b: Target) -> PathResult:
        # The graph holds edges, not paths: one PAA* search, under the same problem.
        """A PAA* path from ``a`` to ``b`` (the graph holds edges only: one search, kept)."""
        if (a, b) not in self._paths:
            self._paths[(a, b)] = _search(self.problem, a, b)
        return self._paths[(a, b)]

    def stats(self) -> dict:
        """Search counters for reports (the graph engine runs no per-question searches)."""
        return {
            "searches": 0,
            "expanded": 0,
            "limit_hits": 0,
            "graph_ms": self.graph.build_ms,
            "graph_edges": int(len(self.graph.src)),
            "graph_builder": self.graph.builder,
        }


class PairwiseEngine:
    """The paper's protocol: one PAA* search per question, each path kept."""

    name = "pairwise"

    def __init__(self, problem: Problem, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS) -> None:
        self.problem = problem
        self.max_expansions = max_expansions
        self.searches = 0
        self.expanded = 0
        self.limit_hits = 0
        self._results: dict[tuple[Cell, Target], PathResult] = {}

    def _search(self, a: Cell, b: Target) -> PathResult:
        if (a, b) not in self._results:
            result = _search(self.problem, a, b, self.max_expansions)
            self.searches += 1
            self.expanded += result.expanded
            if result.status == "unknown":
                self.limit_hits += 1
            self._results[(a, b)] = result
        return self._results[(a, b)]

    def reaches(self, a: Cell, b: Target) -> bool | None:
        """Whether ``b`` is reachable from ``a``: one PAA* search; None when it hits its limit."""
        b = as_cell(b) or b
        if a == b:
            return True
        result = self._search(a, b)
        return None if result.status == "unknown" else result.found

    def reached_from(self, spawn: Cell) -> Callable[[Target], bool | None]:
        """A test of which cells are reachable from ``spawn`` (one search per cell asked)."""
        return lambda target: self.reaches(spawn, target)

    def softlocks(
        self, spawn: Cell, goal: Target | None, reachable: Sequence[Platform]
    ) -> dict[Platform, bool | None]:
        """For each reachable platform, whether standing on it can never lead on to the goal (or
        back to the spawn's landing without one)."""
        if goal is None:
            return {}
        out: dict[Platform, bool | None] = {}
        for p in reachable:
            back = self.reaches((p.x0, p.y), goal)
            out[p] = None if back is None else not back
        return out

    def ledge_pairs(
        self, ledges: Sequence[Cell], progress: Progress | None
    ) -> tuple[list[Pair], set[Pair]]:
        """The ordered ledge pairs, and the subset reachable one from the other (one search each)."""
        pairs: list[Pair] = []
        unknown: set[Pair] = set()
        total = len(ledges) * (len(ledges) - 1)
        done = 0
        for a in ledges:
            for b in ledges:
                if a == b:
                    continue
                r = self.reaches(a, b)
                if r:
                    pairs.append((a, b))
                elif r is None:
                    unknown.add((a, b))
                done += 1
                if progress and (done % 16 == 0 or done == total):
                    progress(done, total)
        return pairs, unknown

    def ledge_reachability(self, ledges: Sequence[Cell], progress: Progress | None) -> LedgeReachability:
        """The pairs found (one search each; unknown ones left out) as groups and their DAG."""
        pairs, _unknown = self.ledge_pairs(ledges, progress)
        return from_pairs(ledges, pairs)

    def reached_by_others(
        self, platforms: Sequence[Platform], reach: LedgeReachability
    ) -> dict[Platform, bool | None]:
        """For each platform, whether another platform's ledges reach it, from the pairs already
        searched."""
        owner = {c: p for p in platforms for c in p.ledges}
        out: dict[Platform, bool | None] = {}
        for a, b in reach.pairs():  # a ledge of another platform reaches one of its ledges
            if owner[a] is not owner[b]:
                out[owner[b]] = True
        for p in platforms:
            if p in out:
                continue
            answers = []
            for q in platforms:
                if q is p:
                    continue
                answers.append(self.reaches((q.x0, q.y), (p.x0, p.y)))
                if answers[-1]:
                    break
            out[p] = True if any(answers) else None if None in answers else False
        return out

    def path(self, a: Cell, b: Target) -> PathResult:
        """The PAA* path from ``a`` to ``b`` (the search behind the verdict, kept)."""
        return self._search(a, as_cell(b) or b)

    def stats(self) -> dict:
        """How many searches ran, the nodes they expanded and how many hit the limit."""
        return {"searches": self.searches, "expanded": self.expanded, "limit_hits": self.limit_hits}


def _search(problem: Problem, a: Cell, b: Target, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS) -> PathResult:
    """One PAA* search to a cell or a region."""
    if isinstance(b, Region):
        return paastar_region(problem, a, b, max_expansions)
    return problem.paastar(a, b, max_expansions)


def make_engine(
    name: str, problem: Problem, watch: Sequence[Target], max_expansions: int | None = DEFAULT_MAX_EXPANSIONS
) -> Engine:
    """The engine called ``name`` (see :data:`ENGINES`) for ``problem``; ``watch`` names the
    mid-air cells (the goal) the graph engine must track."""
    if name == "fast":
        return GraphEngine(problem, watch)
    if name == "pairwise":
        return PairwiseEngine(problem, max_expansions)
    raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {name!r}")
