"""`paastar check` tells the whole truth (issue 12): all-pairs and spawn-less findings,
replay failures as findings, every finding explained in every format."""

from __future__ import annotations

import json
from pathlib import Path

from paastar_cli.exitcodes import EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def as_json(cli, *args: object) -> dict:
    r = cli("check", *args, "--format", "json")
    doc = json.loads(r.stdout)
    doc["_exit"] = r.exit_code
    return doc


def _no_markers(tmp_path: Path, name: str) -> Path:
    """The example without its S and G (a spawn-less level)."""
    out = tmp_path / name
    out.write_text((EXAMPLES / name).read_text().replace("S", ".").replace("G", "."))
    return out


# 1. All-pairs and spawn-less ---------------------------------------------------------------


def test_all_pairs_reports_the_platform_no_other_platform_reaches(cli) -> None:
    # Its two ledges reach each other, which used to count as "reached".
    for engine in ("fast", "pairwise"):
        doc = as_json(cli, EXAMPLES / "unreachable_platform.txt", "--all-pairs", "--engine", engine)
        (f,) = doc["files"]
        unreached = [(p["x0"], p["y"]) for p in f["platforms"] if p["reachable"] is False]
        assert unreached == [(3, 2)], engine
        assert [x["rule"] for x in f["findings"]] == ["PAA003", "PAA004"]
        assert "cannot be reached from any other platform" in f["findings"][0]["message"]
        assert [[3, 2], [6, 2]] in f["reachable_pairs"]  # the ledges still reach each other


def test_spawn_less_level_gets_the_same_platform_findings_as_spawn_mode(cli, tmp_path) -> None:
    """Where both modes ask the same question (nothing reaches the platform), they agree."""
    spawned = as_json(cli, EXAMPLES / "unreachable_platform.txt")["files"][0]
    bare = as_json(cli, _no_markers(tmp_path, "unreachable_platform.txt"))["files"][0]
    assert bare["mode"] == "all-pairs" and spawned["mode"] == "spawn"

    def key(f):
        return [(x["rule"], x["cell"]) for x in f["findings"] if x["rule"] in ("PAA003", "PAA004")]

    assert key(bare) == key(spawned) == [("PAA003", [3, 2]), ("PAA004", [3, 8])]
    assert bare["unreachable_ledges"] == spawned["unreachable_ledges"] == [[3, 2], [6, 2]]


def test_all_pairs_with_a_spawn_still_reports_soft_locks(cli) -> None:
    spawned = as_json(cli, EXAMPLES / "softlock_pit.txt")["files"][0]
    pairs = as_json(cli, EXAMPLES / "softlock_pit.txt", "--all-pairs")["files"][0]
    assert [x["rule"] for x in spawned["findings"]] == ["PAA002"]
    assert [(x["rule"], x["cell"]) for x in pairs["findings"]] == [(x["rule"], x["cell"]) for x in spawned["findings"]]


def test_table_lists_the_reachable_pairs_and_summarises_long_lists(cli) -> None:
    r = cli("check", EXAMPLES / "unreachable_platform.txt", "--all-pairs")
    assert "8 of 12 ordered ledge pairs reachable: 3,2 -> 6,2" in r.stdout
    assert "more (--format json lists all)" not in r.stdout
    r = cli("check", EXAMPLES / "detour.txt", "--all-pairs")
    (line,) = [x for x in r.stdout.splitlines() if "ordered ledge pairs reachable" in x]
    doc = as_json(cli, EXAMPLES / "detour.txt", "--all-pairs")
    n = len(doc["files"][0]["reachable_pairs"])
    assert n > 12 and line.endswith(f"+{n - 12} more (--format json lists all)")
    # Listed even when there is no finding (the findings table is not printed then).
    assert "findings in" not in r.stdout
