"""The precompute crossover (paper, Sections 5 and 6: "identify the crossover point where
pre-computation becomes more advantageous").

For each map and factor, the same deterministic sample of ordered ledge pairs is answered two
ways:

* **on demand** — one PAA* search per query, cold (``problem.ctx`` memo dicts cleared first),
  ``time.perf_counter()`` around the call, no tracing;
* **precomputed** — the ground graph built once (``jumpgraph.build`` plus its adjacency
  lists, cold, median of ``--build-repeats`` builds), then one breadth-first search from the
  query's source per query, timed one by one.

Reported per map: the build time, the median per-query times, ``N* = build / (PAA*_median -
graph_median)`` (the number of queries from which precomputing wins; "never" when a graph
query is not cheaper), the same from the means, the *measured* crossing (queries taken in a
seeded random order, the first N at which build + the N graph queries cost no more than the N
PAA* queries; "> n" when it is not reached within the sample), and the cumulative measured
times of both strategies for the first N queries of that order. It also checks that the graph
answers every query as PAA* does (a difference is a bug: exit status 1).

    python benchmarks/crossover.py                       # the four examples/paper maps, factor 1
    python benchmarks/crossover.py --factor 1 2 --max-pairs 40 --json crossover.json

The same measurement is ``paastar bench --crossover`` (which also measures memory).
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import EXAMPLES, fmt, machine_info, print_machine_info  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from paastar_cli.analysis.bench import PAPER_MAPS, bench  # noqa: E402
from paastar_cli.levels import load_level  # noqa: E402
from paastar_cli.physics import PhysicsProfile  # noqa: E402
from paastar_cli.search.problem import Problem  # noqa: E402

PAPER = EXAMPLES / "paper"
CHECKPOINTS = (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000)


def cumulative(result, seed: int) -> list[tuple[int, float, float]]:
    """(N, on-demand seconds, precomputed seconds) for the first N queries of a seeded order."""
    c = result.crossover
    order = list(range(len(result.queries)))
    random.Random(seed).shuffle(order)
    graph_times = c.graph_times
    assert len(graph_times) == len(result.queries)
    out = []
    on = 0.0
    pre = c.build_s
    for n, j in enumerate(order, start=1):
        on += result.queries[j].paastar_time_s
        pre += graph_times[j]
        if n in CHECKPOINTS or n == len(order):
            out.append((n, on, pre))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", nargs="*", type=Path, help="level files (default: examples/paper/*.txt with their PAPER_MAPS profiles)")
    ap.add_argument("--factor", type=int, nargs="+", default=[1], help="granularity factors (default: 1)")
    ap.add_argument("--max-pairs", type=int, default=60, help="ordered ledge pairs per map and factor, seeded sample (0: all; default 60)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the pair sample and of the query order (default 0)")
    ap.add_argument("--build-repeats", type=int, default=3, help="ground-graph builds timed; the median is kept (default 3)")
    ap.add_argument("--jump-height", type=float, default=None, help="for levels not in PAPER_MAPS (default 4)")
    ap.add_argument("--jump-distance", type=float, default=None, help="for levels not in PAPER_MAPS (default 6)")
    ap.add_argument("--json", type=Path, help="write every number to this JSON file")
    ap.add_argument("--width", type=int, default=170, help="console width for the tables")
    args = ap.parse_args(argv)

    console = Console(width=args.width, highlight=False, soft_wrap=True)
    info = machine_info()
    print_machine_info(console, info)
    files = sorted(args.levels or PAPER.glob("*.txt"))
    rows = []
    for path in files:
        level = load_level(path)
        H, D = PAPER_MAPS.get(path.name, (args.jump_height or 4.0, args.jump_distance or 6.0))
        for factor in args.factor:
            problem = Problem(level, PhysicsProfile.from_jump(H, D), factor=factor)
            result = bench(
                problem, path.stem, max_pairs=args.max_pairs or None, seed=args.seed, memory=False,
                with_crossover=True, build_repeats=args.build_repeats,
            )
            console.print(
                f"  {path.stem} factor {factor} (H {H:g}, D {D:g}): {result.pairs} of {result.pairs_total} pairs "
                f"in {result.wall_s:.1f} s",
                style="dim",
            )
            rows.append((path, H, D, result))

    table = Table(title="Crossover: ground graph built once + BFS per query, against PAA* per query (cold)")
    for col in ("map", "factor", "pairs", "build (s)", "graph query median (ms)", "PAA* median (ms)",
                "N* (medians)", "N* (means)", "measured crossing", "graph = PAA*"):
        table.add_column(col, justify="left" if col == "map" else "right")
    for path, _H, _D, r in rows:
        c = r.crossover
        table.add_row(
            path.stem, str(r.factor), f"{r.pairs}/{r.pairs_total}", fmt(c.build_s), fmt(c.graph_query_s.median * 1e3),
            fmt(c.paastar_query_s.median * 1e3),
            "never" if c.n_star is None else str(math.ceil(c.n_star)),
            "never" if c.n_star_mean is None else str(math.ceil(c.n_star_mean)),
            str(c.measured_crossing) if c.measured_crossing is not None else f"> {r.pairs}",
            f"{c.agree}/{c.compared}",
        )
    console.print(table)

    cum = Table(title="Measured time for the first N queries (s): on demand / precomputed (build included)")
    cum.add_column("map", justify="left")
    cum.add_column("factor", justify="right")
    shown = sorted({n for _, _, _, r in rows for n, _, _ in cumulative(r, args.seed)})
    for n in shown:
        cum.add_column(f"N={n}", justify="right")
    for path, _H, _D, r in rows:
        points = {n: (on, pre) for n, on, pre in cumulative(r, args.seed)}
        cells = [f"{fmt(points[n][0])} / {fmt(points[n][1])}" if n in points else "" for n in shown]
        cum.add_row(path.stem, str(r.factor), *cells)
    console.print(cum)

    bad = [f"{p.stem} factor {r.factor}: graph and PAA* disagree on {r.crossover.compared - r.crossover.agree} queries"
           for p, _, _, r in rows if r.crossover.agree != r.crossover.compared]
    for b in bad:
        console.print(f"[bold red]{b}[/]")

    if args.json:
        out = {
            "machine": info,
            "settings": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items() if k != "json"},
            "rows": [
                {"map": p.stem, "jump_height": H, "jump_distance": D, "factor": r.factor, "pairs": r.pairs,
                 "pairs_total": r.pairs_total, "crossover": r.crossover.as_dict(),
                 "cumulative": [{"n": n, "on_demand_s": on, "precomputed_s": pre} for n, on, pre in cumulative(r, args.seed)]}
                for p, H, D, r in rows
            ],
        }
        args.json.write_text(json.dumps(out, indent=2, default=str) + "\n")
        console.print(f"wrote {args.json}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
