"""`paastar check` end to end on the shipped examples."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from PIL import Image

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def as_json(cli, *args: str) -> dict:
    r = cli("check", *args, "--format", "json")
    doc = json.loads(r.stdout)
    doc["_exit"] = r.exit_code
    return doc


def test_clean_level_passes_quietly(cli) -> None:
    r = cli("check", EXAMPLES / "clean.txt")
    assert r.exit_code == EXIT_OK, r.output
    assert "all 1 file(s) pass" in r.stdout
    assert "findings in" not in r.stdout


def test_unreachable_platform_is_reported_with_the_numbers(cli) -> None:
    doc = as_json(cli, EXAMPLES / "unreachable_platform.txt")
    assert doc["_exit"] == EXIT_OK  # default --fail-on is goal,softlock
    (f,) = doc["files"]
    assert f["goal_reachable"] is True
    assert [3, 2] in f["unreachable_ledges"] and [6, 2] in f["unreachable_ledges"]
    rules = [x["rule"] for x in f["findings"]]
    assert rules.count("PAA003") == 1 and "PAA004" in rules
    (jump,) = f["impossible_jumps"]
    assert jump["from"] == [3, 8] and jump["to"] == [3, 2]
    assert jump["miss"] == "needs 6.0 cells of height, a jump reaches 4.0"
    assert as_json(cli, EXAMPLES / "unreachable_platform.txt", "--fail-on", "unreachable")["_exit"] == EXIT_FAIL


def test_softlock_pit_fails_by_default_and_not_with_fail_on_goal(cli) -> None:
    doc = as_json(cli, EXAMPLES / "softlock_pit.txt")
    assert doc["_exit"] == EXIT_FAIL
    (f,) = doc["files"]
    assert [(s["x0"], s["x1"], s["y"]) for s in f["softlocks"]] == [(7, 10, 11)]
    assert as_json(cli, EXAMPLES / "softlock_pit.txt", "--fail-on", "goal")["_exit"] == EXIT_OK
    assert as_json(cli, EXAMPLES / "softlock_pit.txt", "--fail-on", "none")["_exit"] == EXIT_OK


def test_too_high_goal_is_unreachable(cli) -> None:
    doc = as_json(cli, EXAMPLES / "too_high.txt")
    assert doc["_exit"] == EXIT_FAIL
    (f,) = doc["files"]
    assert f["goal_reachable"] is False and f["goal_status"] == "unreachable"
    assert "PAA001" in [x["rule"] for x in f["findings"]]
    # The wall is 5 cells: a jump whose apex is exactly 5 is level with the top only at one
    # instant and cannot step on (the exact trajectory mode); a little more height does it,
    # and the floor behind the wall can be left the same way, so nothing else fails.
    doc5 = as_json(cli, EXAMPLES / "too_high.txt", "--jump-height", "5")
    assert doc5["files"][0]["goal_status"] == "unreachable"
    doc55 = as_json(cli, EXAMPLES / "too_high.txt", "--jump-height", "5.5")
    assert doc55["files"][0]["goal_status"] == "reachable" and doc55["_exit"] == EXIT_OK
    # The paper's grid-line arcs are more generous at the apex and stricter at the corner.
    paper = as_json(cli, EXAMPLES / "too_high.txt", "--jump-height", "5", "--trajectory", "paper")
    assert paper["files"][0]["goal_status"] == "reachable"
    assert [s["x0"] for s in paper["files"][0]["softlocks"]] == [14]


def _closure_pairs(rel: dict) -> list:
    """The ordered pairs a JSON ``reachability`` object stands for (groups + edges, closed)."""
    groups = rel["groups"]
    succ: dict = {}
    for i, j in rel["edges"]:
        succ.setdefault(i, []).append(j)
    out = []
    for g, members in enumerate(groups):
        seen, todo = set(), [g]
        while todo:
            for j in succ.get(todo.pop(), []):
                if j not in seen:
                    seen.add(j)
                    todo.append(j)
        targets = [c for j in sorted(seen) for c in groups[j]] + members
        out += [[a, b] for a in members for b in targets if a != b]
    return sorted(out)


def test_all_pairs_lists_ordered_pairs_and_engines_agree(cli) -> None:
    fast = as_json(cli, EXAMPLES / "detour.txt", "--all-pairs", "--pairs", "full")
    slow = as_json(cli, EXAMPLES / "detour.txt", "--all-pairs", "--engine", "pairwise", "--pairs", "full")
    (a,), (b,) = fast["files"], slow["files"]
    assert a["reachable_pairs"] and sorted(a["reachable_pairs"]) == sorted(b["reachable_pairs"])
    for pair in a["reachable_pairs"]:
        assert pair[0] != pair[1]
    # The groups and edges stand for exactly those pairs.
    assert _closure_pairs(a["reachability"]) == sorted(a["reachable_pairs"])
    assert a["reachability"]["pairs"] == len(a["reachable_pairs"])


def test_all_pairs_default_output_is_groups_not_pairs(cli) -> None:
    doc = as_json(cli, EXAMPLES / "unreachable_platform.txt", "--all-pairs")
    (f,) = doc["files"]
    assert "reachable_pairs" not in f
    rel = f["reachability"]
    assert len(rel["groups"]) == 2 and rel["edges"] == [[0, 1]] and rel["pairs"] == 8
    assert [[3, 2], [6, 2]] in _closure_pairs(rel)
    bad = cli("check", EXAMPLES / "detour.txt", "--all-pairs", "--pairs", "some")
    assert bad.exit_code == 2 and "error: --pairs must be one of groups, full" in bad.stderr


def test_level_without_goal_reports_reachability_only(cli, tmp_path: Path) -> None:
    text = (EXAMPLES / "softlock_pit.txt").read_text().replace("G", ".")
    p = tmp_path / "nogoal.txt"
    p.write_text(text)
    doc = as_json(cli, p)
    (f,) = doc["files"]
    assert f["goal_reachable"] is None and f["goal_status"] == "no-goal"
    assert f["softlocks"] == []  # nothing to lose: no soft-lock without a goal
    # The old rule, "a place from which the spawn cannot be reached again", on request.
    doc = as_json(cli, p, "--goal", "spawn")
    (f,) = doc["files"]
    assert f["goal_status"] == "reachable"
    assert [(s["x0"], s["y"]) for s in f["softlocks"]] == [(7, 11)]


def test_a_broken_file_does_not_stop_the_others(cli, tmp_path: Path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text("S.Q\n###\n")
    r = cli("check", EXAMPLES / "clean.txt", bad, EXAMPLES / "softlock_pit.txt", "--format", "json")
    assert r.exit_code == EXIT_ERROR, r.output
    doc = json.loads(r.stdout)
    assert [f["path"] for f in doc["files"]] == [str(EXAMPLES / "clean.txt"), str(bad), str(EXAMPLES / "softlock_pit.txt")]
    assert doc["files"][1]["ok"] is False and ":1:3: unknown character 'Q'" in doc["files"][1]["error"]
    assert doc["files"][2]["softlocks"]
    assert r.stderr.count("error:") == 1


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--engine", "slow"], "--engine must be one of"),
        (["--fail-on", "lava"], "--fail-on takes"),
        (["--fail-on", "none,goal"], "cannot be combined"),
        (["--spawn", "1"], "spawn '1': '1' is not a marker of the legend"),
        (["--goal", "edge:up"], "--goal: goal 'edge:up': the side must be one of"),
        (["--spawn", "8,9"], "overlaps the solid cell"),
    ],
)
def test_usage_errors_exit_2(cli, args: list[str], needle: str) -> None:
    r = cli("check", EXAMPLES / "clean.txt", *args)
    assert r.exit_code == EXIT_ERROR, r.output
    assert needle in r.stderr


def test_png_examples_match_their_text_twins(cli) -> None:
    for png in sorted(EXAMPLES.glob("*.png")):
        twin = png.with_suffix(".txt")
        assert twin.exists(), f"{png.name} has no text twin"
        a, b = as_json(cli, png), as_json(cli, twin)
        fa, fb = a["files"][0], b["files"][0]
        for key in ("goal_status", "unreachable_ledges", "softlocks", "ledges"):
            assert fa[key] == fb[key], (png.name, key)


def test_images_are_written_per_file(cli, tmp_path: Path) -> None:
    out = tmp_path / "pics"
    out.mkdir()
    r = cli("check", EXAMPLES / "clean.txt", EXAMPLES / "softlock_pit.txt", "--image-dir", out)
    assert r.exit_code == EXIT_FAIL, r.output
    names = sorted(p.name for p in out.iterdir())
    assert names == ["clean.png", "softlock_pit.png"]
    with Image.open(out / "softlock_pit.png") as im:
        assert im.width >= 28 * 3
    r = cli("check", EXAMPLES / "clean.txt", EXAMPLES / "softlock_pit.txt", "--image", tmp_path / "x.png")
    assert r.exit_code == EXIT_ERROR and "--image-dir" in r.stderr


def test_input_is_never_overwritten(cli, tmp_path: Path) -> None:
    lvl = tmp_path / "clean.txt"
    shutil.copy(EXAMPLES / "clean.txt", lvl)
    before = lvl.read_bytes()
    r = cli("check", lvl, "--image", lvl)
    assert r.exit_code == EXIT_ERROR, r.output
    assert lvl.read_bytes() == before


def _without_times(doc: dict) -> dict:
    for f in doc["files"]:
        f.pop("stats", None)
    doc.pop("_exit", None)
    return doc


def test_jobs_give_the_same_report_in_the_same_order(cli, tmp_path: Path) -> None:
    files = [EXAMPLES / n for n in ("softlock_pit.txt", "clean.txt", "too_high.png", "unreachable_platform.txt")]
    bad = tmp_path / "bad.txt"
    bad.write_text("S#Q\n")
    one = as_json(cli, *files, bad)
    two = as_json(cli, *files, bad, "--jobs", "2")
    assert one["_exit"] == two["_exit"] == EXIT_ERROR
    assert _without_times(one) == _without_times(two)
    assert [f["path"] for f in two["files"]] == [str(f) for f in [*files, bad]]


def test_a_directory_expands_to_its_levels(cli) -> None:
    doc = as_json(cli, EXAMPLES / "tiled")
    assert sorted(Path(f["path"]).name for f in doc["files"]) == ["level.tmj", "level.tmx"]
