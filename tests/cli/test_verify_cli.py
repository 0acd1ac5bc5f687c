"""--verify, --trajectory and --margin through the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize(
    "name", ["clean.txt", "detour.txt", "softlock_pit.txt", "unreachable_platform.txt", "tiled/level.tmx"]
)
def test_path_verify_executes_the_shipped_examples(cli, name: str) -> None:
    r = cli("path", EXAMPLES / name, "--verify", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    v = json.loads(r.stdout)["verify"]
    assert v["executed"] is True
    for j in v["jumps"]:
        m = j["margin"]
        if m["height"]["used"] is not None:  # None: no exact arc at this profile (see margins.py)
            assert m["height"]["used"] <= m["height"]["limit"] + 1e-6


def test_path_verify_without_a_path_says_so(cli) -> None:
    r = cli("path", EXAMPLES / "too_high.txt", "--verify", "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    v = json.loads(r.stdout)["verify"]
    assert v["executed"] is False and "no path" in v["reason"]


def test_check_verify_replays_every_reachable_verdict(cli) -> None:
    r = cli("check", EXAMPLES / "detour.txt", "--verify", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    (f,) = json.loads(r.stdout)["files"]
    reachable = sum(1 for p in f["platforms"] if p["reachable"])
    assert f["verify"]["paths"] == reachable + 1  # every reachable platform and the goal
    assert f["verify"]["executed"] == f["verify"]["paths"]


def test_margin_requires_slack(cli) -> None:
    # The too_high goal is 5 rows up: a 6-cell jump makes it with 0.4 cells to spare, not 1.
    cli.expect(EXIT_OK, "check", EXAMPLES / "too_high.txt", "--jump-height", "6", "--fail-on", "goal")
    cli.expect(EXIT_OK, "check", EXAMPLES / "too_high.txt", "--jump-height", "6", "--margin", "0.4", "--fail-on", "goal")
    r = cli("check", EXAMPLES / "too_high.txt", "--jump-height", "6", "--margin", "1", "--fail-on", "goal")
    assert r.exit_code == EXIT_FAIL, r.output


def test_trajectory_modes_and_bad_values(cli) -> None:
    for mode in ("paper", "exact"):
        cli.expect(EXIT_OK, "check", EXAMPLES / "clean.txt", "--trajectory", mode)
    r = cli("check", EXAMPLES / "clean.txt", "--trajectory", "wobbly")
    assert r.exit_code == EXIT_ERROR and "unknown trajectory mode" in r.stderr
    r = cli("path", EXAMPLES / "clean.txt", "--margin", "10")
    assert r.exit_code == EXIT_ERROR and "leaves no jump" in r.stderr


def test_paper_mode_path_on_the_tiled_example_does_not_fly(cli) -> None:
    # The paper's grid-line arcs accept a one-way climb the simulator bonks on: the kind of
    # false positive that made exact the default.
    r = cli("path", EXAMPLES / "tiled/level.tmx", "--trajectory", "paper", "--verify", "--format", "json")
    v = json.loads(r.stdout)["verify"]
    assert v["executed"] is False and v["divergence"]["reason"]


def test_image_with_verify_draws_the_simulated_trajectory(cli, tmp_path: Path) -> None:
    from PIL import Image

    from paastar_cli.reporting.image import SIMULATED_RGB

    plain, verified = tmp_path / "plain.png", tmp_path / "verified.png"
    cli.expect(EXIT_OK, "path", EXAMPLES / "detour.txt", "--image", plain)
    cli.expect(EXIT_OK, "path", EXAMPLES / "detour.txt", "--image", verified, "--verify")
    import numpy as np

    def blue(p: Path) -> int:
        with Image.open(p) as im:
            return int((np.asarray(im.convert("RGB")) == SIMULATED_RGB).all(axis=2).sum())

    assert blue(plain) == 0 and blue(verified) > 20


def test_the_miss_of_an_impossible_jump_uses_the_mode_that_judged_it(cli, tmp_path: Path) -> None:
    # A ledge exactly H = 4 rows up beside the take-off: the paper's arcs accept it, the
    # exact sweep does not, and the explanation must say why in the exact mode's terms.
    level = tmp_path / "exact_h.txt"
    level.write_text(
        "........\n"
        "........\n"
        "....G###\n"
        "...#####\n"
        "...#####\n"
        "...#####\n"
        ".S.#####\n"
        "########\n"
    )
    exact = json.loads(cli("check", level, "--format", "json").stdout)["files"][0]
    paper = json.loads(cli("check", level, "--format", "json", "--trajectory", "paper").stdout)["files"][0]
    assert paper["goal_status"] == "reachable"
    assert exact["goal_status"] == "unreachable"
    misses = [j["miss_filter"] for j in exact["impossible_jumps"]]
    assert "jump-trajectory-exact" in misses, exact["impossible_jumps"]


def test_check_verify_table_says_how_many_paths_were_not_replayed(cli) -> None:
    # Paths that use a move the simulator does not fly (ballistic air jumps) are left out of
    # the replays; the table says so, as JSON's verify.unsimulated does, so "1 of 1 path(s)"
    # is not read as every verdict flown.
    args = ("check", str(EXAMPLES / "too_high.txt"), "--air-jumps", "1", "--air-control", "none", "--verify")
    doc = json.loads(cli(*args, "--format", "json").stdout)
    left_out = doc["files"][0]["verify"]["unsimulated"]
    assert left_out, "the air jumps' paths should be left out of the replays"
    table = cli(*args).stdout
    for move, count in left_out.items():
        assert f"{count} not replayed: they use {move}, which the simulator does not model yet" in table


def test_a_verified_spring_bounce_is_not_called_infeasible(cli, tmp_path) -> None:
    # Review finding: a path that walks onto a spring and rides its bounce 6 rows up (above the
    # 4-cell jump) verified, yet its margin line said "jump not feasible with the exact arc":
    # the margin swept a plain jump. A spring's air time now says no jump margin is measured.
    (tmp_path / "paastar.toml").write_text('[legend]\nspring = ["*"]\n')
    level = tmp_path / "l.txt"
    level.write_text("........\n....G...\n....#...\n........\n........\n........\n........\n.S*.....\n########\n")
    r = cli.expect(0, "path", level, "--verify")
    assert "verified: the simulator executes the PAA* path" in r.stdout
    assert "not feasible" not in r.stdout
    assert "jump off a spring: its height is the spring's (spring_height)" in r.stdout
    doc = json.loads(cli.expect(0, "path", level, "--verify", "-f", "json").stdout)
    [j] = doc["verify"]["jumps"]
    assert j["executed"] and j["margin"]["height"]["used"] is None


def test_the_route_picture_adds_sky_rows_for_an_arc_that_rises_above_the_map(cli, tmp_path) -> None:
    # Review finding: the simulated arc that rises above row 0 was cut off at the picture's top.
    import numpy as np
    from PIL import Image

    from paastar_cli.reporting.canvas import SKY_RGB
    from paastar_cli.reporting.route_picture import SIMULATED_RGB

    level = Path(__file__).resolve().parents[2] / "docs" / "images" / "one_way_and_hazards.txt"
    verified, plain = tmp_path / "v.png", tmp_path / "p.png"
    cli.expect(EXIT_OK, "path", level, "--verify", "--image", verified)
    cli.expect(EXIT_OK, "path", level, "--image", plain)
    v = np.asarray(Image.open(verified).convert("RGB"))
    sky = np.all(v == np.array(SKY_RGB, dtype=np.uint8), axis=-1)
    rows = np.nonzero(sky.any(axis=1))[0]
    assert len(rows) > 20  # a band of sky rows (at least one cell) above the map
    band = v[rows.min() : rows.max() + 1]
    # the simulated trajectory's apex is drawn inside that band, not cut off
    assert np.all(band == np.array(SIMULATED_RGB, dtype=np.uint8), axis=-1).sum() > 10
    # without --verify nothing leaves the top here: no sky, and the picture is shorter
    p = np.asarray(Image.open(plain).convert("RGB"))
    assert not np.all(p == np.array(SKY_RGB, dtype=np.uint8), axis=-1).any()
    assert p.shape[0] < v.shape[0]
