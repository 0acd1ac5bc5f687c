"""Rendering the bench results: Rich tables (Tables 1 and 2 as the paper prints them, the
ratios, the crossover), JSON, CSV (one row per configuration) and a box-plot PNG (Pillow).

Every function takes the :class:`~paastar_cli.bench.harness.BenchResult` records and writes
or returns text/bytes; nothing here measures.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from typing import TextIO

from .harness import BenchResult, Quartiles, ratio, sample_note

FORMATS = ("table", "json", "csv")


def write_results(results: list[BenchResult], fmt: str, out: TextIO | None = None) -> None:
    """Print ``results`` in ``fmt`` (one of :data:`FORMATS`) to ``out`` (standard output)."""
    out = out if out is not None else sys.stdout
    if fmt == "json":
        out.write(json.dumps(_clean([r.as_dict() for r in results]), indent=2, allow_nan=False) + "\n")
    elif fmt == "csv":
        out.write(to_csv(results))
    else:
        print_tables(results, out)


# Tables -----------------------------------------------------------------------------------


def num(v: float | None, digits: int = 3) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if v == 0:
        return "0"
    return f"{v:.{digits}g}"


def _clean(obj):
    """NaN -> None, recursively (JSON has no NaN)."""
    if isinstance(obj, float) and math.isnan(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_clean(v) for v in obj]
    return obj


def print_tables(results: list[BenchResult], out: TextIO | None = None) -> None:
    from rich.console import Console
    from rich.table import Table

    # Piped to a file, Rich would wrap at 80 columns; the tables are wider than that.
    out = out if out is not None else sys.stdout
    wide = os.environ.get("COLUMNS") is None and not out.isatty()
    console = Console(file=out, highlight=False, width=170 if wide else None)
    t1 = Table(title="Table 1: paths per configuration (ordered ledge pairs)")
    for col in ("map", "dimensions", "factor", "pairs", "A* found", "A* validated", "PAA* found", "PAA* / A* validated", "precomp. (ms)"):
        t1.add_column(col, justify="left" if col == "map" else "right")
    for r in results:
        sw, sh = r.search_size
        pairs = f"{r.pairs}" if not r.sampled else f"{r.pairs} of {r.pairs_total}"
        pf = str(r.paastar.found) + (f" (+{r.paastar.unknown} unknown)" if r.paastar.unknown else "")
        t1.add_row(
            r.map, f"{sw}x{sh}", str(r.factor), pairs, str(r.astar.found), str(r.astar.validated), pf,
            times(r.found_ratio), num(r.precompute_ms),
        )
    console.print(t1)

    full = [r for r in results if r.all_pairs is not None]
    if full:
        t1b = Table(title="Table 1 over every ordered ledge pair (untimed; PAA* from the ground graph)")
        for col in ("map", "dimensions", "factor", "pairs", "A* found", "A* validated", "PAA* found", "PAA* / A* validated"):
            t1b.add_column(col, justify="left" if col == "map" else "right")
        for r in full:
            a = r.all_pairs
            assert a is not None
            sw, sh = r.search_size
            t1b.add_row(r.map, f"{sw}x{sh}", str(r.factor), str(a.pairs), str(a.astar_found), str(a.astar_validated),
                        str(a.paastar_found), times(ratio(a.paastar_found, a.astar_validated)))
        console.print(t1b)

    t2 = Table(title="Table 2: per query (quartiles over the pairs)")
    for col in ("map", "factor", "algorithm", "metric", "min", "Q1", "median", "Q3", "max"):
        t2.add_column(col, justify="left" if col in ("map", "algorithm", "metric") else "right")
    for r in results:
        rows = []
        for label, stats in (("A*", r.astar), ("PAA*", r.paastar)):
            if stats.memory_mb is not None:
                rows.append((label, "memory (MB)", stats.memory_mb))
        for label, stats in (("A*", r.astar), ("PAA*", r.paastar)):
            rows.append((label, "time (s)", stats.time_s))
        for i, (label, metric, q) in enumerate(rows):
            t2.add_row(
                r.map if i == 0 else "", str(r.factor) if i == 0 else "", label, metric,
                *(num(v) for v in (q.min, q.q1, q.median, q.q3, q.max)),
                end_section=i == len(rows) - 1,
            )
    console.print(t2)

    t3 = Table(title="PAA* / A* at the median")
    for col in ("map", "factor", "time", "memory"):
        t3.add_column(col, justify="left" if col == "map" else "right")
    for r in results:
        t3.add_row(r.map, str(r.factor), times(r.time_ratio), times(r.memory_ratio))
    console.print(t3)

    crossed = [r for r in results if r.crossover is not None]
    if crossed:
        t4 = Table(title="Crossover: ground graph built once + BFS per query vs PAA* per query")
        for col in ("map", "factor", "build (s)", "graph query median (ms)", "PAA* median (ms)",
                    "N* (medians)", "N* (means)", "measured crossing", "graph = PAA*"):
            t4.add_column(col, justify="left" if col == "map" else "right")
        for r in crossed:
            c = r.crossover
            assert c is not None
            t4.add_row(
                r.map, str(r.factor), num(c.build_s), num(c.graph_query_s.median * 1e3), num(c.paastar_query_s.median * 1e3),
                _nstar(c.n_star), _nstar(c.n_star_mean),
                str(c.measured_crossing) if c.measured_crossing is not None else f"> {c.compared}",
                f"{c.agree}/{c.compared}",
            )
        console.print(t4)
    for r in results:
        if r.sampled:
            console.print(f"{r.map} factor {r.factor}: {sample_note(r)}")


def times(v: float) -> str:
    return "-" if math.isnan(v) else f"{num(v)}x"


def _nstar(v: float | None) -> str:
    return "never" if v is None else str(math.ceil(v))


CSV_QUARTILES = ("min", "q1", "median", "q3", "max")


def csv_header() -> list[str]:
    cols = ["map", "source", "width", "height", "factor", "dimensions", "jump_height", "jump_distance", "gravity",
            "ledges", "pairs", "pairs_total", "sampled", "seed", "precompute_ms",
            "astar_found", "astar_validated", "astar_unknown", "paastar_found", "paastar_unknown"]
    for algo in ("astar", "paastar"):
        for metric in ("time_s", "memory_mb"):
            cols += [f"{algo}_{metric}_{q}" for q in CSV_QUARTILES]
    cols += ["time_ratio", "memory_ratio", "wall_s",
             "crossover_build_s", "crossover_graph_query_median_s", "crossover_paastar_query_median_s",
             "crossover_n_star", "crossover_n_star_mean", "crossover_measured_crossing",
             "crossover_queries", "crossover_agree",
             "all_pairs", "all_pairs_astar_found", "all_pairs_astar_validated", "all_pairs_paastar_found"]
    return cols


def to_csv(results: list[BenchResult]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(csv_header())
    for r in results:
        d = _clean(r.as_dict())
        row = [d["map"], d["source"], d["width"], d["height"], d["factor"], d["dimensions"],
               d["physics"]["jump_height"], d["physics"]["jump_distance"], d["physics"]["gravity"],
               d["ledges"], d["pairs"], d["pairs_total"], d["sampled"], d["seed"], d["precompute_ms"],
               d["astar"]["found"], d["astar"]["validated"], d["astar"]["unknown"],
               d["paastar"]["found"], d["paastar"]["unknown"]]
        for algo in ("astar", "paastar"):
            for metric in ("time_s", "memory_mb"):
                q = d[algo][metric]
                row += [("" if q is None or q[k] is None else q[k]) for k in CSV_QUARTILES]
        c = d.get("crossover")
        row += [_blank(d["ratios"]["time"]), _blank(d["ratios"]["memory"]), d["wall_s"],
                _blank(c and c["build_s"]), _blank(c and c["graph_query_s"]["median"]),
                _blank(c and c["paastar_query_s"]["median"]),
                _blank(c and c["n_star"]), _blank(c and c["n_star_mean"]), _blank(c and c["measured_crossing"]),
                _blank(c and c["queries"]), _blank(c and c["agree"])]
        a = d.get("all_pairs")
        row += [_blank(a and a["pairs"]), _blank(a and a["astar_found"]), _blank(a and a["astar_validated"]),
                _blank(a and a["paastar_found"])]
        w.writerow(row)
    return buf.getvalue()


def _blank(v) -> object:
    return "" if v is None else v


# Box plots (Pillow) ---------------------------------------------------------------------

_ASTAR = (200, 50, 50)
_PAASTAR = (30, 150, 60)


def _log_axis(lo: int, hi: int, y0: int, y1: int):
    """Pixel row of a value on a log10 axis from 10**lo (row y1) to 10**hi (row y0); values
    below 10**lo (a zero, say) sit on the bottom line."""

    def ypos(v: float) -> float:
        v = max(v, 10.0**lo)
        return y1 - (math.log10(v) - lo) / (hi - lo) * (y1 - y0)

    return ypos


def render_plot(results: list[BenchResult]) -> bytes:
    """Two panels, time and memory per query, log scale: per configuration a box for A*
    (red) and one for PAA* (green); box Q1-Q3, a line at the median, whiskers to min and
    max. PNG bytes."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    panels = [("time per query (s)", "time_s")]
    if any(r.astar.memory_mb is not None for r in results):
        panels.append(("memory per query (MB)", "memory_mb"))
    group_w, left, right, top_pad, panel_h, label_h = 150, 80, 20, 40, 300, 46
    width = left + right + group_w * max(1, len(results))
    height = top_pad + len(panels) * (panel_h + label_h) + 20
    img = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(img)
    draw.text((left, 8), "PAA* (green) vs plain A* (red): box Q1-Q3, line median, whiskers min-max",
              fill="black", font=font)
    for p, (title, key) in enumerate(panels):
        y0 = top_pad + p * (panel_h + label_h)
        y1 = y0 + panel_h
        boxes: list[tuple[int, int, Quartiles, tuple[int, int, int]]] = []
        for i, r in enumerate(results):
            for j, (stats, colour) in enumerate(((r.astar, _ASTAR), (r.paastar, _PAASTAR))):
                q = stats.time_s if key == "time_s" else stats.memory_mb
                if q is not None and q.n:
                    boxes.append((i, j, q, colour))
        positive = [v for _, _, q, _ in boxes for v in (q.min, q.max) if v > 0]
        lo = math.floor(math.log10(min(positive))) if positive else -6
        hi = math.ceil(math.log10(max(positive))) if positive else 0
        if hi <= lo:
            hi = lo + 1
        ypos = _log_axis(lo, hi, y0, y1)

        draw.rectangle([left, y0, width - right, y1], outline="black")
        draw.text((left + 4, y0 + 4), title, fill="black", font=font)
        for e in range(lo, hi + 1):
            yy = ypos(10.0**e)
            draw.line([left - 4, yy, width - right, yy], fill=(225, 225, 225))
            draw.line([left - 4, yy, left, yy], fill="black")
            draw.text((8, yy - 6), f"1e{e}", fill="black", font=font)
        for i, j, q, colour in boxes:
            cx = left + i * group_w + group_w // 2 + (-1 if j == 0 else 1) * group_w // 5
            half = group_w // 8
            draw.line([cx, ypos(q.min), cx, ypos(q.q1)], fill=colour, width=1)
            draw.line([cx, ypos(q.q3), cx, ypos(q.max)], fill=colour, width=1)
            for v in (q.min, q.max):
                draw.line([cx - half // 2, ypos(v), cx + half // 2, ypos(v)], fill=colour, width=1)
            draw.rectangle([cx - half, ypos(q.q3), cx + half, ypos(q.q1)], outline=colour, width=2)
            draw.line([cx - half, ypos(q.median), cx + half, ypos(q.median)], fill="black", width=2)
        for i, r in enumerate(results):
            gx = left + i * group_w
            if i:
                draw.line([gx, y0, gx, y1], fill=(200, 200, 200))
            name = r.map if len(r.map) <= 24 else r.map[:23] + "~"
            draw.text((gx + 4, y1 + 4), name, fill="black", font=font)
            draw.text((gx + 4, y1 + 18), f"factor {r.factor}, {r.pairs} pairs", fill="black", font=font)
    out = io.BytesIO()
    img.save(out, format="PNG")
    return out.getvalue()
