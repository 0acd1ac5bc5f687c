"""``paastar check`` on the VGLC corpus, per game: CPU seconds per level of the whole command
(a child process, start-up included, ``--jobs 1``), this checkout against a baseline source
tree side by side (the runs alternate between the trees), the median of ``--repeats``.

Issue 11 asks that the moves (ladders, wrap, goal regions) cost at most twice the time per
level that the corpus check cost when it was filed; make the baseline from that commit:

    git archive 2a90940 | tar -x -C /tmp/corpus-base
    nice python benchmarks/bench_corpus.py --baseline /tmp/corpus-base --repeats 3

Each game runs with its legend and ``--profile smb-small-mario --factor 1`` (the flags of
the README's batch table), in each tree's default mode; the corpus is ../shared/corpus/vglc.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import ROOT, machine_info, median, print_machine_info  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

CORPUS = ROOT.parent / "shared" / "corpus" / "vglc"
LEGENDS = {"smb": "vglc-smb", "kid_icarus": "vglc-kid-icarus", "megaman": "vglc-megaman"}


def cpu_of(cmd: list[str], cwd: Path) -> tuple[float, int]:
    """CPU seconds (user + system) of one child process, and its exit code."""
    env = dict(os.environ, PYTHONPATH=str(cwd))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), done.returncode


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--baseline", type=Path, default=None, help="a source tree of another commit")
    ap.add_argument("--games", nargs="*", default=list(LEGENDS), help=f"of {', '.join(LEGENDS)}")
    args = ap.parse_args(argv)
    console = Console(width=140)
    if not CORPUS.is_dir():
        console.print(f"no corpus at {CORPUS}: nothing to measure")
        return 0
    print_machine_info(console, machine_info())
    trees = {"this checkout": ROOT}
    if args.baseline is not None:
        trees["baseline"] = args.baseline.resolve()
    table = Table(title="paastar check on the VGLC corpus: CPU s per level (median of the runs)")
    for col in ("game", "levels", *trees, *(["ratio"] if len(trees) > 1 else []), "exit codes"):
        table.add_column(col, justify="left" if col in ("game", "exit codes") else "right")
    for game in args.games:
        files = sorted(str(p) for p in (CORPUS / game / "levels").glob("*.txt"))
        if not files:
            continue
        flags = ["--legend", LEGENDS[game], "--profile", "smb-small-mario", "--factor", "1", "--jobs", "1"]
        runs: dict[str, list[float]] = {name: [] for name in trees}
        codes: dict[str, set[int]] = {name: set() for name in trees}
        for _ in range(args.repeats):
            for name, tree in trees.items():
                cpu, code = cpu_of([sys.executable, "-m", "paastar_cli", "check", *files, *flags], tree)
                runs[name].append(cpu / len(files))
                codes[name].add(code)
        per = {name: median(v) for name, v in runs.items()}
        row = [game, str(len(files)), *(f"{per[n]:.3f}" for n in trees)]
        if len(trees) > 1:
            row.append(f"{per['this checkout'] / per['baseline']:.2f}x")
        row.append("; ".join(f"{n}: {sorted(c)}" for n, c in codes.items()))
        table.add_row(*row)
        console.print(f"  {game}: done")
    console.print(table)
    console.print(f"loadavg at the end: {[round(v, 2) for v in os.getloadavg()]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
