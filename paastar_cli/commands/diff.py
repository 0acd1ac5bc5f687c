"""``paastar diff``: what an edit did to a level's reachability."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from ..errors import PaastarError, UsageError
from ..pipeline import DIFF_FAIL_ON, CheckOptions, Summary, diff_files, exit_code
from ..search.filters import DEFAULT_TRAJECTORY
from ..search.problem import DEFAULT_MAX_EXPANSIONS
from .check import fail_on_categories
from .common import (
    LEVEL_FORMATS,
    Agent,
    AirControl,
    AirJumpHeight,
    AirJumps,
    Bottom,
    ClimbSpeed,
    ConfigFileOpt,
    CoyoteTime,
    DropThrough,
    Factor,
    Format,
    Gravity,
    JumpDistance,
    JumpHeight,
    JumpHeightMin,
    JumpSpeed,
    LegendName,
    Margin,
    MaxFallSpeed,
    MaxStates,
    NoConfig,
    Profile,
    RunAcceleration,
    RunSpeed,
    SpringHeight,
    TileSize,
    Top,
    Trajectory,
    WallJump,
    WallJumpHeight,
    WallJumpSpeed,
    WallSlideSpeed,
    Wrap,
    echo_warnings,
    fail,
    get_reporter,
    shared_options,
)

__all__ = ["DIFF_FAIL_ON", "diff", "old_version"]


def _git(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    if shutil.which("git") is None:
        raise UsageError("--rev needs git, and git is not on PATH")
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True)


def old_version(level: Path, rev: str, into: Path) -> Path | None:
    """Write ``level`` as it was at ``rev`` into the folder ``into``; None if it did not
    exist there (a new level). A world's level (``world.ldtk#Level_0``) is the world file at
    ``rev``, named the same way."""
    from ..levels import split_level_name  # here, not at import: start-up (issue 13)

    level, ident = split_level_name(level)
    if ident is not None:
        old = old_version(level, rev, into)
        return None if old is None else Path(f"{old}#{ident}")
    folder = level.resolve().parent
    top = _git(["rev-parse", "--show-toplevel"], folder)
    if top.returncode != 0:
        raise UsageError(f"{level}: --rev needs the level to be inside a git repository")
    root = Path(top.stdout.decode().strip())
    rel = level.resolve().relative_to(root.resolve()).as_posix()
    if _git(["rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}"], root).returncode != 0:
        raise UsageError(f"--rev {rev}: not a commit in {root}")
    shown = _git(["show", f"{rev}:{rel}"], root)
    if shown.returncode != 0:
        return None
    out = into / f"{level.stem}@{rev.replace('/', '_')}{level.suffix}"
    out.write_bytes(shown.stdout)
    return out


def diff(
    levels: Annotated[
        list[Path],
        typer.Argument(metavar="OLD NEW | LEVEL", help=f"Two versions of a level, or one level with --rev; {LEVEL_FORMATS}.", show_default=False),
    ],
    rev: Annotated[
        str | None, typer.Option("--rev", metavar="REV", help="Compare LEVEL with its version at this git revision (e.g. HEAD).")
    ] = None,
    fail_on: Annotated[
        list[str] | None,
        typer.Option("--fail-on", metavar="CATEGORY", help="Regressions that fail the run [default: goal,softlock,unreachable]."),
    ] = None,
    profile: Profile = None,
    legend: LegendName = None,
    agent: Agent = None,
    jump_height: JumpHeight = None,
    jump_distance: JumpDistance = None,
    gravity: Gravity = None,
    run_speed: RunSpeed = None,
    jump_speed: JumpSpeed = None,
    factor: Factor = None,
    bottom: Bottom = None,
    top: Top = None,
    jump_height_min: JumpHeightMin = None,
    air_control: AirControl = None,
    max_fall_speed: MaxFallSpeed = None,
    coyote_time: CoyoteTime = None,
    run_acceleration: RunAcceleration = None,
    tile_size: TileSize = None,
    climb_speed: ClimbSpeed = None,
    drop_through: DropThrough = None,
    wrap: Wrap = None,
    spring_height: SpringHeight = None,
    air_jumps: AirJumps = None,
    air_jump_height: AirJumpHeight = None,
    wall_jump: WallJump = None,
    wall_jump_height: WallJumpHeight = None,
    wall_jump_speed: WallJumpSpeed = None,
    wall_slide_speed: WallSlideSpeed = None,
    max_states: MaxStates = DEFAULT_MAX_EXPANSIONS,
    fmt: Format = "table",
    config: ConfigFileOpt = None,
    no_config: NoConfig = False,
    trajectory: Trajectory = DEFAULT_TRAJECTORY,
    margin: Margin = 0.0,
) -> None:
    """What did this edit do to reachability? Lists platforms that became unreachable, new
    soft-locks and a lost goal (and what the edit fixed).

    Both versions are checked with the settings of the new one. Exit code 0 when no
    regression fails the run (see --fail-on), 1 when one does, 2 for bad input or usage.
    """
    with tempfile.TemporaryDirectory(prefix="paastar-diff-") as tmp:
        try:
            reporter = get_reporter(fmt)
            categories = fail_on_categories(fail_on) or DIFF_FAIL_ON
            if rev is not None:
                if len(levels) != 1:
                    raise UsageError("--rev takes one LEVEL")
                new_path = levels[0]
                from ..levels import split_level_name

                if not split_level_name(new_path)[0].exists():
                    raise UsageError(f"{new_path}: no such file")
                old_path = old_version(new_path, rev, Path(tmp))
                old_label = f"{new_path}@{rev}"
            else:
                if len(levels) != 2:
                    raise UsageError("give OLD and NEW, or one LEVEL with --rev")
                old_path, new_path = levels
                old_label = str(old_path)
            cli = shared_options(locals(), fail_on=categories)
            options = CheckOptions(
                cli=cli, config=config, no_config=no_config, max_states=max_states, trajectory=trajectory,
                margin=margin,
            )
            result = diff_files(old_path, new_path, options, categories, old_label)
        except PaastarError as exc:
            raise fail(exc) from None
    echo_warnings(result.warnings)
    summary = Summary(command="diff", exit_code=exit_code([result]), fail_on=categories, order={result.path: 0})
    reporter.write([result], summary, sys.stdout)
    raise typer.Exit(summary.exit_code)
