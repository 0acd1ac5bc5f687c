"""Hostile input through the CLI (issue 17): each crash the fuzzing found is one ``error:``
line and exit code 2 now, with the other files of a ``check`` still checked; what the profile
derives is validated in one place, naming the flag or key that caused it."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_INTERNAL, EXIT_OK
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


# Usage errors and internal errors: one line, and the exit code says which ---------------


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["check", "{lvl}", "--factor", "0"], "invalid value for '--factor': it should be greater than or equal to 1 (valid: 1 to 8)"),
        (["check", "{lvl}", "--factor", "9"], "(valid: 1 to 8)"),
        (["path", "{lvl}", "--tile-size", "0"], "invalid value for '--tile-size'"),
        (["check", "{lvl}", "--jobs", "0"], "(valid: at least 1)"),
        (["check", "{lvl}", "--margin", "-1"], "(valid: at least 0"),
        (["check", "{lvl}", "--bogus"], "no such option: --bogus"),
        (["check", "{lvl}", "--format"], "option '--format' requires an argument"),
        (["check"], "missing argument 'LEVEL...'"),
        (["nosuch"], "no such command 'nosuch'"),
    ],
)
def test_click_usage_errors_are_one_error_line(cli, lvl: Path, args: list[str], needle: str) -> None:
    r = cli.expect(EXIT_ERROR, *(a.format(lvl=lvl) for a in args))
    line = one_error_line(r)
    assert needle in line, line
    assert "Usage:" not in r.output and "Try '" not in r.output, r.output


def test_bare_command_still_shows_the_help(cli) -> None:
    r = cli()
    assert r.exit_code == EXIT_ERROR and "Usage:" in r.output and "check" in r.output, r.output


def _boom(*args, **kwargs):
    raise ZeroDivisionError("boom")


def test_an_unexpected_exception_is_one_internal_error_line_and_exit_3(cli, lvl: Path, monkeypatch) -> None:
    from paastar_cli.search.problem import Problem

    monkeypatch.setattr(Problem, "paastar", _boom)
    r = cli("path", lvl, "--format", "json")
    assert r.exit_code == EXIT_INTERNAL, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, r.output
    assert re.fullmatch(
        r"internal error: ZeroDivisionError at paastar_cli/[\w/]+\.py:\d+: boom; this is a bug in "
        r"paastar, please report it with the command and the input \(--debug shows the traceback\)",
        lines[0],
    ), lines[0]
    assert "Traceback" not in r.output
    # --debug, anywhere on the line, adds the traceback and keeps the exit code
    for args in (["--debug", "path", lvl], ["path", lvl, "--debug"]):
        r = cli(*args)
        assert r.exit_code == EXIT_INTERNAL and "Traceback (most recent call last)" in r.stderr, r.output
        assert r.stderr.rstrip().splitlines()[-1].startswith("internal error: ZeroDivisionError")


def test_internal_errors_have_their_own_exit_code() -> None:
    assert len({EXIT_OK, EXIT_FAIL, EXIT_ERROR, EXIT_INTERNAL}) == 4 and EXIT_INTERNAL == 3


# Configuration files -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "body"),
    [
        ("paastar.toml", "a = " + "[" * 500 + "]" * 500 + "\n"),
        ("pyproject.toml", "[tool.paastar]\na = " + "{b = " * 900 + "1" + "}" * 900 + "\n"),
    ],
)
@pytest.mark.parametrize("command", ["check", "path", "config"])
def test_deeply_nested_toml_is_one_error_line(cli, lvl: Path, name: str, body: str, command: str) -> None:
    # 5. RecursionError from tomllib, for check, path and config
    (lvl.parent / name).write_text(body)
    r = cli.expect(EXIT_ERROR, command, lvl)
    assert one_error_line(r) == f"error: {name}: invalid TOML: values nested too deeply" or one_error_line(
        r
    ).endswith(f"{name}: invalid TOML: values nested too deeply"), r.output


def test_a_configuration_that_is_a_fifo_is_never_read(cli, lvl: Path) -> None:
    fifo = lvl.parent / "paastar.toml"
    os.mkfifo(fifo)  # reading it would block forever
    cli.expect(EXIT_OK, "check", lvl)  # discovery takes regular files only
    r = cli.expect(EXIT_ERROR, "check", lvl, "--config", fifo)
    assert one_error_line(r).endswith("paastar.toml: not a regular file"), r.output


def test_a_bug_on_one_file_is_that_files_internal_error_and_the_others_are_checked(cli, tmp_path: Path, monkeypatch) -> None:
    import paastar_cli.pipeline as pipeline

    real = pipeline.check_level

    def flaky(problem, *args, **kwargs):
        if problem.level.width == 7:
            raise KeyError("boom")
        return real(problem, *args, **kwargs)

    monkeypatch.setattr(pipeline, "check_level", flaky)
    good, bad = tmp_path / "good.txt", tmp_path / "bad.txt"
    good.write_text(LVL)
    bad.write_text(".S....G\n#######\n")
    r = cli("check", bad, good, "--format", "json")
    assert r.exit_code == EXIT_INTERNAL, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("internal error: KeyError at paastar_cli/"), r.output
    assert f"(checking {bad})" in lines[0], lines[0]
    doc = json.loads(r.stdout)
    assert [(f["path"], f["ok"]) for f in doc["files"]] == [(str(bad), False), (str(good), True)], doc
    assert doc["files"][0]["error"] == lines[0]
    r = cli("check", bad, good, "--debug")
    assert r.exit_code == EXIT_INTERNAL and "Traceback (most recent call last)" in r.stderr, r.output
    assert "PAASTAR_DEBUG" not in os.environ  # --debug does not leak out of the run
