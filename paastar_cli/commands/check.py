"""``paastar check``: validate whole levels."""

from __future__ import annotations

import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ..defaults import DEFAULT_MAX_EXPANSIONS, DEFAULT_TRAJECTORY
from ..errors import PaastarError, UsageError, debug_enabled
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
    GoalSpec,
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
    Profiles,
    RunAcceleration,
    RunSpeed,
    SpawnSpec,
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
    shared_options,
)
from .inputs import expand, run_all

if TYPE_CHECKING:  # the pipeline (and the search under it) loads when a check runs, not for --help
    from ..pipeline import CheckOptions, FileResult


def fail_on_categories(values: list[str] | None) -> tuple[str, ...] | None:
    """The --fail-on flags as categories; ``None`` when none was given (the configuration,
    else the default, decides)."""
    if not values:
        return None
    from ..config import parse_fail_on

    try:
        return parse_fail_on(values)
    except ValueError as exc:
        raise UsageError(f"--fail-on {exc}") from None


@dataclass(frozen=True)
class _Job:
    """One file's check for a worker: the pipeline's inputs, picklable for ``--jobs``."""

    path: Path
    options: CheckOptions
    image: Path | None


def _check_one(job: _Job, progress=None) -> FileResult:
    """One file's check under one profile."""
    from ..pipeline import check_file

    return check_file(job.path, job.options, job.image, progress)


def _check_each(job: _Job, progress=None) -> list[FileResult]:
    """One file's results: one, or one per profile when the run checks it under several."""
    from ..pipeline import check_file_profiles

    return check_file_profiles(job.path, job.options, job.image, progress)


def _image_paths(files: list[Path], image: Path | None, image_dir: Path | None) -> dict[Path, Path]:
    """Each level's picture: ``--image`` for one level, or under ``--image-dir`` (created)
    at the level's relative path (:func:`paastar_cli.pipeline.image_names`)."""
    from ..pipeline import image_names

    if image is not None and image_dir is not None:
        raise UsageError("give --image or --image-dir, not both")
    if image is not None:
        if len(files) != 1:
            raise UsageError("--image takes one level; use --image-dir DIR for several")
        check_image_output(image, files)
        return {files[0]: image}
    if image_dir is None:
        return {}
    if image_dir.exists() and not image_dir.is_dir():
        raise UsageError(f"--image-dir {image_dir}: not a directory")
    out = image_names(files, image_dir)
    for target in out.values():
        check_image_output(target, files, "--image-dir")
    try:
        image_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--image-dir {image_dir}: cannot create it: {exc.strerror or exc}") from None
    return out


def check(
    level_files: Annotated[
        list[Path],
        typer.Argument(metavar="LEVEL...", help=f"Files, folders or quoted globs of {LEVEL_FORMATS}.", show_default=False),
    ],
    spawn: SpawnSpec = None,
    goal: GoalSpec = None,
    all_pairs: Annotated[
        bool,
        typer.Option(
            "--all-pairs", help="Check every ordered pair of ledges (the paper's protocol)."
        ),
    ] = False,
    pairs: Annotated[
        str,
        typer.Option(
            "--pairs",
            metavar="groups|full",
            help="All-pairs mode: how reachable ledge pairs are reported. groups: the groups of "
            "mutually reachable ledges and which groups reach which (linear in the answer); "
            "full: also every ordered pair, streamed to the output.",
        ),
    ] = "groups",
    engine: Annotated[
        str,
        typer.Option(
            "--engine", metavar="fast|pairwise", help="fast: jump graph built once; pairwise: one PAA* search per question."
        ),
    ] = "fast",
    fail_on: Annotated[
        list[str] | None,
        typer.Option(
            "--fail-on",
            metavar="CATEGORY",
            help="Findings that fail the run: goal, softlock, unreachable, replay (--verify), none [default: goal,softlock,replay].",
        ),
    ] = None,
    profile: Profiles = None,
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
        typer.Option("--image", metavar="FILE.png", help="Draw the findings of one level to this PNG (never over an input)."),
    ] = None,
    image_dir: Annotated[
        Path | None,
        typer.Option(
            "--image-dir", metavar="DIR",
            help="Draw each level's findings to DIR (created), at the level's path relative to "
            "the folder the levels share: DIR/<sub/folders>/<name>.png.",
        ),
    ] = None,
    config: ConfigFileOpt = None,
    no_config: NoConfig = False,
    trajectory: Trajectory = DEFAULT_TRAJECTORY,
    margin: Margin = 0.0,
    verify: Verify = False,
    suggest: Annotated[
        bool,
        typer.Option(
            "--suggest",
            help="For each finding that fails the run, up to three ranked repairs: the fewest tile "
            "edits that remove it and make no new finding, re-checked and replayed in the simulator.",
        ),
    ] = False,
    suggest_unreachable: Annotated[
        bool,
        typer.Option("--suggest-unreachable", help="--suggest, also for every unreachable platform."),
    ] = False,
    jobs: Annotated[
        int,
        typer.Option("--jobs", "-j", min=1, metavar="N", help="Check files in N worker processes (output order stays the input order)."),
    ] = 1,
    no_timings: Annotated[
        bool,
        typer.Option(
            "--no-timings",
            help="Leave measured durations out of the output: the same inputs then give "
            "byte-identical output on every run and for every --jobs.",
        ),
    ] = False,
    html: Annotated[
        Path | None,
        typer.Option(
            "--html",
            help="Also write a static HTML report to DIR: an index and a page per level with its picture and findings.",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Check each file as a task on a Dask cluster: a scheduler address (tcp://host:8786), or 'local' for a cluster of this machine's cores [needs the 'dask' extra; configuration: scheduler].",
        ),
    ] = None,
) -> None:
    """Validate whole levels: goal reachability, unreachable platforms, soft-locks, and the
    exact jump that physics forbids.

    Settings come from the nearest paastar.toml (or pyproject.toml [tool.paastar]) above
    each level; flags override them (see `paastar config LEVEL`).

    Exit code 0 when nothing fails the run, 1 when a finding does (see --fail-on), 2 for
    usage errors or when a file could not be loaded or configured (the other files are
    still checked), 3 when paastar itself failed on a file (a bug: please report it). A LEVEL may be a file, a directory (its level files, recursively) or a
    quoted glob such as 'levels/**/*.txt'.
    """
    from ..analysis.engines import ENGINES
    from ..pipeline import PAIRS_FORMS, CheckOptions, Summary, exit_code, summary_fail_on

    try:
        reporter = get_reporter(fmt)
        if engine not in ENGINES:
            raise UsageError(f"--engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        if pairs not in PAIRS_FORMS:
            raise UsageError(f"--pairs must be one of {', '.join(PAIRS_FORMS)}, got {pairs!r}")
        categories = fail_on_categories(fail_on)
        level_files = expand(level_files)
        if not level_files:
            raise UsageError("no level files to check")
        images = _image_paths(level_files, image, image_dir)
        if html is not None:
            from ..reporting.html.site import check_site_dir

            check_site_dir(html, level_files)
        # The shared options are checked once, before any file is read.
        cli = shared_options(locals(), fail_on=categories, spawn=spawn, goal=goal)
        if scheduler is not None and jobs > 1:
            raise UsageError("give --jobs or --scheduler, not both")
        # --jobs N on the command line beats a scheduler from the configuration.
        scheduler = run_scheduler(scheduler, config, no_config, level_files) if jobs == 1 else None
    except PaastarError as exc:
        raise fail(exc) from None

    options = CheckOptions(
        cli=cli, config=config, no_config=no_config, all_pairs=all_pairs,
        engine=engine, max_states=max_states, trajectory=trajectory, margin=margin, verify=verify,
        suggest=suggest, suggest_unreachable=suggest_unreachable, picture=html is not None,
    )
    work = [_Job(f, options, images.get(f)) for f in level_files]
    results: list[FileResult] = []
    with _progress_bar(enabled=all_pairs or spawn is None or len(work) > 1) as progress:
        outcomes: Iterable[list[FileResult]]
        if scheduler is not None:
            from ..cluster import run_on_cluster

            try:
                outcomes = list(run_on_cluster(_check_each, work, scheduler, progress=progress("levels (dask)")))
            except PaastarError as exc:
                raise fail(exc) from None
        elif jobs > 1 and len(work) > 1:
            overall = progress("levels")
            done: list[list[FileResult]] = []
            for i, each in enumerate(run_all(_check_each, work, jobs)):
                done.append(each)
                if overall:
                    overall(i + 1, len(work))
            outcomes = done
        else:
            outcomes = (_check_each(job, progress(str(job.path))) for job in work)
        for outcome in (one for each_file in outcomes for one in each_file):
            echo_warnings(outcome.warnings)
            if outcome.internal:
                if debug_enabled() and outcome.traceback:
                    typer.echo(outcome.traceback.rstrip(), err=True)
                typer.echo(outcome.error, err=True)
            elif outcome.error is not None:
                under = f" (under profile {outcome.profile})" if outcome.profile is not None else ""
                typer.echo(f"error: {outcome.error}{under}", err=True)
            results.append(outcome)
    summary = Summary(
        command="check",
        exit_code=exit_code(results),
        fail_on=summary_fail_on(results, categories),
        order={str(f): i for i, f in enumerate(level_files)},
        timings=not no_timings,
        pairs=pairs,
    )
    if html is not None:
        write_html(html, results, summary, level_files)
    reporter.write(results, summary, sys.stdout)
    raise typer.Exit(summary.exit_code)


def run_scheduler(
    given: str | None, config: Path | None, no_config: bool, level_files: list[Path]
) -> str | None:
    """``--scheduler``, else the configuration's ``scheduler`` key: a run-level setting, read
    from ``--config FILE`` or else from the configuration of the first level (the nearest
    paastar.toml / pyproject.toml above it); never with ``--no-config``."""
    if given is not None:
        if not given.strip():
            raise UsageError("--scheduler needs an address (tcp://host:8786) or 'local'")
        return given
    if no_config:
        return None
    from ..errors import ConfigError
    from ..pipeline import resolver

    try:
        found = resolver(config, no_config).config_for(level_files[0])
    except ConfigError:
        return None  # that file's check reports its configuration error
    value = None if found is None else found.scheduler
    return None if value is None else value.value


def write_html(out: Path, results: list[FileResult], summary, level_files: list[Path]) -> None:
    """``--html DIR``: the site of the run (raises :func:`fail` on an unwritable DIR)."""
    from ..reporting import html

    try:
        html.write(results, summary, out, inputs=level_files)
    except PaastarError as exc:
        raise fail(exc) from None
    except OSError as exc:
        raise fail(UsageError(f"{out}: cannot write the HTML report: {exc.strerror or exc}")) from None


class _progress_bar:
    """A Rich progress bar on stderr for long runs; silent when stderr is not a terminal."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled and sys.stderr.isatty()
        self._progress = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import Progress

            self._progress = Progress(console=Console(stderr=True), transient=True)
            self._progress.start()
        return self

    def __call__(self, name: str):
        if self._progress is None:
            return None
        task = self._progress.add_task(name, total=None)

        def update(done: int, total: int) -> None:
            self._progress.update(task, completed=done, total=total)

        return update

    def __exit__(self, *exc) -> None:
        if self._progress is not None:
            self._progress.stop()
