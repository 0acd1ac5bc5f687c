"""Start-up cost of the command line (issue 13, target 1): CPU seconds of whole processes.

Runs each command N times, interleaved (one round runs every command once, in turn, so
machine noise hits all of them alike), and prints the median CPU time (user + system of the
child, from ``os.wait4``'s rusage) and wall time of each, with its ratio to the baseline
``python -c "import numpy, PIL.Image"`` — the libraries any picture-drawing level tool
loads. The target is ``paastar --version`` and ``paastar check --help`` within 1.2x of it.

    python benchmarks/bench_startup.py            # 15 rounds
    python benchmarks/bench_startup.py --runs 31

The commands run as ``python -m paastar_cli`` from this checkout (the console script adds
only its own small import of ``paastar_cli.cli``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

from _common import ROOT, fmt, median, ratio

COMMANDS: list[tuple[str, list[str]]] = [
    ('python -c "import numpy, PIL.Image"', [sys.executable, "-c", "import numpy, PIL.Image"]),
    ('python -c "pass"', [sys.executable, "-c", "pass"]),
    ("paastar --version", [sys.executable, "-m", "paastar_cli", "--version"]),
    ("paastar check --help", [sys.executable, "-m", "paastar_cli", "check", "--help"]),
    ("paastar --help", [sys.executable, "-m", "paastar_cli", "--help"]),
    (
        "paastar check examples/clean.txt",
        [sys.executable, "-m", "paastar_cli", "check", str(ROOT / "examples" / "clean.txt")],
    ),
]


def run_once(argv: list[str]) -> tuple[float, float]:
    """CPU (user + system) and wall seconds of one run of ``argv``."""
    start = time.perf_counter()
    proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    return usage.ru_utime + usage.ru_stime, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15, help="rounds (each runs every command once)")
    args = parser.parse_args()
    cpu: dict[str, list[float]] = {name: [] for name, _ in COMMANDS}
    wall: dict[str, list[float]] = {name: [] for name, _ in COMMANDS}
    for _, argv in COMMANDS:  # warm the file cache once
        run_once(argv)
    for _ in range(args.runs):
        for name, argv in COMMANDS:
            c, w = run_once(argv)
            cpu[name].append(c)
            wall[name].append(w)
    base = median(cpu[COMMANDS[0][0]])
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cpus, loadavg {load}, {args.runs} runs each")
    print(f"{'command':<40} {'CPU s (median)':>15} {'wall s (median)':>16} {'CPU / baseline':>15}")
    for name, _ in COMMANDS:
        c, w = median(cpu[name]), median(wall[name])
        print(f"{name:<40} {fmt(c):>15} {fmt(w):>16} {fmt(ratio(c, base)) + 'x':>15}")


if __name__ == "__main__":
    main()
