"""``check --format json --no-timings`` is byte-identical across runs (other hash seeds) and
``--jobs`` values (issue 17 item 8): measured durations were the only difference."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from helpers import CLI_ENV

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
LEVELS = [*sorted(EXAMPLES.glob("*.txt")), EXAMPLES / "tiled" / "level.tmj", EXAMPLES / "tiled" / "level.tmx"]


def run(*args: str, seed: str) -> bytes:
    env = {**os.environ, **CLI_ENV, "PYTHONHASHSEED": seed, "PYTHONPATH": str(ROOT)}
    r = subprocess.run([sys.executable, "-m", "paastar_cli", "check", *args], capture_output=True, env=env,
                       cwd=ROOT, timeout=600, check=False)
    assert r.returncode in (0, 1), r.stderr.decode()
    return r.stdout


def test_json_without_timings_is_byte_identical_across_runs_and_jobs() -> None:
    files = [str(p.relative_to(ROOT)) for p in LEVELS]
    outputs = [
        run(*files, "--format", "json", "--no-timings", "--jobs", jobs, seed=seed)
        for jobs, seed in (("1", "0"), ("2", "1"), ("3", "2"))
    ]
    assert outputs[0] == outputs[1] == outputs[2]
    doc = json.loads(outputs[0])
    assert [f["path"] for f in doc["files"]] == files
    assert all(not k.endswith("_ms") for f in doc["files"] for k in f["stats"]), doc["files"][0]["stats"]
    # and with timings, they are there (so the flag is what removed them)
    timed = json.loads(run(files[0], "--format", "json", seed="0"))
    assert any(k.endswith("_ms") for k in timed["files"][0]["stats"])
