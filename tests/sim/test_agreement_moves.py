"""benchmarks/fpfn.py's ``--moves`` rows in small: on seeded generated levels changed to use
each move of issue 11 (ladders planted on floors, springs, one-way platforms to drop
through, a map that wraps sideways), PAA*'s exact mode reports no ledge pair the strict
ground truth cannot reach, and the sampled true positives fly in the simulator."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import fpfn  # noqa: E402

from paastar_cli.levels.model import Tile  # noqa: E402


@pytest.mark.parametrize("move", sorted(fpfn.MOVES))
def test_exact_mode_has_no_false_positive_with_the_move(move: str) -> None:
    rows, replays = Counter(), Counter()
    for name, spec, prof, agent, bottom in fpfn.suite(6, 1000):
        out = fpfn.run_level((name, spec, prof, agent, bottom, 0.05, 2, fpfn.DEFAULT_DT, 1, "none", move))
        rows.update(out["rows"][("exact", "strict")])
        replays.update(out["replays"])
        if spec[0] == "gen" and move in ("ladders", "springs"):
            kind = Tile.LADDER if move == "ladders" else Tile.SPRING
            assert np.any(fpfn.load(spec, move).tiles == kind), name
    assert rows["fp"] == 0, rows
    assert rows["tp"] > 50
    flown = replays[("exact", "tp", "executed")]
    assert flown >= 8 and replays[("exact", "tp", "failed")] == 0, replays
