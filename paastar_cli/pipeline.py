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
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from . import presets
from .analysis.diff import LevelDiff, diff_reports
from .analysis.engines import STEPPED, make_engine
from .analysis.levelcheck import CheckReport, check_level, with_fail_on, with_profile
from .analysis.route import RouteReport, analyse_route
from .analysis.rules import DEFAULT_FAIL_ON
from .config import CommandLine, Resolver, Settings, show
from .errors import LevelError, PaastarError, UsageError, internal_error_line
from .exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_INTERNAL, EXIT_OK
from .goals import GoalError, Region, Site, point, resolve_goal, resolve_spawn
from .levels import Level, load_level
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


# The PNG signature (as paastar_cli/levels/image.py has it): the image loader and Pillow are
# imported only for a PNG level (issue 13: nothing imported that the command does not use).
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def is_png(path: Path) -> bool:
    """Whether ``path`` starts with the PNG signature (an unreadable file is not)."""
    try:
        with path.open("rb") as f:
            return f.read(len(PNG_SIGNATURE)) == PNG_SIGNATURE
    except OSError:
        return False  # load_level reports it


def guess_tile_size(path: Path, limit: int = 64) -> int:
    """The largest ``N`` (up to ``limit``) such that the PNG at ``path`` is made of whole
    ``N`` x ``N`` blocks of one colour each: an upscaled level drawn ``N`` pixels a cell.
    1 when it is not, or when the image cannot be read."""
    import math

    import numpy as np
    from PIL import Image

    try:
        with Image.open(path) as im:
            if im.width * im.height > 16_000_000:  # the loader refuses such an image anyway
                return 1
            arr = np.asarray(im.convert("RGBA"))
    except (OSError, ValueError, Image.DecompressionBombError):
        return 1
    h, w = arr.shape[:2]
    g = math.gcd(h, w)
    for n in sorted((d for d in range(2, min(g, limit) + 1) if g % d == 0), reverse=True):
        blocks = arr.reshape(h // n, n, w // n, n, 4)
        if (blocks == blocks[:, :1, :, :1, :]).all():
            return n
    return 1


def load(path: Path, settings: Settings) -> Level:
    """Load a level with the legend of ``settings`` (the text legend, or for a PNG its
    colour legend and tile size; for the level editors' formats their ``[ldtk]``,
    ``[godot]``, ``[ogmo]`` names), markers as the file gives them."""
    if is_png(path):
        from .levels.image import load_png

        try:
            return load_png(path, settings.tile_size, settings.png_legend())
        except LevelError as exc:
            # A PNG drawn N pixels a cell, loaded one pixel a cell, fails on its markers
            # ("two spawns ... in 16 pixels"): say what would load it.
            n = guess_tile_size(path) if settings.tile_size == 1 else 1
            if n > 1:
                raise LevelError(
                    f"{exc}; the image is drawn in {n}x{n}-pixel blocks: give --tile-size {n} "
                    f"(or tile_size = {n} in [physics] of paastar.toml)"
                ) from None
            raise
    return load_level(
        path, tile_size=settings.tile_size, legend=settings.text_legend(), editors=settings.editor_options()
    )


def problem_for(level: Level, settings: Settings, trajectory: str = "paper", margin: float = 0.0) -> Problem:
    """The search problem for ``level`` under ``settings``, with the ``--trajectory`` mode's
    chains and the physics shrunk by ``--margin`` cells."""
    from .search.filters import chains_for

    try:
        physics = settings.physics
        if margin != 0:  # the simulator package is imported only for --margin
            from .sim.margins import with_margin

            physics = with_margin(physics, margin)
        chains = chains_for(trajectory)
    except (ValueError, KeyError) as exc:
        raise UsageError(str(exc.args[0]) if isinstance(exc, KeyError) else str(exc)) from None
    check_stepped(settings)
    check_physics_fits(level, settings)
    check_memory(level, settings.factor)
    from .search.moves import make_problem

    try:
        return make_problem(
            level, physics, settings.agent, settings.factor, settings.bottom, chains=chains,
            top=settings.top, moves=settings.moves,
        )
    except ValueError as exc:
        raise LevelError(f"{level.source}: {exc}") from None


# The settings a stepped profile's own rules decide: a value for one of them from anywhere
# but the profile (a flag, an override, a legend's wrap) would be silently ignored, so it is
# an error instead.
def _stepped_fixed() -> tuple[str, ...]:
    from .config.schema import PHYSICS_KEYS

    return tuple(k for k in PHYSICS_KEYS if k != "tile_size")  # a PNG's pixels per tile still apply


STEPPED_FIXED = _stepped_fixed()


def check_stepped(settings: Settings) -> None:
    """Refuse a physics value a stepped profile cannot take (see :data:`STEPPED_FIXED`)."""
    if settings.stepped is None:
        return
    name = settings["profile"]
    for key in STEPPED_FIXED:
        s = settings.values.get(f"physics.{key}")
        if s is None or s.source == "default" or s.source.startswith("preset:") or s.value is None:
            continue
        raise UsageError(
            f"{key} = {show(s.value)} ({s.source}): profile {name!r} is stepped like the game, "
            f"its own per-tick rules fix {key}; drop the setting, or choose a closed-form profile"
        )


def check_physics_fits(level: Level, settings: Settings) -> None:
    """The one place where what the profile derives is checked against the level (issue 17):
    :func:`paastar_cli.physics.level_bound_error`, with the keys and flags that set the
    profile named in the message."""
    from .physics import level_bound_error

    problem = level_bound_error(settings.physics, level.height, level.width)
    if problem is not None:
        raise UsageError(f"{level.source or 'level'}: {problem} ({physics_sources(settings)})")


def check_memory(level: Level, factor: int) -> None:
    """Refuse a level whose search cells alone would exceed the --max-memory budget
    (:mod:`paastar_cli.memory`, step 1), before anything is allocated for them."""
    from . import memory

    what = f"{level.source or 'level'}: {level.width} x {level.height} cells at factor {factor}"
    refusal = memory.over_budget(what, memory.grid_estimate(level.width, level.height, factor), memory.budget())
    if refusal is not None:
        raise LevelError(refusal)


def check_graph_memory(path: Path, problem: Problem) -> None:
    """Step 2 of the estimate, before the fast engine builds its ground graph."""
    from . import memory

    refusal = memory.over_budget(f"{path}: the ground graph", memory.reach_estimate(problem), memory.budget())
    if refusal is not None:
        raise LevelError(refusal)


def out_of_memory(path: Path | str) -> str:
    """The error for a level whose search ran out of the --max-memory budget anyway."""
    from . import memory

    return (
        f"{path}: out of memory within the --max-memory budget of {memory.show_size(memory.budget())} "
        "(the estimate was too low); raise --max-memory, or lower --factor"
    )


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

        ctx = WrapContext(
            problem.body, ctx.physics, problem.factor, wrap=wrap,
            take_off_mask=getattr(problem.ctx, "take_off_mask", None),
        )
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
        """The spawn cell of the loaded level, or None."""
        return self.level.spawn


def prepare(
    path: Path, settings: Settings, trajectory: str = DEFAULT_TRAJECTORY, margin: float = 0.0
) -> Loaded:
    """Load ``path``, build its one collision grid and problem, and resolve its spawn and
    goal specs (markers, placements, regions)."""
    png = is_png(path)
    return prepare_level(load(path, settings), settings, trajectory, margin, png)


def prepare_level(
    level: Level,
    settings: Settings,
    trajectory: str = DEFAULT_TRAJECTORY,
    margin: float = 0.0,
    png: bool = False,
) -> Loaded:
    """:func:`prepare` for a level already in memory (the Python API's way in). A physics
    value that does nothing here (``Settings.inert_settings``) joins the level's warnings."""
    problem = problem_for(level, settings, trajectory, margin)
    inert = settings.inert_settings()
    if inert:
        level = replace(level, warnings=(*level.warnings, *inert))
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


# Images -----------------------------------------------------------------------------------

# Every picture paastar writes says so in a PNG text chunk: a later run may replace a file
# that carries it, and refuses to replace any other (a level, a tileset, a photo).
IMAGE_SOFTWARE = "paastar"


def written_by_paastar(path: Path) -> bool:
    """Whether ``path`` is a PNG that paastar wrote (its ``Software`` text chunk)."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            return str(im.info.get("Software", "")).startswith(IMAGE_SOFTWARE)
    except (OSError, UnidentifiedImageError, ValueError, Image.DecompressionBombError):
        return False


def write_image(image: Any, path: Path) -> None:
    """Write a picture as a PNG, whole or not at all, creating its folder; tagged as
    paastar's so a later run may replace it."""
    from PIL.PngImagePlugin import PngInfo

    from . import __version__
    from .atomic import write_atomic

    info = PngInfo()
    info.add_text("Software", f"{IMAGE_SOFTWARE} {__version__}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{path}: cannot write the image: {exc.strerror or exc}") from None
    write_atomic(path, lambda fh: image.save(fh, format="PNG", pnginfo=info), what="the image")


def check_image_target(out: Path, inputs: Sequence[Path], flag: str = "--image") -> None:
    """An image target must end in ``.png``, must not be an input of the run, and must not
    replace a file paastar did not write (a sibling PNG level, a tileset)."""
    target = out.resolve()
    for p in inputs:
        if p.exists() and p.resolve() == target:
            raise UsageError(f"{out}: refusing to overwrite the input level with an image")
    if out.suffix.lower() != ".png":
        raise UsageError(f"{flag} {out}: paastar writes PNG images; give a name ending in .png")
    if out.is_dir():
        raise UsageError(f"{out}: cannot write the image: it is a directory")
    if out.exists() and not written_by_paastar(out):
        raise UsageError(
            f"{out}: refusing to overwrite a file paastar did not write (a level or an image of "
            f"yours?); choose another name"
        )


def image_names(files: Sequence[Path], image_dir: Path) -> dict[Path, Path]:
    """Where ``--image-dir`` puts each level's picture: the level's path relative to the
    folder all the levels share, kept under ``image_dir``, as ``<stem>.png``; two levels
    of one stem in one folder (``clean.txt``, ``clean.png``) become ``clean.txt.png`` and
    ``clean.png.png``, so every picture maps back to its level."""
    from .levels import split_level_name

    # A level of a multi-level project (world.ldtk#Level_0) is named world-Level_0.
    split = {f: split_level_name(f) for f in files}
    parents = [world.resolve().parent for world, _ in split.values()]
    base = Path(os.path.commonpath(parents)) if parents else Path(".")
    named: dict[Path, tuple[Path, str, str]] = {}  # folder, stem, name
    for f, (world, level) in split.items():
        r = world.resolve().relative_to(base)
        stem = f"{r.stem}-{level}" if level else r.stem
        name = f"{r.name}-{level}" if level else r.name
        named[f] = (r.parent, stem, name)
    stems: dict[tuple[Path, str], int] = {}
    for folder, stem, _ in named.values():
        stems[(folder, stem)] = stems.get((folder, stem), 0) + 1
    out = {}
    for f, (folder, stem, name) in named.items():
        clash = stems[(folder, stem)] > 1
        out[f] = image_dir / folder / (f"{name}.png" if clash else f"{stem}.png")
    return out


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
    suggest: bool = False  # --suggest: repair the findings that fail the run
    suggest_unreachable: bool = False  # --suggest-unreachable: and every unreachable platform
    picture: bool = False  # --html: the annotated picture travels back as PNG bytes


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
    # An unexpected exception (a bug, exit code 3): ``error`` is then the one
    # ``internal error: ...`` line and ``traceback`` the text ``--debug`` shows.
    internal: bool = False
    traceback: str | None = None
    # ``--html``: the level's annotated picture (PNG bytes), rendered where it was checked
    # (a ``--jobs`` process or a Dask worker) so the site needs no level files afterwards.
    picture: bytes | None = None
    # The profile of this check when the run checks the file under several (``--profile``
    # repeated, ``profile = [...]``): one result per profile, in the order given. None in a
    # run under one profile, whose output is then what it always was.
    profile: str | None = None

    @property
    def failing(self) -> bool:
        """A finding of a ``--fail-on`` category (an error is not "failing": see exit codes)."""
        return self.report is not None and self.report.failing


def check_file(
    path: Path,
    options: CheckOptions,
    image: Path | None = None,
    progress: Progress | None = None,
    profile: str | None = None,
) -> FileResult:
    """Check one file. Never raises for bad input: the error is this file's result.
    ``profile``: the check is one of several profiles' (:func:`check_file_profiles`); the
    result and its findings are stamped with it."""
    try:
        # A bad configuration is this file's error, like a bad level.
        settings = resolver(options.config, options.no_config).resolve(path, options.cli)
        loaded = prepare(path, settings, options.trajectory, options.margin)
        report = check_loaded(loaded, options, image, progress, profile)
        picture = check_picture_png(loaded, report) if options.picture else None
        return FileResult(
            str(path), report, None, loaded.level.warnings, settings.fail_on, picture=picture,
            profile=profile,
        )
    except PaastarError as exc:
        from .analysis.messages import xy_text

        return FileResult(str(path), None, xy_text(str(exc)), profile=profile)
    except MemoryError:  # past --max-memory's address-space cap: this file only, never a kill
        return FileResult(str(path), None, out_of_memory(path), profile=profile)
    except Exception as exc:  # noqa: BLE001 - a bug in one file never stops the others
        import traceback

        return FileResult(
            str(path), None, internal_error_line(exc, f"checking {path}"), internal=True,
            traceback="".join(traceback.format_exception(exc)), profile=profile,
        )


def check_file_profiles(
    path: Path,
    options: CheckOptions,
    image: Path | None = None,
    progress: Progress | None = None,
) -> list[FileResult]:
    """Check one file under every profile the run names for it (``--profile`` repeated, or
    ``profile = [...]`` in its configuration or a matching override): one result per
    profile, in that order, each stamped with its profile; a run under one profile gives
    the one :func:`check_file` result, unchanged. Each profile is resolved as if
    ``--profile NAME`` alone had been given (the other flags apply to every profile)."""
    try:
        names = resolver(options.config, options.no_config).profiles(path, options.cli)
    except PaastarError as exc:
        from .analysis.messages import xy_text

        return [FileResult(str(path), None, xy_text(str(exc)))]
    if names is None:
        return [check_file(path, options, image, progress)]
    out = []
    for name in names:
        cli = replace(options.cli or CommandLine(), profile=name, profiles=None)
        out.append(
            check_file(path, replace(options, cli=cli), profile_image(image, name), progress, name)
        )
    return out


def profile_image(image: Path | None, profile: str) -> Path | None:
    """Where a level's picture goes under one of several profiles: ``name.PROFILE.png``
    beside the one a run under one profile writes (``--image``, ``--image-dir``).

    >>> profile_image(Path("out/level.png"), "big").as_posix()
    'out/level.big.png'
    """
    if image is None:
        return None
    safe = "".join(c if c.isalnum() or c in "-_" else "-" for c in profile)
    return image.with_name(f"{image.stem}.{safe}{image.suffix}")


def check_loaded(
    loaded: Loaded,
    options: CheckOptions,
    image: Path | None = None,
    progress: Progress | None = None,
    profile: str | None = None,
) -> CheckReport:
    """The check of a prepared level (:func:`prepare` / :func:`prepare_level`): engine,
    findings under the settings' ``fail_on``, ``--verify`` replays, the picture. Raises
    :class:`PaastarError` on bad input; :func:`check_file` and the Python API call it."""
    level, problem, settings = loaded.level, loaded.problem, loaded.settings
    spawn = options.spawn or level.spawn
    goal: Region | None = loaded.goal
    if options.goal is not None:
        goal = point(options.goal, level.width, level.height)
    target = goal.cell if goal is not None and goal.cell is not None else goal
    engine = engine_for(loaded, options.engine, [target] if target is not None else [], options.max_states)
    report = check_level(
        problem, spawn, goal, all_pairs=options.all_pairs, engine=engine,
        max_expansions=options.max_states, progress=progress, explain=engine.name != STEPPED,
    )
    if options.verify and engine.name == STEPPED:
        from .analysis.findings import replay_findings
        from .sim.stepped_route import verify_check

        # The routes behind the verdicts, played as input programs and replayed alone.
        verification = verify_check(engine, report)
        found = replay_findings(report.platforms, report.goal, verification.replays)
        report = replace(report, verify=verification, findings=[*report.findings, *found])
    elif options.verify:
        from .analysis.findings import replay_findings
        from .sim.verify import verify_paths

        # The paths behind the verdicts, replayed under the real profile (--margin only
        # shrinks the search's); each one the simulator cannot fly is a PAA006 finding.
        real = with_physics(problem, settings.physics)
        verification = verify_paths(real, report, engine.path)
        found = replay_findings(report.platforms, report.goal, verification.replays)
        report = replace(report, verify=verification, findings=[*report.findings, *found])
    report = with_fail_on(report, settings.fail_on)
    if profile is not None:
        report = with_profile(report, profile)
    if options.suggest or options.suggest_unreachable:
        graph = getattr(engine, "graph", None)  # the fast engine's: re-checks start from it
        repairs = suggest_repairs(Path(level.source), loaded, report, options, graph)
        report = replace(report, repairs=repairs, repair_note=repair_note(report, loaded.settings, options, repairs))
    if image is not None:
        from .reporting.image import render_check

        write_image(render_check(level, report, physics=problem.physics, agent=problem.agent), image)
    return report


def engine_for(loaded: Loaded, name: str, watch: Sequence[Any], max_states: int | None = DEFAULT_MAX_EXPANSIONS):
    """The engine for one level: the stepped engine when the profile is stepped like the
    game (whatever ``--engine`` says, except ``pairwise``, which is refused: it searches the
    closed-form model the stepped profile replaces), else ``--engine``'s."""
    rules = loaded.settings.stepped
    if rules is not None:
        if name == "pairwise":
            raise UsageError(
                f"--engine pairwise: profile {loaded.settings['profile']!r} is stepped like the game; "
                "its verdicts come from the stepped engine (drop --engine)"
            )
        from .analysis.engines import SteppedEngine

        return SteppedEngine(loaded.problem, rules, watch)
    if name == "fast":
        check_graph_memory(Path(loaded.level.source), loaded.problem)
    return make_engine(name, loaded.problem, watch, max_states)


def check_picture_png(loaded: Loaded, report: CheckReport) -> bytes:
    """The picture ``check --image`` draws, as PNG bytes (for ``--html``)."""
    import io

    from .reporting.image import render_check

    problem = loaded.problem
    buf = io.BytesIO()
    render_check(loaded.level, report, physics=problem.physics, agent=problem.agent).save(buf, format="PNG")
    return buf.getvalue()


def repair_names(path: Path, loaded: Loaded):
    """How edits are named: a text level's own characters, else tile class names."""
    from .repair import ClassNames, TextNames

    if loaded.png or "#" in str(path) or path.suffix.lower() in (".tmx", ".tmj", ".ldtk", ".ldtkl", ".tscn", ".json"):
        return ClassNames()
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ClassNames()
    return TextNames(text, loaded.settings.text_legend().tiles)


def repair_categories(settings_fail_on: Sequence[str], unreachable: bool) -> tuple[str, ...]:
    """The finding categories a repair is searched for: those that fail the run, plus
    ``unreachable`` with ``--suggest-unreachable``."""
    cats = tuple(c for c in settings_fail_on if c != "none")
    return (*cats, "unreachable") if unreachable and "unreachable" not in cats else cats


def suggest_repairs(path: Path, loaded: Loaded, report: CheckReport, options: CheckOptions, graph=None) -> tuple:
    """``--suggest``: one repair search per finding that fails the run (and per unreachable
    platform with ``--suggest-unreachable``), None for the others, in finding order. The
    re-checks use the fast engine and this file's settings (incrementally from ``graph``,
    the check's ground graph, when given); the replays the real profile."""
    from .repair import Repairer, edited_problem, repairable

    settings, problem = loaded.settings, loaded.problem
    replay = None
    if options.margin:
        def replay(level: Level) -> Problem:
            return with_physics(edited_problem(problem, level), settings.physics)

    repairer = Repairer(problem, report, all_pairs=options.all_pairs, names=repair_names(path, loaded), replay=replay, graph=graph)
    wanted = repairable(report, repair_categories(settings.fail_on, options.suggest_unreachable))
    repairs = tuple(repairer.suggest(f) if any(f is w for w in wanted) else None for f in report.findings)
    return tuple(_with_png_files(path, settings, r) for r in repairs) if loaded.png else repairs


def repair_note(report: CheckReport, settings: Settings, options: CheckOptions, repairs: tuple) -> str:
    """``--suggest``: why no finding was searched (one line for the reporters), or "" when
    one was. Decided: every case where suggestions were asked and none could be searched for
    says so, so an empty suggestion list is never silent."""
    from .repair import REPAIRABLE

    if any(r is not None for r in repairs):
        return ""
    cats = repair_categories(settings.fail_on, options.suggest_unreachable)
    wanted = [f for f in report.findings if f.category in cats]
    if not wanted:
        return f"no finding fails the run (--fail-on {','.join(settings.fail_on)}), so there is nothing to repair"
    rules = sorted({f.rule.id for f in wanted})
    why = ""
    if "PAA005" in rules:
        why = ("; PAA005 is unknown, not proved unreachable"
               + (" (a stepped profile proves nothing unreachable)" if settings.stepped is not None else "")
               + ", so no edit can be shown to be needed")
    return (f"the failing finding(s) are {', '.join(rules)}, and repair searches only "
            f"{', '.join(REPAIRABLE)}{why}")


# A PNG level's suggestions carry the repaired file (SARIF's byte-replacement fix) up to
# this size; a larger picture's fixes stay tile edits only (JSON, SARIF properties).
PNG_FIX_MAX_BYTES = 1 << 20


def _with_png_files(path: Path, settings: Settings, repair):
    """``repair`` with each suggestion's repaired PNG attached (``Suggestion.file_change``):
    a pixel edit re-encodes the whole compressed file, so SARIF's only exact change is the
    whole artifact's bytes."""
    if repair is None or not repair.suggestions:
        return repair
    size = path.stat().st_size
    out = []
    for sug in repair.suggestions:
        try:
            data = _png_after(path, settings, sug.edits)
        except UsageError:  # the legend has no colour for the new tile class: edits only
            out.append(sug)
            continue
        out.append(replace(sug, file_change=(size, data)) if len(data) <= PNG_FIX_MAX_BYTES else sug)
    return replace(repair, suggestions=tuple(out))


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
    inputs: bool = False  # --inputs: keep the controller's input script for the path


@dataclass(frozen=True)
class RouteResult:
    """One ``path`` answer: the route report and the level's load warnings; with
    ``--inputs``, the input script (the same object ``--verify`` judged), None without a
    path."""

    path: str
    report: RouteReport
    warnings: tuple[str, ...] = ()
    script: Any = None  # paastar_cli.sim.inputs_script.InputScript

    @property
    def failing(self) -> bool:
        """No traversable path was found (proved unreachable, or unknown), or under
        ``--verify`` the simulator could not fly the one found (PAA006)."""
        return not self.report.paastar.found or self.report.replay_failed


def route_file(path: Path, options: RouteOptions, image: Path | None = None) -> RouteResult:
    """Answer ``path``'s question for one level; raises :class:`PaastarError` on bad input."""
    settings = resolver(options.config, options.no_config).resolve(path, options.cli)
    loaded = prepare(path, settings, options.trajectory, options.margin)
    level = loaded.level
    start = options.start or level.spawn
    goal = options.goal or level.goal
    if start is None:
        raise UsageError(f"{path}: no spawn{marker_label(path, settings, 'spawn')} in the level; give --from X,Y")
    if settings.stepped is not None:
        return route_stepped(loaded, start, options, image)
    if goal is None and loaded.goal is not None:
        # A goal region: the route goes to the first of its cells PAA* reaches (or, when
        # none is reachable, to the region's cell nearest the start, for the explanation).
        from .search.regions import paastar_region

        found = paastar_region(loaded.problem, start, loaded.goal, options.max_states)
        goal = (found.steps[-1].x, found.steps[-1].y) if found.found else loaded.goal.anchor(start)
    if goal is None:
        raise UsageError(f"{path}: no goal{marker_label(path, settings, 'goal')} in the level; give --to X,Y")
    report = route_loaded(loaded, start, goal, options, image)
    script = None
    if options.inputs and report.paastar.found:
        if report.verify is not None:
            script = getattr(report.verify, "script", None)  # the script --verify replayed
        else:
            from .sim.inputs_script import synthesize

            real = with_physics(loaded.problem, loaded.settings.physics)
            script = synthesize(real, report.paastar, controls=route_controls(loaded)).script
    return RouteResult(str(path), report, level.warnings, script)


def route_stepped(loaded: Loaded, start: Cell, options: RouteOptions, image: Path | None = None) -> RouteResult:
    """``path`` under a stepped profile: the stepped route (cells of its flights), plain
    A*'s route for comparison, ``--verify``'s replay of the route's input script, and the
    script for ``--inputs`` (the same one the replay judged)."""
    from .analysis.engines import SteppedEngine
    from .sim.stepped_route import replay, route, script

    level, problem, rules = loaded.level, loaded.problem, loaded.settings.stepped
    target: Cell | Region
    if options.goal is not None:
        target = options.goal
    elif loaded.goal is not None:
        target = loaded.goal.cell if loaded.goal.cell is not None else loaded.goal
    else:
        raise UsageError(f"{level.source}: no goal{marker_label(Path(level.source), loaded.settings, 'goal')} in the level; give --to X,Y")
    problem.check_cell(start, "start")
    if not isinstance(target, Region):
        problem.check_cell(target, "goal")
    engine = SteppedEngine(problem, rules, [target])
    rt = route(engine, start, target)
    if rt.path.found:
        goal = (rt.path.steps[-1].x, rt.path.steps[-1].y) if isinstance(target, Region) else target
    else:
        goal = target.anchor(start) if isinstance(target, Region) else target
    from .search.problem import PathResult

    try:  # plain A* for comparison (a region's anchor may be a cell the body cannot be in)
        plain = problem.plain_astar(start, goal, options.max_states)
    except PaastarError:
        plain = PathResult("unknown")
    report = RouteReport(
        source=level.source, start=start, goal=goal, paastar=rt.path, astar=plain,
        precompute_ms=problem.precompute_ms, factor=problem.factor, agent=problem.agent,
        physics={}, stepped=rules.name, stepped_reason=rt.reason,
    )
    sc = script(rt, rules, start, goal, level.source) if rt.path.found else None
    if options.verify:
        from .sim.verify import PathVerification

        verification: Any = (
            replay(engine, rt, start, target, sc, trajectory=image is not None) if sc is not None
            else PathVerification(None, reason=f"no route to replay ({rt.reason})")
        )
        report = replace(report, verify=verification)
    if image is not None:
        from .reporting.image import render_route

        write_image(render_route(level, report), image)
    return RouteResult(str(level.source), report, level.warnings, sc if options.inputs else None)


def route_controls(loaded: Loaded):
    """The button scheme of the level's profile (:func:`~paastar_cli.sim.inputs_script.controls_for`)."""
    from .sim.inputs_script import controls_for

    return controls_for(loaded.settings["profile"])


def route_loaded(
    loaded: Loaded, start: Cell, goal: Cell, options: RouteOptions, image: Path | None = None
) -> RouteReport:
    """The route question on a prepared level, from ``start`` to ``goal``; :func:`route_file`
    and the Python API call it."""
    if loaded.settings.stepped is not None:  # a profile stepped like the game: its own route
        return route_stepped(loaded, start, replace(options, goal=goal), image).report
    report = analyse_route(loaded.problem, start, goal, options.max_states)
    if options.verify:
        from .sim.verify import verify_route

        # Replay and judge margins under the real profile: --margin only shrinks the search's.
        real = with_physics(loaded.problem, loaded.settings.physics)
        report = replace(
            report,
            verify=verify_route(
                real, report.paastar, trajectory=image is not None, controls=route_controls(loaded)
            ),
        )
    if image is not None:
        from .reporting.image import render_route

        write_image(render_route(loaded.level, report), image)
    return report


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
        target = loaded.goal.cell if loaded.goal is not None and loaded.goal.cell is not None else loaded.goal
        engine = engine_for(loaded, options.engine, [target] if target is not None else [], options.max_states)
        report = check_level(
            loaded.problem, loaded.level.spawn, loaded.goal, engine=engine, max_expansions=options.max_states,
            explain=engine.name != STEPPED,
        )
        # Each version's own verdict ("ok" in JSON) under the categories the diff judges by.
        reports.append(with_fail_on(report, fail_on))
    old, new = reports
    assert new is not None
    if old is not None and old_label is not None:
        old = replace(old, source=old_label)
    return DiffResult(diff_reports(old, new), fail_on, tuple(warnings))


# The run ----------------------------------------------------------------------------------


PAIRS_FORMS = ("groups", "full")  # ``check --pairs``


@dataclass(frozen=True)
class Summary:
    """What a reporter needs beside the results: the command, the order the user gave the
    files in, the ``--fail-on`` categories the run was judged by, and the exit code,
    decided once by :func:`exit_code` (reporters print it, never recompute it)."""

    command: str  # check | path | diff
    exit_code: int
    fail_on: tuple[str, ...] = ()
    order: dict[str, int] = field(default_factory=dict)
    # False under --no-timings: reporters leave out every measured duration (the only part
    # of an output that differs between runs and --jobs values), so the output is
    # byte-identical for the same inputs.
    timings: bool = True
    # ``--pairs``: "groups" (the ledge groups and the DAG between them, linear in the answer)
    # or "full" (also every reachable ordered pair, streamed by the reporter).
    pairs: str = "groups"

    def position(self, path: str) -> int:
        """Where ``path`` came in the user's arguments (0 when unknown)."""
        return self.order.get(path, 0)


def exit_code(results: Sequence[Any]) -> int:
    """3 when paastar failed on some file (a bug), else 2 when some file could not be
    checked, else 1 when some result fails the run, else 0."""
    if any(getattr(r, "internal", False) for r in results):
        return EXIT_INTERNAL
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


# fix --------------------------------------------------------------------------------------

FIX_ROUNDS = 8  # findings repaired one after another, at most


@dataclass(frozen=True)
class FixResult:
    """``paastar fix``: the edits applied (in order, each with the finding it was for),
    the check of the edited level, and the findings left without a repair."""

    path: str
    applied: tuple[tuple[str, Any], ...]  # (finding message, Suggestion)
    report: CheckReport
    unfixed: tuple[tuple[str, str], ...]  # (finding message, why: "no edit of <= 3 tiles found")
    warnings: tuple[str, ...] = ()

    @property
    def edits(self) -> tuple:
        """Every tile edit, in the order applied."""
        return tuple(e for _, s in self.applied for e in s.edits)

    @property
    def failing(self) -> bool:
        """The edited level still fails the run."""
        return self.report.failing


def fix_file(path: Path, options: CheckOptions) -> tuple[FixResult, bytes | None]:
    """Repair ``path`` greedily: check, apply the first suggestion of the first finding
    that fails the run (and, with ``options.suggest_unreachable``, of each unreachable
    platform), check again, up to :data:`FIX_ROUNDS` times. Returns the result and the
    edited file's bytes (None when nothing was edited), written by the level's own
    format (:mod:`paastar_cli.levels.writeback`): text levels keep every other character
    and line ending; PNG levels every other pixel (an edited tile repainted in its new
    class's first legend colour); Tiled maps every other tile. Raises PaastarError (a
    format or map that cannot be written back: before any search)."""
    from .repair import Repairer, TextNames, WritableNames, apply_edits, edited_problem, repairable

    settings = resolver(options.config, options.no_config).resolve(path, options.cli)
    if settings.stepped is not None:
        # The repair search screens edits on the closed-form graph and replays them in the
        # closed-form simulator; neither is the stepped profile's game.
        raise UsageError(
            f"{path}: paastar fix does not repair under a stepped profile ({settings['profile']}) yet; "
            "check it with paastar check, and edit by hand"
        )
    loaded = prepare(path, settings, options.trajectory, options.margin)
    level, problem = loaded.level, loaded.problem
    spawn = options.spawn or level.spawn
    # the goal spec's region (issue 11), or the --goal cell the caller gave
    goal = point(options.goal, level.width, level.height) if options.goal is not None else loaded.goal
    cats = repair_categories(settings.fail_on, options.suggest_unreachable)
    # The writer first: a format (or a map) whose tile mapping cannot be inverted is one
    # error line before any search, and the search proposes only classes it can write.
    writer, text = _writer_for(path, loaded, settings)
    applied: list[tuple[str, Any]] = []
    unfixed: list[tuple[str, str]] = []
    skipped: set[tuple] = set()
    def checked(problem: Problem) -> tuple[CheckReport, Any]:
        # The fast engine kept, so the repair's re-checks start from its ground graph.
        target = goal.cell if isinstance(goal, Region) and goal.cell is not None else goal
        engine = make_engine("fast", problem, [target] if target is not None else [])
        got = check_level(problem, spawn, goal, all_pairs=options.all_pairs, engine=engine)
        return with_fail_on(got, settings.fail_on), getattr(engine, "graph", None)

    report, graph = checked(problem)
    for _ in range(FIX_ROUNDS):
        todo = [f for f in repairable(report, cats) if (f.rule.id, f.cell) not in skipped]
        if not todo:
            break
        names: TextNames | WritableNames
        if text is not None:
            names = TextNames(_text_after(text, [e for _, s in applied for e in s.edits]), settings.text_legend().tiles)
        else:
            names = WritableNames(writer.can_write)
        repairer = Repairer(problem, report, all_pairs=options.all_pairs, names=names, graph=graph)
        f = todo[0]
        res = repairer.suggest(f)
        if not res.suggestions:
            unfixed.append((f.message, res.message))
            skipped.add((f.rule.id, f.cell))
            continue
        best = res.suggestions[0]
        applied.append((f.message, best))
        level = apply_edits(level, best.edits)
        problem = edited_problem(problem, level)
        report, graph = checked(problem)
    for f in repairable(report, cats):
        if (f.rule.id, f.cell) not in skipped:
            unfixed.append((f.message, f"not repaired within {FIX_ROUNDS} rounds"))
    edits = [e for _, s in applied for e in s.edits]
    data = None
    if edits:
        data = writer.write(edits)
    return FixResult(str(path), tuple(applied), report, tuple(unfixed), loaded.level.warnings), data


def _writer_for(path: Path, loaded: Loaded, settings: Settings):
    """The writer of ``path`` (:mod:`paastar_cli.levels.writeback`) and, for a text
    level, its text."""
    from .levels import EDITOR_SUFFIXES, split_level_name
    from .levels.model import Tile
    from .levels.writeback import CallbackWriter, editor_writer

    base, ident = split_level_name(path)
    if ident is not None or base.suffix.lower() in (".tmx", ".tmj", *EDITOR_SUFFIXES):
        return editor_writer(path, settings.editor_options()), None
    if loaded.png:
        classes = {int(Tile.SOLID), int(Tile.EMPTY), *(int(t) for t in settings.png_legend().tiles.values())}
        return CallbackWriter(classes, lambda edits: _png_after(path, settings, edits)), None
    text = path.read_bytes().decode("utf-8")
    chars = {int(t) for t in settings.text_legend().tiles.values()}
    return CallbackWriter(chars, lambda edits: _text_after(text, edits).encode("utf-8")), text


def _text_after(text: str, edits) -> str:
    """``text`` with each edit's character replaced in place (line endings kept; a short
    row is padded with "." up to the edited column)."""
    lines = text.splitlines(keepends=True)
    for e in edits:
        line = lines[e.y]
        body = line.rstrip("\r\n")
        end = line[len(body):]
        if len(body) <= e.x:
            body = body + "." * (e.x + 1 - len(body))
        lines[e.y] = body[: e.x] + e.to + body[e.x + 1 :] + end
    return "".join(lines)


def _png_after(path: Path, settings: Settings, edits) -> bytes:
    import io

    import numpy as np
    from PIL import Image

    from .levels.model import Tile

    legend = settings.png_legend()
    colours: dict[int, tuple[int, int, int]] = {int(Tile.SOLID): (0, 0, 0), int(Tile.EMPTY): (255, 255, 255)}
    firsts: dict[int, tuple[int, int, int]] = {}
    for rgb, tile in legend.tiles.items():
        firsts.setdefault(int(tile), rgb)
    colours.update(firsts)
    with Image.open(path) as img:
        alpha = "A" in img.getbands()
        pixels = np.array(img.convert("RGBA"))
    n = settings.tile_size
    for e in edits:
        if int(e.tile) not in colours:
            raise UsageError(f"{path}: the PNG legend has no colour for {e.to} tiles; cannot write the fix")
        pixels[e.y * n : (e.y + 1) * n, e.x * n : (e.x + 1) * n, :3] = colours[int(e.tile)]
        pixels[e.y * n : (e.y + 1) * n, e.x * n : (e.x + 1) * n, 3] = 255
    out = io.BytesIO()
    Image.fromarray(pixels if alpha else np.ascontiguousarray(pixels[..., :3])).save(out, format="PNG")
    return out.getvalue()
