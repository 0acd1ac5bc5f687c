"""How `paastar check` grows with the level: CPU time and peak memory against cells.

Generates seeded square-ish levels from about 10^3 to 10^6 cells (the SMB-like generator of
``paastar_cli.levels.generate``), writes each as a text level, and runs the real command on it
in a subprocess (start-up included), once with the spawn and goal the generator placed
("spawn" mode) and once with ``--all-pairs``. Each run is capped in memory
(``--max-rss-gb``, via RLIMIT_AS) and time (``--timeout``); a run that hits a cap is reported
as such, not dropped. CPU is user+system seconds of the child, peak memory its max RSS.

The table gives the median of ``--repeats`` runs per size, and a least-squares slope of
log(CPU) and log(memory) against log(cells) over the sizes that finished. ``--plot PATH`` draws
both curves on log-log axes (PNG).

    python benchmarks/bench_growth.py [--repeats 1] [--max-cells 1000000] [--plot docs/images/growth.png]
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _common import machine_info  # noqa: E402

SIDES = [(40, 25), (80, 50), (160, 100), (200, 200), (400, 400), (1000, 1000)]


def measure(level: Path, extra: list[str], timeout: float, max_rss_gb: float) -> dict:
    """One `paastar check` in a child process: status, wall and CPU seconds, peak RSS (MB),
    read from that child's own rusage (os.wait4), so runs never mix."""
    limit = int(max_rss_gb * 1024**3)

    def cap() -> None:  # runs in the child before exec
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    cmd = [sys.executable, "-m", "paastar_cli", "check", str(level), "--format", "json", *extra]
    with tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=err, preexec_fn=cap)
        timer = threading.Timer(timeout, proc.kill)
        timer.start()
        _, status, usage = os.wait4(proc.pid, 0)
        timer.cancel()
        wall = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        tail = err.read().decode(errors="replace")[-300:]
    rc = proc.returncode
    state = "ok"
    if wall >= timeout and rc < 0:
        state = "timeout"
    elif rc not in (0, 1):
        state = "memory" if "Memory" in tail or rc < 0 else f"exit {rc}"
    return {"rc": rc, "status": state, "wall": wall, "cpu": usage.ru_utime + usage.ru_stime,
            "rss_mb": usage.ru_maxrss / 1024, "stderr": tail}


def slope(points: list[tuple[float, float]]) -> float:
    """Least-squares slope of log(y) on log(x)."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = statistics.fmean(p[0] for p in pts)
    my = statistics.fmean(p[1] for p in pts)
    num = sum((x - mx) * (y - my) for x, y in pts)
    den = sum((x - mx) ** 2 for x, _ in pts)
    return num / den if den else float("nan")


def plot(rows: list[dict], out: Path) -> None:
    """Two log-log panels (CPU s, peak MB) against cells, one line per mode."""
    from PIL import Image, ImageDraw

    from paastar_cli.atomic import write_atomic

    W, H, M = 900, 420, 60
    im = Image.new("RGB", (W, H), "white")
    d = ImageDraw.Draw(im)
    colours = {"spawn": (30, 110, 200), "all-pairs": (200, 60, 40)}
    panels = [("cpu", "CPU seconds"), ("rss_mb", "peak memory (MB)")]
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return
    xs = [math.log10(r["cells"]) for r in ok]
    x0, x1 = math.floor(min(xs)), math.ceil(max(xs))
    for i, (key, title) in enumerate(panels):
        left = M + i * (W // 2)
        right = left + W // 2 - M - 20
        top, bottom = 40, H - M
        vals = [math.log10(max(r[key], 1e-3)) for r in ok]
        y0, y1 = math.floor(min(vals)), math.ceil(max(vals))
        if y1 == y0:
            y1 += 1

        # Called only within this iteration, so the loop variables it reads are current.
        def px(lx: float, ly: float) -> tuple[float, float]:
            return (
                left + (lx - x0) / max(x1 - x0, 1) * (right - left),  # noqa: B023
                bottom - (ly - y0) / (y1 - y0) * (bottom - top),  # noqa: B023
            )

        d.rectangle([left, top, right, bottom], outline=(0, 0, 0))
        d.text((left, 15), f"{title} vs cells (log-log)", fill=(0, 0, 0))
        for e in range(x0, x1 + 1):
            x, _ = px(e, y0)
            d.line([x, bottom, x, bottom + 5], fill=(0, 0, 0))
            d.text((x - 12, bottom + 8), f"1e{e}", fill=(0, 0, 0))
        for e in range(y0, y1 + 1):
            _, y = px(x0, e)
            d.line([left - 5, y, left, y], fill=(0, 0, 0))
            d.text((left - 40, y - 6), f"1e{e}", fill=(0, 0, 0))
        for j, (mode, colour) in enumerate(colours.items()):
            pts = [px(math.log10(r["cells"]), math.log10(max(r[key], 1e-3))) for r in ok if r["mode"] == mode]
            if len(pts) > 1:
                d.line(pts, fill=colour, width=2)
            for x, y in pts:
                d.ellipse([x - 3, y - 3, x + 3, y + 3], fill=colour)
            d.text((left + 10, top + 8 + 14 * j), mode, fill=colour)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(out, lambda fh: im.save(fh, format="PNG"), what="the plot")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--max-cells", type=int, default=1_000_000)
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per run")
    ap.add_argument("--max-rss-gb", type=float, default=8.0, help="address-space cap per run")
    ap.add_argument("--modes", default="spawn,all-pairs")
    ap.add_argument("--plot", type=Path, default=None)
    args = ap.parse_args()

    from paastar_cli.levels.generate import generate
    from paastar_cli.levels.text import to_text

    info = machine_info()
    print(f"machine: {info['platform']}, python {info['python']}, cpu_count={info['cpu_count']}, "
          f"numpy {info['numpy']}, loadavg={info['loadavg_1_5_15']}")
    modes = {"spawn": [], "all-pairs": ["--all-pairs"]}
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as tmp:
        for mode in args.modes.split(","):
            stop = False
            for w, h in SIDES:
                if w * h > args.max_cells or stop:
                    continue
                level = Path(tmp) / f"gen_{w}x{h}.txt"
                if not level.exists():
                    level.write_text(to_text(generate(w, h, seed=7)))
                runs = [measure(level, modes[mode], args.timeout, args.max_rss_gb) for _ in range(args.repeats)]
                status = next((r["status"] for r in runs if r["status"] != "ok"), "ok")
                row = {
                    "mode": mode, "cells": w * h, "size": f"{w}x{h}", "status": status,
                    "cpu": statistics.median(r["cpu"] for r in runs),
                    "wall": statistics.median(r["wall"] for r in runs),
                    "rss_mb": statistics.median(r["rss_mb"] for r in runs),
                }
                rows.append(row)
                print(f"{mode:9} {row['size']:>9} {row['cells']:>9} cells  cpu {row['cpu']:8.2f} s  "
                      f"wall {row['wall']:8.2f} s  peak {row['rss_mb']:8.0f} MB  {status}", flush=True)
                if status != "ok":
                    stop = True  # larger sizes would only hit the same cap later
    print()
    print("| mode | size | cells | CPU s | peak MB | status |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['mode']} | {r['size']} | {r['cells']:,} | {r['cpu']:.2f} | {r['rss_mb']:.0f} | {r['status']} |")
    for mode in modes:
        ok = [(r["cells"], r["cpu"]) for r in rows if r["mode"] == mode and r["status"] == "ok"]
        mem = [(r["cells"], r["rss_mb"]) for r in rows if r["mode"] == mode and r["status"] == "ok"]
        # the start-up floor flattens the small sizes: fit over the sizes of 10^4 cells and up too
        big = [p for p in ok if p[0] >= 10_000]
        bigm = [p for p in mem if p[0] >= 10_000]
        if ok:
            print(f"{mode}: slope CPU {slope(ok):.2f} (>=1e4 cells: {slope(big):.2f}), "
                  f"memory {slope(mem):.2f} (>=1e4 cells: {slope(bigm):.2f})")
    if args.plot:
        plot(rows, args.plot)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    os.environ.setdefault("COLUMNS", "160")
    main()
