"""A short seeded fuzz run through the real CLI (issue 17): a few hundred generated hostile
inputs — text, PNG and Tiled levels, configurations and flags — each run by the console
script as a subprocess under a 2 GB address-space limit and a timeout. No case may crash
(internal error, traceback, signal, timeout, bad output, a modified input). Long runs:
``python benchmarks/fuzz.py``."""

from __future__ import annotations

import sys
import json
from collections import Counter
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hostile  # noqa: E402

SEED = 17
CASES = 240


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory) -> list:
    return hostile.campaign(SEED, CASES, tmp_path_factory.mktemp("fuzz"), batch=15)


def test_no_case_crashes(outcomes) -> None:
    crashes = [(kind, detail, o.command[0], [c.kind for c in o.cases], o.stderr[-400:])
               for o in outcomes for kind, detail in o.crashes]
    assert not crashes, "\n".join(map(str, crashes[:10]))


def test_the_run_covers_every_loader_the_configuration_and_every_command(outcomes) -> None:
    kinds = Counter(c.kind.split("+")[0] for o in outcomes for c in o.cases)
    assert sum(kinds.values()) == CASES
    assert {"text", "png", "tiled-json", "tiled-xml"} <= set(kinds), kinds
    assert min(kinds.values()) >= 20, kinds
    assert sum("+config" in c.kind for o in outcomes for c in o.cases) >= 40
    assert {o.command[0] for o in outcomes} == {"check", "path", "config", "diff"}
    # Hostile, not hopeless: some inputs are accepted and checked, some are refused.
    codes = Counter(o.returncode for o in outcomes)
    assert codes[2] >= 5, codes
    # Batches mix hostile and sound files, so most batches exit 2; per file, a fair share of the
    # check cases must still load and be judged (a loader that refused everything would pass
    # "no crash" trivially).
    judged = total = 0
    for o in outcomes:
        if o.command[0] == "check" and o.stdout.strip().startswith("{"):
            files = json.loads(o.stdout)["files"]
            total += len(files)
            judged += sum(1 for f in files if not f.get("error"))
    assert total >= 60 and judged >= 0.15 * total, (judged, total)


def test_the_same_seed_gives_the_same_inputs() -> None:
    a = hostile.plan(SEED, 30)
    b = hostile.plan(SEED, 30)
    assert [(cmd, [c.files for c in cases], flags) for cmd, cases, flags in a] == [
        (cmd, [c.files for c in cases], flags) for cmd, cases, flags in b]
    assert a != hostile.plan(SEED + 1, 30)


def test_the_classifier_sees_each_kind_of_crash(tmp_path: Path) -> None:
    p = [tmp_path / "a.txt"]
    assert hostile.classify("check", p, None, "", "") == [("timeout", "")]
    assert hostile.classify("check", p, -9, "", "") == [("signal 9", "")]
    tb = "Traceback (most recent call last):\n  File x\nZeroDivisionError: boom\n"
    assert hostile.classify("path", p, 1, "", tb) == [("traceback", "ZeroDivisionError: boom")]
    line = "internal error: KeyError at paastar_cli/x.py:3: 'k'; this is a bug"
    assert hostile.classify("path", p, 3, "", line) == [("internal error: KeyError", "paastar_cli/x.py:3")]
    assert hostile.classify("path", p, 2, "", "Error: two lines\nUsage: x")[0][0] == "bad output"
    ok = '{"files": [{"path": "%s"}]}' % p[0]
    assert hostile.classify("check", p, 1, ok, "warning: w\nerror: e") == []
    assert hostile.classify("check", p * 2, 1, ok, "")[0][0] == "bad output"
