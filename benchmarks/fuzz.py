"""Long fuzz runs of the real CLI (issue 17): generated hostile inputs (text, PNG and Tiled
levels, configurations, flags; see ``tests/fuzz/hostile.py``) run by the console script as
subprocesses under a memory limit and a timeout. Prints the cases run, the outcomes by exit
code, the crashes by kind (with a reproducer folder for each) and the slowest batches.

    python benchmarks/fuzz.py --cases 10000 --seed 1 --budget 3600 --out /tmp/fuzz

``--big`` adds large text levels (up to 2000 x 2000 and 5000 x 200 cells) to the mix. The
inputs of every batch stay under ``--out`` so that a crash can be replayed with the printed
command.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests" / "fuzz"), str(ROOT)]  # the checkout's paastar_cli
import hostile  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batch", type=int, default=15, help="files per `paastar check` run")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--budget", type=float, default=None, help="stop starting batches after this many seconds")
    ap.add_argument("--big", action="store_true", help="also large text levels (memory bounds)")
    ap.add_argument("--out", type=Path, default=None, help="keep the inputs here (default: a temporary folder)")
    ap.add_argument("--json", type=Path, default=None, help="also write the summary as JSON here")
    args = ap.parse_args(argv)

    out = args.out or Path(tempfile.mkdtemp(prefix="paastar-fuzz-"))
    if out.exists() and args.out is not None:
        shutil.rmtree(out)
    out.mkdir(parents=True)
    lock = threading.Lock()
    state = {"cases": 0, "batches": 0, "start": time.perf_counter()}

    def progress(o: hostile.Outcome) -> None:
        with lock:
            state["cases"] += len(o.cases)
            state["batches"] += 1
            if state["batches"] % 25 == 0:
                el = time.perf_counter() - state["start"]
                print(f"  {state['cases']} cases, {state['batches']} batches, {el:.0f} s", file=sys.stderr, flush=True)

    start = time.perf_counter()
    outcomes = hostile.campaign(
        args.seed, args.cases, out, batch=args.batch, big=args.big, budget=args.budget,
        workers=args.workers, report=progress,
    )
    elapsed = time.perf_counter() - start
    cases = sum(len(o.cases) for o in outcomes)
    kinds = Counter(c.kind for o in outcomes for c in o.cases)
    codes = Counter("timeout" if o.returncode is None else o.returncode for o in outcomes)
    crashes = Counter(kind for o in outcomes for kind, _ in o.crashes)
    example: dict[str, hostile.Outcome] = {}
    for o in outcomes:
        for kind, _ in o.crashes:
            example.setdefault(kind, o)

    print(f"paastar fuzz: seed {args.seed}, {cases} cases in {len(outcomes)} runs, {elapsed:.0f} s "
          f"({args.workers} workers, memory limit {hostile.MEMORY_LIMIT / 2**30:g} GiB, timeout {hostile.TIMEOUT:g} s)")
    print("\ncases by input kind")
    for k, n in sorted(kinds.items()):
        print(f"  {k:<22} {n:>6}")
    print("\nruns by exit code")
    for k, n in sorted(codes.items(), key=str):
        print(f"  {k!s:<22} {n:>6}")
    print("\ncrashes by kind" + ("" if crashes else ": none"))
    for kind, n in crashes.most_common():
        o = example[kind]
        print(f"  {kind:<40} {n:>5}   e.g. paastar {' '.join(o.command)}")
    print("\nslowest runs")
    for o in sorted(outcomes, key=lambda o: -o.seconds)[:8]:
        print(f"  {o.seconds:7.1f} s  exit {o.returncode!s:<4} {o.command[0]:<6} {', '.join(c.kind for c in o.cases)[:90]}")
    print(f"\ninputs kept in {out}")
    if args.json is not None:
        args.json.write_text(json.dumps({
            "seed": args.seed, "cases": cases, "runs": len(outcomes), "seconds": round(elapsed, 1),
            "kinds": dict(kinds), "exit_codes": {str(k): v for k, v in codes.items()},
            "crashes": dict(crashes),
            "slowest": [{"seconds": round(o.seconds, 2), "command": o.command[0], "kinds": [c.kind for c in o.cases]}
                        for o in sorted(outcomes, key=lambda o: -o.seconds)[:8]],
        }, indent=2))
    return 1 if crashes else 0


if __name__ == "__main__":
    sys.exit(main())
