"""Repair suggestions (issue 16): how often a fix is found, how many tiles it edits, how long
the search takes.

Target: under 2 s per Super Mario Bros.-size level (202 x 14 at the preset's factor 2) for a
one-tile fix, on one core.

Sections:

1. **Examples** — every shipped example (``examples/*.txt``, ``*.png``, ``examples/paper``,
   each with its own configuration) and every finding a repair answers (``goal``,
   ``softlock`` and ``unreachable`` categories): suggestions found, edits of the first, whether
   it was verified in the simulator, the search's time, local searches and re-checks.
2. **VGLC, one tile removed** — each level of ``../shared/corpus/vglc/smb`` (skipped when
   absent) with the ``vglc-smb`` legend and the ``smb-small-mario`` preset: solid tiles at the
   edge of a gap (removing one widens the gap) are removed one at a time, in a seeded random
   order, then other top-surface tiles, until the level has a finding the intact level lacks
   (goal, soft-lock or unreachable platform; at most ``--tries`` removals); then each new
   finding is repaired. A removal that breaks nothing is put back.
3. **Generated broken levels, SMB size** — ``generate(202, 14, seed)`` for ``--seeds`` seeds
   under the ``smb-small-mario`` preset (H 5, D 8.5 cells, g 49.4 cells/s², factor 2,
   ``--bottom pit``): the levels that fail the run (goal or soft-lock), repaired. This is the
   set the 2 s target was first measured on; few of them have a fix of 3 tiles or less.
4. **Generated passing levels, one tile removed** — the generated levels of section 3 that
   pass (of ``--removed-seeds``), broken as the VGLC levels are (section 2): a one-tile fix
   is known to exist (the tile put back), so this is the set the 2 s target is about.

Times are the repair search alone (``Repairer.suggest``: local searches, whole re-checks with
the fast engine, simulator replays), per failing level, summed over its failing findings;
the original check is timed apart (``check s``). Medians over levels. ``repair s`` is wall
time, ``cpu s`` this process's CPU time (``time.process_time``): on a shared, overloaded
machine the second is the fairer measure of the search's own cost; both are printed.

    python benchmarks/bench_repair.py
    python benchmarks/bench_repair.py --seeds 20 --json repair.json
    python benchmarks/bench_repair.py --whole   # every re-check whole, as before issue 16's speed work

Re-checks are incremental by default (``paastar_cli/repair/incremental.py``): only the
take-offs an edit can affect are rebuilt, starting from the check's own ground graph.
"""

from __future__ import annotations

import argparse
import gc
import json
import random
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(1, str(Path(__file__).resolve().parent.parent))  # this checkout's package

from _common import EXAMPLES, ROOT, fmt, machine_info, median, print_machine_info
from rich.console import Console
from rich.table import Table

from paastar_cli.analysis.engines import make_engine
from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.config import CommandLine
from paastar_cli.levels import Level, Tile
from paastar_cli.levels.generate import generate
from paastar_cli.physics import resolve_profile
from paastar_cli.pipeline import load_configured, problem_for, resolver
from paastar_cli.presets import PROFILES
from paastar_cli.repair import Repairer, TextNames, repairable, same_finding
from paastar_cli.search.filters import chains_for
from paastar_cli.search.problem import Problem

VGLC = ROOT.parent / "shared" / "corpus" / "vglc" / "smb"
TARGET_S = 2.0
FAILING = ("goal", "softlock")
ALL = ("goal", "softlock", "unreachable")


# --whole: re-check every edited level whole (the search before incremental re-checks).
INCREMENTAL = True


def checked(problem: Problem, level: Level):
    gc.collect()
    t0 = time.perf_counter()
    engine = make_engine("fast", problem, [level.goal] if level.goal is not None else [])
    report = check_level(problem, level.spawn, level.goal, engine=engine)
    # The check's ground graph rides with the report: the repair's incremental re-checks
    # start from it, as `check --suggest` does (its build is in check s, not repair s).
    return replace(report, stats={**report.stats, "graph": engine.graph}), time.perf_counter() - t0


def repair_level(name: str, problem: Problem, report, check_s: float, categories, names=None, only=None) -> dict:
    """Repair every finding of ``report`` in ``categories`` (or the findings ``only``); one row."""
    import inspect

    kwargs = {}
    if "incremental" in inspect.signature(Repairer).parameters:  # this script also runs on older checkouts
        kwargs = {"graph": report.stats.get("graph"), "incremental": INCREMENTAL}
    repairer = Repairer(problem, report, names=names, **kwargs)
    findings = repairable(report, categories) if only is None else only
    rows = []
    total = total_cpu = 0.0
    for f in findings:
        gc.collect()
        t0, c0 = time.perf_counter(), time.process_time()
        res = repairer.suggest(f)
        dt, cpu = time.perf_counter() - t0, time.process_time() - c0
        total += dt
        total_cpu += cpu
        first = res.suggestions[0] if res.suggestions else None
        rows.append({
            "rule": f.rule.id, "cell": list(f.cell), "found": first is not None,
            "edits": first.cost if first else None, "verified": bool(first and first.verified),
            "suggestions": len(res.suggestions), "seconds": dt, "cpu_s": cpu, "screened": res.screened,
            "rechecked": res.rechecked, "message": res.message,
            "first": first.describe() if first else None,
        })
    return {
        "level": name, "size": f"{problem.level.width}x{problem.level.height}", "factor": problem.factor,
        "check_s": check_s, "repair_s": total, "repair_cpu_s": total_cpu, "findings": rows,
        "fixed": bool(rows) and all(r["found"] for r in rows),
        "max_edits": max((r["edits"] or 0) for r in rows) if rows else 0,
    }


def examples(console: Console) -> list[dict]:
    out = []
    paths = sorted(EXAMPLES.glob("*.txt")) + sorted(EXAMPLES.glob("*.png")) + sorted((EXAMPLES / "paper").glob("*.txt"))
    for path in paths:
        settings = resolver(None, False).resolve(path, CommandLine.from_flags())
        level = load_configured(path, settings)
        problem = problem_for(level, settings, "exact")
        report, check_s = checked(problem, level)
        if not repairable(report, ALL):
            continue
        names = TextNames(path.read_text(), settings.text_legend().tiles) if path.suffix == ".txt" else None
        out.append(repair_level(str(path.relative_to(ROOT)), problem, report, check_s, ALL, names))
        console.print(f"  {path.name}: {len(out[-1]['findings'])} finding(s), {out[-1]['repair_s']:.2f} s", highlight=False)
    return out


def break_by_removal(problem_of, level: Level, rng: random.Random, tries: int):
    """See :func:`_break`: (removed cell, broken level, its problem, its report, check s,
    the new findings) or None."""
    intact, _ = checked(problem_of(level), level)
    return _break(problem_of, level, rng, tries, intact)


def _break(problem_of, level: Level, rng: random.Random, tries: int, intact):
    """Remove tiles at the edge of a gap (a solid tile with an empty one above and a column
    with nothing solid below beside it: removing it widens the gap by one) in a seeded
    order, then any other top-surface tile, until the level has a finding the intact level
    lacks (a repair's kind: goal, soft-lock, unreachable platform)."""
    solid = level.tiles == Tile.SOLID
    h, w = solid.shape

    def gap(x: int, y: int) -> bool:
        return 0 <= x < w and not solid[y:, x].any()

    tops = [(x, y) for y in range(1, h) for x in range(w)
            if solid[y, x] and not solid[y - 1, x] and (x, y - 1) not in (level.spawn, level.goal)]
    edges = [c for c in tops if gap(c[0] - 1, c[1]) or gap(c[0] + 1, c[1])]
    rest = [c for c in tops if c not in edges]
    rng.shuffle(edges)
    rng.shuffle(rest)
    tops = edges + rest
    for x, y in tops[:tries]:
        tiles = level.tiles.copy()
        tiles[y, x] = Tile.EMPTY
        broken = Level(tiles=tiles, source=f"{level.source} without {x},{y}", spawn=level.spawn, goal=level.goal)
        problem = problem_of(broken)
        report, check_s = checked(problem, broken)
        new = [f for f in repairable(report, ALL) if not any(same_finding(g, f) for g in intact.findings)]
        if new:
            return (x, y), broken, problem, report, check_s, new
    return None


def vglc(console: Console, tries: int, seed: int, limit: int | None, factor: int | None = None) -> list[dict]:
    if not VGLC.is_dir():
        console.print(f"  no VGLC corpus at {VGLC}: skipped")
        return []
    out = []
    for path in sorted((VGLC / "levels").glob("*.txt"))[:limit]:
        cli = CommandLine.from_flags(legend="vglc-smb", profile="smb-small-mario", factor=factor)
        settings = resolver(None, False).resolve(path, cli)
        level = load_configured(path, settings)
        got = break_by_removal(lambda lv, s=settings: problem_for(lv, s, "exact"), level, random.Random(f"{seed}:{path.stem}"), tries)
        if got is None:
            out.append({"level": path.stem, "broken": False})
            console.print(f"  {path.stem}: no removal of {tries} broke it", highlight=False)
            continue
        cell, _broken, problem, report, check_s, new = got
        row = repair_level(path.stem, problem, report, check_s, ALL, only=new)
        row.update(broken=True, removed=list(cell))
        out.append(row)
        console.print(f"  {path.stem}: removed {cell}, {len(row['findings'])} new finding(s), repair {row['repair_s']:.2f} s", highlight=False)
    return out


def generated(console: Console, seeds: int, width: int) -> list[dict]:
    out = []
    preset = PROFILES["smb-small-mario"].values
    physics = resolve_profile(preset["jump_height"], preset["jump_distance"], preset["gravity"])
    for seed in range(seeds):
        level = generate(width, 14, seed)
        if level.spawn is None or level.goal is None:
            continue
        problem = Problem(level, physics, factor=preset["factor"], bottom=preset["bottom"], chains=chains_for("exact"))
        report, check_s = checked(problem, level)
        if not repairable(report, FAILING):
            continue
        out.append(repair_level(f"generate({width}, 14, {seed})", problem, report, check_s, FAILING))
        r = out[-1]
        console.print(f"  seed {seed}: {len(r['findings'])} failing finding(s), repair {r['repair_s']:.2f} s "
                      f"(cpu {r['repair_cpu_s']:.2f} s), fixed: {r['fixed']}", highlight=False)
    console.print(f"  {len(out)} of {seeds} generated levels fail the run", highlight=False)
    return out


def generated_removed(console: Console, seeds: int, width: int, tries: int, seed: int) -> list[dict]:
    """Generated SMB-size levels that pass, broken by one removed tile (:func:`_break`): a
    one-tile fix is known to exist (putting the tile back), so this is the set the 2 s
    target is about."""
    out = []
    preset = PROFILES["smb-small-mario"].values
    physics = resolve_profile(preset["jump_height"], preset["jump_distance"], preset["gravity"])

    def problem_of(lv: Level) -> Problem:
        return Problem(lv, physics, factor=preset["factor"], bottom=preset["bottom"], chains=chains_for("exact"))

    for s in range(seeds):
        level = generate(width, 14, s)
        if level.spawn is None or level.goal is None:
            continue
        intact, _ = checked(problem_of(level), level)
        if repairable(intact, FAILING):
            continue  # already failing: section 3
        got = _break(problem_of, level, random.Random(f"{seed}:{s}"), tries, intact)
        if got is None:
            console.print(f"  seed {s}: no removal of {tries} broke it", highlight=False)
            continue
        cell, _broken, problem, report, check_s, new = got
        row = repair_level(f"generate({width}, 14, {s}) - {cell[0]},{cell[1]}", problem, report, check_s, ALL, only=new)
        row.update(broken=True, removed=list(cell))
        out.append(row)
        console.print(f"  seed {s}: removed {cell}, {len(row['findings'])} new finding(s), repair {row['repair_s']:.2f} s "
                      f"(cpu {row['repair_cpu_s']:.2f} s)", highlight=False)
    return out


def table(console: Console, title: str, rows: list[dict]) -> None:
    t = Table(title=title)
    for c in ("level", "size", "f", "finding", "found", "edits", "verified", "repair s", "cpu s", "screens", "re-checks", "first suggestion"):
        t.add_column(c, justify="right" if c in ("f", "edits", "repair s", "cpu s", "screens", "re-checks") else "left")
    for r in rows:
        if not r.get("findings"):
            continue
        for i, f in enumerate(r["findings"]):
            t.add_row(
                r["level"] if i == 0 else "", r["size"] if i == 0 else "", str(r["factor"]) if i == 0 else "",
                f"{f['rule']} {f['cell'][0]},{f['cell'][1]}", "yes" if f["found"] else "no",
                "-" if f["edits"] is None else str(f["edits"]), "yes" if f["verified"] else "no",
                fmt(f["seconds"]), fmt(f["cpu_s"]), str(f["screened"]), str(f["rechecked"]), f["first"] or f["message"],
            )
    console.print(t)


def summary(console: Console, sections: dict[str, list[dict]]) -> None:
    t = Table(title="summary (per failing level; times are medians)")
    for c in ("set", "levels", "all fixed", "findings", "found", "verified", "median edits", "median repair s", "median cpu s", "max repair s", "median check s", f"1-tile fixes < {TARGET_S:g} s (cpu)"):
        t.add_column(c, justify="right" if c != "set" else "left")
    for name, rows in sections.items():
        rows = [r for r in rows if r.get("findings")]
        fs = [f for r in rows for f in r["findings"]]
        one = [r for r in rows if r["fixed"] and r["max_edits"] == 1]
        t.add_row(
            name, str(len(rows)), str(sum(r["fixed"] for r in rows)), str(len(fs)),
            str(sum(f["found"] for f in fs)), str(sum(f["verified"] for f in fs)),
            fmt(median(f["edits"] for f in fs if f["edits"])), fmt(median(r["repair_s"] for r in rows)),
            fmt(median(r["repair_cpu_s"] for r in rows)),
            fmt(max((r["repair_s"] for r in rows), default=float("nan"))), fmt(median(r["check_s"] for r in rows)),
            f"{sum(r['repair_s'] < TARGET_S for r in one)}/{len(one)} ({sum(r['repair_cpu_s'] < TARGET_S for r in one)}/{len(one)})",
        )
    console.print(t)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=12, help="generated levels to try")
    ap.add_argument("--gen-width", type=int, default=202)
    ap.add_argument("--tries", type=int, default=8, help="removals tried per VGLC level")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--vglc-levels", type=int, default=None, help="only the first N VGLC SMB levels")
    ap.add_argument("--vglc-factor", type=int, default=None, help="VGLC at this --factor [default: the preset's 2]")
    ap.add_argument("--skip", nargs="*", default=(), choices=("examples", "vglc", "generated", "removed"))
    ap.add_argument("--removed-seeds", type=int, default=40, help="generated levels tried for section 4")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--whole", action="store_true",
                    help="re-check every edited level whole (no incremental re-check), for a before/after comparison")
    args = ap.parse_args(argv)
    global INCREMENTAL
    INCREMENTAL = not args.whole
    console = Console(width=200)
    info = machine_info()
    print_machine_info(console, info)
    sections: dict[str, list[dict]] = {}
    if "examples" not in args.skip:
        console.print("examples:")
        sections["examples"] = examples(console)
        table(console, "1. shipped examples, every repairable finding", sections["examples"])
    if "vglc" not in args.skip:
        console.print("VGLC SMB, one tile removed:")
        sections["vglc-smb"] = vglc(console, args.tries, args.seed, args.vglc_levels, args.vglc_factor)
        table(console, "2. VGLC SMB with a tile removed (the findings the removal made)", sections["vglc-smb"])
    if "generated" not in args.skip:
        console.print("generated:")
        sections["generated"] = generated(console, args.seeds, args.gen_width)
        table(console, "3. generated broken levels (failing findings)", sections["generated"])
    if "removed" not in args.skip:
        console.print("generated, one tile removed:")
        sections["gen-removed"] = generated_removed(console, args.removed_seeds, args.gen_width, args.tries, args.seed)
        table(console, "4. generated passing levels with a tile removed (the findings the removal made)", sections["gen-removed"])
    summary(console, sections)
    if args.json:
        args.json.write_text(json.dumps({"machine": info, "sections": sections}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
