"""How good is the --max-memory estimate? For seeded generated levels, the estimate paastar
makes before allocating (paastar_cli/memory.py: step 1 per search cell, step 2 per sampled
(take-off, reached cell) pair) beside the peak RSS of a real `paastar check` of the level in a
child process (start-up included, about 100 MB; the budget is counted above start-up).

    python benchmarks/memory_estimate.py [--sizes 80x50 160x100 200x200] [--factor 1]
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from paastar_cli import memory  # noqa: E402
from paastar_cli.levels import to_text  # noqa: E402
from paastar_cli.levels.generate import generate  # noqa: E402
from paastar_cli.physics import resolve_profile  # noqa: E402
from paastar_cli.search.filters import TRAJECTORY_MODES  # noqa: E402
from paastar_cli.search.problem import Problem  # noqa: E402


def peak_rss_mb(level: Path, factor: int) -> tuple[float, float, int]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    start = time.perf_counter()
    r = subprocess.run(
        [sys.executable, "-m", "paastar_cli", "check", str(level), "--no-config", "--factor", str(factor),
         "--format", "json", "--no-timings", "--max-memory", "64G"],
        capture_output=True, cwd=ROOT, check=False,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of children is the max over all children so far: run the sizes smallest first
    return max(after, before) / 1024, time.perf_counter() - start, r.returncode


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", nargs="*", default=["80x50", "160x100", "200x200"])
    ap.add_argument("--factor", type=int, default=1)
    args = ap.parse_args()
    print("| level | cells | step 1 MB | step 2 MB | estimate MB | peak RSS MB (child) | exit | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for size in args.sizes:
            w, h = (int(v) for v in size.split("x"))
            level = generate(w, h, seed=1)
            path = Path(tmp) / f"g{w}x{h}.txt"
            path.write_text(to_text(level))
            s1 = memory.grid_estimate(w, h, args.factor)
            problem = Problem(level, resolve_profile(), factor=args.factor, chains=TRAJECTORY_MODES["exact"])
            s2 = memory.reach_estimate(problem)
            rss, wall, rc = peak_rss_mb(path, args.factor)
            print(f"| {w} x {h} | {w * h:,} | {s1 / 2**20:.0f} | {s2 / 2**20:.0f} | {(s1 + s2) / 2**20:.0f} | "
                  f"{rss:.0f} | {rc} | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    main()
