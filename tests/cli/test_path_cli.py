"""`paastar path` end to end: through Typer's runner, and once as a real subprocess."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import CLI_ENV
from PIL import Image

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

STEP = """\
..........
..........
..........
..........
....G.....
....#.....
....#.....
.S..#.....
##########
"""


@pytest.fixture
def step_level(tmp_path: Path) -> Path:
    p = tmp_path / "step.txt"
    p.write_text(STEP)
    return p


def test_reachable_step_prints_path_and_exits_0(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--jump-height", "3.5")
    assert r.exit_code == EXIT_OK, r.output
    assert r.stdout.splitlines()[0].startswith("traversable")
    assert "PAA* path" in r.stdout and "jumping" in r.stdout


def test_too_high_step_exits_1_and_names_the_numbers(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--jump-height", "2.5")
    assert r.exit_code == EXIT_FAIL, r.output
    assert r.stdout.startswith("not traversable")
    assert "jump-reachability" in r.stdout
    assert "needs 3.0 cells of height, a jump reaches 2.5" in r.stdout


def test_json_has_the_documented_keys(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--jump-height", "2.5", "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    doc = json.loads(r.stdout)
    assert doc["found"] is False and doc["path"] == [] and doc["status"] == "unreachable"
    assert doc["astar"]["found"] is True
    (jump,) = doc["astar"]["impossible_jumps"]
    assert jump["from"] == [1, 7] and jump["to"] == [4, 4]
    assert jump["filter"] == "jump-reachability"
    assert "needs 3.0 cells of height" in jump["reason"]
    for key in ("expanded", "time_ms", "precompute_ms"):
        assert key in doc["stats"]


def test_json_path_states_and_cost(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    assert doc["found"] is True
    assert doc["path"][0] == {"x": 1, "y": 7, "state": "grounded", "origin": [1, 7]}
    assert doc["path"][-1]["x"] == 4 and doc["path"][-1]["y"] == 4
    assert {p["state"] for p in doc["path"]} >= {"grounded", "jumping"}
    assert doc["cost"] >= len(doc["path"]) - 1


def test_from_and_to_override_markers(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--from", "0,7", "--to", "9,7", "-f", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    assert doc["from"] == [0, 7] and doc["to"] == [9, 7]


def test_factor_two_gives_the_same_verdicts(cli, step_level: Path) -> None:
    cli.expect(EXIT_OK, "path", str(step_level), "--jump-height", "3.5", "--factor", "2")
    cli.expect(EXIT_FAIL, "path", str(step_level), "--jump-height", "2.5", "--factor", "2")
@pytest.mark.parametrize(
    "args, needle",
    [
        (["--from", "4,5"], "overlaps the solid cell 4,5"),
        (["--from", "40,5"], "outside the 10 x 9 level"),
        (["--from", "nope"], "--from must be X,Y"),
        (["--agent", "0x2"], "agent size must look like WxH"),
        (["--jump-height", "-1"], "jump_height must be a positive number"),
        (["--jump-height", "3", "--jump-speed", "5"], "not both"),
        (["--bottom", "lava"], "--bottom must be one of floor, pit"),
        (["--format", "xml"], "unknown format 'xml'"),
        (["--agent", "1x9", "--top", "solid"], "leaves the grid"),  # open sky fits a tall body
    ],
)
def test_bad_usage_is_one_line_and_exit_2(cli, step_level: Path, args: list[str], needle: str) -> None:
    r = cli("path", str(step_level), *args)
    assert r.exit_code == EXIT_ERROR, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
    assert needle in lines[0]
    assert "Traceback" not in r.output


def test_missing_file_and_unknown_character(cli, tmp_path: Path) -> None:
    r = cli("path", str(tmp_path / "nope.txt"))
    assert r.exit_code == EXIT_ERROR and "no such file" in r.stderr
    bad = tmp_path / "bad.txt"
    bad.write_text("S..\n.Q.\n..G\n")
    r = cli("path", str(bad))
    assert r.exit_code == EXIT_ERROR, r.output
    assert f"{bad}:2:2: unknown character 'Q'" in r.stderr


def test_level_without_markers_needs_from_and_to(cli, tmp_path: Path) -> None:
    p = tmp_path / "plain.txt"
    p.write_text("....\n####\n")
    r = cli("path", str(p))
    assert r.exit_code == EXIT_ERROR and "no spawn" in r.stderr
    cli.expect(EXIT_OK, "path", str(p), "--from", "0,0", "--to", "3,0")
def test_ragged_rows_warn_on_stderr(cli, tmp_path: Path) -> None:
    p = tmp_path / "ragged.txt"
    p.write_text("S...G\n####\n")
    r = cli("path", str(p), "--bottom", "floor")
    assert "warning:" in r.stderr and ":2:5:" in r.stderr


def test_unusable_usage_is_exit_2(cli, step_level: Path) -> None:
    r = cli("path", str(step_level), "--bogus")
    assert r.exit_code == EXIT_ERROR, r.output
def test_image_is_written_and_input_never_overwritten(cli, step_level: Path, tmp_path: Path) -> None:
    out = tmp_path / "route.png"
    r = cli("path", str(step_level), "--image", str(out))
    assert r.exit_code == EXIT_OK, r.output
    with Image.open(out) as im:
        assert im.width > 10 * 3 and im.height > 9 * 3
    before = step_level.read_bytes()
    r = cli("path", str(step_level), "--image", str(step_level))
    assert r.exit_code == EXIT_ERROR and "refusing to overwrite" in r.stderr
    assert step_level.read_bytes() == before


def test_png_level_gives_the_same_answer(cli, step_level: Path, tmp_path: Path) -> None:
    from paastar_cli.levels import load_text, save_png

    png = tmp_path / "step.png"
    save_png(load_text(step_level), png)
    for h, code in (("3.5", EXIT_OK), ("2.5", EXIT_FAIL)):
        cli.expect(code, "path", str(png), "--jump-height", h)


def test_version(cli) -> None:
    r = cli("--version")
    assert r.exit_code == 0 and r.stdout.startswith("paastar ")


def test_real_subprocess_on_shipped_example() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "paastar_cli", "path", str(EXAMPLES / "detour.txt"), "-f", "json"],
        capture_output=True,
        text=True,
        env={**os.environ, **CLI_ENV},
        timeout=120,
    )
    assert proc.returncode == EXIT_OK, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["found"] is True
    # The example is built so that plain A*'s shortest route is not executable.
    assert doc["astar"]["impossible_jumps"], doc["astar"]


# A 5-high wall a 4-cell jump cannot clear: the goal is reached round the map's edge, and plain
# A*'s route over the wall is refused on its way down.
WRAPPED_WALL = """\
..........#.........
..........#.........
..........#.........
..........#.........
......S...#.......G.
####################
"""


def test_wrapped_map_rejections_name_the_levels_own_cells(cli, tmp_path: Path) -> None:
    # The search runs on the map repeated around itself; a rejection's cells were once printed
    # in that repeated grid ("cannot move sideways from 33,2 to 34,2" on a 20-wide map).
    level = tmp_path / "wrapped.txt"
    level.write_text(WRAPPED_WALL)
    r = cli("path", str(level), "--wrap", "horizontal", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    jumps = doc["astar"]["impossible_jumps"]
    assert jumps, "plain A*'s route over the wall should be refused"


    for j in jumps:
        for text in (j["reason"], j["miss"] or ""):
            for x, _y in re.findall(r"(-?\d+),(-?\d+)", text):
                assert 0 <= int(x) < 20, text
    falling = [j for j in jumps if j["filter"] == "downward-only"]
    assert falling and f"to {falling[0]['at'][0]},{falling[0]['at'][1]} " in falling[0]["reason"]
