"""``paastar check``: validate whole levels."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Optional

import typer

from ..defaults import DEFAULT_MAX_EXPANSIONS, DEFAULT_TRAJECTORY
from ..errors import PaastarError, UsageError, debug_enabled
from .common import (
    Agent,
    Bottom,
    ClimbSpeed,
    ConfigFileOpt,
    DropThrough,
    Factor,
    Format,
    GoalSpec,
    Gravity,
    JumpDistance,
    JumpHeight,
    JumpSpeed,
    LegendName,
    Margin,
    MaxStates,
    NoConfig,
    Profile,
    RunSpeed,
    SpawnSpec,
    TileSize,
    Trajectory,
    Verify,
    SpringHeight,
    Wrap,
    check_output,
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
    from ..pipeline import check_file

    return check_file(job.path, job.options, job.image, progress)


def _image_paths(files: list[Path], image: Path | None, image_dir: Path | None) -> dict[Path, Path]:
    if image is not None and image_dir is not None:
        raise UsageError("give --image or --image-dir, not both")
    if image is not None:
        if len(files) != 1:
            raise UsageError("--image takes one level; use --image-dir DIR for several")
        check_output(image, files)
        return {files[0]: image}
    if image_dir is None:
        return {}
    if not image_dir.is_dir():
        raise UsageError(f"{image_dir}: --image-dir must be an existing directory")
    from ..levels import split_level_name

    out: dict[Path, Path] = {}
    used: set[str] = set()
    for f in files:
        world, level = split_level_name(f)  # world.ldtk#Level_0 -> world-Level_0.png
        stem = f"{world.stem}-{level}" if level else f.stem
        name = f"{stem}.png"
        i = 2
        while name in used:  # the same stem in two folders: keep both pictures
            name = f"{stem}-{i}.png"
            i += 1
        used.add(name)
        out[f] = image_dir / name
        check_output(out[f], files)
    return out


def check(
    level_files: Annotated[
        list[Path],
        typer.Argument(metavar="LEVEL...", help="Text or PNG levels.", show_default=False),
    ],
    spawn: SpawnSpec = None,
    goal: GoalSpec = None,
    all_pairs: Annotated[
        bool,
        typer.Option(
            "--all-pairs", help="Check every ordered pair of ledges (the paper's protocol)."
        ),
    ] = False,
    engine: Annotated[
        str,
        typer.Option(
            "--engine", help="fast: jump graph built once; pairwise: one PAA* search per question."
        ),
    ] = "fast",
    fail_on: Annotated[
        Optional[list[str]],
        typer.Option(
            "--fail-on",
            help="Findings that fail the run: goal, softlock, unreachable, none [default: goal,softlock].",
        ),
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
    climb_speed: ClimbSpeed = None,
    drop_through: DropThrough = None,
    wrap: Wrap = None,
    spring_height: SpringHeight = None,
    max_states: MaxStates = DEFAULT_MAX_EXPANSIONS,
    fmt: Format = "table",
    image: Annotated[
        Optional[Path], typer.Option("--image", help="Draw the findings of one level to this PNG.")
    ] = None,
    image_dir: Annotated[
        Optional[Path],
        typer.Option("--image-dir", help="Draw each level's findings to DIR/<name>.png."),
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
        typer.Option("--jobs", "-j", min=1, help="Check files in N worker processes (output order stays the input order)."),
    ] = 1,
    no_timings: Annotated[
        bool,
        typer.Option(
            "--no-timings",
            help="Leave measured durations out of the output: the same inputs then give "
            "byte-identical output on every run and for every --jobs.",
        ),
    ] = False,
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
    from ..pipeline import CheckOptions, Summary, exit_code, summary_fail_on

    try:
        reporter = get_reporter(fmt)
        if engine not in ENGINES:
            raise UsageError(f"--engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        categories = fail_on_categories(fail_on)
        level_files = expand(level_files)
        if not level_files:
            raise UsageError("no level files to check")
        images = _image_paths(level_files, image, image_dir)
        # The shared options are checked once, before any file is read.
        cli = shared_options(locals(), fail_on=categories, spawn=spawn, goal=goal)
    except PaastarError as exc:
        raise fail(exc) from None

    options = CheckOptions(
        cli=cli, config=config, no_config=no_config, all_pairs=all_pairs,
        engine=engine, max_states=max_states, trajectory=trajectory, margin=margin, verify=verify,
        suggest=suggest, suggest_unreachable=suggest_unreachable,
    )
    work = [_Job(f, options, images.get(f)) for f in level_files]
    results: list[FileResult] = []
    with _progress_bar(enabled=all_pairs or spawn is None or len(work) > 1) as progress:
        if jobs > 1 and len(work) > 1:
            overall = progress("levels")
            outcomes = []
            for i, outcome in enumerate(run_all(_check_one, work, jobs)):
                outcomes.append(outcome)
                if overall:
                    overall(i + 1, len(work))
        else:
            outcomes = (_check_one(job, progress(str(job.path))) for job in work)
        for outcome in outcomes:
            echo_warnings(outcome.warnings)
            if outcome.internal:
                if debug_enabled() and outcome.traceback:
                    typer.echo(outcome.traceback.rstrip(), err=True)
                typer.echo(outcome.error, err=True)
            elif outcome.error is not None:
                typer.echo(f"error: {outcome.error}", err=True)
            results.append(outcome)
    summary = Summary(
        command="check",
        exit_code=exit_code(results),
        fail_on=summary_fail_on(results, categories),
        order={str(f): i for i, f in enumerate(level_files)},
        timings=not no_timings,
    )
    reporter.write(results, summary, sys.stdout)
    raise typer.Exit(summary.exit_code)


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
            self._progress.update(task, completed=done, total=total)  # type: ignore[union-attr]

        return update

    def __exit__(self, *exc) -> None:
        if self._progress is not None:
            self._progress.stop()
