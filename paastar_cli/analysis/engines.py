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

A third engine, :class:`SteppedEngine`, is chosen by the pipeline (never by ``--engine``)
when the profile is stepped like the game (``mario-ai-small``): it answers the same
questions on :func:`paastar_cli.stepped.ground_graph`, a platform graph built by playing a
family of input programs tick by tick with the game's own rules. Every edge of that graph is
a trajectory the rules produce, so a "reachable" is shown by a program; the family is not
every program a player could press, so a place it does not reach is **unknown** (``None``),
never "unreachable": the standard's "unreachable" is a proof, and this search proves none.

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
STEPPED = "stepped"  # the engine of a stepped profile (chosen by the profile, not --engine)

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


class SteppedEngine:
    """The engine of a profile stepped like the game: reachability on the stepped ground
    graph (:mod:`paastar_cli.stepped`), built lazily from the platforms a question leaves.

    Answers are ``True`` (some input program of the family gets there: the graph holds it)
    or ``None`` (no program tried does: unknown, not proved unreachable). A cell is reached
    when the stepped platform standing in it is; a goal region (``column:X`` ...) when some
    flight or walk passes through it (the feet's centre in one of its cells; above the map
    counts as row 0, so ``column:X`` is the framework's own win) or Mario stands in it.
    A place not on a platform (a spawn in mid-air, row -1 falling in from above the map)
    starts with a fall, steered left, right or not at all."""

    name = STEPPED

    def __init__(self, problem: Problem, rules, watch: Sequence[Target]) -> None:
        import time

        import numpy as np

        from ..stepped import ground_graph

        self.problem = problem
        level = problem.level
        mask = np.zeros((level.height, level.width), dtype=bool)
        for t in watch:
            if isinstance(t, Region):
                mask |= t.mask()
            else:
                mask[t[1], t[0]] = True
        self.watched = [t for t in watch]
        self.graph = ground_graph(level, rules, mask if watch else None)
        self._reaches: dict[Cell, tuple[set[int], bool]] = {}
        self._falls: dict[Cell, tuple[set[int], object, dict]] = {}
        self._ms = 0.0
        self._clock = time.perf_counter

    # the graph --------------------------------------------------------------------------

    def index(self, cell: Cell) -> int | None:
        """The stepped platform standing in ``cell``, or None."""
        return self.graph.by_cell.get((cell[0], cell[1]))

    def fall(self, cell: Cell):
        """Where Mario placed in mid-air at ``cell`` lands: (platforms, goal program, programs)."""
        if cell not in self._falls:
            t0 = self._clock()
            self._falls[cell] = self.graph.fall_in(cell)
            self._ms += (self._clock() - t0) * 1e3
        return self._falls[cell]

    def out_edges(self, i: int) -> set[int]:
        """The platforms the family's programs from platform ``i`` land on."""
        t0 = self._clock()
        try:
            return self.graph.out_edges(i)
        finally:
            self._ms += (self._clock() - t0) * 1e3

    def _reach(self, cell: Cell) -> tuple[set[int], bool]:
        """The platforms reached from ``cell``, and whether its first fall passed the goal."""
        if cell not in self._reaches:
            i = self.index(cell)
            if i is not None:
                srcs, passed = {i}, False
            else:
                landed, hit, _ = self.fall(cell)
                srcs, passed = set(landed), hit is not None
            seen = set(srcs)
            todo = list(srcs)
            while todo:
                for q in self.out_edges(todo.pop()):
                    if q not in seen:
                        seen.add(q)
                        todo.append(q)
            self._reaches[cell] = (seen, passed)
        return self._reaches[cell]

    def _goal_nodes(self, nodes: set[int]) -> set[int]:
        """The platforms of ``nodes`` that reach the goal themselves (a program from them
        passes it, or Mario stands in it there)."""
        g = self.graph
        return {i for i in nodes if i in g.hits or g.platform_in_goal(g.platforms[i])}

    def _hit(self, reach: set[int], passed: bool, target: Target) -> bool:
        if isinstance(target, Region) or target in self.watched:
            if passed or self._goal_nodes(reach):
                return True
        if not isinstance(target, Region):
            i = self.index(target)
            return i is not None and i in reach
        return False

    # the protocol -----------------------------------------------------------------------

    def reached_from(self, spawn: Cell) -> Callable[[Target], bool | None]:
        """A test of what the family's programs reach from ``spawn`` (True, else None)."""
        reach, passed = self._reach(spawn)

        def reached(target: Target) -> bool | None:
            if as_cell(target) == spawn:
                return True
            return True if self._hit(reach, passed, target) else None

        return reached

    def reaches(self, a: Cell, b: Target) -> bool | None:
        """Whether a program of the family gets from ``a`` to ``b`` (True), else None."""
        return self.reached_from(a)(b)

    def softlocks(
        self, spawn: Cell, goal: Target | None, reachable: Sequence[Platform]
    ) -> dict[Platform, bool | None]:
        """For each reachable platform: False when a program leads on from it to the goal,
        else None (a possible soft-lock: not proved)."""
        if goal is None:
            return {}
        reach, _ = self._reach(spawn)
        good = self._goal_nodes(reach)
        radj: dict[int, list[int]] = {}
        for i in reach:
            for q in self.out_edges(i):
                radj.setdefault(q, []).append(i)
        todo = list(good)
        while todo:
            for i in radj.get(todo.pop(), ()):
                if i not in good:
                    good.add(i)
                    todo.append(i)
        out: dict[Platform, bool | None] = {}
        for p in reachable:
            k = self.index((p.x0, p.y))
            out[p] = False if k is not None and k in good else None
        return out

    def ledge_pairs(
        self, ledges: Sequence[Cell], progress: Progress | None
    ) -> tuple[list[Pair], set[Pair]]:
        """The ordered ledge pairs a program connects; every other pair is unknown."""
        pairs: list[Pair] = []
        unknown: set[Pair] = set()
        for k, a in enumerate(ledges):
            reach, _ = self._reach(a)
            for b in ledges:
                if b == a:
                    continue
                i = self.index(b)
                if i is not None and i in reach:
                    pairs.append((a, b))
                else:
                    unknown.add((a, b))
            if progress:
                progress(k + 1, len(ledges))
        return pairs, unknown

    def ledge_reachability(self, ledges: Sequence[Cell], progress: Progress | None) -> LedgeReachability:
        """The pairs a program connects as groups and their DAG (the unknown ones left out)."""
        pairs, _unknown = self.ledge_pairs(ledges, progress)
        return from_pairs(ledges, pairs)

    def reached_by_others(
        self, platforms: Sequence[Platform], reach: LedgeReachability
    ) -> dict[Platform, bool | None]:
        """For each platform: True when a program from another platform lands on it, else None."""
        reached = {p: self._reach((p.x0, p.y))[0] for p in platforms}
        out: dict[Platform, bool | None] = {}
        for p in platforms:
            i = self.index((p.x0, p.y))
            hit = i is not None and any(i in reached[q] for q in platforms if q is not p)
            out[p] = True if hit else None
        return out

    def path(self, a: Cell, b: Target) -> PathResult:
        """The route behind a verdict: the stepped route's cells (see
        :func:`paastar_cli.sim.stepped_route.route`)."""
        from ..sim.stepped_route import route

        return route(self, a, b).path

    def stats(self) -> dict:
        """Counters: the platforms whose programs were played, the ticks simulated."""
        return {
            "searches": 0,
            "expanded": 0,
            "limit_hits": 0,
            "graph_ms": self._ms,
            "graph_edges": sum(len(e) for e in self.graph.edges.values()),
            "graph_builder": "stepped",
            "platforms_played": len(self.graph.edges),
            "ticks_simulated": self.graph.ticks,
        }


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
