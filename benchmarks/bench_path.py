"""Per-query cost of PAA* against plain A*, after the paper's protocol (Section 3.2, Table 2).

For every shipped example (``examples/*.txt``) and every ``--factor``, every ordered pair of
distinct ledge cells (sampled deterministically down to ``--max-pairs``) is one query, run
with both algorithms:

* time: ``time.perf_counter()`` around ``problem.plain_astar`` / ``problem.paastar``, no
  tracing active. The two algorithms are interleaved per query (and which one goes first
  alternates), so machine noise hits both alike; each query is repeated ``--repeats`` times
  and its median is kept;
* memory: the ``tracemalloc`` peak of the same query, in a separate, traced run (tracing slows
  Python down several times, so it never overlaps a timed run). It is the peak of memory
  allocated by the call (its open list, closed set, parents, path, and the memo entries it
  adds), in KiB — measured, where the paper estimated memory analytically;
* PAA* is measured cold: the problem's memo caches (``problem.clear_caches()``) (pure memo
  dicts shared between searches) are cleared before every PAA* run, timed or traced.

Then: how many queries each algorithm answered ``found``, how many plain-A* paths survive
indirect validation (``problem.validate(path) == []``), the median time and peak memory per
algorithm and their ratio PAA*/A* (ratio of the medians, as the paper reports it; the JSON
also has the median of the per-query ratios). The paper measured 21-97x (time) and 10-35x
(memory) at the median; the project's target is at most 10x time.

    python benchmarks/bench_path.py                        # factors 1 and 2
    python benchmarks/bench_path.py --factor 1 --json out.json
"""

from __future__ import annotations

import argparse
import gc
import json
import random
import sys
import time
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import EXAMPLES, fmt, fmt_x, machine_info, median, print_machine_info, ratio  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from paastar_cli.analysis.platforms import find_platforms  # noqa: E402
from paastar_cli.levels import load_level  # noqa: E402
from paastar_cli.levels.generate import generate  # noqa: E402
from paastar_cli.physics import resolve_profile  # noqa: E402
from paastar_cli.search.problem import Problem, path_cells  # noqa: E402

TARGET_TIME_RATIO = 10.0


def ledge_pairs(problem: Problem, max_pairs: int, seed: int) -> tuple[list, int]:
    ledges = [c for p in find_platforms(problem.coarse_body) for c in p.ledges]
    pairs = [(a, b) for a in ledges for b in ledges if a != b]
    total = len(pairs)
    if max_pairs and total > max_pairs:
        pairs = sorted(random.Random(seed).sample(pairs, max_pairs))
    return pairs, total


def cold(problem: Problem) -> None:
    problem.clear_caches()


def timed(fn, *args) -> tuple[float, object]:
    gc.collect()
    t0 = time.perf_counter()
    out = fn(*args)
    return (time.perf_counter() - t0) * 1e3, out


def traced_peak_kib(fn, *args) -> float:
    gc.collect()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        fn(*args)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return (peak - base) / 1024.0


def bench_level(name: str, level, factor: int, args, physics, console: Console) -> dict:
    problem = Problem(level, physics, factor=factor)
    pairs, total = ledge_pairs(problem, args.max_pairs, args.seed)
    a_ms, p_ms, a_kib, p_kib, per_query_time_ratio = [], [], [], [], []
    a_found = a_valid = p_found = p_unknown = 0
    anomalies: list[str] = []
    if pairs:  # one untimed warm-up query per level and factor (first-call effects)
        problem.plain_astar(*pairs[0])
        cold(problem)
        problem.paastar(*pairs[0])
    t_level = time.perf_counter()
    for qi, (s, g) in enumerate(pairs):
        ta, tp = [], []
        res_a = res_p = None
        for r in range(args.repeats):
            # Interleave per query, and alternate which algorithm runs first.
            order = ("a", "p") if (qi + r) % 2 == 0 else ("p", "a")
            for which in order:
                if which == "a":
                    ms, res_a = timed(problem.plain_astar, s, g)
                    ta.append(ms)
                else:
                    cold(problem)
                    ms, res_p = timed(problem.paastar, s, g)
                    tp.append(ms)
        ma, mp = median(ta), median(tp)
        a_ms.append(ma)
        p_ms.append(mp)
        if ma > 0:
            per_query_time_ratio.append(mp / ma)
        if not args.no_memory:
            a_kib.append(traced_peak_kib(problem.plain_astar, s, g))
            cold(problem)
            p_kib.append(traced_peak_kib(problem.paastar, s, g))

        # Counts, and consistency checks that would reveal a bug if they failed.
        a_ok = res_a.found and problem.validate(res_a.fine_path) == []
        a_found += res_a.found
        a_valid += a_ok
        p_found += res_p.found
        p_unknown += res_p.status == "unknown"
        if res_p.found and problem.validate(path_cells(res_p)) != []:
            anomalies.append(f"PAA* path {s}->{g} fails indirect validation")
        if res_p.found and not res_a.found:
            anomalies.append(f"PAA* found {s}->{g} but plain A* did not")
        if a_ok and res_p.status == "unreachable":
            anomalies.append(f"plain A* path {s}->{g} validates but PAA* says unreachable")
        if res_p.found and res_a.found and res_p.cost + 1e-9 < res_a.cost:
            anomalies.append(f"PAA* cost {res_p.cost} < A* cost {res_a.cost} for {s}->{g}")
    wall_s = time.perf_counter() - t_level
    row = {
        "level": name,
        "width": level.width,
        "height": level.height,
        "factor": factor,
        "pairs_total": total,
        "pairs": len(pairs),
        "astar_found": a_found,
        "astar_validated": a_valid,
        "paastar_found": p_found,
        "paastar_unknown": p_unknown,
        "median_ms_astar": median(a_ms),
        "median_ms_paastar": median(p_ms),
        "time_ratio": ratio(median(p_ms), median(a_ms)),
        "median_of_per_query_time_ratios": median(per_query_time_ratio),
        "median_kib_astar": median(a_kib),
        "median_kib_paastar": median(p_kib),
        "memory_ratio": ratio(median(p_kib), median(a_kib)),
        "median_of_per_query_memory_ratios": median(
            pk / ak for ak, pk in zip(a_kib, p_kib) if ak > 0
        ),
        "max_ms_paastar": max(p_ms, default=float("nan")),
        "anomalies": anomalies,
        "wall_s": wall_s,
        "_a_ms": a_ms,
        "_p_ms": p_ms,
        "_a_kib": a_kib,
        "_p_kib": p_kib,
    }
    console.print(
        f"  {name} factor {factor}: {len(pairs)} pairs in {wall_s:.1f} s", style="dim"
    )
    return row


def parse_generated(spec: str) -> tuple[int, int, int]:
    # "200x15:3" -> (200, 15, 3)
    dims, _, seed = spec.partition(":")
    w, _, h = dims.lower().partition("x")
    return int(w), int(h), int(seed or 0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--factor", type=int, nargs="+", default=[1, 2], help="granularity factors (default: 1 2)")
    ap.add_argument("--max-pairs", type=int, default=400, help="cap on ordered ledge pairs per level and factor, sampled with --seed (0: no cap; default 400)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the pair sample (default 0)")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs per query and algorithm; the median is kept (default 3)")
    ap.add_argument("--no-memory", action="store_true", help="skip the tracemalloc runs")
    ap.add_argument("--levels", nargs="*", type=Path, help="level files (default: examples/*.txt)")
    ap.add_argument("--generated", nargs="*", default=[], metavar="WxH:SEED", help="also benchmark generated levels, e.g. 200x15:1 (reported in the same table, not in the examples' median)")
    ap.add_argument("--no-examples", action="store_true", help="only the --generated levels")
    ap.add_argument("--json", type=Path, help="write every number to this JSON file")
    ap.add_argument("--width", type=int, default=180, help="console width for the table")
    args = ap.parse_args(argv)

    console = Console(width=args.width, highlight=False, soft_wrap=True)
    info = machine_info()
    print_machine_info(console, info)
    physics = resolve_profile()
    console.print(
        f"physics: {physics.describe()}; agent 1x1; bottom=floor; repeats {args.repeats}; "
        f"max pairs {args.max_pairs} (seed {args.seed}); PAA* caches cleared before every PAA* query (cold)"
    )

    levels = [] if args.no_examples else [
        (p.stem, load_level(p)) for p in sorted(args.levels or EXAMPLES.glob("*.txt"))
    ]
    generated = []
    for spec in args.generated:
        w, h, s = parse_generated(spec)
        generated.append((f"generated {w}x{h} seed {s}", generate(w, h, s)))

    rows = []
    for factor in args.factor:
        for name, level in levels:
            rows.append(bench_level(name, level, factor, args, physics, console) | {"kind": "example"})
        for name, level in generated:
            rows.append(bench_level(name, level, factor, args, physics, console) | {"kind": "generated"})

    table = Table(title="PAA* vs plain A*, per query (medians over ordered ledge pairs)")
    for col, just in [
        ("level", "left"), ("dims", "right"), ("factor", "right"), ("pairs", "right"),
        ("A* found", "right"), ("A* validated", "right"), ("PAA* found", "right"),
        ("time A* ms", "right"), ("time PAA* ms", "right"), ("time ratio", "right"),
        ("peak A* KiB", "right"), ("peak PAA* KiB", "right"), ("mem ratio", "right"),
    ]:
        table.add_column(col, justify=just, no_wrap=col == "level")
    for r in rows:
        pairs = f"{r['pairs']}" if r["pairs"] == r["pairs_total"] else f"{r['pairs']}/{r['pairs_total']}"
        pf = f"{r['paastar_found']}" + (f" ({r['paastar_unknown']} unknown)" if r["paastar_unknown"] else "")
        table.add_row(
            r["level"], f"{r['width'] * r['factor']}x{r['height'] * r['factor']}", str(r["factor"]), pairs,
            str(r["astar_found"]), str(r["astar_validated"]), pf,
            fmt(r["median_ms_astar"]), fmt(r["median_ms_paastar"]), fmt_x(r["time_ratio"]),
            fmt(r["median_kib_astar"]), fmt(r["median_kib_paastar"]), fmt_x(r["memory_ratio"]),
        )
    console.print(table)

    summary = {}
    examples = [r for r in rows if r["kind"] == "example" and r["pairs"]]
    for label, subset in [*((f"factor {f}", [r for r in examples if r["factor"] == f]) for f in args.factor), ("all", examples)]:
        if not subset:
            continue
        all_a = [v for r in subset for v in r["_a_ms"]]
        all_p = [v for r in subset for v in r["_p_ms"]]
        all_ak = [v for r in subset for v in r["_a_kib"]]
        all_pk = [v for r in subset for v in r["_p_kib"]]
        summary[label] = {
            "rows": len(subset),
            "median_of_level_time_ratios": median(r["time_ratio"] for r in subset),
            "median_of_level_memory_ratios": median(r["memory_ratio"] for r in subset),
            "pooled_time_ratio": ratio(median(all_p), median(all_a)),
            "pooled_memory_ratio": ratio(median(all_pk), median(all_ak)),
            "queries": len(all_a),
        }
    if summary:
        console.print("\nAll shipped examples (generated levels excluded):")
    for label, s in summary.items():
        verdict = "meets" if s["median_of_level_time_ratios"] <= TARGET_TIME_RATIO else "MISSES"
        console.print(
            f"  {label:>8}: median over {s['rows']} level/factor rows of the time ratio "
            f"{fmt_x(s['median_of_level_time_ratios'])} ({verdict} the <= {TARGET_TIME_RATIO:g}x target), "
            f"of the memory ratio {fmt_x(s['median_of_level_memory_ratios'])}; pooled over "
            f"{s['queries']} queries: time {fmt_x(s['pooled_time_ratio'])}, memory {fmt_x(s['pooled_memory_ratio'])}"
        )
    console.print("  paper (Lion King etc., Godot/C#): time 21-97x, memory 10-35x at the median")

    anomalies = [a for r in rows for a in r["anomalies"]]
    if anomalies:
        console.print(f"\n[bold red]{len(anomalies)} consistency check(s) failed:[/]")
        for a in anomalies[:50]:
            console.print(f"  {a}")
    else:
        console.print(
            "\nconsistency checks: every PAA* path validates, PAA* found => A* found, "
            "A* path validated => PAA* found, cost(PAA*) >= cost(A*): all passed"
        )

    load_end = machine_info()["loadavg_1_5_15"]
    console.print(f"loadavg(1/5/15 min) at the end: {load_end}")
    if args.json:
        out = {
            "loadavg_at_end": load_end,
            "machine": info,
            "physics": {"gravity": physics.gravity, "run_speed": physics.run_speed, "jump_speed": physics.jump_speed},
            "settings": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items() if k != "json"},
            "rows": [
                {k: v for k, v in r.items() if not k.startswith("_")}
                | {"per_query_ms_astar": r["_a_ms"], "per_query_ms_paastar": r["_p_ms"],
                   "per_query_kib_astar": r["_a_kib"], "per_query_kib_paastar": r["_p_kib"]}
                for r in rows
            ],
            "summary": summary,
        }
        args.json.write_text(json.dumps(out, indent=2, default=str) + "\n")
        console.print(f"wrote {args.json}")
    return 1 if anomalies else 0


if __name__ == "__main__":
    raise SystemExit(main())
