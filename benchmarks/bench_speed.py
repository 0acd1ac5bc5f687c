"""Issue 13's whole-process targets, before and after, side by side: CPU seconds of real
``paastar check`` runs (start-up included), on this machine.

"Before" is another commit of this repository (``--before REF``, exported with ``git
archive`` to a temporary folder); "after" is this checkout. Every case runs ``--repeats``
times, before and after alternating (which goes first alternates too), each run in its own
child process under ``nice``; CPU is user + system of that child (``os.wait4``), peak memory
its max RSS. Both trees run with compiled bytecode, as an installed package has (``pip``
compiles ``.pyc`` at install): the cache goes to a temporary ``PYTHONPYCACHEPREFIX`` and an
untimed warm-up run fills it.

Cases (the levels are generated with ``paastar_cli.levels.generate``, seeded):

* ``check 200x15``: a 200 x 15 level with spawn and goal (target 2: <= 0.25 s CPU);
* ``all-pairs 126x172``: ``--all-pairs`` (target 4: <= 1.5 s CPU);
* ``vglc smb --jobs 2``: the 15 VGLC SMB levels, ``--legend vglc-smb --profile
  smb-small-mario --jobs 2`` (target 3: >= 20 levels a second, wall clock); skipped without
  the corpus;
* ``30 levels --jobs 1`` / ``--jobs 2``: 30 generated 200 x 14 levels (target 7: wall ratio
  >= 1.7; on a shared 2-core machine the wall clock is only as good as the machine is idle);
* ``all-pairs 400x400`` (target 6: <= 5 s CPU, <= 1 GB).

    python benchmarks/bench_speed.py [--before REF] [--repeats 3] [--cases check,allpairs,...]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _common import machine_info  # noqa: E402

CORPUS = ROOT.parent / "shared" / "corpus" / "vglc" / "smb" / "levels"
DEFAULT_BEFORE = "78f988f"  # main when issue 13's engine work started


def run(tree: Path, args: list[str], env: dict) -> dict:
    """One ``paastar`` run in ``tree``: CPU s, wall s, peak MB, exit code."""
    cmd = ["nice", sys.executable, "-m", "paastar_cli", *args]
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=tree, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
    rc = os.waitstatus_to_exitcode(status)
    if rc not in (0, 1):
        print(f"  {tree.name}: exit {rc}: {err.strip()[-300:]}", file=sys.stderr)
    return {"cpu": usage.ru_utime + usage.ru_stime, "wall": wall, "rss": usage.ru_maxrss / 1024, "rc": rc}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", default=DEFAULT_BEFORE, help="git ref of the 'before' tree (default: %(default)s)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cases", default="check,allpairs,vglc,jobs,big")
    ap.add_argument("--no-before", action="store_true", help="only this checkout")
    args = ap.parse_args()
    wanted = set(args.cases.split(","))

    from paastar_cli.levels.generate import generate
    from paastar_cli.levels.text import to_text

    info = machine_info()
    print(f"machine: {info['platform']}, python {info['python']}, cpu_count={info['cpu_count']}, "
          f"numpy {info['numpy']}, loadavg={info['loadavg_1_5_15']}")
    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        trees = {"after": ROOT}
        if not args.no_before:
            before = tmp / "before"
            before.mkdir()
            archive = subprocess.run(["git", "archive", args.before], cwd=ROOT, capture_output=True, check=True).stdout
            subprocess.run(["tar", "-x", "-C", str(before)], input=archive, check=True)
            trees = {"before": before, "after": ROOT}
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
        env.setdefault("COLUMNS", "160")

        def level(w: int, h: int, seed: int, name: str | None = None) -> Path:
            p = tmp / "levels" / (name or f"gen_{w}x{h}_s{seed}.txt")
            p.parent.mkdir(parents=True, exist_ok=True)
            if not p.exists():
                p.write_text(to_text(generate(w, h, seed=seed)))
            return p

        many = tmp / "many"
        many.mkdir()
        for s in range(1, 31):
            (many / f"gen_{s:02d}.txt").write_text(to_text(generate(200, 14, seed=s)))
        cases: list[tuple[str, list[str], int]] = []  # (name, args, levels)
        if "check" in wanted:
            cases.append(("check 200x15", ["check", str(level(200, 15, 1)), "--format", "json"], 1))
        if "allpairs" in wanted:
            cases.append(("all-pairs 126x172", ["check", str(level(126, 172, 1)), "--all-pairs", "--format", "json"], 1))
        if "vglc" in wanted and CORPUS.is_dir():
            vglc = ["check", str(CORPUS), "--legend", "vglc-smb", "--profile", "smb-small-mario", "--format", "json"]
            cases.append(("vglc smb (15) --jobs 2", [*vglc, "--jobs", "2"], 15))
        if "jobs" in wanted:
            cases.append(("30 levels --jobs 1", ["check", str(many), "--format", "json", "--jobs", "1"], 30))
            cases.append(("30 levels --jobs 2", ["check", str(many), "--format", "json", "--jobs", "2"], 30))
        if "big" in wanted:
            cases.append(("all-pairs 400x400", ["check", str(level(400, 400, 7)), "--all-pairs", "--format", "json"], 1))

        for tree in trees.values():  # warm-up: fills the bytecode cache
            run(tree, ["check", str(level(40, 12, 1)), "--format", "json"], env)
        results: dict[tuple[str, str], list[dict]] = {}
        for name, cargs, _ in cases:
            for i in range(args.repeats):
                order = list(trees.items()) if i % 2 == 0 else list(reversed(trees.items()))
                for label, tree in order:
                    results.setdefault((name, label), []).append(run(tree, cargs, env))
            print(f"  done: {name}", file=sys.stderr, flush=True)

    def med(name: str, label: str, key: str) -> float:
        runs = results.get((name, label), [])
        return statistics.median(r[key] for r in runs) if runs else float("nan")

    print()
    print(f"median of {args.repeats} runs each; CPU = user + system seconds of the whole process")
    print()
    print("| case | before CPU s | after CPU s | before/after | after wall s | after levels/s (wall) | after peak MB |")
    print("|---|---|---|---|---|---|---|")
    for name, _, n in cases:
        b, a = med(name, "before", "cpu"), med(name, "after", "cpu")
        wall = med(name, "after", "wall")
        print(f"| {name} | {b:.2f} | {a:.2f} | {b / a:.1f}x | {wall:.2f} | {n / wall:.1f} | {med(name, 'after', 'rss'):.0f} |")
    if "jobs" in wanted:
        for label in trees:
            w1, w2 = med("30 levels --jobs 1", label, "wall"), med("30 levels --jobs 2", label, "wall")
            print(f"{label}: --jobs 2 is {w1 / w2:.2f}x --jobs 1 in wall time on 30 levels ({w1:.2f} s -> {w2:.2f} s)")


if __name__ == "__main__":
    main()
