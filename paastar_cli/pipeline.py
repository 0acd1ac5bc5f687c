"""The core pipeline: one level walked forward once, for ``check``, ``path`` and ``diff``.

    path ─settings─▶ Settings ─load─▶ Level ─grid─▶ Problem (one collision grid)
         ─specs─▶ spawn cell, goal region ─engine─▶ CheckReport / RouteReport ─replay─▶ verification
         ─▶ FileResult / RouteResult / DiffResult ─▶ a reporter

Settings are resolved once per file; the collision grid is built once (the spawn and goal
specs of :mod:`paastar_cli.goals` are resolved against the level's markers and the problem's
own ground grid); ``--verify`` replays the paths the
engine already found (see :mod:`paastar_cli.sim.verify`). Nothing here prints or exits:
bad input raises :class:`~paastar_cli.errors.PaastarError`, and :func:`check_file` turns
it into its file's error so one bad file never stops the others. The commands in
``paastar_cli/commands/`` parse options, call these functions and pick a reporter.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from . import presets
from .analysis.diff import LevelDiff, diff_reports
from .analysis.engines import make_engine
from .analysis.levelcheck import CheckReport, check_level, with_fail_on
from .analysis.route import RouteReport, analyse_route
from .analysis.rules import DEFAULT_FAIL_ON
from .config import CommandLine, Resolver, Settings, show
from .errors import LevelError, PaastarError, UsageError
from .exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from .goals import GoalError, Region, Site, point, resolve_goal, resolve_spawn
from .levels import Level, load_level
from .levels.image import PNG_SIGNATURE, load_png
from .levels.model import Cell
from .physics import PhysicsProfile
from .search.context import FilterContext
from .search.filters import DEFAULT_TRAJECTORY
from .search.problem import DEFAULT_MAX_EXPANSIONS, Problem

Progress = Callable[[int, int], None]

# Settings, loading and the problem ----------------------------------------------------------


def resolver(config: Path | None, no_config: bool) -> Resolver:
    """The configuration resolver: ``config`` for every level, none with ``no_config``,
    else the nearest ``paastar.toml`` / ``pyproject.toml [tool.paastar]`` above each level."""
    return Resolver(config=config, isolated=no_config)


def is_png(path: Path) -> bool:
    """Whether ``path`` starts with the PNG signature (an unreadable file is not)."""
    try:
        with path.open("rb") as f:
            return f.read(len(PNG_SIGNATURE)) == PNG_SIGNATURE
    except OSError:
        return False  # load_level reports it


def load(path: Path, settings: Settings) -> Level:
    """Load a level with the legend of ``settings`` (the text legend, or for a PNG its
    colour legend and tile size), markers as the file gives them."""
    if is_png(path):
        return load_png(path, settings.tile_size, settings.png_legend())
    return load_level(path, tile_size=settings.tile_size, legend=settings.text_legend())


def problem_for(level: Level, settings: Settings, trajectory: str = "paper", margin: float = 0.0) -> Problem:
    """The search problem for ``level`` under ``settings``, with the ``--trajectory`` mode's
    chains and the physics shrunk by ``--margin`` cells."""
    from .search.filters import chains_for
    from .sim.margins import with_margin

    try:
        physics = with_margin(settings.physics, margin)
        chains = chains_for(trajectory)
    except (ValueError, KeyError) as exc:
        raise UsageError(str(exc.args[0]) if isinstance(exc, KeyError) else str(exc)) from None
    check_physics_fits(level, settings)
    from .search.moves import make_problem

    try:
        return make_problem(
            level, physics, settings.agent, settings.factor, settings.bottom, chains=chains,
            moves=settings.moves,
        )
    except ValueError as exc:
        raise LevelError(f"{level.source}: {exc}") from None


def check_physics_fits(level: Level, settings: Settings) -> None:
    """The one place where what the profile derives is checked against the level (issue 17):
    :func:`paastar_cli.physics.level_bound_error`, with the keys and flags that set the
    profile named in the message."""
    from .physics import level_bound_error

    problem = level_bound_error(settings.physics, level.height, level.width)
    if problem is not None:
        raise UsageError(f"{level.source or 'level'}: {problem} ({physics_sources(settings)})")


def physics_sources(settings: Settings) -> str:
    """``"set by jump_height = 1e+20 from command line (--jump-height)"``: the profile's
    inputs that are not defaults, with where each came from."""
    given = []
    for key in ("jump_height", "jump_distance", "gravity", "run_speed", "jump_speed"):
        s = settings.values.get(f"physics.{key}")
        if s is not None and s.value is not None and s.source != "default":
            given.append(f"{key} = {s.value:g} from {s.source}")
    return "set by " + ", ".join(given) if given else "the default profile"


def with_physics(problem: Problem, physics: PhysicsProfile) -> Problem:
    """``problem`` under another profile, sharing its collision grid (``--verify`` with
    ``--margin`` replays the shrunk profile's paths under the real one)."""
    if physics == problem.physics:
        return problem
    other = copy.copy(problem)
    other.physics = physics
    ctx = FilterContext(problem.body, physics.scaled(problem.factor), problem.factor)
    wrap = getattr(problem.ctx, "wrap", None)
    if wrap is not None:  # a map that wraps keeps its geometry (search/wrap.py)
        from .search.filters.wrap import WrapContext

        ctx = WrapContext(problem.body, ctx.physics, problem.factor, wrap=wrap)
    other.ctx = ctx
    return other


def site(level: Level, settings: Settings, ground, png: bool) -> Site:
    """What the spawn and goal specs are resolved against: the level's size and solid cells,
    its markers by character (the text legend's spawn and goal characters; in every format
    the loaded markers also answer to ``S`` and ``G``) and the agent's ground positions."""
    markers: dict[str, Cell] = {}
    legend = settings.text_legend()
    for ch, cell in ((legend.spawn, level.spawn), (legend.goal, level.goal), ("S", level.spawn), ("G", level.goal)):
        if ch and cell is not None and ch not in markers:
            markers[ch] = cell
    return Site(level.width, level.height, markers, level.solid, ground)


def places(level: Level, settings: Settings, ground, png: bool) -> tuple[Cell | None, Region | None]:
    """The spawn cell and the goal region of ``level`` under its settings' specs."""
    where = site(level, settings, ground, png)
    legend = settings.text_legend()
    known = [m for m in dict.fromkeys((legend.spawn, legend.goal, "S", "G")) if m]
    try:
        specs = {role: settings.spec(role, png) for role in ("spawn", "goal")}
        for role, spec in specs.items():
            for m in spec.markers:
                if m not in known:
                    raise UsageError(
                        f"{level.source}: {role} {spec.text!r}: {m!r} is not a marker of the "
                        f"legend (its markers: {', '.join(known)}); give X,Y for a cell"
                    )
        spawn = resolve_spawn(specs["spawn"], where)
        goal = resolve_goal(specs["goal"], replace(where, spawn=spawn))
    except GoalError as exc:
        raise LevelError(f"{level.source}: {exc}") from None
    return spawn, goal


def with_places(level: Level, spawn: Cell | None, goal: Region | None) -> Level:
    """``level`` with the spawn and, for a one-cell goal, the goal as its markers (a larger
    region has no marker cell: the level's goal is then ``None``)."""
    cell = goal.cell if goal is not None else None
    if spawn == level.spawn and cell == level.goal:
        return level
    return Level(tiles=level.tiles, source=level.source, spawn=spawn, goal=cell, warnings=level.warnings)


@dataclass(frozen=True)
class Loaded:
    """A level ready to search: its settings, the level with its markers, and the problem."""

    settings: Settings
    level: Level
    problem: Problem
    png: bool
    goal: Region | None = None  # the goal region (its cell is also ``level.goal``)

    @property
    def spawn(self) -> Cell | None:
        return self.level.spawn


def prepare(
    path: Path, settings: Settings, trajectory: str = DEFAULT_TRAJECTORY, margin: float = 0.0
) -> Loaded:
    """Load ``path``, build its one collision grid and problem, and resolve its spawn and
    goal specs (markers, placements, regions)."""
    png = is_png(path)
    level = load(path, settings)
    problem = problem_for(level, settings, trajectory, margin)
    spawn, goal = places(level, settings, problem.coarse_body.ground, png)
    return Loaded(settings, with_places(level, spawn, goal), problem, png, goal)


def load_configured(path: Path, settings: Settings) -> Level:
    """The level of ``path`` under ``settings`` with its spawn and (one-cell) goal placed (no
    search; :func:`load_places` also gives a region goal)."""
    return load_places(path, settings)[0]


def load_places(path: Path, settings: Settings) -> tuple[Level, Region | None]:
    """The level of ``path`` with its spawn placed, and its goal region."""
    png = is_png(path)
    level = load(path, settings)
    from .body import BodyGrid

    try:
        ground = BodyGrid.build(level, settings.agent, settings.bottom).ground
    except ValueError as exc:
        raise LevelError(f"{path}: {exc}") from None
    spawn, goal = places(level, settings, ground, png)
    return with_places(level, spawn, goal), goal


def marker_label(path: Path, settings: Settings, name: str) -> str:
    """`` 'S'`` or `` #00ff00`` — the marker a level of this format would have — or ``""``."""
    given = settings.values.get(name)
    if given is not None and given.value is not None:
        return f" {show(given.value)}"
    value = settings[f"legend.png.{name}" if is_png(path) else f"legend.{name}"]
    if isinstance(value, tuple) and len(value) == 3 and all(isinstance(v, int) for v in value):
        return " " + show(value).strip('"')
    if isinstance(value, str) and len(value) == 1:
        return f" {value!r}"
    return f" ({show(value)})" if value != presets.NO_MARKER else ""


# check ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CheckOptions:
    """What every file of one ``check`` run shares; picklable, so ``--jobs`` can send it
    to a worker."""

    cli: CommandLine | None = None
    config: Path | None = None
    no_config: bool = False
    spawn: Cell | None = None
    goal: Cell | None = None
    all_pairs: bool = False
    engine: str = "fast"
    max_states: int = DEFAULT_MAX_EXPANSIONS
    trajectory: str = DEFAULT_TRAJECTORY
    margin: float = 0.0
    verify: bool = False


@dataclass(frozen=True)
class FileResult:
    """One file's ``check``: its report (``None`` when it could not be checked, ``error``
    then says why in one line), the level's load warnings and the ``--fail-on`` categories
    its settings gave. ``report.verify`` holds the replays under ``--verify``."""

    path: str
    report: CheckReport | None = None
    error: str | None = None
    warnings: tuple[str, ...] = ()
    fail_on: tuple[str, ...] = ()

    @property
    def failing(self) -> bool:
        """A finding of a ``--fail-on`` category (an error is not "failing": see exit codes)."""
        return self.report is not None and self.report.failing


def check_file(
    path: Path,
    options: CheckOptions,
    image: Path | None = None,
    progress: Progress | None = None,
) -> FileResult:
    """Check one file. Never raises for bad input: the error is this file's result."""
    try:
        # A bad configuration is this file's error, like a bad level.
        settings = resolver(options.config, options.no_config).resolve(path, options.cli)
        loaded = prepare(path, settings, options.trajectory, options.margin)
        level, problem = loaded.level, loaded.problem
        spawn = options.spawn or level.spawn
        goal: Region | None = loaded.goal
        if options.goal is not None:
            goal = point(options.goal, level.width, level.height)
        target = goal.cell if goal is not None and goal.cell is not None else goal
        engine = make_engine(options.engine, problem, [target] if target is not None else [], options.max_states)
        report = check_level(
            problem, spawn, goal, all_pairs=options.all_pairs, engine=engine,
            max_expansions=options.max_states, progress=progress,
        )
        report = with_fail_on(report, settings.fail_on)
        if options.verify:
            from .sim.verify import verify_paths

            # The paths behind the verdicts, replayed under the real profile (--margin only
            # shrinks the search's).
            real = with_physics(problem, settings.physics)
            report = replace(report, verify=verify_paths(real, report, engine.path))
        if image is not None:
            from .reporting.image import render_check, write_png_atomic

            write_png_atomic(render_check(level, report), image)
        return FileResult(str(path), report, None, level.warnings, settings.fail_on)
    except PaastarError as exc:
        return FileResult(str(path), None, str(exc))


# path -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RouteOptions:
    """``paastar path``'s question and settings."""

    cli: CommandLine | None = None
    config: Path | None = None
    no_config: bool = False
    start: Cell | None = None
    goal: Cell | None = None
    max_states: int = DEFAULT_MAX_EXPANSIONS
    trajectory: str = DEFAULT_TRAJECTORY
    margin: float = 0.0
    verify: bool = False


@dataclass(frozen=True)
class RouteResult:
    """One ``path`` answer: the route report and the level's load warnings."""

    path: str
    report: RouteReport
    warnings: tuple[str, ...] = ()

    @property
    def failing(self) -> bool:
        """No traversable path was found (proved unreachable, or unknown)."""
        return not self.report.paastar.found


def route_file(path: Path, options: RouteOptions, image: Path | None = None) -> RouteResult:
    """Answer ``path``'s question for one level; raises :class:`PaastarError` on bad input."""
    settings = resolver(options.config, options.no_config).resolve(path, options.cli)
    loaded = prepare(path, settings, options.trajectory, options.margin)
    level = loaded.level
    start = options.start or level.spawn
    goal = options.goal or level.goal
    if start is None:
        raise UsageError(f"{path}: no spawn{marker_label(path, settings, 'spawn')} in the level; give --from X,Y")
    if goal is None and loaded.goal is not None:
        # A goal region: the route goes to the first of its cells PAA* reaches (or, when
        # none is reachable, to the region's cell nearest the start, for the explanation).
        from .search.regions import paastar_region

        found = paastar_region(loaded.problem, start, loaded.goal, options.max_states)
        goal = (found.steps[-1].x, found.steps[-1].y) if found.found else loaded.goal.anchor(start)
    if goal is None:
        raise UsageError(f"{path}: no goal{marker_label(path, settings, 'goal')} in the level; give --to X,Y")
    report = analyse_route(loaded.problem, start, goal, options.max_states)
    if options.verify:
        from .sim.verify import verify_route

        # Replay and judge margins under the real profile: --margin only shrinks the search's.
        real = with_physics(loaded.problem, settings.physics)
        report = replace(report, verify=verify_route(real, report.paastar, trajectory=image is not None))
    if image is not None:
        from .reporting.image import render_route, write_png_atomic

        write_png_atomic(render_route(level, report), image)
    return RouteResult(str(path), report, level.warnings)


# diff -------------------------------------------------------------------------------------

# A review wants to hear about every regression, so diff fails on all of them by default.
DIFF_FAIL_ON = ("goal", "softlock", "unreachable")


@dataclass(frozen=True)
class DiffResult:
    """One ``diff``: the change list between two checked versions, under ``fail_on``; the
    warnings of both levels."""

    diff: LevelDiff
    fail_on: tuple[str, ...]
    warnings: tuple[str, ...] = ()

    @property
    def path(self) -> str:
        """The new version's path."""
        return self.diff.new.source

    @property
    def failing(self) -> bool:
        """A regression of a ``fail_on`` category."""
        return self.diff.failing(self.fail_on)


def diff_files(
    old_path: Path | None,
    new_path: Path,
    options: CheckOptions,
    fail_on: tuple[str, ...] = DIFF_FAIL_ON,
    old_label: str | None = None,
) -> DiffResult:
    """Check both versions with the settings of the new one and compare them. ``old_path``
    None: the level is new. Raises :class:`PaastarError` on bad input."""
    settings = resolver(options.config, options.no_config).resolve(new_path, options.cli)
    reports: list[CheckReport | None] = []
    warnings: list[str] = []
    for p in (old_path, new_path):
        if p is None:
            reports.append(None)
            continue
        loaded = prepare(p, settings, options.trajectory, options.margin)
        warnings.extend(loaded.level.warnings)
        report = check_level(loaded.problem, loaded.level.spawn, loaded.goal, max_expansions=options.max_states)
        reports.append(report)
    old, new = reports
    assert new is not None
    if old is not None and old_label is not None:
        old = replace(old, source=old_label)
    return DiffResult(diff_reports(old, new), fail_on, tuple(warnings))


# The run ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Summary:
    """What a reporter needs beside the results: the command, the order the user gave the
    files in, the ``--fail-on`` categories the run was judged by, and the exit code,
    decided once by :func:`exit_code` (reporters print it, never recompute it)."""

    command: str  # check | path | diff
    exit_code: int
    fail_on: tuple[str, ...] = ()
    order: dict[str, int] = field(default_factory=dict)

    def position(self, path: str) -> int:
        """Where ``path`` came in the user's arguments (0 when unknown)."""
        return self.order.get(path, 0)


def exit_code(results: Sequence[Any]) -> int:
    """2 when some file could not be checked, else 1 when some result fails the run, else 0."""
    if any(getattr(r, "error", None) is not None for r in results):
        return EXIT_ERROR
    return EXIT_FAIL if any(r.failing for r in results) else EXIT_OK


def summary_fail_on(results: Sequence[FileResult], given: tuple[str, ...] | None) -> tuple[str, ...]:
    """What the summary line names: the flag when given, else every category some file
    fails on (files may have their own fail-on in their configuration)."""
    if given is not None:
        return given
    per_file = [r.fail_on for r in results if r.report is not None]
    if not per_file:
        return DEFAULT_FAIL_ON
    out: list[str] = []
    for cats in per_file:
        out.extend(c for c in cats if c != "none" and c not in out)
    return tuple(out) if out else ("none",)
