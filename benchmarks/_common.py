"""Shared helpers for the benchmark scripts (not part of the package, not a test)."""

from __future__ import annotations

import os
import platform
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

# Every script measures this checkout's package, installed or not (`python benchmarks/X.py`
# from a fresh clone would otherwise fail to import it, or time an older installed copy).
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def machine_info() -> dict:
    import numpy

    try:
        load = os.getloadavg()
    except (AttributeError, OSError):
        load = None
    return {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or "?",
        "python": sys.version.split()[0],
        "implementation": platform.python_implementation(),
        "cpu_count": os.cpu_count(),
        "numpy": numpy.__version__,
        "loadavg_1_5_15": None if load is None else [round(v, 2) for v in load],
    }


def print_machine_info(console, info: dict) -> None:
    console.print(
        f"machine: {info['platform']} ({info['machine']}), {info['implementation']} "
        f"{info['python']}, cpu_count={info['cpu_count']}, numpy {info['numpy']}, "
        f"loadavg(1/5/15 min)={info['loadavg_1_5_15']}"
    )


def median(values) -> float:
    values = list(values)
    return statistics.median(values) if values else float("nan")


def ratio(num: float, den: float) -> float:
    if den != den or num != num or den <= 0:
        return float("nan")
    return num / den


def fmt(value: float, digits: int = 3) -> str:
    if value != value:  # NaN
        return "-"
    if value == 0:
        return "0"
    if abs(value) >= 100:
        return f"{value:.0f}"
    return f"{value:.{digits}g}"


def fmt_x(value: float) -> str:
    """A ratio: "12.3x", or "-" when undefined."""
    return "-" if value != value else fmt(value) + "x"
