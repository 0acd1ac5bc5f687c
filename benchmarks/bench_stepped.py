"""CPU seconds of ``paastar check --profile mario-ai-small`` per level of the VGLC Super Mario
Bros. corpus (../shared/corpus/vglc/smb/levels, read in place; nothing is copied).

Each level is checked in a fresh child process (``python -m paastar_cli check LEVEL
--legend vglc-smb --profile mario-ai-small --format json --no-timings``), so each figure is
the whole command's CPU time (user + system of the child: start-up, load, the stepped graph
build, findings), as ``time`` would report it. ``--repeats N`` runs each level N times and
prints the median. The verdicts are printed beside the times, so a faster build that changed
an answer shows in the table (tests/sim/test_stepped_speed.py holds the answers).

    nice python benchmarks/bench_stepped.py [--repeats 1] [--levels mario-1-1 mario-1-2]

``--graph`` instead times only the stepped ground graph of each level (every platform's
programs played), in this process, with the reference tick (``ReferenceTickSim``, the
framework-shaped code) and the fast one (``TickSim``) side by side, alternating which goes
first, and checks that both give the same edges.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SMB = ROOT.parent / "shared" / "corpus" / "vglc" / "smb" / "levels"


def child_cpu(cmd: list[str]) -> tuple[float, str]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, out.stdout


def graph_table(levels: list[Path]) -> int:
    import time

    from paastar_cli.config import CommandLine, resolve
    from paastar_cli.pipeline import load
    from paastar_cli.stepped import MARIO_AI_SMALL, ReferenceTickSim, TickSim, ground_graph

    print(f"{'level':<12} {'reference s':>11} {'fast s':>7} {'ratio':>6} {'ticks':>9}")
    ratios, refs, fasts = [], [], []
    for k, p in enumerate(levels):
        level = load(p, resolve(p, None, CommandLine.from_flags(legend="vglc-smb")))
        times: dict[str, float] = {}
        edges = {}
        order = (ReferenceTickSim, TickSim) if k % 2 == 0 else (TickSim, ReferenceTickSim)
        for sim in order:
            g = ground_graph(level, MARIO_AI_SMALL)
            g.sim = sim(g.sim.world, MARIO_AI_SMALL)
            t0 = time.process_time()
            for pl in g.platforms:
                g.out_edges(pl.index)
            times[sim.__name__] = time.process_time() - t0
            edges[sim.__name__] = g.edges
        if edges["TickSim"] != edges["ReferenceTickSim"]:
            print(f"{p.stem}: the edges differ", file=sys.stderr)
            return 1
        r, f = times["ReferenceTickSim"], times["TickSim"]
        refs.append(r)
        fasts.append(f)
        ratios.append(r / f)
        print(f"{p.stem:<12} {r:>11.2f} {f:>7.2f} {r / f:>6.2f} {g.ticks:>9}")
    print(f"median: reference {statistics.median(refs):.2f} s, fast {statistics.median(fasts):.2f} s, "
          f"ratio {statistics.median(ratios):.2f}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--levels", nargs="*", default=None, help="level stems (default: all 15)")
    ap.add_argument("--graph", action="store_true", help="time the graph build, reference vs fast tick")
    args = ap.parse_args()
    if not SMB.is_dir():
        print(f"no VGLC SMB corpus at {SMB}", file=sys.stderr)
        return 2
    levels = sorted(SMB.glob("*.txt"))
    if args.levels:
        levels = [p for p in levels if p.stem in args.levels]
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}")
    if args.graph:
        sys.path.insert(0, str(ROOT))
        return graph_table(levels)
    print(f"{'level':<12} {'size':>8} {'goal':>10} {'platforms':>9} {'played':>6} {'ticks':>9} {'CPU s':>7}")
    total = []
    for p in levels:
        cmd = [sys.executable, "-m", "paastar_cli", "check", str(p), "--legend", "vglc-smb",
               "--profile", "mario-ai-small", "--format", "json", "--no-timings"]
        times, doc = [], None
        for _ in range(args.repeats):
            cpu, out = child_cpu(cmd)
            times.append(cpu)
            doc = json.loads(out)
        assert doc is not None
        f = doc["files"][0]
        st = f["stats"]
        med = statistics.median(times)
        total.append(med)
        print(f"{p.stem:<12} {f['width']:>4}x{f['height']:<3} {f['goal_status']:>10} {len(f['platforms']):>9} "
              f"{st.get('platforms_played', 0):>6} {st.get('ticks_simulated', 0):>9} {med:>7.2f}")
    print(f"median {statistics.median(total):.2f} CPU s per level, total {sum(total):.1f} CPU s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
