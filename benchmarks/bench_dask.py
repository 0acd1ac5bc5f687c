"""Dask against --jobs: `paastar check`'s per-file work on generated SMB-size levels (200 x 14
cells, the size of a VGLC Super Mario Bros. level, default profile) on a 2-worker
LocalCluster (what `--scheduler local` starts on this 2-core machine) and on a pool of 2
processes (what `--jobs 2` uses), plus each runner's start-up and its overhead on an empty
task.

The machine is shared and its load swings by a factor of two within minutes, so the two
runners take turns on chunks of `--chunk` levels (the order alternating every round) and
the table sums the rounds; results are checked equal chunk by chunk. Start-up (pool or
cluster) is measured apart, once, and is not in the per-level figures. Overhead per task =
(Dask time - pool time) / levels.

    python benchmarks/bench_dask.py [--levels 1000] [--chunk 100]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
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


def _comparable(results) -> list:
    from paastar_cli.reporting.json_format import check_file_dict

    return [
        (r.path, r.error, None if r.report is None else check_file_dict(r.report, timings=False))
        for r in results
    ]


def main() -> None:
    from paastar_cli.cluster import client_for, run_on_cluster
    from paastar_cli.commands.check import _check_one, _Job
    from paastar_cli.commands.common import command_line
    from paastar_cli.pipeline import CheckOptions

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, default=1000)
    ap.add_argument("--chunk", type=int, default=100)
    args = ap.parse_args()
    print(f"machine: {platform.platform()}, CPython {platform.python_version()}, "
          f"cpu_count={os.cpu_count()}, loadavg={[round(x, 2) for x in os.getloadavg()]}", flush=True)
    totals = {"--jobs 2 (process pool)": 0.0, "--scheduler local (2 workers)": 0.0}
    done = 0
    with tempfile.TemporaryDirectory(prefix="paastar-bench-dask-") as tmp:
        files = write_levels(Path(tmp), args.levels)
        options = CheckOptions(cli=command_line())
        jobs = [_Job(f, options, None) for f in files]
        t0 = time.perf_counter()
        pool = ProcessPoolExecutor(max_workers=2)
        list(pool.map(_noop, range(2)))
        pool_start = time.perf_counter() - t0
        t0 = time.perf_counter()
        with client_for("local", n_workers=2) as client:
            client.run(lambda: None)
            cluster_start = time.perf_counter() - t0
            print(f"start-up: process pool {pool_start:.2f} s, LocalCluster {cluster_start:.2f} s", flush=True)
            for rnd, lo in enumerate(range(0, len(jobs), args.chunk)):
                chunk = jobs[lo : lo + args.chunk]
                got = {}
                order = list(totals) if rnd % 2 == 0 else list(reversed(totals))
                for name in order:
                    t1 = time.perf_counter()
                    if name.startswith("--jobs"):
                        res = list(pool.map(_check_one, chunk, chunksize=1))
                    else:
                        res = list(run_on_cluster(_check_one, chunk, client))
                    totals[name] += time.perf_counter() - t1
                    got[name] = _comparable(res)
                a, b = got.values()
                assert a == b, "the runners disagree"
                done += len(chunk)
                print(f"  round {rnd + 1}: {done} levels, "
                      + ", ".join(f"{k} {v:.1f} s" for k, v in totals.items())
                      + f", loadavg {os.getloadavg()[0]:.1f}", flush=True)
            n = 2000
            t1 = time.perf_counter()
            list(pool.map(_noop, range(n), chunksize=1))
            empty_pool = (time.perf_counter() - t1) / n
            t1 = time.perf_counter()
            assert list(run_on_cluster(_noop, list(range(n)), client)) == list(range(n))
            empty_dask = (time.perf_counter() - t1) / n
        pool.shutdown()
    base = totals["--jobs 2 (process pool)"]
    print(f"\n{'runner':32} {'levels':>6} {'total s':>8} {'levels/s':>9} {'overhead/task ms':>17}")
    for name, t in totals.items():
        print(f"{name:32} {done:>6} {t:>8.1f} {done / t:>9.2f} {(t - base) / done * 1e3:>17.1f}")
    print(f"\nempty task ({n}): process pool {empty_pool * 1e3:.2f} ms, Dask {empty_dask * 1e3:.2f} ms per task")
    print(f"loadavg after: {[round(x, 2) for x in os.getloadavg()]}")


if __name__ == "__main__":
    main()
