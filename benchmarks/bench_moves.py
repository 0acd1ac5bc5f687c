"""``paastar check`` with the moves that start air times in mid-air off and on: the CPU
seconds of the whole command (a child process: start-up, load, search, report) per shipped
example, the median of ``--repeats`` interleaved runs, side by side, with ratios to the
default (moves off).

Configurations: ``off`` (the default), ``air`` (``--air-jumps 1``), ``wall``
(``--wall-jump``), ``both`` (``--air-jumps 1 --wall-jump --wall-slide-speed 3``). With
``--baseline DIR`` (a source tree of another commit, e.g. ``git archive main | tar -x -C
DIR``) the default is also run from there (``baseline``): the default must cost what it
cost before the moves existed.

    nice python benchmarks/bench_moves.py
    nice python benchmarks/bench_moves.py --baseline /tmp/main-src --repeats 5
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import EXAMPLES, ROOT, machine_info, median, print_machine_info  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

CONFIGS = {
    "off": [],
    "air": ["--air-jumps", "1"],
    "wall": ["--wall-jump"],
    "both": ["--air-jumps", "1", "--wall-jump", "--wall-slide-speed", "3"],
}


def cpu_of(cmd: list[str], cwd: Path, env: dict) -> tuple[float, int]:
    """CPU seconds (user + system) of one child process, and its exit code."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, done.returncode


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--baseline", type=Path, default=None, help="a source tree to run the default from")
    args = ap.parse_args(argv)
    console = Console(width=140)
    print_machine_info(console, machine_info())
    files = sorted(p for p in EXAMPLES.glob("*.txt"))
    runs: dict[tuple[str, str], list[float]] = {}
    codes: dict[tuple[str, str], set[int]] = {}
    configs = dict(CONFIGS)
    trees = {name: ROOT for name in configs}
    if args.baseline is not None:
        configs = {"baseline": [], **configs}
        trees["baseline"] = args.baseline.resolve()
    for rep in range(args.repeats):
        order = list(configs) if rep % 2 == 0 else list(reversed(configs))
        for f in files:
            for name in order:
                tree = trees[name]
                env = {**os.environ, "PYTHONPATH": str(tree)}
                cmd = [sys.executable, "-m", "paastar_cli", "check", str(f), "--no-config", "--format", "json", *configs[name]]
                cpu, code = cpu_of(cmd, tree, env)
                runs.setdefault((f.name, name), []).append(cpu)
                codes.setdefault((f.name, name), set()).add(code)
    table = Table(title=f"paastar check CPU seconds per example (median of {args.repeats}; exit codes in brackets)")
    table.add_column("example")
    for name in configs:
        table.add_column(name, justify="right")
    for name in configs:
        if name != "off":
            table.add_column(f"{name}/off", justify="right")
    totals = {name: 0.0 for name in configs}
    for f in files:
        meds = {name: median(runs[(f.name, name)]) for name in configs}
        for name in configs:
            totals[name] += meds[name]
        row = [f.name]
        row += [f"{meds[n]:.2f} [{','.join(map(str, sorted(codes[(f.name, n)])))}]" for n in configs]
        row += [f"{meds[n] / meds['off']:.2f}x" for n in configs if n != "off"]
        table.add_row(*row)
    table.add_row("total", *[f"{totals[n]:.2f}" for n in configs], *[f"{totals[n] / totals['off']:.2f}x" for n in configs if n != "off"])
    console.print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
