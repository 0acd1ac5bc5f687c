"""``paastar check`` engines: ``--engine pairwise`` (one PAA* search per question, the paper's
protocol) against ``--engine fast`` (the ground graph, then graph reachability), and the two
ground-graph builders.

Targets: fast is at least 50x faster than pairwise on the largest shipped example (all-pairs
mode), and a typical 200 x 15 level checks in under 0.5 s of engine time.

Sections:

1. The largest shipped example (by cell count): ``check_level`` with both engines, in spawn
   mode and in all-pairs mode, ``--repeats`` runs interleaved (the two engines alternate, and
   which goes first alternates). Median ``stats["engine_ms"]``, the ratio pairwise/fast, and
   whether the results are identical: the reachable ordered ledge pairs, every platform's
   status (reachable, soft-lock, assessed), the goal's status and the findings' rule and cell.
2. ``generate(200, 15, seed)`` for ``--seeds``: the fast engine's time in spawn mode and in
   all-pairs mode (median of ``--repeats`` per seed, then the median over seeds). As a
   cross-check, the pairwise engine runs in spawn mode in full, and in all-pairs mode on a
   deterministic sample of ``--sample-pairs`` ordered ledge pairs, compared with fast.
3. ``generate(200, 200, seed=1)``: fast in all-pairs mode (and spawn mode), then pairwise on a
   deterministic random sample of ordered ledge pairs until ``--pairwise-budget-s`` is spent.
   The full pairwise time is EXTRAPOLATED (mean time per pair x number of pairs), and the
   sampled pairs' answers are compared with the fast engine's.
4. ``jumpgraph.build_batch`` against ``build_scalar`` on the same levels (``build_ms``), with
   a check that nodes and edges are identical.

Every run starts cold: the problem's memo caches (``problem.clear_caches()``) are cleared first.
Within one run they fill as they would in ``paastar check`` (the pairwise engine shares them
between its searches; so does the sampled pairwise run of section 3).

    python benchmarks/bench_check.py
    python benchmarks/bench_check.py --pairwise-budget-s 30 --json check.json
"""

from __future__ import annotations

import argparse
import gc
import json
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import EXAMPLES, fmt, fmt_x, machine_info, median, print_machine_info, ratio  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from paastar_cli.analysis.levelcheck import check_level  # noqa: E402
from paastar_cli.analysis.platforms import find_platforms  # noqa: E402
from paastar_cli.levels import load_level  # noqa: E402
from paastar_cli.levels.generate import generate  # noqa: E402
from paastar_cli.physics import resolve_profile  # noqa: E402
from paastar_cli.search import jumpgraph  # noqa: E402
from paastar_cli.search.problem import DEFAULT_MAX_EXPANSIONS, Problem  # noqa: E402

TARGET_SPEEDUP = 50.0
TARGET_200x15_S = 0.5


def cold(problem: Problem) -> None:
    problem.clear_caches()


def run_check(problem: Problem, level, all_pairs: bool, engine: str, max_states: int):
    cold(problem)
    gc.collect()
    return check_level(
        problem, level.spawn, level.goal, all_pairs=all_pairs, engine=engine,
        max_expansions=max_states, explain=False,
    )


def signature(rep) -> dict:
    """What must be identical between engines."""
    return {
        "pairs": None if rep.reachable_pairs is None else sorted(rep.reachable_pairs),
        "platforms": [
            ((p.platform.x0, p.platform.x1, p.platform.y), p.reachable, p.softlock, p.assessed)
            for p in rep.platforms
        ],
        "goal": rep.goal_status,
        "findings": sorted((f.rule.id, f.cell) for f in rep.findings),
    }


def differences(a: dict, b: dict) -> list[str]:
    out = []
    if a["goal"] != b["goal"]:
        out.append(f"goal status {a['goal']} (pairwise) vs {b['goal']} (fast)")
    if a["pairs"] != b["pairs"]:
        pa, pb = set(a["pairs"] or ()), set(b["pairs"] or ())
        out.append(
            f"reachable pairs: {len(pa)} vs {len(pb)}; only pairwise: {sorted(pa - pb)[:10]}; "
            f"only fast: {sorted(pb - pa)[:10]}"
        )
    for x, y in zip(a["platforms"], b["platforms"]):
        if x != y:
            out.append(f"platform {x[0]}: pairwise (reachable, softlock, assessed)={x[1:]} fast={y[1:]}")
    if len(a["platforms"]) != len(b["platforms"]):
        out.append("different number of platforms")
    if a["findings"] != b["findings"]:
        fa, fb = set(a["findings"]), set(b["findings"])
        out.append(f"findings only pairwise: {sorted(fa - fb)[:10]}; only fast: {sorted(fb - fa)[:10]}")
    return out


def engines_side_by_side(problem, level, all_pairs: bool, repeats: int, max_states: int) -> dict:
    times = {"pairwise": [], "fast": []}
    sigs = {}
    stats = {}
    for engine in ("pairwise", "fast"):  # untimed warm-up (first-call effects)
        run_check(problem, level, all_pairs, engine, max_states)
    for r in range(repeats):
        order = ("pairwise", "fast") if r % 2 == 0 else ("fast", "pairwise")
        for engine in order:
            rep = run_check(problem, level, all_pairs, engine, max_states)
            times[engine].append(rep.stats["engine_ms"])
            sig = signature(rep)
            if engine in sigs and sigs[engine] != sig:
                sigs[engine + "_unstable"] = True
            sigs.setdefault(engine, sig)
            stats[engine] = rep.stats
    diffs = differences(sigs["pairwise"], sigs["fast"])
    return {
        "mode": "all-pairs" if all_pairs else "spawn",
        "ms_pairwise": median(times["pairwise"]),
        "ms_fast": median(times["fast"]),
        "runs_ms_pairwise": times["pairwise"],
        "runs_ms_fast": times["fast"],
        "speedup": ratio(median(times["pairwise"]), median(times["fast"])),
        "identical": not diffs and not any(k.endswith("_unstable") for k in sigs),
        "differences": diffs,
        "pairs": None if sigs["fast"]["pairs"] is None else len(sigs["fast"]["pairs"]),
        "searches": stats["pairwise"].get("searches"),
        "graph_builder": stats["fast"].get("graph_builder"),
    }


def ledges_of(problem: Problem) -> list:
    return [c for p in find_platforms(problem.coarse_body) for c in p.ledges]


class PairwiseSampler:
    """PAA* on ordered pairs, each search as the pairwise engine runs it (status ``unknown``
    when it hits the state limit), in chunks that can be interleaved with other runs. The
    memo caches start cold and are carried from chunk to chunk (saved and restored around
    the other runs, which clear them), as they are shared within one pairwise check."""

    def __init__(self, problem: Problem, max_states: int) -> None:
        self.problem = problem
        self.max_states = max_states
        self.results: list[tuple] = []  # (a, b, status, ms)
        self.elapsed_s = 0.0
        self._caches: tuple[dict, dict] = ({}, {})

    def run(self, pairs: list, start: int, budget_s: float | None = None, min_pairs: int = 0) -> int:
        """Search ``pairs[start:]`` until ``budget_s`` is spent (at least ``min_pairs``);
        returns the index to continue from."""
        caches = self.problem.caches
        for live, saved in zip((caches.trajectory, caches.reach), self._caches):
            live.clear()
            live.update(saved)
        gc.collect()
        t_start = time.perf_counter()
        i = start
        while i < len(pairs):
            if budget_s is not None and i - start >= min_pairs and time.perf_counter() - t_start >= budget_s:
                break
            a, b = pairs[i]
            t0 = time.perf_counter()
            res = self.problem.paastar(a, b, self.max_states)
            self.results.append((a, b, res.status, (time.perf_counter() - t0) * 1e3))
            i += 1
        self.elapsed_s += time.perf_counter() - t_start
        self._caches = (dict(caches.trajectory), dict(caches.reach))
        return i

    def summary(self, fast_pairs: set) -> dict:
        per_ms = [r[3] for r in self.results]
        known = [r for r in self.results if r[2] != "unknown"]
        mismatches = [
            {"pair": [a, b], "pairwise": st, "fast": (a, b) in fast_pairs}
            for a, b, st, _ in known
            if (st == "found") != ((a, b) in fast_pairs)
        ]
        n = len(per_ms)
        return {
            "sampled": n,
            "elapsed_s": self.elapsed_s,
            "mean_ms": sum(per_ms) / n if n else float("nan"),
            "median_ms": median(per_ms),
            "max_ms": max(per_ms, default=float("nan")),
            "agree": len(known) - len(mismatches),
            "unknown": n - len(known),
            "mismatches": mismatches,
            "reachable_pairwise": sum(r[2] == "found" for r in known),
            "reachable_fast": sum((a, b) in fast_pairs for a, b, _, _ in self.results),
            "identical": not mismatches,
        }


def graph_builders(problem: Problem, repeats: int) -> dict:
    times = {"batch": [], "scalar": []}
    graphs = {}
    if problem.ctx.width * problem.ctx.height <= 10_000:  # untimed warm-up on small levels
        jumpgraph.build_batch(problem)
        jumpgraph.build_scalar(problem)
    for r in range(repeats):
        order = ("batch", "scalar") if r % 2 == 0 else ("scalar", "batch")
        for which in order:
            cold(problem)
            gc.collect()
            g = (jumpgraph.build_batch if which == "batch" else jumpgraph.build_scalar)(problem)
            times[which].append(g.build_ms)
            graphs[which] = g
    b, s = graphs["batch"], graphs["scalar"]
    identical = bool((b.nodes == s.nodes).all()) and b.edge_set() == s.edge_set()
    return {
        "ms_batch": median(times["batch"]),
        "ms_scalar": median(times["scalar"]),
        "runs_ms_batch": times["batch"],
        "runs_ms_scalar": times["scalar"],
        "speedup": ratio(median(times["scalar"]), median(times["batch"])),
        "edges": int(len(b.src)),
        "edges_scalar": int(len(s.src)),
        "nodes": int(len(b.nodes)),
        "identical": identical,
    }


def yn(flag: bool) -> str:
    return "yes" if flag else "[bold red]NO[/]"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs per engine on the largest example (default 5)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5], help="seeds of the 200 x 15 levels (default 1..5)")
    ap.add_argument("--repeats-generated", type=int, default=3, help="fast-engine runs per 200 x 15 level, and runs on 200 x 200 (default 3)")
    ap.add_argument("--sample-pairs", type=int, default=100, help="ordered ledge pairs checked pairwise per 200 x 15 level (default 100; 0: skip)")
    ap.add_argument("--pairwise-budget-s", type=float, default=120.0, help="seconds of pairwise PAA* on the 200 x 200 level (default 120; 0: skip)")
    ap.add_argument("--big", default="200x200:1", metavar="WxH:SEED", help="the big generated level (default 200x200:1)")
    ap.add_argument("--graph-repeats", type=int, default=3, help="runs per ground-graph builder (default 3)")
    ap.add_argument("--max-states", type=int, default=DEFAULT_MAX_EXPANSIONS, help="pairwise state limit per search (default: the CLI's)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the pair samples (default 0)")
    ap.add_argument("--json", type=Path, help="write every number to this JSON file")
    ap.add_argument("--width", type=int, default=180, help="console width for the tables")
    args = ap.parse_args(argv)

    console = Console(width=args.width, highlight=False, soft_wrap=True)
    info = machine_info()
    print_machine_info(console, info)
    physics = resolve_profile()
    console.print(f"physics: {physics.describe()}; agent 1x1; factor 1; bottom=floor; explain=False; caches cleared before every run (cold)")
    out: dict = {"machine": info, "settings": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}}
    failures: list[str] = []

    # 1. Largest shipped example ----------------------------------------------------------
    examples = [(p, load_level(p)) for p in sorted(EXAMPLES.rglob("*.txt"))]
    path, level = max(examples, key=lambda e: e[1].width * e[1].height)
    problem = Problem(level, physics)
    console.print(f"\n[bold]1. Largest shipped example:[/] {path.name} ({level.width} x {level.height}, "
                  f"{len(ledges_of(problem))} ledges), {args.repeats} interleaved runs per engine", style="")
    largest = [engines_side_by_side(problem, level, ap_mode, args.repeats, args.max_states) for ap_mode in (False, True)]
    t = Table(title=f"check_level on {path.name}: pairwise vs fast (median engine_ms)")
    for col in ("mode", "pairwise ms", "fast ms", "speedup", "identical", "pairs found", "pairwise searches", "target"):
        t.add_column(col, justify="left" if col in ("mode", "target") else "right")
    for r in largest:
        target = ""
        if r["mode"] == "all-pairs":
            ok = r["speedup"] >= TARGET_SPEEDUP
            target = f">= {TARGET_SPEEDUP:g}x: {'met' if ok else 'MISSED'}"
        t.add_row(r["mode"], fmt(r["ms_pairwise"]), fmt(r["ms_fast"]), fmt_x(r["speedup"]),
                  yn(r["identical"]), "-" if r["pairs"] is None else str(r["pairs"]), str(r["searches"]), target)
        for d in r["differences"]:
            failures.append(f"{path.name} {r['mode']}: {d}")
    console.print(t)
    out["largest_example"] = {"level": path.name, "width": level.width, "height": level.height, "modes": largest}

    # 2. 200 x 15 levels --------------------------------------------------------------------
    console.print(f"\n[bold]2. generate(200, 15, seed)[/] for seeds {args.seeds}: fast engine, "
                  f"median of {args.repeats_generated} interleaved runs per mode and seed")
    rows15 = []
    for seed in args.seeds:
        lv = generate(200, 15, seed)
        pb = Problem(lv, physics)
        spawn_ms, all_ms = [], []
        fast_sig = {}
        run_check(pb, lv, True, "fast", args.max_states)  # untimed warm-up
        for r in range(args.repeats_generated):
            order = (False, True) if r % 2 == 0 else (True, False)
            for ap_mode in order:
                rep = run_check(pb, lv, ap_mode, "fast", args.max_states)
                (all_ms if ap_mode else spawn_ms).append(rep.stats["engine_ms"])
                fast_sig[ap_mode] = signature(rep)
        # Cross-check against pairwise: spawn mode in full, all-pairs on a sample of pairs.
        rep_pw = run_check(pb, lv, False, "pairwise", args.max_states)
        spawn_diffs = differences(signature(rep_pw), fast_sig[False])
        fast_pairs = set(fast_sig[True]["pairs"])
        ledges = ledges_of(pb)
        all_pairs_list = [(a, b) for a in ledges for b in ledges if a != b]
        sample = random.Random(args.seed + seed).sample(all_pairs_list, min(args.sample_pairs, len(all_pairs_list)))
        smp = None
        if sample:
            sampler = PairwiseSampler(pb, args.max_states)
            sampler.run(sample, 0)
            smp = sampler.summary(fast_pairs)
        row = {
            "seed": seed, "ledges": len(ledges), "pairs_total": len(all_pairs_list),
            "pairs_reachable_fast": len(fast_pairs), "goal": fast_sig[False]["goal"],
            "ms_fast_spawn": median(spawn_ms), "ms_fast_all_pairs": median(all_ms),
            "runs_ms_fast_spawn": spawn_ms, "runs_ms_fast_all_pairs": all_ms,
            "ms_pairwise_spawn": rep_pw.stats["engine_ms"],
            "speedup_spawn": ratio(rep_pw.stats["engine_ms"], median(spawn_ms)),
            "spawn_identical": not spawn_diffs, "spawn_differences": spawn_diffs,
            "sample": smp,
        }
        rows15.append(row)
        failures += [f"200x15 seed {seed} spawn: {d}" for d in spawn_diffs]
        if smp:
            failures += [f"200x15 seed {seed} all-pairs sample: {m}" for m in smp["mismatches"]]
        console.print(f"  seed {seed} done", style="dim")
    t = Table(title="generate(200, 15, seed): engine_ms (fast: median of runs; pairwise: one run)")
    for col in ("seed", "ledges", "reachable pairs", "goal", "fast spawn ms", "fast all-pairs ms",
                "pairwise spawn ms", "speedup spawn", "spawn identical", "sampled pairs", "sample identical"):
        t.add_column(col, justify="right")
    for r in rows15:
        s = r["sample"]
        t.add_row(str(r["seed"]), str(r["ledges"]), f"{r['pairs_reachable_fast']}/{r['pairs_total']}", r["goal"],
                  fmt(r["ms_fast_spawn"]), fmt(r["ms_fast_all_pairs"]), fmt(r["ms_pairwise_spawn"]),
                  fmt_x(r["speedup_spawn"]), yn(r["spawn_identical"]),
                  "-" if not s else f"{s['sampled']}" + (f" ({s['unknown']} unknown)" if s["unknown"] else ""),
                  "-" if not s else yn(s["identical"]))
    med_spawn = median(r["ms_fast_spawn"] for r in rows15)
    med_all = median(r["ms_fast_all_pairs"] for r in rows15)
    t.add_row("median", "", "", "", fmt(med_spawn), fmt(med_all), fmt(median(r["ms_pairwise_spawn"] for r in rows15)),
              fmt_x(median(r["speedup_spawn"] for r in rows15)), "", "", "")
    console.print(t)
    worst = max(med_spawn, med_all)
    console.print(f"  target: a 200 x 15 level checks in < {TARGET_200x15_S * 1e3:g} ms of engine time: "
                  f"median spawn {fmt(med_spawn)} ms, all-pairs {fmt(med_all)} ms -> "
                  f"{'met' if worst < TARGET_200x15_S * 1e3 else 'MISSED'}")
    out["generated_200x15"] = {"rows": rows15, "median_ms_fast_spawn": med_spawn, "median_ms_fast_all_pairs": med_all}

    # 3. The big generated level ----------------------------------------------------------------
    dims, _, bseed = args.big.partition(":")
    bw, bh = (int(v) for v in dims.lower().split("x"))
    bseed = int(bseed or 1)
    lv = generate(bw, bh, bseed)
    pb = Problem(lv, physics)
    ledges = ledges_of(pb)
    all_pairs_list = [(a, b) for a in ledges for b in ledges if a != b]
    console.print(f"\n[bold]3. generate({bw}, {bh}, seed={bseed})[/]: {len(ledges)} ledges, "
                  f"{len(all_pairs_list)} ordered pairs, {int(pb.body.ground.sum())} ground positions")
    big_ms = {False: [], True: []}
    big_sig = {}
    order = list(all_pairs_list)
    random.Random(args.seed).shuffle(order)
    sampler = PairwiseSampler(pb, args.max_states)
    chunks = max(1, args.repeats_generated)
    if args.pairwise_budget_s > 0:
        console.print(f"  fast runs interleaved with {chunks} chunks of pairwise PAA* on a random sample of "
                      f"pairs, {args.pairwise_budget_s:g} s in all ...", style="dim")
    nxt = 0
    for r in range(chunks):
        modes = (True, False) if r % 2 == 0 else (False, True)
        for ap_mode in modes:
            rep = run_check(pb, lv, ap_mode, "fast", args.max_states)
            big_ms[ap_mode].append(rep.stats["engine_ms"])
            big_sig[ap_mode] = signature(rep)
        if args.pairwise_budget_s > 0:
            nxt = sampler.run(order, nxt, args.pairwise_budget_s / chunks, min_pairs=-(-10 // chunks))
    fast_pairs = set(big_sig[True]["pairs"])
    fast_all_ms = median(big_ms[True])
    big = {"width": bw, "height": bh, "seed": bseed, "ledges": len(ledges), "pairs_total": len(all_pairs_list),
           "pairs_reachable_fast": len(fast_pairs), "ms_fast_all_pairs": fast_all_ms,
           "ms_fast_spawn": median(big_ms[False]), "runs_ms_fast_all_pairs": big_ms[True],
           "runs_ms_fast_spawn": big_ms[False]}
    if args.pairwise_budget_s > 0:
        smp = sampler.summary(fast_pairs)
        extrapolated_ms = smp["mean_ms"] * len(all_pairs_list)
        big |= {"sample": smp, "ms_pairwise_all_pairs_EXTRAPOLATED": extrapolated_ms,
                "speedup_all_pairs_EXTRAPOLATED": ratio(extrapolated_ms, fast_all_ms)}
        failures += [f"{bw}x{bh} all-pairs sample: {m}" for m in smp["mismatches"]]
    t = Table(title=f"check_level on generate({bw}, {bh}, seed={bseed}), all-pairs mode")
    for col in ("engine", "engine time", "how", "pairs", "reachable", "identical"):
        t.add_column(col, justify="left" if col in ("engine", "how") else "right")
    t.add_row("fast", f"{fmt(fast_all_ms)} ms", f"median of {args.repeats_generated} runs (spawn mode: {fmt(big['ms_fast_spawn'])} ms)",
              str(len(all_pairs_list)), str(len(fast_pairs)), "")
    if "sample" in big:
        s = big["sample"]
        ext = big["ms_pairwise_all_pairs_EXTRAPOLATED"]
        t.add_row("pairwise (sample)", f"{fmt(s['elapsed_s'])} s",
                  f"{s['sampled']} pairs measured: mean {fmt(s['mean_ms'])} ms, median {fmt(s['median_ms'])} ms, max {fmt(s['max_ms'])} ms per pair",
                  str(s["sampled"]), f"{s['reachable_pairwise']} (fast: {s['reachable_fast']})"
                  + (f", {s['unknown']} unknown" if s["unknown"] else ""),
                  yn(s["identical"]) + " (on the sampled pairs)")
        t.add_row("pairwise (EXTRAPOLATED)", f"{fmt(ext / 1e3)} s = {fmt(ext / 3.6e6)} h",
                  f"mean per pair x {len(all_pairs_list)} pairs; speedup fast vs pairwise ~{fmt_x(big['speedup_all_pairs_EXTRAPOLATED'])} (extrapolated)",
                  str(len(all_pairs_list)), "", "")
    console.print(t)
    out["generated_big"] = big

    # 4. Ground-graph builders ------------------------------------------------------------------
    console.print(f"\n[bold]4. jumpgraph.build_batch vs build_scalar[/] ({args.graph_repeats} interleaved runs each, median build_ms)")
    targets = [(path.name, level)] + [(f"generate(200, 15, {s})", generate(200, 15, s)) for s in args.seeds] + [
        (f"generate({bw}, {bh}, {bseed})", lv)]
    rows_g = []
    for name, lvl in targets:
        g = graph_builders(Problem(lvl, physics), args.graph_repeats) | {"level": name, "width": lvl.width, "height": lvl.height}
        rows_g.append(g)
        if not g["identical"]:
            failures.append(f"build_batch and build_scalar differ on {name}: {g['edges']} vs {g['edges_scalar']} edges")
        console.print(f"  {name} done", style="dim")
    t = Table(title="Ground graph: build_batch vs build_scalar")
    for col in ("level", "dims", "ground nodes", "edges", "batch ms", "scalar ms", "speedup", "identical"):
        t.add_column(col, justify="left" if col == "level" else "right")
    for g in rows_g:
        t.add_row(g["level"], f"{g['width']}x{g['height']}", str(g["nodes"]), str(g["edges"]), fmt(g["ms_batch"]),
                  fmt(g["ms_scalar"]), fmt_x(g["speedup"]), yn(g["identical"]))
    console.print(t)
    out["graph_builders"] = rows_g

    if failures:
        console.print(f"\n[bold red]{len(failures)} difference(s) between engines or builders:[/]")
        for f in failures[:50]:
            console.print(f"  {f}")
    else:
        console.print("\nall comparisons identical (engines and builders)")
    out["failures"] = failures
    out["loadavg_at_end"] = machine_info()["loadavg_1_5_15"]
    console.print(f"loadavg(1/5/15 min) at the end: {out['loadavg_at_end']}")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2, default=str) + "\n")
        console.print(f"wrote {args.json}")
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
