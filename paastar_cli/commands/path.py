"""``paastar path``: one route question."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..analysis.route import analyse_route
from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_FAIL, EXIT_OK
from ..search.filters import DEFAULT_TRAJECTORY
from ..search.problem import DEFAULT_MAX_EXPANSIONS
from .common import (
    Agent,
    Bottom,
    ConfigFileOpt,
    Factor,
    Format,
    Gravity,
    JumpDistance,
    JumpHeight,
    JumpSpeed,
    LegendName,
    MaxStates,
    NoConfig,
    Profile,
    RunSpeed,
    TileSize,
    check_output,
    shared_options,
    fail,
    get_reporter,
    load_configured,
    marker_label,
    parse_cell,
    Margin,
    Trajectory,
    Verify,
    problem_for,
    resolver,
    warn,
)


def path(
    level_file: Annotated[
        Path, typer.Argument(metavar="LEVEL", help="A text or PNG level.", show_default=False)
    ],
    from_: Annotated[
        Optional[str], typer.Option("--from", help="Start cell X,Y [default: the level's spawn S].")
    ] = None,
    to: Annotated[
        Optional[str], typer.Option("--to", help="Goal cell X,Y [default: the level's goal G].")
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
    tile_size: TileSize = None,
    max_states: MaxStates = DEFAULT_MAX_EXPANSIONS,
    fmt: Format = "table",
    image: Annotated[
        Optional[Path],
        typer.Option("--image", help="Also draw the level with both paths to this PNG."),
    ] = None,
    config: ConfigFileOpt = None,
    no_config: NoConfig = False,
    trajectory: Trajectory = DEFAULT_TRAJECTORY,
    margin: Margin = 0.0,
    verify: Verify = False,
    inputs: Annotated[
        Optional[Path],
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
            check_output(image, [level_file])
        if inputs is not None:
            from ..sim.inputs_script import check_script_path

            check_script_path(inputs, [level_file, *([image] if image is not None else [])])
        cli = shared_options(locals())
        settings = resolver(config, no_config).resolve(level_file, cli)
        level = load_configured(level_file, settings)
        warn(level)
        start = start or level.spawn
        goal = goal or level.goal
        if start is None:
            raise UsageError(
                f"{level_file}: no spawn{marker_label(level_file, settings, 'spawn')} in the level; give --from X,Y"
            )
        if goal is None:
            raise UsageError(
                f"{level_file}: no goal{marker_label(level_file, settings, 'goal')} in the level; give --to X,Y"
            )
        problem = problem_for(level, settings, trajectory, margin)
        report = analyse_route(problem, start, goal, max_states)
        # Replay and judge margins under the real profile: --margin only shrinks the search's.
        real = problem if margin == 0 else problem_for(level, settings, trajectory, 0.0)
        verification = None
        if (inputs is not None or verify) and report.paastar.found:
            from ..sim.inputs_script import controls_for, verify_route

            verification = verify_route(
                real, report.paastar, controls=controls_for(settings["profile"])
            )
        if verify:
            from dataclasses import replace

            from ..sim.verify import verify_path_json

            # The same script --inputs writes is the one judged here.
            report = replace(
                report,
                verify=verify_path_json(
                    real, report.paastar, trajectory=image is not None, verification=verification
                ),
            )
        if inputs is not None:
            if verification is None:
                typer.echo(
                    f"warning: {level_file}: no PAA* path ({report.paastar.status}): "
                    f"no input script written to {inputs}",
                    err=True,
                )
            else:
                from ..sim.inputs_script import write_script

                write_script(verification.script, inputs)
        if image is not None:
            from ..reporting.image import render_route, write_png_atomic

            write_png_atomic(render_route(level, report), image)
    except PaastarError as exc:
        raise fail(exc) from None
    reporter.route(report, sys.stdout)
    raise typer.Exit(EXIT_OK if report.paastar.found else EXIT_FAIL)
