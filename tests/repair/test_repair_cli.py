"""``paastar check --suggest`` and ``paastar fix`` end to end: every output format carries
the suggestions, and the written level really passes."""

from __future__ import annotations

import base64
import json
import os
import shutil
from pathlib import Path

import jsonschema
import numpy as np
from PIL import Image

from paastar_cli.levels import load_level, parse_text

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCHEMA = Path(__file__).resolve().parents[3] / "shared" / "schemas" / "sarif-schema-2.1.0.json"


def test_json_has_suggestions_on_the_failing_finding_only(cli) -> None:
    r = cli.expect(1, "check", EXAMPLES / "softlock_pit.txt", "--suggest", "-f", "json")
    [f] = json.loads(r.stdout)["files"][0]["findings"]
    assert f["rule"] == "PAA002"
    first = f["suggestions"][0]
    assert set(first) >= {"edits", "fixes", "cost", "verified"}
    assert first["fixes"][0] == "PAA002" and first["cost"] == len(first["edits"]) == 1 and first["verified"]
    e = first["edits"][0]
    assert (e["from"], e["to"]) == (".", "#")
    assert f["repair"]["message"].endswith("suggestion(s)")


def test_unreachable_platforms_only_with_suggest_unreachable(cli) -> None:
    path = EXAMPLES / "unreachable_platform.txt"
    plain = json.loads(cli.expect(0, "check", path, "--suggest", "-f", "json").stdout)["files"][0]["findings"]
    assert all("suggestions" not in f for f in plain)  # PAA003 does not fail the run by default
    asked = json.loads(cli.expect(0, "check", path, "--suggest-unreachable", "-f", "json").stdout)["files"][0]["findings"]
    [f] = [f for f in asked if f["rule"] == "PAA003"]
    assert f["suggestions"] and f["suggestions"][0]["fixes"][:2] == ["PAA003", "PAA004"]
    assert all("suggestions" not in g for g in asked if g["rule"] == "PAA004")


def test_table_lists_the_edits_and_the_route(cli) -> None:
    r = cli.expect(1, "check", EXAMPLES / "softlock_pit.txt", "--suggest")
    assert "suggested repairs in" in r.stdout
    assert "'.' -> '#'" in r.stdout and " -> 11,6" in r.stdout


def test_sarif_fixes_replace_the_character_and_validate(cli, monkeypatch, tmp_path) -> None:
    monkeypatch.chdir(EXAMPLES)
    doc = json.loads(cli.expect(1, "check", "softlock_pit.txt", "too_high.png", "--suggest", "-f", "sarif").stdout)
    results = doc["runs"][0]["results"]
    text = [r for r in results if r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] == "softlock_pit.txt"]
    [fix, *_] = text[0]["fixes"]
    change = fix["artifactChanges"][0]
    rep = change["replacements"][0]
    region = rep["deletedRegion"]
    assert region["endColumn"] == region["startColumn"] + 1
    # Applying the replacement to the file gives a level the check passes.
    lines = (EXAMPLES / "softlock_pit.txt").read_text().splitlines()
    row = lines[region["startLine"] - 1]
    lines[region["startLine"] - 1] = row[: region["startColumn"] - 1] + rep["insertedContent"]["text"] + row[region["startColumn"]:]
    fixed = parse_text("\n".join(lines) + "\n")
    assert fixed.tiles[region["startLine"] - 1, region["startColumn"] - 1] == 1
    # A PNG has no characters to replace: each fix replaces the whole file's bytes with the
    # repaired PNG, which differs from the level in exactly the suggestion's tiles.
    png = [r for r in results if r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] == "too_high.png"]
    with_fixes = [r for r in png if r.get("fixes")]
    assert with_fixes and all(r.get("properties", {}).get("suggestions") for r in with_fixes)
    size = (EXAMPLES / "too_high.png").stat().st_size
    original = load_level(EXAMPLES / "too_high.png").tiles
    for r in with_fixes:
        suggestions = r["properties"]["suggestions"]
        # The PNG legend has colours for solid and empty only: a one-way edit has no file.
        paintable = [s for s in suggestions if all(e["to"] in ("solid", "empty") for e in s["edits"])]
        assert len(r["fixes"]) == len(paintable) >= 1
        for fix, sug in zip(r["fixes"], paintable, strict=True):
            [change] = fix["artifactChanges"]
            [rep] = change["replacements"]
            assert rep["deletedRegion"] == {"byteOffset": 0, "byteLength": size}
            repaired = tmp_path / "repaired.png"
            repaired.write_bytes(base64.b64decode(rep["insertedContent"]["binary"]))
            tiles = load_level(repaired).tiles
            changed = sorted((int(x), int(y)) for y, x in np.argwhere(tiles != original))
            assert changed == sorted((e["x"], e["y"]) for e in sug["edits"])
    if SCHEMA.is_file():
        schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
        cls = jsonschema.validators.validator_for(schema)
        errors = list(cls(schema, format_checker=jsonschema.FormatChecker()).iter_errors(doc))
        assert not errors, errors[:3]


def test_github_annotation_carries_a_suggestion_block(cli) -> None:
    r = cli.expect(1, "check", EXAMPLES / "softlock_pit.txt", "--suggest", "-f", "github")
    [line] = r.stdout.splitlines()
    assert line.startswith("::error ")
    assert "suggested change (1 tile(s)" in line and "```suggestion%0A" in line
    # The suggested line is the file's row with one character changed.
    block = line.split("```suggestion%0A", 1)[1].split("%0A```", 1)[0]
    rows = (EXAMPLES / "softlock_pit.txt").read_text().splitlines()
    assert any(len(block) == len(row) and sum(a != b for a, b in zip(block, row, strict=False)) == 1 for row in rows)


def test_fix_writes_a_text_level_that_passes_and_keeps_everything_else(cli, tmp_path) -> None:
    src = tmp_path / "too_high.txt"
    shutil.copy(EXAMPLES / "too_high.txt", src)
    out = tmp_path / "fixed.txt"
    r = cli.expect(0, "fix", src, "--write", out)
    assert "the repaired level passes" in r.stdout
    before, after = src.read_text().splitlines(), out.read_text().splitlines()
    changed = [(y, x) for y, (a, b) in enumerate(zip(before, after, strict=False)) for x, (p, q) in enumerate(zip(a, b, strict=False)) if p != q]
    assert 1 <= len(changed) <= 3 and len(before) == len(after)
    assert "S" in out.read_text() and "G" in out.read_text()
    cli.expect(0, "check", out)
    assert src.read_text() == (EXAMPLES / "too_high.txt").read_text()  # the input is untouched


def test_fix_never_overwrites_its_input_without_in_place(cli, tmp_path) -> None:
    src = tmp_path / "pit.txt"
    shutil.copy(EXAMPLES / "softlock_pit.txt", src)
    r = cli.expect(2, "fix", src, "--write", src)
    assert "refusing to overwrite the input level" in r.output
    cli.expect(2, "fix", src)  # neither --write nor --in-place
    assert src.read_text() == (EXAMPLES / "softlock_pit.txt").read_text()
    cli.expect(0, "fix", src, "--in-place")
    assert src.read_text() != (EXAMPLES / "softlock_pit.txt").read_text()
    cli.expect(0, "check", src)


def test_fix_writes_a_png_level_repainting_only_the_edited_tiles(cli, tmp_path) -> None:
    out = tmp_path / "fixed.png"
    cli.expect(0, "fix", EXAMPLES / "softlock_pit.png", "--write", out)
    a = np.array(Image.open(EXAMPLES / "softlock_pit.png").convert("RGB"))
    b = np.array(Image.open(out).convert("RGB"))
    assert a.shape == b.shape
    diff = np.argwhere((a != b).any(axis=2))
    assert 0 < len(diff) <= 3  # tile size 1: one pixel per edited tile
    assert (load_level(out).tiles != load_level(EXAMPLES / "softlock_pit.png").tiles).sum() == len(diff)
    cli.expect(0, "check", out)
    assert oct(os.stat(out).st_mode & 0o777) != "0o600"  # the atomic writer's normal mode


def test_fix_with_nothing_to_repair_writes_nothing(cli, tmp_path) -> None:
    out = tmp_path / "clean.txt"
    r = cli.expect(0, "fix", EXAMPLES / "clean.txt", "--write", out)
    assert "nothing to write" in r.stdout and not out.exists()


def test_check_image_outlines_the_edited_tiles(cli, tmp_path) -> None:
    from paastar_cli.config import CommandLine
    from paastar_cli.pipeline import CheckOptions, check_loaded, prepare, resolver
    from paastar_cli.reporting.check_picture import EDIT_RGB, check_canvas

    path = EXAMPLES / "softlock_pit.txt"
    plain = tmp_path / "plain.png"
    cli.expect(1, "check", path, "--image", plain)
    assert not (np.array(Image.open(plain).convert("RGB")) == EDIT_RGB).all(axis=2).any()
    # The same picture with --suggest: the first suggestion's tiles are outlined on the grid.
    settings = resolver(None, False).resolve(path, CommandLine.from_flags())
    loaded = prepare(path, settings)
    report = check_loaded(loaded, CheckOptions(suggest=True))
    canvas = check_canvas(loaded.level, report)
    img = np.array(canvas.image.convert("RGB"))
    edits = report.repair_of(0).suggestions[0].edits
    grid_bottom = canvas.origin[1] + canvas.rows * canvas.scale
    on_grid = (img[:grid_bottom] == EDIT_RGB).all(axis=2)
    inside = np.zeros_like(on_grid)
    for e in edits:
        x0, y0, x1, y1 = canvas.box(e.cell)
        assert on_grid[y0 : y1 + 1, x0 : x1 + 1].sum() >= 4 * (canvas.scale // 7), e
        inside[y0 : y1 + 1, x0 : x1 + 1] = True
    assert not (on_grid & ~inside).any()  # nowhere else on the level
    cli.expect(1, "check", path, "--suggest", "--image", tmp_path / "suggested.png")  # and the CLI draws it


def test_fix_bad_input_is_one_error_line(cli, tmp_path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text("..S..\n##Z##\n")
    r = cli.expect(2, "fix", bad, "--write", tmp_path / "out.txt")
    assert r.output.strip().splitlines()[-1].startswith(f"error: {bad}:2:3: unknown character 'Z'")
    assert "Traceback" not in r.output and not (tmp_path / "out.txt").exists()
    r = cli.expect(2, "fix", EXAMPLES / "too_high.txt", "--write", tmp_path / "no" / "such" / "dir.txt")
    assert "does not exist" in r.output


def test_fix_takes_checks_model_options_from_check_itself() -> None:
    """fix's physics, move, marker and settings options are check's own parameters
    (commands/common.py options_of): same flags, same help, so they cannot drift apart."""
    import typer.main

    from paastar_cli.commands.check import check
    from paastar_cli.commands.common import MODEL_OPTIONS, MOVE_OPTIONS
    from paastar_cli.commands.fix import fix

    def options(fn) -> dict:
        app = typer.Typer()
        app.command()(fn)
        return {p.name: (tuple(p.opts), tuple(p.secondary_opts), getattr(p, "help", None)) for p in typer.main.get_command(app).params}

    mine, theirs = options(fix), options(check)
    assert set(MOVE_OPTIONS) <= set(MODEL_OPTIONS)
    for name in MODEL_OPTIONS:
        assert mine[name] == theirs[name], name
    assert {"write", "in_place", "unreachable", "fail_on"} <= set(mine)


def test_fix_honours_the_move_flags(cli, tmp_path) -> None:
    # Only dropping through the one-way ledge reaches G (tests/cli/test_goals_cli.py's level).
    level = tmp_path / "drop.txt"
    level.write_text("######\nS..#..\n===#..\n......\n...G..\n######\n")
    out = tmp_path / "out.txt"
    r = cli.expect(0, "fix", level, "--write", out, "--drop-through")
    assert "nothing to repair" in r.stdout and not out.exists()
    r = cli.expect(0, "fix", level, "--write", out)  # without the move: a wall comes down
    assert "fixes PAA001" in r.stdout and out.read_text() != level.read_text()
    cli.expect(0, "check", out)
    # wrap: walled off inside the map, reached round the edge.
    around = tmp_path / "around.txt"
    around.write_text("..........\nS..#..#..G\n##########\n")
    r = cli.expect(0, "fix", around, "--write", tmp_path / "a.txt", "--jump-height", "0.5", "--wrap", "horizontal")
    assert "nothing to repair" in r.stdout
    cli.expect(0, "fix", around, "--write", tmp_path / "a.txt", "--jump-height", "0.5")


def test_suggest_under_a_stepped_profile_is_no_internal_error(cli) -> None:
    # The stepped engine's graph is not the ground graph the incremental re-check starts from.
    r = cli("check", EXAMPLES / "too_high.txt", "--suggest", "--profile", "mario-ai-small")
    assert r.exit_code in (0, 1), r.output
    assert "internal error" not in r.output


def test_suggest_that_searches_nothing_says_why(cli) -> None:
    # Review finding: under a stepped profile every finding is PAA005 (unknown), which repair
    # does not search; --suggest printed nothing at all. Now one line (table) / a field (JSON).
    r = cli.expect(1, "check", EXAMPLES / "too_high.txt", "--suggest", "--profile", "mario-ai-small")
    [line] = [ln for ln in r.stdout.splitlines() if "no suggestions" in ln]
    assert "PAA005" in line and "PAA001" in line and "unknown" in line
    doc = json.loads(cli.expect(1, "check", EXAMPLES / "too_high.txt", "--suggest", "--profile", "mario-ai-small",
                                "-f", "json").stdout)
    assert "PAA005" in doc["files"][0]["suggestions_note"]
    # Nothing fails the run: said too, naming the --fail-on categories.
    clean = cli.expect(0, "check", EXAMPLES / "clean.txt", "--suggest")
    assert "no suggestions: no finding fails the run (--fail-on goal,softlock,replay)" in clean.stdout
    # When a finding was searched there is no note, and without --suggest none either.
    searched = json.loads(cli.expect(1, "check", EXAMPLES / "softlock_pit.txt", "--suggest", "-f", "json").stdout)
    assert "suggestions_note" not in searched["files"][0]
    assert "no suggestions" not in cli.expect(0, "check", EXAMPLES / "clean.txt").stdout
