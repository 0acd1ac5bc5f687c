"""``paastar check``: validate whole levels."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..config import parse_fail_on
from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from ..search.filters import DEFAULT_TRAJECTORY
from ..search.problem import DEFAULT_MAX_EXPANSIONS
from .inputs import expand, run_all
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
    Margin,
    MaxStates,
    NoConfig,
    Profile,
    RunSpeed,
    TileSize,
    Trajectory,
    Verify,
    check_output,
    shared_options,
    fail,
    get_reporter,
    load_configured,
    parse_cell,
    problem_for,
    resolver,
)


def fail_on_categories(values: list[str] | None) -> tuple[str, ...] | None:
    """The --fail-on flags as categories; ``None`` when none was given (the configuration,
    else the default, decides)."""
    if not values:
        return None
    try:
        return parse_fail_on(values)
    except ValueError as exc:
        raise UsageError(f"--fail-on {exc}") from None


def _summary_fail_on(
    per_file: list[tuple[str, ...]], given: tuple[str, ...] | None
) -> tuple[str, ...]:
    """What the summary line names: the flag when given, else every category some file
    fails on (files may have their own fail-on in their configuration)."""
    from ..analysis.rules import DEFAULT_FAIL_ON

    if given is not None:
        return given
    if not per_file:
        return DEFAULT_FAIL_ON
    out: list[str] = []
    for cats in per_file:
        out.extend(c for c in cats if c != "none" and c not in out)
    return tuple(out) if out else ("none",)


@dataclass(frozen=True)
class _Job:
    """Everything one file's check needs; picklable, so ``--jobs`` can send it to a worker."""

    path: Path
    cli: Any
    config: Path | None
    no_config: bool
    spawn: tuple[int, int] | None
    goal: tuple[int, int] | None
    all_pairs: bool
    engine: str
    max_states: int
    image: Path | None
    trajectory: str = DEFAULT_TRAJECTORY
    margin: float = 0.0
    verify: bool = False
    picture: bool = False  # --html: return the annotated picture as PNG bytes


@dataclass(frozen=True)
class _Outcome:
    path: str
    report: Any = None  # CheckReport, or None when the file could not be checked
    error: str | None = None
    warnings: tuple[str, ...] = ()
    fail_on: tuple[str, ...] = ()
    picture: bytes | None = None


def _check_one(job: _Job, progress=None) -> _Outcome:
    """Check one file. Never raises for bad input: the error is this file's outcome, so one
    bad file never stops the others."""
    from ..analysis.levelcheck import apply_fail_on, check_level

    try:
        # A bad configuration is this file's error, like a bad level.
        settings = resolver(job.config, job.no_config).resolve(job.path, job.cli)
        level = load_configured(job.path, settings)
        problem = problem_for(level, settings, job.trajectory, job.margin)
        report = check_level(
            problem,
            job.spawn or level.spawn,
            job.goal or level.goal,
            all_pairs=job.all_pairs,
            engine=job.engine,
            max_expansions=job.max_states,
            progress=progress,
        )
        apply_fail_on(report, settings.fail_on)
        if job.verify:
            from ..sim.verify import verify_check

            # Searches keep --margin's shrunk profile; the replay uses the real one.
            real = problem if job.margin == 0 else problem_for(level, settings, job.trajectory, 0.0)
            report.verify = verify_check(real, report)
        if job.image is not None:
            from ..reporting.image import render_check, write_png_atomic

            write_png_atomic(render_check(level, report), job.image)
        picture = None
        if job.picture:
            import io

            from ..reporting.image import render_check

            buf = io.BytesIO()
            render_check(level, report).save(buf, format="PNG")
            picture = buf.getvalue()
        return _Outcome(str(job.path), report, None, level.warnings, settings.fail_on, picture)
    except PaastarError as exc:
        return _Outcome(str(job.path), None, str(exc))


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
    out: dict[Path, Path] = {}
    used: set[str] = set()
    for f in files:
        name = f"{f.stem}.png"
        i = 2
        while name in used:  # the same stem in two folders: keep both pictures
            name = f"{f.stem}-{i}.png"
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
    spawn: Annotated[
        Optional[str], typer.Option("--spawn", help="Spawn cell X,Y [default: the level's S].")
    ] = None,
    goal: Annotated[
        Optional[str], typer.Option("--goal", help="Goal cell X,Y [default: the level's G].")
    ] = None,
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
    jobs: Annotated[
        int,
        typer.Option("--jobs", "-j", min=1, help="Check files in N worker processes (output order stays the input order)."),
    ] = 1,
    html: Annotated[
        Optional[Path],
        typer.Option(
            "--html",
            help="Also write a static HTML report to DIR: an index and a page per level with its picture and findings.",
        ),
    ] = None,
    scheduler: Annotated[
        Optional[str],
        typer.Option(
            "--scheduler",
            help="Check each file as a task on a Dask cluster: a scheduler address (tcp://host:8786), or 'local' for a cluster of this machine's cores [needs paastar[dask]].",
        ),
    ] = None,
) -> None:
    """Validate whole levels: goal reachability, unreachable platforms, soft-locks, and the
    exact jump that physics forbids.

    Settings come from the nearest paastar.toml (or pyproject.toml [tool.paastar]) above
    each level; flags override them (see `paastar config LEVEL`).

    Exit code 0 when nothing fails the run, 1 when a finding does (see --fail-on), 2 for
    usage errors or when a file could not be loaded or configured (the other files are
    still checked). A LEVEL may be a file, a directory (its level files, recursively) or a
    quoted glob such as 'levels/**/*.txt'.
    """
    from ..analysis.levelcheck import ENGINES, CheckRun

    try:
        reporter = get_reporter(fmt)
        if engine not in ENGINES:
            raise UsageError(f"--engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        categories = fail_on_categories(fail_on)
        spawn_cell = parse_cell(spawn, "--spawn")
        goal_cell = parse_cell(goal, "--goal")
        level_files = expand(level_files)
        if not level_files:
            raise UsageError("no level files to check")
        images = _image_paths(level_files, image, image_dir)
        if html is not None:
            from ..reporting.html.site import check_site_dir

            check_site_dir(html, level_files)
        if scheduler is not None and jobs > 1:
            raise UsageError("give --jobs or --scheduler, not both")
        # The shared options are checked once, before any file is read.
        cli = shared_options(locals(), fail_on=categories)
        settings_for = resolver(config, no_config)
    except PaastarError as exc:
        raise fail(exc) from None

    run = CheckRun(
        reports=[], errors=[], fail_on=(), order={str(f): i for i, f in enumerate(level_files)}
    )
    used_fail_on: list[tuple[str, ...]] = []
    work = [
        _Job(f, cli, config, no_config, spawn_cell, goal_cell, all_pairs, engine, max_states, images.get(f),
             trajectory, margin, verify, html is not None)
        for f in level_files
    ]
    pages = []
    with _progress_bar(enabled=all_pairs or spawn_cell is None or len(work) > 1) as progress:
        if scheduler is not None:
            from ..cluster import run_on_cluster

            overall = progress("levels (dask)")
            try:
                outcomes = list(run_on_cluster(_check_one, work, scheduler, progress=overall))
            except PaastarError as exc:
                raise fail(exc) from None
        elif jobs > 1 and len(work) > 1:
            overall = progress("levels")
            outcomes = []
            for i, outcome in enumerate(run_all(_check_one, work, jobs)):
                outcomes.append(outcome)
                if overall:
                    overall(i + 1, len(work))
        else:
            outcomes = (_check_one(job, progress(str(job.path))) for job in work)
        for outcome in outcomes:
            for w in outcome.warnings:
                typer.echo(f"warning: {w}", err=True)
            if outcome.error is not None:
                typer.echo(f"error: {outcome.error}", err=True)
                run.errors.append((outcome.path, outcome.error))
            else:
                run.reports.append(outcome.report)
                used_fail_on.append(outcome.fail_on)
            if html is not None:
                from ..reporting.html import LevelPage

                pages.append(
                    LevelPage(outcome.path, outcome.report, outcome.picture, outcome.error, outcome.warnings)
                )
    run.fail_on = _summary_fail_on(used_fail_on, categories)
    if html is not None:
        from ..reporting.html import write_site

        try:
            write_site(pages, html, run.fail_on, inputs=level_files)
        except PaastarError as exc:
            raise fail(exc) from None
        except OSError as exc:
            raise fail(UsageError(f"{html}: cannot write the HTML report: {exc.strerror or exc}")) from None
    reporter.check(run, sys.stdout)
    if run.errors:
        raise typer.Exit(EXIT_ERROR)
    raise typer.Exit(EXIT_FAIL if any(r.failing for r in run.reports) else EXIT_OK)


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
