"""The bench harness: the paper's experiment (Section 3.2; Tables 1 and 2) and the
precompute crossover. (It was ``paastar_cli/analysis/bench.py``; rendering is in
:mod:`.render`.)

:func:`bench` runs the paper's protocol on one :class:`~paastar_cli.search.problem.Problem`:
every ordered pair of distinct ledge cells (a deterministic seeded sample when there are more
than ``max_pairs``) is one query, answered by plain A* and by PAA*. Per configuration it
returns what Table 1 reports (paths found by each algorithm, the A* paths that survive
indirect validation, the collision-grid precompute time) and what Table 2 reports (the
min / Q1 / median / Q3 / max of time and memory per query), and the PAA*/A* ratios of the
medians.

How each number is measured:

* **time** — ``time.perf_counter()`` around one call, with ``tracemalloc`` off, after
  collecting the young generations and with the collector paused during the call; with ``repeats`` > 1 the query's median is kept. The two algorithms are
  interleaved per query and which one goes first alternates, so machine noise hits both.
* **memory** — the ``tracemalloc`` peak above the traced baseline during one call, in MB
  (10^6 bytes), in a separate run (tracing slows Python down several times, so it never
  overlaps a timed run). It is what the call allocates: open and closed sets, parents, the
  path, and the memo entries it adds. The paper *estimated* memory analytically (C#); this
  is measured Python allocation.
* **cold** — PAA*'s memo caches (``problem.caches``, cleared by ``problem.clear_caches()``) are pure
  shared between searches; they are cleared before every PAA* run, timed or traced.
* **validated** — an A* query counts as validated when A* found a path and
  ``problem.validate(path) == []`` (no impossible jump). PAA*'s paths are traversable by
  construction; the paper's "Proposed" column counts the paths PAA* found, and so do we.

:func:`crossover` compares answering queries on demand with PAA* against building the ground
graph once (:func:`paastar_cli.search.jumpgraph.build`, plus its adjacency lists) and
answering each query with a breadth-first search from the source. It is measured on the
same pairs as the benchmark, reusing their PAA* times:
``N* = build_time / (PAA*_median - graph_query_median)`` is the number of queries from which
precomputing wins.
"""

from __future__ import annotations

import gc
import math
import random
import statistics
import time
import tracemalloc
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from ..analysis.platforms import find_platforms
from ..levels.model import Cell
from ..search import jumpgraph
from ..search.problem import DEFAULT_MAX_EXPANSIONS, PathResult, Problem, path_cells

T = TypeVar("T")  # what a measured call returns

# The four paper-shaped maps of examples/paper/ and the profile each was drawn for: file name
# -> (jump height H, jump distance D), cells. examples/paper/make_maps.py draws every jump at
# the limit of these numbers; ``paastar bench --paper-profiles`` uses them.
PAPER_MAPS: dict[str, tuple[float, float]] = {
    "smb_1_3_like.txt": (4.5, 8.5),
    "lion_king_like.txt": (5.5, 6.5),
    "sotn_gallery_like.txt": (3.5, 7.5),
    "sotn_stairs_like.txt": (3.5, 4.5),
}

# The paper's figures, for side-by-side comparison (Table 1: map, dimensions, factor, A*
# validated paths, PAA* paths, precompute ms; Table 2: Lion King, per query).
PAPER_TABLE1: tuple[tuple[str, str, int, int, int, float], ...] = (
    ("SMB", "176x23", 1, 173, 2010, 3.4),
    ("SMB", "352x46", 2, 193, 2428, 14.3),
    ("Lion King", "63x86", 1, 1010, 6757, 5.1),
    ("Lion King", "126x172", 2, 1144, 6757, 37.6),
    ("SOTN Gallery", "96x41", 1, 137, 841, 3.4),
    ("SOTN Gallery", "192x82", 2, 145, 870, 24.2),
    ("SOTN Stairs", "45x105", 1, 2005, 6476, 4.2),
    ("SOTN Stairs", "90x210", 2, 949, 6480, 29.0),
)
PAPER_TABLE2_LION_KING: dict[int, dict[str, dict[str, tuple[float, ...]]]] = {
    1: {
        "astar": {"memory_mb": (0.0011, 0.0202, 0.0526, 0.1290, 0.4724),
                  "time_s": (6e-6, 0.000084, 0.000230, 0.000610, 0.00396)},
        "paastar": {"memory_mb": (0.0022, 0.1801, 0.9008, 4.7037, 13.3171),
                    "time_s": (1.2e-5, 0.001285, 0.007855, 0.04710, 0.16093)},
    },
    2: {
        "astar": {"memory_mb": (0.0016, 0.0655, 0.1895, 0.4917, 1.8695),
                  "time_s": (9e-6, 0.000311, 0.000908, 0.002427, 0.01103)},
        "paastar": {"memory_mb": (0.0041, 1.2111, 6.7021, 34.0760, 96.8234),
                    "time_s": (1.9e-5, 0.01385, 0.088417, 0.48596, 1.47687)},
    },
}

MB = 1e6  # bytes


# Statistics -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Quartiles:
    """Five-number summary; quartiles by linear interpolation (numpy's default, the
    "inclusive" method), so ``min <= q1 <= median <= q3 <= max``. NaN when empty."""

    min: float
    q1: float
    median: float
    q3: float
    max: float
    n: int = 0

    @classmethod
    def of(cls, values: Sequence[float]) -> Quartiles:
        """
        >>> Quartiles.of([4, 1, 3, 2, 5]).as_dict()
        {'min': 1.0, 'q1': 2.0, 'median': 3.0, 'q3': 4.0, 'max': 5.0}
        """
        if not values:
            nan = float("nan")
            return cls(nan, nan, nan, nan, nan, 0)
        q = np.percentile(np.asarray(values, dtype=float), [0, 25, 50, 75, 100])
        lo, q1, median, q3, hi = (float(v) for v in q)
        return cls(lo, q1, median, q3, hi, n=len(values))

    def as_dict(self) -> dict[str, float]:
        return {"min": self.min, "q1": self.q1, "median": self.median, "q3": self.q3, "max": self.max}


def ratio(num: float, den: float) -> float:
    """``num / den``, NaN when either is NaN or ``den`` is not positive."""
    if math.isnan(num) or math.isnan(den) or den <= 0:
        return float("nan")
    return num / den


# Measurement ----------------------------------------------------------------------------


def cold(problem: Problem) -> None:
    """Forget PAA*'s memo dicts, so the next query is measured cold."""
    problem.clear_caches()


def timed(fn: Callable[..., T], *args: Any) -> tuple[float, T]:
    """Seconds one call takes (tracemalloc must be off), and its result. The young
    generations are collected first and the collector is paused during the call, so no
    collection lands inside a measurement; a full ``gc.collect()`` per query cost more than
    the query itself in a long-lived process with a large heap (a test run: minutes)."""
    gc.collect(1)
    gc.disable()
    try:
        t0 = time.perf_counter()
        out = fn(*args)
        return time.perf_counter() - t0, out
    finally:
        gc.enable()


def traced_peak(fn: Callable[..., T], *args: Any) -> tuple[float, T]:
    """The tracemalloc peak of one call above the baseline before it, in MB, and its result.
    Works whether or not tracemalloc was already tracing (it is left as it was)."""
    gc.collect(1)
    was_tracing = tracemalloc.is_tracing()
    if not was_tracing:
        tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        out = fn(*args)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        if not was_tracing:
            tracemalloc.stop()
    return max(0, peak - base) / MB, out


# The protocol ---------------------------------------------------------------------------


def ledges(problem: Problem) -> list[Cell]:
    """Every ledge cell of the level (file cells), platforms top to bottom."""
    return [c for p in find_platforms(problem.coarse_body) for c in p.ledges]


def ledge_pairs(problem: Problem, max_pairs: int | None = None, seed: int = 0) -> tuple[list[tuple[Cell, Cell]], int]:
    """Ordered pairs of distinct ledges and how many there are in all. When there are more
    than ``max_pairs`` (None or 0: no cap), a seeded sample of ``max_pairs`` of them, sorted;
    the same level and seed always give the same sample, at any factor."""
    cells = ledges(problem)
    pairs = [(a, b) for a in cells for b in cells if a != b]
    total = len(pairs)
    if max_pairs and total > max_pairs:
        pairs = sorted(random.Random(seed).sample(pairs, max_pairs))
    return pairs, total


@dataclass(frozen=True)
class Query:
    """One ordered ledge pair, answered by both algorithms."""

    start: Cell
    goal: Cell
    astar_status: str  # found | unreachable | unknown
    astar_validated: bool
    paastar_status: str
    astar_time_s: float
    paastar_time_s: float
    astar_memory_mb: float | None
    paastar_memory_mb: float | None
    astar_expanded: int
    paastar_expanded: int


@dataclass(frozen=True)
class AlgorithmStats:
    found: int
    unknown: int  # a search limit was hit (--max-states)
    time_s: Quartiles
    memory_mb: Quartiles | None
    validated: int | None = None  # plain A* only

    def as_dict(self) -> dict:
        out: dict = {"found": self.found}
        if self.validated is not None:
            out["validated"] = self.validated
        out["unknown"] = self.unknown
        out["time_s"] = self.time_s.as_dict()
        out["memory_mb"] = None if self.memory_mb is None else self.memory_mb.as_dict()
        return out


@dataclass(frozen=True)
class Crossover:
    """On-demand PAA* against a ground graph built once and queried by BFS."""

    build_s: float  # median over build runs: jumpgraph.build + adjacency lists, cold
    build_runs: tuple[float, ...]
    graph_query_s: Quartiles
    paastar_query_s: Quartiles  # the benchmark's own PAA* times, same pairs
    graph_edges: int
    agree: int  # queries where the graph's answer equals PAA*'s (PAA* unknowns excluded)
    compared: int
    paastar_query_mean_s: float
    graph_query_mean_s: float
    measured_crossing: int | None  # first N where build + sum(graph) <= sum(PAA*), in a seeded order
    graph_times: tuple[float, ...] = field(default=(), repr=False)  # per query, in the queries' order

    @property
    def n_star(self) -> float | None:
        """Queries from which precomputing wins, from the medians; None if never."""
        gain = self.paastar_query_s.median - self.graph_query_s.median
        if not gain > 0:
            return None
        return self.build_s / gain

    @property
    def n_star_mean(self) -> float | None:
        gain = self.paastar_query_mean_s - self.graph_query_mean_s
        if not gain > 0:
            return None
        return self.build_s / gain

    def as_dict(self) -> dict:
        return {
            "build_s": self.build_s,
            "build_runs_s": list(self.build_runs),
            "graph_edges": self.graph_edges,
            "graph_query_s": self.graph_query_s.as_dict(),
            "paastar_query_s": self.paastar_query_s.as_dict(),
            "graph_query_mean_s": self.graph_query_mean_s,
            "paastar_query_mean_s": self.paastar_query_mean_s,
            "n_star": self.n_star,
            "n_star_mean": self.n_star_mean,
            "measured_crossing": self.measured_crossing,
            "queries": self.compared,
            "agree": self.agree,
        }


@dataclass(frozen=True)
class AllPairsCounts:
    """Table 1 over every ordered ledge pair, untimed: plain A* run and validated per pair,
    and PAA*'s answer read from the ground graph (exhaustive, so never "unknown"; the test
    suite holds its answers to PAA*'s, and ``--crossover`` re-checks them per query)."""

    pairs: int
    astar_found: int
    astar_validated: int
    paastar_found: int
    wall_s: float

    def as_dict(self) -> dict:
        return {"pairs": self.pairs, "astar_found": self.astar_found, "astar_validated": self.astar_validated,
                "paastar_found": self.paastar_found, "wall_s": self.wall_s}


def all_pairs_counts(problem: Problem, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS) -> AllPairsCounts:
    t0 = time.perf_counter()
    cells = ledges(problem)
    graph = jumpgraph.build(problem)
    adj = graph.adjacency()
    nodes = set(graph.nodes.tolist())
    a_found = a_valid = p_found = pairs = 0
    for a in cells:
        src = _flat(problem, a)
        reach = jumpgraph.reach_from(adj, (src,) if src in nodes else ())
        for b in cells:
            if a == b:
                continue
            pairs += 1
            p_found += _flat(problem, b) in reach
            plain = problem.plain_astar(a, b, max_expansions)
            if plain.found:
                a_found += 1
                a_valid += problem.validate(plain.fine_path) == []
    return AllPairsCounts(pairs, a_found, a_valid, p_found, time.perf_counter() - t0)


@dataclass
class BenchResult:
    """One configuration: a map at one factor."""

    map: str
    source: str
    width: int
    height: int
    factor: int
    jump_height: float
    jump_distance: float
    gravity: float
    agent: tuple[int, int]
    bottom: str
    ledges: int
    pairs_total: int
    seed: int
    repeats: int
    precompute_ms: float
    queries: list[Query]
    wall_s: float
    astar: AlgorithmStats = field(init=False)
    paastar: AlgorithmStats = field(init=False)
    crossover: Crossover | None = None
    all_pairs: AllPairsCounts | None = None
    anomalies: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        q = self.queries
        memory = bool(q) and all(x.astar_memory_mb is not None for x in q)
        self.astar = AlgorithmStats(
            found=sum(x.astar_status == "found" for x in q),
            validated=sum(x.astar_validated for x in q),
            unknown=sum(x.astar_status == "unknown" for x in q),
            time_s=Quartiles.of([x.astar_time_s for x in q]),
            memory_mb=Quartiles.of([x.astar_memory_mb for x in q]) if memory else None,  # type: ignore[misc]
        )
        self.paastar = AlgorithmStats(
            found=sum(x.paastar_status == "found" for x in q),
            unknown=sum(x.paastar_status == "unknown" for x in q),
            time_s=Quartiles.of([x.paastar_time_s for x in q]),
            memory_mb=Quartiles.of([x.paastar_memory_mb for x in q]) if memory else None,  # type: ignore[misc]
        )

    @property
    def pairs(self) -> int:
        return len(self.queries)

    @property
    def sampled(self) -> bool:
        return self.pairs < self.pairs_total

    @property
    def search_size(self) -> tuple[int, int]:
        return self.width * self.factor, self.height * self.factor

    @property
    def time_ratio(self) -> float:
        return ratio(self.paastar.time_s.median, self.astar.time_s.median)

    @property
    def memory_ratio(self) -> float:
        if self.astar.memory_mb is None or self.paastar.memory_mb is None:
            return float("nan")
        return ratio(self.paastar.memory_mb.median, self.astar.memory_mb.median)

    @property
    def found_ratio(self) -> float:
        """PAA* paths found per validated A* path (the paper's "3-13x")."""
        return ratio(self.paastar.found, self.astar.validated or 0)

    def as_dict(self) -> dict:
        sw, sh = self.search_size
        out = {
            "map": self.map,
            "source": self.source,
            "width": self.width,
            "height": self.height,
            "factor": self.factor,
            "dimensions": f"{sw}x{sh}",
            "physics": {"jump_height": self.jump_height, "jump_distance": self.jump_distance, "gravity": self.gravity},
            "agent": f"{self.agent[0]}x{self.agent[1]}",
            "bottom": self.bottom,
            "ledges": self.ledges,
            "pairs": self.pairs,
            "pairs_total": self.pairs_total,
            "sampled": self.sampled,
            "seed": self.seed,
            "repeats": self.repeats,
            "precompute_ms": self.precompute_ms,
            "astar": self.astar.as_dict(),
            "paastar": self.paastar.as_dict(),
            "ratios": {"time": self.time_ratio, "memory": self.memory_ratio, "found_vs_validated": self.found_ratio},
            "wall_s": self.wall_s,
            "anomalies": list(self.anomalies),
        }
        if self.crossover is not None:
            out["crossover"] = self.crossover.as_dict()
        if self.all_pairs is not None:
            out["all_pairs"] = self.all_pairs.as_dict()
        return out


Progress = Callable[[int, int], None]  # (done, total)


def bench(
    problem: Problem,
    name: str | None = None,
    *,
    max_pairs: int | None = None,
    seed: int = 0,
    repeats: int = 1,
    memory: bool = True,
    max_expansions: int | None = DEFAULT_MAX_EXPANSIONS,
    with_crossover: bool = False,
    build_repeats: int = 3,
    precompute_repeats: int = 3,
    with_all_pairs: bool = False,
    progress: Progress | None = None,
) -> BenchResult:
    """The paper's protocol on one problem (one map at one factor); see the module docstring."""
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    if tracemalloc.is_tracing():
        raise RuntimeError("tracemalloc is tracing: timed runs would be slowed down; stop it first")
    level = problem.level
    pairs, total = ledge_pairs(problem, max_pairs, seed)
    n_ledges = len(ledges(problem))
    queries: list[Query] = []
    anomalies: list[str] = []
    t_start = time.perf_counter()
    precompute = precompute_ms(problem, precompute_repeats)

    def run_astar(s: Cell, g: Cell) -> PathResult:
        return problem.plain_astar(s, g, max_expansions)

    def run_paastar(s: Cell, g: Cell) -> PathResult:
        cold(problem)
        return problem.paastar(s, g, max_expansions)

    if pairs:  # warm up (lazy imports, first-call costs) outside the measurements
        warm = run_astar(*pairs[0])
        run_paastar(*pairs[0])
        problem.validate(warm.fine_path)

    for i, (s, g) in enumerate(pairs):
        ta: list[float] = []
        tp: list[float] = []
        res_a: PathResult | None = None
        res_p: PathResult | None = None
        for r in range(repeats):
            # Interleave per query, and alternate which algorithm goes first.
            first_astar = (i + r) % 2 == 0
            for which in ("a", "p") if first_astar else ("p", "a"):
                if which == "a":
                    dt, res_a = timed(run_astar, s, g)
                    ta.append(dt)
                else:
                    dt, res_p = timed(run_paastar, s, g)
                    tp.append(dt)
        ma = mp = None
        if memory:
            if i % 2 == 0:
                ma, _ = traced_peak(run_astar, s, g)
                mp, _ = traced_peak(run_paastar, s, g)
            else:
                mp, _ = traced_peak(run_paastar, s, g)
                ma, _ = traced_peak(run_astar, s, g)
        assert res_a is not None and res_p is not None
        validated = res_a.found and problem.validate(res_a.fine_path) == []
        # Consistency: a failure here is a bug in the engine, not noise.
        if res_p.found and problem.validate(list(path_cells(res_p))) != []:
            anomalies.append(f"PAA* path {s} -> {g} fails indirect validation")
        if res_p.found and res_a.status == "unreachable":
            anomalies.append(f"PAA* found {s} -> {g} but plain A* proved it unreachable")
        if validated and res_p.status == "unreachable":
            anomalies.append(f"plain A* path {s} -> {g} validates but PAA* says unreachable")
        queries.append(
            Query(
                start=s, goal=g,
                astar_status=res_a.status, astar_validated=validated, paastar_status=res_p.status,
                astar_time_s=statistics.median(ta), paastar_time_s=statistics.median(tp),
                astar_memory_mb=ma, paastar_memory_mb=mp,
                astar_expanded=res_a.expanded, paastar_expanded=res_p.expanded,
            )
        )
        if progress is not None:
            progress(i + 1, len(pairs))

    physics = problem.physics
    result = BenchResult(
        map=name or Path(level.source).stem,
        source=level.source,
        width=level.width,
        height=level.height,
        factor=problem.factor,
        jump_height=physics.jump_height,
        jump_distance=physics.jump_distance,
        gravity=physics.gravity,
        agent=problem.agent,
        bottom=problem.bottom,
        ledges=n_ledges,
        pairs_total=total,
        seed=seed,
        repeats=repeats,
        precompute_ms=precompute,
        queries=queries,
        wall_s=0.0,
        anomalies=anomalies,
    )
    if with_crossover:
        result.crossover = crossover(problem, queries, build_repeats=build_repeats, seed=seed)
        if result.crossover.agree != result.crossover.compared:
            anomalies.append(
                f"the ground graph and PAA* disagree on {result.crossover.compared - result.crossover.agree} "
                f"of {result.crossover.compared} queries"
            )
    if with_all_pairs:
        result.all_pairs = all_pairs_counts(problem, max_expansions)
    result.wall_s = time.perf_counter() - t_start
    return result


def sample_note(r: BenchResult) -> str:
    """Which pairs were measured: ``all 12 ordered ledge pairs`` or ``30 of 812 ... (seeded
    sample, seed 0)``."""
    if r.sampled:
        return f"{r.pairs} of {r.pairs_total} ordered ledge pairs (seeded sample, seed {r.seed})"
    return f"all {r.pairs_total} ordered ledge pairs"


def bench_all(
    configurations: Sequence[tuple[Path, Problem]],
    *,
    note: Callable[[str], None] = lambda line: None,
    **options,
) -> list[BenchResult]:
    """:func:`bench` on each ``(level file, problem)`` in turn (``options`` as for
    :func:`bench`), calling ``note`` with one progress line before and after each."""
    results: list[BenchResult] = []
    for f, problem in configurations:
        factor = problem.factor
        note(f"bench: {f} factor {factor}: {problem.physics.describe()}")
        result = bench(problem, Path(f).stem, **options)
        note(f"bench: {f} factor {factor}: {sample_note(result)}, {result.wall_s:.1f} s")
        results.append(result)
    return results


def precompute_ms(problem: Problem, repeats: int = 3) -> float:
    """The agent-body collision grid's build time (the paper's "Precomp."), the median of
    ``problem``'s own and ``repeats - 1`` rebuilds of the same problem."""
    runs = [problem.precompute_ms]
    for _ in range(repeats - 1):
        runs.append(
            Problem(problem.level, problem.physics, problem.agent, problem.factor, problem.bottom, problem.chains, top=problem.top).precompute_ms
        )
    return statistics.median(runs)


def _flat(problem: Problem, cell: Cell) -> int:
    x, y = problem.to_fine(cell)
    return y * problem.ctx.width + x


def _build_graph(problem: Problem) -> tuple[jumpgraph.GroundGraph, dict[int, list[int]]]:
    """The ground graph and its adjacency: what the crossover's build time covers."""
    graph = jumpgraph.build(problem)
    return graph, graph.adjacency()


def _graph_reaches(adj: dict[int, list[int]], sources: tuple[int, ...], dst: int) -> bool:
    """One query answered from the ground graph: a BFS from ``sources``."""
    return dst in jumpgraph.reach_from(adj, sources)


def crossover(problem: Problem, queries: Sequence[Query], build_repeats: int = 3, seed: int = 0) -> Crossover:
    """Build the ground graph ``build_repeats`` times (cold; the median is kept), then answer
    every query of ``queries`` by a BFS from its source, timed one by one."""
    if build_repeats < 1:
        raise ValueError(f"build_repeats must be >= 1, got {build_repeats}")
    runs: list[float] = []
    for _ in range(build_repeats):
        graph = adj = None  # free the previous build before timing the next
        cold(problem)
        dt, built = timed(_build_graph, problem)
        graph, adj = built
        runs.append(dt)
    assert graph is not None and adj is not None
    nodes = set(graph.nodes.tolist())
    graph_times: list[float] = []
    agree = compared = 0
    for q in queries:
        src, dst = _flat(problem, q.start), _flat(problem, q.goal)
        dt, reached = timed(_graph_reaches, adj, (src,) if src in nodes else (), dst)
        graph_times.append(dt)
        if q.paastar_status != "unknown":
            compared += 1
            agree += reached == (q.paastar_status == "found")
    paa_times = [q.paastar_time_s for q in queries]
    # The measured crossing: queries taken in a seeded random order, the first N at which
    # build + N graph queries costs no more than N PAA* queries.
    order = list(range(len(queries)))
    random.Random(seed).shuffle(order)
    crossing = None
    pre, ondemand = statistics.median(runs), 0.0
    for n, j in enumerate(order, start=1):
        pre += graph_times[j]
        ondemand += paa_times[j]
        if pre <= ondemand:
            crossing = n
            break
    return Crossover(
        build_s=statistics.median(runs),
        build_runs=tuple(runs),
        graph_query_s=Quartiles.of(graph_times),
        paastar_query_s=Quartiles.of(paa_times),
        graph_edges=len(graph.src),
        agree=agree,
        compared=compared,
        paastar_query_mean_s=statistics.fmean(paa_times) if paa_times else float("nan"),
        graph_query_mean_s=statistics.fmean(graph_times) if graph_times else float("nan"),
        measured_crossing=crossing,
        graph_times=tuple(graph_times),
    )


__all__ = [
    "PAPER_MAPS",
    "PAPER_TABLE1",
    "PAPER_TABLE2_LION_KING",
    "AlgorithmStats",
    "AllPairsCounts",
    "BenchResult",
    "Crossover",
    "Quartiles",
    "Query",
    "all_pairs_counts",
    "bench",
    "bench_all",
    "cold",
    "crossover",
    "ledge_pairs",
    "ledges",
    "precompute_ms",
    "ratio",
    "sample_note",
    "timed",
    "traced_peak",
]
