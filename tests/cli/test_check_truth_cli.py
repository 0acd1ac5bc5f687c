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
        doc = as_json(cli, EXAMPLES / "unreachable_platform.txt", "--all-pairs", "--engine", engine, "--pairs", "full")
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
    assert "8 of 12 ordered ledge pairs reachable (2 groups, 1 group edge): 3,2 -> 6,2" in r.stdout
    assert "more (--pairs full lists all)" not in r.stdout
    r = cli("check", EXAMPLES / "detour.txt", "--all-pairs")
    (line,) = [x for x in r.stdout.splitlines() if "ordered ledge pairs reachable" in x]
    doc = as_json(cli, EXAMPLES / "detour.txt", "--all-pairs", "--pairs", "full")
    n = len(doc["files"][0]["reachable_pairs"])
    assert n == doc["files"][0]["reachability"]["pairs"]
    assert n > 12 and line.endswith(f"+{n - 12} more (--pairs full lists all)")
    # --pairs full lists every pair in the table too, one a line.
    full = cli("check", EXAMPLES / "detour.txt", "--all-pairs", "--pairs", "full")
    listed = [x.strip() for x in full.stdout.splitlines() if x.startswith("  ") and " -> " in x]
    assert listed == [f"{a[0]},{a[1]} -> {b[0]},{b[1]}" for a, b in doc["files"][0]["reachable_pairs"]]
    # Listed even when there is no finding (the findings table is not printed then).
    assert "findings in" not in r.stdout


# 2. Replay failures are findings ------------------------------------------------------------

TILED = EXAMPLES / "tiled" / "level.tmx"  # under --trajectory paper the model's arcs clip 15,8


def test_a_failed_replay_is_a_paa006_finding_that_fails_the_run(cli) -> None:
    doc = as_json(cli, TILED, "--trajectory", "paper", "--verify")
    assert doc["_exit"] == EXIT_FAIL
    (f,) = doc["files"]
    assert f["ok"] is False and f["verify"]["executed"] < f["verify"]["paths"]
    paa006 = [x for x in f["findings"] if x["rule"] == "PAA006"]
    assert len(paa006) == len(f["verify"]["failed"]) >= 1
    first = paa006[0]
    assert first["level"] == "error" and "bonked on 15,8" in first["message"]
    assert first["cell"] == first["replay"]["divergence"]["cell"]
    assert "replay" in doc["summary"]["fail_on"]
    # --fail-on decides as for every other category.
    assert as_json(cli, TILED, "--trajectory", "paper", "--verify", "--fail-on", "goal")["_exit"] == EXIT_OK
    # The default mode flies: no PAA006, the run passes.
    assert as_json(cli, TILED, "--verify")["_exit"] == EXIT_OK


def test_paa006_shows_in_every_format(cli) -> None:
    args = (TILED, "--trajectory", "paper", "--verify")
    table = cli("check", *args)
    assert table.exit_code == EXIT_FAIL and "PAA006 replay-failed" in table.stdout
    gh = cli("check", *args, "--format", "github")
    assert gh.exit_code == EXIT_FAIL and "title=PAA006 replay-failed::replay failed: " in gh.stdout
    sarif = json.loads(cli("check", *args, "--format", "sarif").stdout)
    run = sarif["runs"][0]
    assert "PAA006" in [r["ruleId"] for r in run["results"]]
    assert "PAA006" in [r["id"] for r in run["tool"]["driver"]["rules"]]
    assert run["invocations"][0]["exitCode"] == EXIT_FAIL


def test_path_verify_failure_is_not_traversable_and_fails(cli) -> None:
    r = cli("path", TILED, "--trajectory", "paper", "--verify")
    assert r.exit_code == EXIT_FAIL, r.output
    assert r.stdout.startswith("not verified: a path from 1,10 to 26,4 exists under the model")
    doc = json.loads(cli("path", TILED, "--trajectory", "paper", "--verify", "--format", "json").stdout)
    assert doc["verdict"].startswith("not verified") and [f["rule"] for f in doc["findings"]] == ["PAA006"]
    gh = cli("path", TILED, "--trajectory", "paper", "--verify", "--format", "github")
    assert "title=PAA006 replay-failed" in gh.stdout


# 3. Every finding explained, the goal's too --------------------------------------------------


def test_the_goal_finding_is_explained_in_every_format(cli) -> None:
    level = EXAMPLES / "too_high.txt"
    doc = as_json(cli, level)
    (goal,) = [x for x in doc["files"][0]["findings"] if x["rule"] == "PAA001"]
    expected = "goal 14,2 cannot be reached from the spawn 1,7; on the closest route the jump from 12,7 to 13,2 fails: needs 5.0 cells of height, a jump reaches 4.0"
    assert goal["message"] == expected
    e = goal["explanation"]
    assert e["to"] == [14, 2] and e["route"][-1] == [14, 2] and e["impossible_jumps"][0]["from"] == [12, 7]
    assert goal["jump"]["reason"] == "needs 5.0 cells of height, a jump reaches 4.0"
    assert expected in cli("check", level, "--format", "github").stdout
    table = cli("check", level).stdout
    assert "on the closest route the jump from 12,7 to 13,2" in table
    sarif = json.loads(cli("check", level, "--format", "sarif").stdout)
    (res,) = [r for r in sarif["runs"][0]["results"] if r["ruleId"] == "PAA001"]
    assert res["message"]["text"] == expected and len(res["relatedLocations"]) == 3


def test_one_impossible_jump_finding_per_blocked_route(cli) -> None:
    """too_high used to add a second PAA004 from the route's later, unreachable part."""
    f = as_json(cli, EXAMPLES / "too_high.txt")["files"][0]
    assert [x["rule"] for x in f["findings"]].count("PAA004") == 1


def test_reason_and_miss_quote_the_same_numbers(cli) -> None:
    f = as_json(cli, EXAMPLES / "unreachable_platform.txt")["files"][0]
    for j in f["impossible_jumps"]:
        assert j["reason"] == j["miss"] == "needs 6.0 cells of height, a jump reaches 4.0"
        assert "move_reason" in j  # the route's own move, for who wants its shape


def test_diff_json_new_summary_ok_follows_the_verdict(cli, tmp_path) -> None:
    old = EXAMPLES / "clean.txt"
    new = tmp_path / "broken.txt"
    new.write_text((EXAMPLES / "too_high.txt").read_text())
    r = cli("diff", old, new, "--format", "json")
    doc = json.loads(r.stdout)
    assert r.exit_code == EXIT_FAIL and doc["new_summary"]["goal_status"] == "unreachable"
    assert doc["new_summary"]["ok"] is False and doc["old_summary"]["ok"] is True


# 4. Messages a designer can act on ----------------------------------------------------------

STEP = """\
..........
.....G....
.....#....
.....#....
.....#....
.S...#....
##########
"""


def test_a_step_as_high_as_the_jump_names_the_height_that_would_do(cli, tmp_path) -> None:
    import re

    level = tmp_path / "step.txt"
    level.write_text(STEP)
    goal = [x for x in as_json(cli, level)["files"][0]["findings"] if x["rule"] == "PAA001"][0]
    text = goal["message"]
    assert "a jump of 4.0 reaches exactly the 4.0 cells from 4,5 up to 5,1" in text
    assert "landing needs more than the apex: try a jump height of " in text
    more = float(re.search(r"try a jump height of (\d+\.\d)", text).group(1))
    assert more > 4.0
    # The suggestion holds, and is the smallest 0.1 step that does.
    assert as_json(cli, level, "--jump-height", more)["files"][0]["goal_status"] == "reachable"
    less = round(more - 0.1, 1)
    if less > 4.0:
        assert as_json(cli, level, "--jump-height", less)["files"][0]["goal_status"] == "unreachable"


def test_a_mid_air_spawn_starts_a_fall_not_a_jump(cli, tmp_path) -> None:
    level = tmp_path / "air.txt"
    level.write_text("......G.\n....####\n.S......\n........\n........\n########\n")
    f = as_json(cli, level)["files"][0]
    (paa003,) = [x for x in f["findings"] if x["rule"] == "PAA003"]
    assert "the fall from 1,2 to 4,0 fails: needs 2.0 cells of height" in paa003["message"]
    assert "jump from 1,2" not in paa003["message"]
    assert paa003["explanation"]["impossible_jumps"][0]["kind"] == "fall"
    assert any(x["rule"] == "PAA004" and x["message"].startswith("impossible fall from 1,2") for x in f["findings"])


def test_no_message_of_the_examples_writes_a_cell_as_a_tuple(cli) -> None:
    import re

    small = sorted(EXAMPLES.glob("*.txt")) + [TILED]
    for args in (["--all-pairs"], [], ["--trajectory", "paper", "--verify"]):
        doc = as_json(cli, *small, *args)
        text = json.dumps(doc)
        assert not re.search(r"\(\d+, \d+\)", text), args


# 6. Image outputs ---------------------------------------------------------------------------


def test_image_dir_is_created_and_keeps_relative_paths(cli, tmp_path) -> None:
    import shutil

    from paastar_cli.pipeline import written_by_paastar

    levels = tmp_path / "levels"
    (levels / "world2").mkdir(parents=True)
    shutil.copy(EXAMPLES / "clean.txt", levels / "clean.txt")
    shutil.copy(EXAMPLES / "clean.png", levels / "clean.png")
    shutil.copy(EXAMPLES / "too_high.txt", levels / "world2" / "clean.txt")
    out = tmp_path / "new" / "pics"
    r = cli("check", levels, "--image-dir", out)
    assert r.exit_code == EXIT_FAIL, r.output
    made = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.png"))
    assert made == ["clean.png.png", "clean.txt.png", "world2/clean.png"]
    assert all(written_by_paastar(p) for p in out.rglob("*.png"))
    # A second run replaces its own pictures.
    assert cli("check", levels, "--image-dir", out).exit_code == EXIT_FAIL


def test_images_never_replace_an_input_or_a_file_paastar_did_not_write(cli, tmp_path) -> None:
    import shutil

    over = tmp_path / "over"
    over.mkdir()
    shutil.copy(EXAMPLES / "clean.txt", over / "clean.txt")
    shutil.copy(EXAMPLES / "clean.png", over / "clean.png")
    sibling = (over / "clean.png").read_bytes()
    r = cli("check", over / "clean.txt", "--image", over / "clean.png")
    assert r.exit_code == 2 and "refusing to overwrite a file paastar did not write" in r.stderr
    assert (over / "clean.png").read_bytes() == sibling
    r = cli("path", over / "clean.txt", "--image", over / "clean.png")
    assert r.exit_code == 2 and (over / "clean.png").read_bytes() == sibling
    # --image-dir onto the level folder: the picture of clean.txt would be the PNG level.
    r = cli("check", over / "clean.txt", "--image-dir", over)
    assert r.exit_code == 2 and (over / "clean.png").read_bytes() == sibling


def test_image_extension_must_be_png_and_a_missing_folder_is_created(cli, tmp_path) -> None:
    r = cli("check", EXAMPLES / "clean.txt", "--image", tmp_path / "out.jpg")
    assert r.exit_code == 2 and "give a name ending in .png" in r.stderr
    assert not (tmp_path / "out.jpg").exists()
    r = cli("path", EXAMPLES / "clean.txt", "--image", tmp_path / "out.JPEG")
    assert r.exit_code == 2
    target = tmp_path / "missing" / "deeper" / "clean.png"
    r = cli("check", EXAMPLES / "clean.txt", "--image", target)
    assert r.exit_code == EXIT_OK, r.output
    assert target.read_bytes().startswith(b"\x89PNG")


# A PNG drawn several pixels a cell -------------------------------------------------------------


def test_an_upscaled_png_without_tile_size_names_the_tile_size(cli, tmp_path) -> None:
    from PIL import Image

    with Image.open(EXAMPLES / "clean.png") as im:
        big = im.resize((im.width * 4, im.height * 4), Image.NEAREST)
    level = tmp_path / "clean4.png"
    big.save(level)
    r = cli("check", level)
    assert r.exit_code == 2
    (line,) = r.stderr.splitlines()
    assert "give --tile-size 4" in line and "4x4-pixel blocks" in line
    assert "(4, " not in line  # cells in the loader's message are x,y too
    ok = cli("check", level, "--tile-size", "4")
    assert ok.exit_code == EXIT_OK, ok.output
    # A PNG at one pixel a cell that fails for another reason gets no such hint.
    broken = tmp_path / "two.png"
    with Image.open(EXAMPLES / "clean.png") as im:
        im = im.convert("RGB")
        spawn = next((x, y) for y in range(im.height) for x in range(im.width) if im.getpixel((x, y)) == (0, 255, 0))
        im.putpixel(((spawn[0] + 3) % im.width, spawn[1]), (0, 255, 0))
        im.save(broken)
    r = cli("check", broken)
    assert r.exit_code == 2 and "two spawns" in r.stderr and "--tile-size" not in r.stderr
