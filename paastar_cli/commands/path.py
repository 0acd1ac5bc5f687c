"""``paastar path``: one route question."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from ..errors import PaastarError
from ..pipeline import RouteOptions, Summary, exit_code, route_file
from ..search.filters import DEFAULT_TRAJECTORY
from ..search.problem import DEFAULT_MAX_EXPANSIONS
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
    Verify,
    WallJump,
    WallJumpHeight,
    WallJumpSpeed,
    WallSlideSpeed,
    Wrap,
    check_image_output,
    echo_warnings,
    fail,
    get_reporter,
    parse_cell,
    shared_options,
)


def path(
    level_file: Annotated[
        Path, typer.Argument(metavar="LEVEL", help=f"One level: {LEVEL_FORMATS[:-1]}.", show_default=False)
    ],
    from_: Annotated[
        str | None, typer.Option("--from", metavar="X,Y", help="Start cell X,Y [default: the level's spawn S].")
    ] = None,
    to: Annotated[
        str | None, typer.Option("--to", metavar="X,Y", help="Goal cell X,Y [default: the level's goal G].")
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
    image: Annotated[
        Path | None,
        typer.Option("--image", metavar="FILE.png", help="Also draw the level with both paths to this PNG."),
    ] = None,
    config: ConfigFileOpt = None,
    no_config: NoConfig = False,
    trajectory: Trajectory = DEFAULT_TRAJECTORY,
    margin: Margin = 0.0,
    verify: Verify = False,
    inputs: Annotated[
        Path | None,
        typer.Option(
            "--inputs",
            help="Write the controller's per-tick input script for the PAA* path to this "
            ".json or .csv file (docs/inputs.md); --verify replays exactly this script.",
        ),
    ] = None,
) -> None:
    """Can the agent get from one cell to another? Prints the PAA* path and why plain A* fails.

    Settings come from the nearest paastar.toml (or pyproject.toml [tool.paastar]) above the
    level; flags override them (see `paastar config LEVEL`).

    Exit code 0 when a traversable path exists, 1 when none was found (proved unreachable,
    or 'unknown' if --max-states was hit), 2 for bad input or usage.
    """
    try:
        reporter = get_reporter(fmt)
        start = parse_cell(from_, "--from")
        goal = parse_cell(to, "--to")
        if image is not None:
            check_image_output(image, [level_file])
        if inputs is not None:
            from ..sim.inputs_script import check_script_path

            check_script_path(inputs, [level_file, *([image] if image is not None else [])])
        cli = shared_options(locals())
        options = RouteOptions(
            cli=cli, config=config, no_config=no_config, start=start, goal=goal, max_states=max_states,
            trajectory=trajectory, margin=margin, verify=verify, inputs=inputs is not None,
        )
        result = route_file(level_file, options, image)
        if inputs is not None and result.script is not None:
            from ..sim.inputs_script import write_script

            write_script(result.script, inputs)
    except PaastarError as exc:
        raise fail(exc) from None
    echo_warnings(result.warnings)
    if inputs is not None and result.script is None:
        typer.echo(
            f"warning: {level_file}: no PAA* path ({result.report.paastar.status}): "
            f"no input script written to {inputs}",
            err=True,
        )
    summary = Summary(command="path", exit_code=exit_code([result]), order={result.path: 0})
    reporter.write([result], summary, sys.stdout)
    raise typer.Exit(summary.exit_code)
