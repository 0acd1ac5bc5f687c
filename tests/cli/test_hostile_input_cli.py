"""Hostile input through the CLI (issue 17): each crash the fuzzing found is one ``error:``
line and exit code 2 now, with the other files of a ``check`` still checked; what the profile
derives is validated in one place, naming the flag or key that caused it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.physics import PhysicsProfile, derived_error, level_bound_error

LVL = ".S...G\n######\n"
STEP = "......\n......\n......\n......\n.S..#.\n######\n"


@pytest.fixture
def lvl(tmp_path: Path) -> Path:
    p = tmp_path / "lvl.txt"
    p.write_text(LVL)
    return p


def one_error_line(r) -> str:
    """The run's stderr is exactly one ``error: ...`` line (no traceback); returns it."""
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert "Traceback" not in r.output, r.output
    assert len(lines) == 1 and lines[0].startswith("error: "), r.output
    return lines[0]


@pytest.mark.parametrize(
    ("flags", "needle"),
    [
        # 1. OverflowError in physics.py
        (["--jump-speed", "1e200"], "jump_speed is 1e+200 cells/s; paastar takes at most 1e+12"),
        # 2. ZeroDivisionError in resolve_profile
        (["--jump-speed", "5e-324"], "air time"),
        # 3. "Maximum allowed dimension exceeded" in jumpgraph's padded grids
        (["--jump-height", "1e20"], "jump height 1e+20 cells is more than this 2-row level allows"),
        # 4. a 41 GiB allocation in the same place
        (["--jump-height", "1e9"], "(16 x 2 + 256 = 288 cells) (set by jump_height = 1e+09 from command line (--jump-height))"),
        (["--jump-distance", "1e9"], "jump distance 1e+09 cells is more than this 6-column level allows"),
        (["--gravity", "1e300", "--jump-height", "1e10"], "air time"),
        (["--run-speed", "1e-300"], "jump distance"),
    ],
)
@pytest.mark.parametrize("command", ["check", "path"])
def test_derived_physics_is_one_error_line(cli, lvl: Path, command: str, flags: list[str], needle: str) -> None:
    r = cli.expect(EXIT_ERROR, command, lvl, *flags)
    assert needle in one_error_line(r), r.output


def test_derived_physics_from_the_configuration_names_the_key(cli, lvl: Path) -> None:
    (lvl.parent / "paastar.toml").write_text("[physics]\njump_height = 1e9\n")
    r = cli.expect(EXIT_ERROR, "check", lvl, "--format", "json")
    line = one_error_line(r)
    assert f"from {lvl.parent / 'paastar.toml'}:[physics].jump_height" in line, line
    doc = json.loads(r.stdout)  # the report is still written, with the error in it
    assert doc["summary"]["errors"] == 1 and "jump height 1e+09" in doc["files"][0]["error"], doc


def test_one_bad_profile_never_stops_the_other_files(cli, tmp_path: Path) -> None:
    tall = tmp_path / "tall"
    tall.mkdir()
    (tall / "paastar.toml").write_text("[physics]\njump_height = 1e9\n")
    bad = tall / "lvl.txt"
    bad.write_text(LVL)
    good = tmp_path / "good.txt"
    good.write_text(LVL)
    r = cli.expect(EXIT_ERROR, "check", bad, good, "--format", "json")
    assert one_error_line(r).startswith(f"error: {bad}:")
    doc = json.loads(r.stdout)
    assert [(f["path"], f["ok"], "error" in f) for f in doc["files"]] == [
        (str(bad), False, True), (str(good), True, False)], doc


def test_floating_point_edge_at_the_apex_is_no_assertion(cli, tmp_path: Path) -> None:
    # 8. AssertionError in jump_reachability ("guaranteed by the height test above"): with
    # g = 3e6 cells/s^2 (1e6 at factor 3) the 1-cell step is within EPS of the apex.
    step = tmp_path / "step.txt"
    step.write_text(STEP)
    r = cli("check", step, "--gravity", "1000000", "--factor", "3")
    assert r.exit_code == EXIT_OK, r.output
    for factor in ("1", "2", "3"):
        # the hop onto the block (4, 4): 1 cell up, within EPS of the apex at some factor
        r = cli("path", step, "--gravity", "1000000", "--factor", factor, "--to", "4,3")
        assert r.exit_code in (EXIT_OK, EXIT_FAIL) and "Traceback" not in r.output, r.output


def test_times_at_drop_agrees_with_the_rise_limit_for_huge_gravity() -> None:
    # The height test is "rise <= limit + EPS" (cells): every such height has a time.
    for g in (50.0, 1e4, 3e6, 1e9):
        p = PhysicsProfile.from_jump(1.0, 1.0, g)
        limit = p.rise_limit(-p.jump_speed)
        for rise in (limit, limit + 0.5e-9, limit * (1 + 1e-15)):
            assert p.times_at_drop(-p.jump_speed, -rise) is not None, (g, rise)
        assert p.times_at_drop(-p.jump_speed, -(limit + 1e-6)) is None


def test_derived_bounds_are_the_documented_ones() -> None:
    ok = PhysicsProfile.from_jump(4.0, 6.0)
    assert derived_error(ok.gravity, ok.run_speed, ok.jump_speed) is None
    assert level_bound_error(ok, 1, 1) is None
    # at the bound and just past it, for a 10 x 20 level (rows x cols)
    assert level_bound_error(PhysicsProfile.from_jump(16 * 10 + 256, 6.0), 10, 20) is None
    assert "jump height" in level_bound_error(PhysicsProfile.from_jump(16 * 10 + 257, 6.0), 10, 20)
    assert level_bound_error(PhysicsProfile.from_jump(4.0, 16 * 20 + 256), 10, 20) is None
    assert "jump distance" in level_bound_error(PhysicsProfile.from_jump(4.0, 16 * 20 + 257), 10, 20)
    with pytest.raises(ValueError, match="at most 1e\\+12"):
        PhysicsProfile(gravity=50.0, run_speed=1.0, jump_speed=1e13)
