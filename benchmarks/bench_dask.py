"""Dask against --jobs: `paastar check` on generated SMB-size levels (200 x 14 cells, the
size of a VGLC Super Mario Bros. level) with `--jobs 2` and with `--scheduler local` (a
LocalCluster of 2 single-threaded worker processes on this 2-core machine), plus the bare
per-task overhead of each runner on a task that does nothing.

Each configuration runs the real command in a subprocess (start-up and, for Dask, the
cluster's start-up included), `--repeats` times, alternating; the table gives the median
wall time, levels per second and the overhead per task: (wall time of the configuration -
wall time of --jobs 2) / levels for the real run, and wall time / tasks for the empty task.

    python benchmarks/bench_dask.py [--levels 1000] [--repeats 1]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

WIDTH, HEIGHT = 200, 14


def _noop(x: int) -> int:
    return x


def write_levels(folder: Path, n: int) -> list[Path]:
    from paastar_cli.levels.generate import generate
    from paastar_cli.levels.text import to_text

    out = []
    for seed in range(n):
        p = folder / f"gen-{seed:04d}.txt"
        p.write_text(to_text(generate(WIDTH, HEIGHT, seed)), encoding="utf-8")
        out.append(p)
    return out


def run_check(folder: Path, flags: list[str]) -> float:
    cmd = [sys.executable, "-m", "paastar_cli", "check", str(folder), "--format", "json",
           "--fail-on", "none", *flags]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=ROOT, check=False)
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"paastar check {' '.join(flags)} failed ({proc.returncode}): {proc.stderr[-500:]}")
    return elapsed


def empty_tasks(n: int) -> dict[str, float]:
    """Seconds per empty task: ProcessPoolExecutor (2 processes) and a 2-worker LocalCluster
    (each timed after its workers are up)."""
    from paastar_cli.cluster import client_for, run_on_cluster
    from paastar_cli.commands.inputs import run_all

    out = {}
    t0 = time.perf_counter()
    list(run_all(_noop, list(range(n)), 2))
    out["--jobs 2 (pool start included)"] = (time.perf_counter() - t0) / n
    t0 = time.perf_counter()
    with client_for("local", n_workers=2) as client:
        out["cluster start-up, s"] = time.perf_counter() - t0
        client.run(lambda: None)
        t1 = time.perf_counter()
        assert list(run_on_cluster(_noop, list(range(n)), client)) == list(range(n))
        out["--scheduler local (cluster up)"] = (time.perf_counter() - t1) / n
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=1)
    args = ap.parse_args()
    print(f"machine: {platform.platform()}, CPython {platform.python_version()}, "
          f"cpu_count={os.cpu_count()}, loadavg={[round(x, 2) for x in os.getloadavg()]}")
    configs = {"--jobs 2": ["--jobs", "2"], "--scheduler local": ["--scheduler", "local"]}
    times: dict[str, list[float]] = {k: [] for k in configs}
    with tempfile.TemporaryDirectory(prefix="paastar-bench-dask-") as tmp:
        folder = Path(tmp)
        files = write_levels(folder, args.levels)
        print(f"{len(files)} generated levels of {WIDTH}x{HEIGHT} cells (seeds 0..{len(files) - 1})")
        for _ in range(args.repeats):
            for name, flags in configs.items():
                times[name].append(run_check(folder, flags))
                print(f"  {name}: {times[name][-1]:.1f} s", flush=True)
    base = statistics.median(times["--jobs 2"])
    print(f"\n{'runner':20} {'levels':>6} {'median s':>9} {'levels/s':>9} {'overhead/task ms':>17}")
    for name, ts in times.items():
        med = statistics.median(ts)
        over = (med - base) / args.levels * 1e3
        print(f"{name:20} {args.levels:>6} {med:>9.1f} {args.levels / med:>9.2f} {over:>17.1f}")
    print(f"loadavg after: {[round(x, 2) for x in os.getloadavg()]}")
    n = min(args.levels, 1000)
    print(f"\nempty tasks ({n}):")
    for name, v in empty_tasks(n).items():
        unit = "s" if name.endswith(", s") else "ms/task"
        print(f"  {name:34} {v if unit == 's' else v * 1e3:8.2f} {unit}")


if __name__ == "__main__":
    main()
