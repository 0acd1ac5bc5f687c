"""Air jumps and wall jumps end to end: the flags and their ``--no-`` pair over the
configuration, bad values as one-line errors, and ``--verify`` flying them."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

# The ledge G is 2 cells up: a 1.5-cell jump needs an air jump.
LEDGE = """
......
......
....G.
....#.
.S..#.
######
"""
# A shaft one column wider than the agent, 6 cells deep.
SHAFT = """
......
......
G.....
#..#..
#..#..
#..#..
#..#..
#..#..
#S.#..
######
"""
JUMP = ("--jump-height", "1.5", "--jump-distance", "3")


def write(tmp_path: Path, text: str, name: str = "level.txt") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).strip("\n") + "\n")
    return p


def as_json(cli, *args) -> dict:
    r = cli("check", *args, "--format", "json")
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    (f,) = json.loads(r.stdout)["files"]
    return f


def test_air_jumps_flag_and_configuration_key(cli, tmp_path: Path) -> None:
    level = write(tmp_path, LEDGE)
    assert as_json(cli, level, *JUMP)["goal_status"] == "unreachable"
    assert as_json(cli, level, *JUMP, "--air-jumps", "1")["goal_status"] == "reachable"
    (tmp_path / "paastar.toml").write_text("[physics]\nair_jumps = 1\nair_jump_height = \"none\"\n")
    assert as_json(cli, level, *JUMP)["goal_status"] == "reachable"
    assert as_json(cli, level, *JUMP, "--air-jumps", "0")["goal_status"] == "unreachable"
    assert as_json(cli, level, *JUMP, "--air-jump-height", "0.9")["goal_status"] == "unreachable"
    r = cli("config", level, *JUMP)
    assert "air_jumps = 1" in r.output and "paastar.toml" in r.output, r.output


def test_wall_jump_has_its_no_pair_over_the_configuration(cli, tmp_path: Path) -> None:
    level = write(tmp_path, SHAFT)
    jump = ("--jump-height", "2", "--jump-distance", "3")
    assert as_json(cli, level, *jump)["goal_status"] == "unreachable"
    assert as_json(cli, level, *jump, "--wall-jump")["goal_status"] == "reachable"
    (tmp_path / "paastar.toml").write_text("[physics]\nwall_jump = true\nwall_slide_speed = 2.5\n")
    assert as_json(cli, level, *jump)["goal_status"] == "reachable"
    assert as_json(cli, level, *jump, "--no-wall-jump")["goal_status"] == "unreachable"
    assert as_json(cli, level, *jump, "--wall-jump-height", "0.9")["goal_status"] == "unreachable"


def test_bad_values_are_one_line_errors(cli, tmp_path: Path) -> None:
    level = write(tmp_path, LEDGE)
    for args, needle in (
        (("--air-jumps", "9"), "--air-jumps: must be a whole number from 0 to 8"),
        (("--air-jump-height", "-1"), "--air-jump-height: must be a positive number of cells"),
        (("--wall-jump-speed", "0"), "--wall-jump-speed: must be a positive number of cells/s"),
        (("--wall-slide-speed", "inf"), "--wall-slide-speed: must be a positive number of cells/s"),
    ):
        r = cli("check", level, *args)
        assert r.exit_code == EXIT_ERROR, r.output
        assert needle in r.output and "Traceback" not in r.output, r.output
    (tmp_path / "paastar.toml").write_text('[physics]\nair_jumps = "two"\n')
    r = cli("check", level)
    assert r.exit_code == EXIT_ERROR and "air_jumps" in r.output and "paastar.toml" in r.output, r.output


def test_verify_flies_air_and_wall_jumps(cli, tmp_path: Path) -> None:
    level = write(tmp_path, LEDGE)
    f = as_json(cli, level, *JUMP, "--air-jumps", "1", "--verify")
    v = f["verify"]
    assert v["paths"] >= 1 and v["failed"] == [] and v["executed"] == v["paths"], v
    assert not v.get("unsimulated"), v
    shaft = write(tmp_path, SHAFT, "shaft.txt")
    f = as_json(cli, shaft, "--jump-height", "2", "--jump-distance", "3", "--wall-jump", "--verify")
    v = f["verify"]
    assert v["paths"] >= 1 and v["failed"] == [] and v["executed"] == v["paths"], v
    r = cli("path", level, *JUMP, "--air-jumps", "1", "--verify", "--format", "json")
    assert json.loads(r.stdout)["verify"]["executed"] is True, r.output
    # ballistic air control: the controller's schedules press no launch: said, not failed
    f = as_json(cli, level, *JUMP, "--air-jumps", "1", "--air-control", "none", "--verify")
    assert f["verify"].get("unsimulated", {}).get("air-jump", 0) >= 1 or f["goal_status"] == "unreachable", f["verify"]


def test_a_tuning_value_for_a_mechanic_that_is_off_warns_with_its_source(cli, tmp_path: Path) -> None:
    # Review finding: --wall-slide-speed without --wall-jump (or --air-jump-height without
    # --air-jumps) was accepted silently and did nothing. One warning line, exit unchanged.
    level = write(tmp_path, LEDGE)
    r = cli.expect(EXIT_OK, "check", level, "--wall-slide-speed", "3")
    [w] = [ln for ln in r.stderr.splitlines() if ln.startswith("warning:")]
    assert "wall_slide_speed" in w and "--wall-slide-speed" in w and "--wall-jump" in w
    r = cli.expect(EXIT_FAIL, "check", level, *JUMP, "--air-jump-height", "2")
    [w] = [ln for ln in r.stderr.splitlines() if ln.startswith("warning:")]
    assert "air_jump_height" in w and "--air-jumps" in w
    # Enabled: no warning.
    r = cli.expect(EXIT_OK, "check", level, *JUMP, "--air-jumps", "1", "--air-jump-height", "2")
    assert "warning:" not in r.stderr
    assert "warning:" not in cli.expect(EXIT_OK, "check", level, "--wall-jump", "--wall-slide-speed", "3").stderr
    # From the configuration: the warning names the file and key.
    (tmp_path / "paastar.toml").write_text("[physics]\nwall_jump_speed = 5.0\n")
    r = cli.expect(EXIT_OK, "check", level)
    [w] = [ln for ln in r.stderr.splitlines() if ln.startswith("warning:")]
    assert "wall_jump_speed" in w and "paastar.toml" in w and "wall_jump = true" in w
