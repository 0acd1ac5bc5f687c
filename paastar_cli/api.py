"""The Python API, for code that makes levels: build or load a level, check it, ask for a path.

Every answer is the one the command line gives for the same level and settings, as frozen
records; ``to_json()`` returns exactly the object ``paastar check --format json`` prints for
the level (one entry of its ``"files"``), or ``paastar path --format json`` prints. Bad input
raises the exceptions the CLI turns into exit code 2 (:class:`~paastar_cli.errors.LevelError`,
:class:`~paastar_cli.errors.UsageError`, :class:`~paastar_cli.errors.ConfigError`, all
:class:`~paastar_cli.errors.PaastarError`).

    >>> from paastar_cli import check, level_from_text
    >>> level = level_from_text('''
    ... ..........
    ... ..........
    ... ..........
    ... ..........
    ... .S......G.
    ... ###...####
    ... ''')
    >>> result = check(level, bottom="pit")      # falling out of the map is death
    >>> result.goal_reachable, [f.rule.id for f in result.findings]
    (True, [])
    >>> short = check(level, bottom="pit", jump_distance=3.0)   # the gap needs 4 cells
    >>> short.goal_reachable, short.findings[0].rule.id
    (False, 'PAA001')

Settings are the command line's flags as keyword arguments (``agent="2x2"``,
``jump_height=3.5``, ``bottom="pit"``, ``fail_on=("goal", "softlock")``, ...; the physics of
:class:`Profile`, whose fields have the same names) plus ``check``'s and ``path``'s own
options. No configuration file is read unless ``config=`` names one: a generator's levels
have no folder to find one in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from . import presets
from .analysis.levelcheck import CheckReport, Finding, PlatformStatus
from .analysis.route import RouteReport
from .config import CommandLine, Settings
from .errors import LevelError, UsageError
from .levels import Level, Tile, parse_text
from .levels.model import Cell
from .levels.text import DEFAULT_LEGEND, MAX_CELLS, TextLegend
from .physics import PhysicsProfile
from .search.filters import DEFAULT_TRAJECTORY
from .search.problem import DEFAULT_MAX_EXPANSIONS

__all__ = [
    "CheckResult",
    "PathResult",
    "Profile",
    "check",
    "level_from_array",
    "level_from_text",
    "load",
    "path",
]

_PHYSICS = ("jump_height", "jump_distance", "gravity", "run_speed", "jump_speed", "agent", "factor", "bottom")


@dataclass(frozen=True)
class Profile:
    """The agent's physics and body, in the units of the ``[physics]`` configuration table:
    cells and seconds (``jump_height`` cells above take-off, ``jump_distance`` cells covered
    at full speed, ``gravity`` cells/s², or ``run_speed`` / ``jump_speed`` in cells/s;
    ``agent`` ``"WxH"`` cells; ``factor`` 1..8; ``bottom`` ``floor`` or ``pit``). A field left
    ``None`` keeps the built-in default (or the preset's value). ``preset`` starts from a
    built-in profile (:func:`Profile.named`).

    >>> Profile(jump_height=5).physics().jump_speed > Profile().physics().jump_speed
    True
    >>> Profile.named("smb-small-mario").preset
    'smb-small-mario'
    """

    jump_height: float | None = None
    jump_distance: float | None = None
    gravity: float | None = None
    run_speed: float | None = None
    jump_speed: float | None = None
    agent: str | None = None
    factor: int | None = None
    bottom: str | None = None
    preset: str | None = None

    @classmethod
    def named(cls, name: str) -> Profile:
        """A built-in profile (see ``paastar check --help`` for the names)."""
        try:
            presets.profile(name)
        except (KeyError, ValueError) as exc:
            raise UsageError(str(exc.args[0]) if exc.args else str(exc)) from None
        return cls(preset=name)

    def flags(self) -> dict[str, Any]:
        """The profile as command-line flags (only the fields that are set)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "preset" and getattr(self, f.name) is not None}

    def physics(self) -> PhysicsProfile:
        """The kinematic constants this profile gives (cells and seconds)."""
        return _settings("<profile>", self, {}, None).physics


# --- levels ---------------------------------------------------------------------------------


def level_from_text(text: str, legend: TextLegend = DEFAULT_LEGEND, source: str = "<string>") -> Level:
    """A level from its text, one character per cell (the text format's default legend:
    ``#`` solid, ``.`` empty, ``=`` one-way, ``^`` hazard, ``S`` spawn, ``G`` goal). An empty
    first line — the newline right after an opening triple quote — is not a row.

    >>> level_from_text("S.G\\n###").goal
    (2, 0)
    >>> level_from_text('''
    ... S.G
    ... ###
    ... ''').height
    2
    """
    if text.startswith("\n"):
        text = text[1:]
    elif text.startswith("\r\n"):
        text = text[2:]
    return parse_text(text, source=source, legend=legend)


def level_from_array(
    tiles: Any, spawn: Cell | None = None, goal: Cell | None = None, source: str = "<array>"
) -> Level:
    """A level from a 2-D integer array of tile classes (:class:`~paastar_cli.levels.Tile`:
    0 empty, 1 solid, 2 one-way, 3 hazard), indexed ``[y, x]`` with row 0 at the top.

    >>> import numpy as np
    >>> level_from_array(np.array([[0, 0], [1, 1]]), spawn=(0, 0)).width
    2
    """
    arr = np.asarray(tiles)
    if arr.ndim != 2 or arr.size == 0:
        raise LevelError(f"{source}: a level needs a non-empty 2-D array, got shape {arr.shape}")
    if arr.dtype == bool or not np.issubdtype(arr.dtype, np.integer):
        raise LevelError(f"{source}: the array must hold integer tile classes, got dtype {arr.dtype}")
    if arr.size > MAX_CELLS:
        raise LevelError(f"{source}: level is {arr.shape[1]} x {arr.shape[0]} cells; paastar reads at most {MAX_CELLS:,}")
    known = [int(t) for t in Tile]
    bad = ~np.isin(arr, known)
    if bad.any():
        y, x = (int(v) for v in np.argwhere(bad)[0])
        raise LevelError(
            f"{source}: cell ({x}, {y}) holds {int(arr[y, x])}, not a tile class "
            f"({', '.join(f'{int(t)} {t.name.lower()}' for t in Tile)})"
        )
    for cell, what in ((spawn, "spawn"), (goal, "goal")):
        if cell is None:
            continue
        x, y = cell
        if not (0 <= x < arr.shape[1] and 0 <= y < arr.shape[0]):
            raise LevelError(f"{source}: {what} {cell} is outside the {arr.shape[1]} x {arr.shape[0]} level")
        if arr[y, x] == Tile.SOLID:
            raise LevelError(f"{source}: {what} {cell} is inside a solid cell")
    return Level(tiles=arr.astype(np.uint8), source=source, spawn=spawn, goal=goal)


def load(level_file: str | Path, *, config: str | Path | None = None, no_config: bool = False, **settings: Any) -> Level:
    """Load a level file as ``paastar check`` does: the nearest ``paastar.toml`` (or
    ``config``, or none with ``no_config``) gives its legend and, for the level editors'
    formats, its layer, value and marker names. An LDtk world's level is
    ``"world.ldtk#Level_0"``; :func:`paastar_cli.levels.world_members` lists them."""
    from .pipeline import load_configured, resolver

    cli = _command_line(None, settings)
    resolved = resolver(Path(config) if config is not None else None, no_config).resolve(Path(level_file), cli)
    return load_configured(Path(level_file), resolved)


# --- answers --------------------------------------------------------------------------------


@dataclass(frozen=True)
class CheckResult:
    """A level's check: the verdict on its goal, the findings (PAA001 goal-unreachable,
    PAA002 softlock, PAA003 unreachable-platform, PAA004 impossible-jump, PAA005 unknown),
    every platform's status, and whether the findings fail under ``fail_on``."""

    source: str
    goal_reachable: bool | None  # None: no goal, or unknown (see goal_status)
    goal_status: str  # reachable | unreachable | unknown | no-goal
    findings: tuple[Finding, ...]
    platforms: tuple[PlatformStatus, ...]
    failing: bool
    report: CheckReport

    def to_json(self) -> dict[str, Any]:
        """What ``paastar check --format json`` prints for this level (one ``"files"`` entry)."""
        from .reporting.json_format import check_file_dict

        return check_file_dict(self.report)


@dataclass(frozen=True)
class PathResult:
    """One path question: PAA*'s answer (``found``, ``status`` found | unreachable | unknown,
    the ``steps`` as cells, its ``cost``) and the verdict line."""

    source: str
    start: Cell
    goal: Cell
    found: bool
    status: str
    steps: tuple[Cell, ...]
    cost: float | None
    verdict: str
    report: RouteReport

    def to_json(self) -> dict[str, Any]:
        """What ``paastar path --format json`` prints for this question."""
        from .reporting.json_format import route_dict

        return route_dict(self.report)


_CHECK_OPTIONS = ("spawn", "goal", "all_pairs", "engine", "max_states", "trajectory", "margin", "verify", "fail_on")
_PATH_OPTIONS = ("max_states", "trajectory", "margin", "verify")


def _command_line(profile: Profile | str | None, settings: dict[str, Any]) -> CommandLine:
    if isinstance(profile, str):
        profile = Profile.named(profile)
    flags = profile.flags() if profile is not None else {}
    unknown = set(settings) - set(_PHYSICS) - {"tile_size", "legend", "fail_on", "profile"}
    if unknown:
        raise UsageError(f"unknown setting {min(unknown)!r} (settings: {', '.join(_PHYSICS)}, fail_on)")
    flags.update({k: v for k, v in settings.items() if k in _PHYSICS or k == "tile_size"})
    fail_on = settings.get("fail_on")
    if isinstance(fail_on, str):
        fail_on = (fail_on,)
    if fail_on is not None:
        from .config import parse_fail_on

        try:
            fail_on = parse_fail_on(list(fail_on))
        except ValueError as exc:
            raise UsageError(f"fail_on {exc}") from None
    from .commands.common import command_line

    return command_line(
        profile=(profile.preset if profile is not None else None) or settings.get("profile"),
        legend=settings.get("legend"),
        fail_on=fail_on,
        **flags,
    )


def _settings(
    source: str, profile: Profile | str | None, settings: dict[str, Any], config: str | Path | None
) -> Settings:
    from .pipeline import resolver

    cli = _command_line(profile, settings)
    return resolver(Path(config) if config is not None else None, config is None).resolve(Path(source), cli)


def _split(settings: dict[str, Any], own: Sequence[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    mine = {k: settings.pop(k) for k in list(settings) if k in own}
    return mine, settings


def check(level: Level, profile: Profile | str | None = None, *, config: str | Path | None = None, **settings: Any) -> CheckResult:
    """Check a level as ``paastar check`` does: the goal, unreachable platforms, soft-locks
    and the jumps physics forbids. Options beside the physics settings: ``spawn`` / ``goal``
    (cells, instead of the level's markers), ``all_pairs``, ``engine`` (``fast`` |
    ``pairwise``), ``max_states``, ``trajectory`` (``exact`` | ``paper``), ``margin``
    (cells), ``verify``, ``fail_on``."""
    opts, rest = _split(dict(settings), [o for o in _CHECK_OPTIONS if o != "fail_on"])
    resolved = _settings(level.source, profile, rest, config)
    report = _run_check(
        level,
        resolved,
        spawn=opts.get("spawn"),
        goal=opts.get("goal"),
        all_pairs=bool(opts.get("all_pairs", False)),
        engine=str(opts.get("engine", "fast")),
        max_states=int(opts.get("max_states", DEFAULT_MAX_EXPANSIONS)),
        trajectory=str(opts.get("trajectory", DEFAULT_TRAJECTORY)),
        margin=float(opts.get("margin", 0.0)),
        verify=bool(opts.get("verify", False)),
    )
    return CheckResult(
        source=report.source,
        goal_reachable=report.goal_reachable,
        goal_status=report.goal_status,
        findings=tuple(report.findings),
        platforms=tuple(report.platforms),
        failing=report.failing,
        report=report,
    )


def path(
    level: Level,
    start: Cell | None = None,
    goal: Cell | None = None,
    profile: Profile | str | None = None,
    *,
    config: str | Path | None = None,
    **settings: Any,
) -> PathResult:
    """Ask for a path as ``paastar path`` does, from ``start`` (default: the level's spawn)
    to ``goal`` (default: its goal). Options beside the physics settings: ``max_states``,
    ``trajectory``, ``margin``, ``verify``."""
    opts, rest = _split(dict(settings), _PATH_OPTIONS)
    resolved = _settings(level.source, profile, rest, config)
    start = start or level.spawn
    goal = goal or level.goal
    if start is None:
        raise UsageError(f"{level.source}: no spawn in the level; pass start=(x, y)")
    if goal is None:
        raise UsageError(f"{level.source}: no goal in the level; pass goal=(x, y)")
    report = _run_route(
        level,
        resolved,
        start,
        goal,
        max_states=int(opts.get("max_states", DEFAULT_MAX_EXPANSIONS)),
        trajectory=str(opts.get("trajectory", DEFAULT_TRAJECTORY)),
        margin=float(opts.get("margin", 0.0)),
        verify=bool(opts.get("verify", False)),
    )
    found = report.paastar.found
    return PathResult(
        source=report.source,
        start=report.start,
        goal=report.goal,
        found=found,
        status=report.paastar.status,
        steps=tuple((s.x, s.y) for s in report.paastar.steps),
        cost=report.paastar.cost if found else None,
        verdict=report.verdict,
        report=report,
    )


# --- the engine room: the pipeline the commands use --------------------------------------------


def _run_check(
    level: Level,
    settings: Settings,
    *,
    spawn: Cell | None,
    goal: Cell | None,
    all_pairs: bool,
    engine: str,
    max_states: int,
    trajectory: str,
    margin: float,
    verify: bool,
) -> CheckReport:
    from .analysis.engines import ENGINES
    from .pipeline import CheckOptions, check_loaded, prepare_level

    if engine not in ENGINES:
        raise UsageError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    options = CheckOptions(
        spawn=spawn, goal=goal, all_pairs=all_pairs, engine=engine, max_states=max_states,
        trajectory=trajectory, margin=margin, verify=verify,
    )
    return check_loaded(prepare_level(level, settings, trajectory, margin), options)


def _run_route(
    level: Level,
    settings: Settings,
    start: Cell,
    goal: Cell,
    *,
    max_states: int,
    trajectory: str,
    margin: float,
    verify: bool,
) -> RouteReport:
    from .pipeline import RouteOptions, prepare_level, route_loaded

    options = RouteOptions(max_states=max_states, trajectory=trajectory, margin=margin, verify=verify)
    return route_loaded(prepare_level(level, settings, trajectory, margin), start, goal, options)
