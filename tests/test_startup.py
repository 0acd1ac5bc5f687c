"""Start-up (issue 13, target 1): ``paastar --version`` and ``paastar check --help`` import
only what they use. Checked by the modules a fresh interpreter has loaded, not by timing
(the figures are benchmarks/bench_startup.py's)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PROBE = """
import json, runpy, sys
sys.argv = ["paastar", *json.loads(sys.argv[1])]
try:
    runpy.run_module("paastar_cli", run_name="__main__")
except SystemExit as exc:
    code = exc.code
else:
    code = 0
print(json.dumps({"code": code, "modules": sorted(sys.modules)}), file=sys.stderr)
"""

# Heavy parts of the package (the search, the pictures, the bench harness, the pipeline and
# the level readers) and the heavy libraries under them. pydantic is what Typer coerces
# un-given options through; the root group keeps it away from --help.
FORBIDDEN_PREFIXES = (
    "paastar_cli.search",
    "paastar_cli.bench",
    "paastar_cli.analysis",
    "paastar_cli.pipeline",
    "paastar_cli.levels",
    "paastar_cli.sim",
    "paastar_cli.reporting.image",
    "paastar_cli.reporting.canvas",
    "paastar_cli.reporting.check_picture",
    "paastar_cli.reporting.route_picture",
    "paastar_cli.reporting.table_format",
    "paastar_cli.commands.bench",
    "paastar_cli.commands.path",
    "numpy",
    "PIL",
    "rich",
    "pydantic",
)


def loaded(*args: str) -> tuple[int, list[str], str]:
    r = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(list(args))],
        cwd=ROOT, capture_output=True, text=True, check=False,
    )
    report = json.loads(r.stderr.strip().splitlines()[-1])
    return report["code"], report["modules"], r.stdout


def heavy(modules: list[str]) -> list[str]:
    return [m for m in modules if m == "paastar_cli.bench" or m.startswith(FORBIDDEN_PREFIXES)]


@pytest.mark.parametrize("args", [("--version",), ("check", "--help")])
def test_version_and_check_help_import_nothing_heavy(args):
    code, modules, out = loaded(*args)
    assert code in (0, None), out
    assert out.strip(), "the command printed nothing"
    assert heavy(modules) == []
    assert "paastar_cli.cli" in modules  # the probe did run the command line


def test_check_help_loads_the_check_command_and_only_it():
    _, modules, out = loaded("check", "--help")
    assert "--all-pairs" in out and "paastar_cli.commands.check" in modules
    others = {"paastar_cli.commands.path", "paastar_cli.commands.bench", "paastar_cli.commands.diff", "paastar_cli.commands.config"}
    assert others.isdisjoint(modules)


def test_a_real_check_does_load_the_engine():
    # The probe would notice an import that moved: a check needs the search and the pipeline.
    code, modules, out = loaded("check", str(ROOT / "examples" / "clean.txt"), "--format", "json")
    assert code == 0, out
    assert "paastar_cli.search.problem" in modules and "paastar_cli.pipeline" in modules
    assert "paastar_cli.bench.harness" not in modules  # still not the bench harness
