"""Goals and spawns as specs, end to end: ``--goal`` regions and several goals, goal-less
levels, the configuration's ``goal``/``spawn`` (and per-file overrides), the ``mario-ai``
legend's marker-else-placement rules, and the move flags with their ``--no-`` pairs."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest
from PIL import Image

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

# The right column can be reached only in the air: a jump over the pit at columns 7-8
# reaches x = 9 at the top of its arc, and the agent falls into the pit from there.
PIT = """
..........
..........
S.........
#######..#
#######..#
"""


def write(tmp_path: Path, text: str, name: str = "level.txt") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).strip("\n") + "\n")
    return p


def as_json(cli, *args) -> dict:
    r = cli("check", *args, "--format", "json")
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    doc = json.loads(r.stdout)
    (f,) = doc["files"]
    f["_exit"] = r.exit_code
    return f


def test_a_column_goal_counts_in_the_air(cli, tmp_path: Path) -> None:
    level = write(tmp_path, PIT)
    flags = ("--bottom", "pit", "--jump-height", "2", "--jump-distance", "4")
    f = as_json(cli, level, "--goal", "column:9", *flags)
    assert f["goal_status"] == "reachable"
    assert f["goal_region"] == {"label": "column:9", "rects": [[9, 0, 9, 4]]}
    # The cell (9, 2) alone needs the agent's feet there: the same jump passes it, so it is
    # reached too; the cell on the far pillar's top cannot be stood on from here.
    assert as_json(cli, level, "--goal", "9,2", *flags)["goal_status"] == "reachable"
    f = as_json(cli, level, "--goal", "column:-1", "--jump-height", "0.5", "--jump-distance", "1", "--bottom", "pit")
    assert f["goal_status"] == "unreachable" and f["_exit"] == EXIT_FAIL
    assert any("goal column:-1 cannot be reached" in x["message"] for x in f["findings"])


def test_several_goals_are_any_of_them(cli, tmp_path: Path) -> None:
    level = write(tmp_path, PIT)
    low = ("--bottom", "pit", "--jump-height", "0.5", "--jump-distance", "1")
    assert as_json(cli, level, "--goal", "edge:right", *low)["goal_status"] == "unreachable"
    f = as_json(cli, level, "--goal", "edge:right", "--goal", "6,2", *low)
    assert f["goal_status"] == "reachable" and f["goal_region"]["label"] == "edge:right; 6,2"
    assert as_json(cli, level, "--goal", "edge:right; 6,2", *low)["goal_status"] == "reachable"


def test_a_goal_less_level_reports_reachability_only(cli, tmp_path: Path) -> None:
    level = write(tmp_path, PIT)
    f = as_json(cli, level, "--bottom", "pit")
    assert f["goal_status"] == "no-goal" and f["goal_region"] is None
    assert f["softlocks"] == [] and f["_exit"] == EXIT_OK


def test_configuration_goal_spawn_and_overrides(cli, tmp_path: Path) -> None:
    write(tmp_path, PIT.replace("S", "."), "a.txt")
    write(tmp_path, PIT.replace("S", "."), "b.txt")
    (tmp_path / "paastar.toml").write_text(
        'spawn = "0,2"\ngoal = "column:-1"\n'
        "[physics]\nbottom = 'pit'\njump_height = 2.0\njump_distance = 4.0\n"
        '[[overrides]]\nfiles = "b.txt"\ngoal = "rect:0,0,2,1"\n'
    )
    a = as_json(cli, tmp_path / "a.txt")
    b = as_json(cli, tmp_path / "b.txt")
    assert a["spawn"] == [0, 2] and a["goal_region"]["label"] == "column:-1"
    assert b["goal_region"]["label"] == "rect:0,0,2,1" and b["goal_status"] == "reachable"
    # The flag wins over the file.
    assert as_json(cli, tmp_path / "a.txt", "--goal", "3,2")["goal_region"]["label"] == "3,2"
    r = cli("config", tmp_path / "a.txt")
    assert "column:-1" in r.stdout, r.output


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--goal", "edge:up"], "--goal: goal 'edge:up': the side must be one of left, right, top, bottom"),
        (["--goal", "column:99"], "goal 'column:99': column 99 is outside the level"),
        (["--spawn", "edge:left"], "a spawn is one cell, not a region"),
        (["--goal", "F"], "'F' is not a marker of the legend (its markers: S, G)"),
        (["--wrap", "sideways"], "--wrap: must be one of none, horizontal, vertical, both"),
    ],
)
def test_bad_specs_and_moves_are_one_line_errors(cli, tmp_path: Path, args, needle) -> None:
    r = cli("check", write(tmp_path, PIT), *args)
    assert r.exit_code == EXIT_ERROR, r.output
    assert needle in r.stderr and r.stderr.count("\n") == 1, r.stderr


MARIO = """
------------------------
------------------------
------------------------
------------------------
---------------------F--
XXXXXXXX-----XXXXXXXXXXX
XXXXXXXX-----XXXXXXXXXXX
"""


def test_the_mario_ai_legend_start_and_exit(cli, tmp_path: Path) -> None:
    # No M: Mario starts in column 0 above the first solid run; F's column is the exit, at
    # any height. A five-column gap is too wide for a 3-cell jump, not for a 7-cell one.
    level = write(tmp_path, MARIO)
    short = as_json(cli, level, "--legend", "mario-ai", "--jump-distance", "3", "--bottom", "pit")
    assert short["spawn"] == [0, 4] and short["goal_region"]["label"] == "column:F"
    assert short["goal_region"]["rects"] == [[21, 0, 21, 6]] and short["goal_status"] == "unreachable"
    long = as_json(cli, level, "--legend", "mario-ai", "--jump-distance", "7", "--bottom", "pit")
    assert long["goal_status"] == "reachable"
    # With M and without F: M is the start, the last column the exit.
    level = write(tmp_path, MARIO.replace("F", "-").replace("------------------------\n---", "---M--------------------\n---", 1))
    f = as_json(cli, level, "--legend", "mario-ai", "--jump-distance", "7", "--bottom", "pit")
    assert f["spawn"] == [3, 0] and f["goal_region"]["label"] == "column:-1"


def test_move_flags_have_no_pairs_over_the_configuration(cli, tmp_path: Path) -> None:
    # A one-way ledge over the goal's floor, boxed in (a ceiling: the sky above the map is
    # open by default): only dropping through reaches G.
    level = write(tmp_path, "######\nS..#..\n===#..\n......\n...G..\n######\n")
    assert as_json(cli, level)["goal_status"] == "unreachable"
    assert as_json(cli, level, "--drop-through")["goal_status"] == "reachable"
    (tmp_path / "paastar.toml").write_text("[physics]\ndrop_through = true\n")
    assert as_json(cli, level)["goal_status"] == "reachable"
    assert as_json(cli, level, "--no-drop-through")["goal_status"] == "unreachable"
    # wrap: walled off inside the map, reached round the edge.
    around = write(tmp_path, "..........\nS..#..#..G\n##########\n", "around.txt")
    assert as_json(cli, around, "--jump-height", "0.5")["goal_status"] == "unreachable"
    f = as_json(cli, around, "--jump-height", "0.5", "--wrap", "horizontal")
    assert f["goal_status"] == "reachable"


def test_the_check_picture_shows_a_goal_region(cli, tmp_path: Path) -> None:
    level_path = write(tmp_path, PIT)
    out = tmp_path / "check.png"
    r = cli("check", level_path, "--goal", "column:9", "--bottom", "pit", "--image", out)
    assert r.exit_code == EXIT_OK, r.output
    assert Image.open(out).size[0] > 0
    # The same picture through the canvas, whose cell boxes say where each cell is drawn.
    from paastar_cli.config import CommandLine, resolve
    from paastar_cli.pipeline import CheckOptions, check_loaded, prepare
    from paastar_cli.reporting.canvas import GOAL_EDGE_RGB
    from paastar_cli.reporting.check_picture import check_canvas

    cli_flags = CommandLine.from_flags(goal="column:9", bottom="pit")
    settings = resolve(level_path, None, cli_flags)
    loaded = prepare(level_path, settings)
    report = check_loaded(loaded, CheckOptions(cli=cli_flags))
    canvas = check_canvas(loaded.level, report)
    image = canvas.image.convert("RGB")
    # The region's outline runs down the whole of column 9, rows 0 to 4; not column 5.
    for y in range(5):
        left, top, right, bottom = canvas.box((9, y))
        assert image.getpixel((left + 1, (top + bottom) // 2)) == GOAL_EDGE_RGB, y
    left, top, right, bottom = canvas.box((5, 1))
    assert image.getpixel((left + 1, (top + bottom) // 2)) != GOAL_EDGE_RGB


def test_verify_replays_paths_that_climb(cli, tmp_path: Path) -> None:
    # Every path behind a verdict climbs the ladder; the simulator climbs it too (issue 11).
    level = write(tmp_path, "....G...\n####|###\n....|...\n....|...\n....|...\nS...|...\n########\n")
    f = as_json(cli, level, "--jump-height", "1.5", "--jump-distance", "3", "--verify")
    v = f["verify"]
    assert v["paths"] >= 5 and v["failed"] == [] and v["executed"] == v["paths"], v
    assert v.get("unsimulated", {}) == {}  # none left out: ladders are simulated
    r = cli("path", level, "--jump-height", "1.5", "--jump-distance", "3", "--verify", "--format", "json")
    doc = json.loads(r.stdout)
    assert doc["verify"]["executed"] is True, doc["verify"]
