"""``paastar bench``: the paper's experiment (Tables 1 and 2), and optionally the crossover.

This module only parses options and sets up one problem per level and factor; the measuring
is :mod:`paastar_cli.bench.harness` and the tables, JSON, CSV and box-plot PNG are
:mod:`paastar_cli.bench.render`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ..atomic import write_bytes_atomic
from ..bench.harness import PAPER_MAPS, bench_all
from ..bench.render import FORMATS, render_plot, to_csv, write_results
from ..bench.render import csv_header as csv_header  # re-exported: tests and scripts use it
from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_FAIL, EXIT_OK
from ..search.problem import DEFAULT_MAX_EXPANSIONS
from .common import (
    Agent,
    AirControl,
    Bottom,
    ConfigFileOpt,
    CoyoteTime,
    Gravity,
    JumpDistance,
    JumpHeight,
    JumpHeightMin,
    JumpSpeed,
    LegendName,
    MaxFallSpeed,
    MaxStates,
    NoConfig,
    Profile,
    RunAcceleration,
    RunSpeed,
    TileSize,
    Top,
    check_output,
    command_line,
    fail,
    load_configured,
    problem_for,
    resolver,
    warn,
)
from .inputs import expand

Factors = Annotated[
    list[int] | None,
    typer.Option(
        "--factor", min=1, max=8, show_default=False,
        help="Granularity factor; repeat for several (--factor 1 --factor 2) [default: the configuration's, else 1].",
    ),
]


def bench(
    level_files: Annotated[
        list[Path], typer.Argument(metavar="LEVEL...", help="Text or PNG levels, or folders of them.", show_default=False)
    ],
    factors: Factors = None,
    paper_profiles: Annotated[
        bool,
        typer.Option("--paper-profiles", help="Levels named in PAPER_MAPS (examples/paper/) use their own jump height and distance."),
    ] = False,
    max_pairs: Annotated[
        int, typer.Option("--max-pairs", min=0, help="At most N ordered ledge pairs per level and factor, a seeded sample (0: all).")
    ] = 0,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the pair sample.")] = 0,
    repeats: Annotated[
        int, typer.Option("--repeats", min=1, help="Timed runs per query and algorithm; the median is kept.")
    ] = 1,
    no_memory: Annotated[bool, typer.Option("--no-memory", help="Skip the tracemalloc runs (time only).")] = False,
    with_crossover: Annotated[
        bool,
        typer.Option("--crossover", help="Also time building the ground graph once and querying it, and report N*."),
    ] = False,
    build_repeats: Annotated[
        int, typer.Option("--build-repeats", min=1, help="--crossover: ground-graph builds timed; the median is kept.")
    ] = 3,
    all_pairs: Annotated[
        bool,
        typer.Option("--all-pairs-counts", help="Also count Table 1 over every ordered pair, untimed (PAA* answers from the ground graph)."),
    ] = False,
    profile: Profile = None,
    legend: LegendName = None,
    agent: Agent = None,
    jump_height: JumpHeight = None,
    jump_distance: JumpDistance = None,
    gravity: Gravity = None,
    run_speed: RunSpeed = None,
    jump_speed: JumpSpeed = None,
    bottom: Bottom = None,
    top: Top = None,
    jump_height_min: JumpHeightMin = None,
    air_control: AirControl = None,
    max_fall_speed: MaxFallSpeed = None,
    coyote_time: CoyoteTime = None,
    run_acceleration: RunAcceleration = None,
    tile_size: TileSize = None,
    max_states: MaxStates = DEFAULT_MAX_EXPANSIONS,
    config: ConfigFileOpt = None,
    no_config: NoConfig = False,
    fmt: Annotated[str, typer.Option("--format", "-f", help=f"Output format: {', '.join(FORMATS)}.")] = "table",
    csv_out: Annotated[Path | None, typer.Option("--csv", help="Also write one CSV row per configuration here.")] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Also draw box plots of time and memory per query to this PNG.")
    ] = None,
) -> None:
    """Reproduce the paper's experiment: plain A* and PAA* on every ordered ledge pair.

    Per level and factor: paths found, A* paths that pass validation, PAA* paths found and
    the precompute time (Table 1), and the min, Q1, median, Q3 and max of time and memory
    per query (Table 2). Settings come from the configuration of each level; flags override
    them, and --paper-profiles overrides both for the maps it knows. Exit code 0, 1 when a
    consistency check fails (a bug, not noise), 2 for bad input or usage.
    """
    try:
        if fmt not in FORMATS:
            raise UsageError(f"--format must be one of {', '.join(FORMATS)}, got {fmt!r}")
        files = expand(level_files)
        if not files:
            raise UsageError("no level files to benchmark")
        for out in (csv_out, plot):
            if out is not None:
                check_output(out, files)
        if paper_profiles and (jump_speed is not None or run_speed is not None):
            raise UsageError("--paper-profiles sets jump height and distance; drop --jump-speed/--run-speed")
        flags: dict[str, Any] = {
            "profile": profile, "legend": legend, "agent": agent, "jump_height": jump_height,
            "jump_distance": jump_distance, "gravity": gravity, "run_speed": run_speed,
            "jump_speed": jump_speed, "bottom": bottom, "tile_size": tile_size,
            "top": top, "jump_height_min": jump_height_min, "air_control": air_control,
            "max_fall_speed": max_fall_speed, "coyote_time": coyote_time,
            "run_acceleration": run_acceleration,
        }
        command_line(**flags)  # the shared options, checked once before any file is read
        settings_for = resolver(config, no_config)
        # Load and set up everything before the first (long) measurement.
        configs = []
        for f in files:
            file_flags = dict(flags)
            if paper_profiles and f.name in PAPER_MAPS:
                file_flags["jump_height"], file_flags["jump_distance"] = PAPER_MAPS[f.name]
                # the paper's mechanics: a fixed impulse, steering without reversal, no
                # terminal velocity, the map's top edge a ceiling (issue 10 keeps it reproducible)
                file_flags.update(
                    jump_height_min=file_flags["jump_height"], air_control="steer",
                    max_fall_speed="none", coyote_time=0.0, run_acceleration="none", top="solid",
                )
            settings = settings_for.resolve(f, command_line(**file_flags))
            level = load_configured(f, settings)
            warn(level)
            for factor in list(dict.fromkeys(factors or [settings.factor])):
                per_factor = settings_for.resolve(f, command_line(**file_flags, factor=factor))
                configs.append((f, problem_for(level, per_factor)))
        results = bench_all(
            configs, note=lambda line: typer.echo(line, err=True),
            max_pairs=max_pairs or None, seed=seed, repeats=repeats, memory=not no_memory,
            max_expansions=max_states, with_crossover=with_crossover, build_repeats=build_repeats,
            with_all_pairs=all_pairs,
        )
        if csv_out is not None:
            write_bytes_atomic(csv_out, to_csv(results).encode(), what="the CSV")
        if plot is not None:
            write_bytes_atomic(plot, render_plot(results), what="the plot")
    except PaastarError as exc:
        raise fail(exc) from None
    write_results(results, fmt)
    anomalies = [a for r in results for a in r.anomalies]
    for a in anomalies:
        typer.echo(f"error: consistency check failed: {a}", err=True)
    raise typer.Exit(EXIT_FAIL if anomalies else EXIT_OK)
