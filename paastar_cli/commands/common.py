"""What the commands share: option types, cell parsing, checking the flags, picking a
reporter, error handling. The core work (settings, loading, markers, the problem) is in
:mod:`paastar_cli.pipeline`; :func:`resolver`, :func:`load_configured`,
:func:`problem_for` and :func:`marker_label` are re-exported from there for the commands
that are not on the pipeline yet (``bench``, ``config``).

Options that the configuration can also set default to ``None`` ("not given"), so a flag
given on the command line overrides the configuration and one left out does not; the help
text states the built-in default.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

# Only what the options' help text needs is imported here: ``paastar check --help`` must not
# load numpy, the levels or the search (start-up time, issue 13; tests/test_startup.py).
from .. import presets, reporting
from ..config import legend_names
from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_ERROR
from ..physics import DEFAULT_GRAVITY, DEFAULT_JUMP_DISTANCE, DEFAULT_JUMP_HEIGHT, resolve_profile

if TYPE_CHECKING:
    from ..config import CommandLine
    from ..levels import Level
    from ..levels.model import Cell
    from ..search.problem import Problem

_FROM_PIPELINE = ("load_configured", "marker_label", "problem_for", "resolver")
__all__ = list(_FROM_PIPELINE)  # re-exported from the pipeline, imported on first use


def __getattr__(name: str) -> Any:
    if name in _FROM_PIPELINE:
        from .. import pipeline

        return getattr(pipeline, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

# Options shared by the commands that load a level and set up the physics ----------------

Agent = Annotated[
    str | None,
    typer.Option(
        "--agent", metavar="WxH",
        show_default=False,
        help="Agent body in cells, WxH (bottom-left cell is its position) [default: 1x1].",
    ),
]
JumpHeight = Annotated[
    float | None,
    typer.Option(
        "--jump-height", metavar="CELLS",
        help=f"Apex of a full jump above take-off, cells [default: {DEFAULT_JUMP_HEIGHT}].",
    ),
]
JumpDistance = Annotated[
    float | None,
    typer.Option(
        "--jump-distance", metavar="CELLS",
        help=f"Horizontal cells a full-speed jump covers before landing at take-off height [default: {DEFAULT_JUMP_DISTANCE}].",
    ),
]
Gravity = Annotated[
    float | None,
    typer.Option(
        "--gravity", metavar="CELLS/S²",
        help=f"Advanced: gravity, cells/s² (sets the time scale) [default: {DEFAULT_GRAVITY}].",
    ),
]
RunSpeed = Annotated[
    float | None,
    typer.Option("--run-speed", metavar="CELLS/S", help="Advanced: v0x, cells/s (replaces --jump-distance)."),
]
JumpSpeed = Annotated[
    float | None,
    typer.Option("--jump-speed", metavar="CELLS/S", help="Advanced: |v0y|, cells/s (replaces --jump-height)."),
]
Factor = Annotated[
    int | None,
    typer.Option(
        "--factor", metavar="N",
        min=1,
        max=8,
        show_default=False,
        help="Subdivide every cell NxN (paper, Section 3.2) [default: 1].",
    ),
]
Bottom = Annotated[
    str | None,
    typer.Option(
        "--bottom", metavar="floor|pit",
        show_default=False,
        help="The grid's bottom edge: 'floor' (stand on it) or 'pit' (falling out is death) [default: floor].",
    ),
]
# issue 10's mechanics (units, defaults and sources: paastar_cli/physics.py)
Top = Annotated[
    str | None,
    typer.Option(
        "--top",
        show_default=False,
        help="The rows above the map: 'open' (sky: arcs may rise above it) or 'solid' (a ceiling, the paper's reading) [default: open].",
    ),
]
JumpHeightMin = Annotated[
    float | None,
    typer.Option(
        "--jump-height-min",
        show_default=False,
        help="Variable jump: the lowest jump's apex, cells; the search chooses any apex up to --jump-height (equal to it: the paper's fixed impulse) [default: 1].",
    ),
]
AirControl = Annotated[
    str | None,
    typer.Option(
        "--air-control",
        show_default=False,
        help="In the air: 'none' (ballistic), 'steer' (any speed up to the run speed, no reversal: the paper's) or 'full' (reversal allowed) [default: steer].",
    ),
]
MaxFallSpeed = Annotated[
    float | None,
    typer.Option("--max-fall-speed", show_default=False, help="Terminal velocity, cells/s [default: none]."),
]
CoyoteTime = Annotated[
    float | None,
    typer.Option(
        "--coyote-time",
        show_default=False,
        help="Seconds a jump may still start after walking off a ledge (coyote time; needs --trajectory exact) [default: 0].",
    ),
]
RunAcceleration = Annotated[
    float | None,
    typer.Option(
        "--run-acceleration",
        show_default=False,
        help="Cells/s² the agent speeds up at on the ground: a jump from a short run-up is shorter (needs --trajectory exact) [default: none, instant top speed].",
    ),
]
ClimbSpeed = Annotated[
    float | None,
    typer.Option(
        "--climb-speed",
        show_default=False,
        help="Cells/s up and down a ladder ('|'; only the simulator's clock) [default: 4].",
    ),
]
DropThrough = Annotated[
    bool | None,
    typer.Option(
        "--drop-through/--no-drop-through",
        show_default=False,
        help="Down + jump falls through a one-way platform [default: no].",
    ),
]
SpringHeight = Annotated[
    float | None,
    typer.Option(
        "--spring-height",
        show_default=False,
        help="Cells a spring tile throws the agent up [default: 7].",
    ),
]
AirJumps = Annotated[
    int | None,
    typer.Option(
        "--air-jumps",
        metavar="N",
        show_default=False,
        help="Jumps in mid-air before landing again, rising or falling (1: a double jump; 0 to 8) [default: 0].",
    ),
]
AirJumpHeight = Annotated[
    float | None,
    typer.Option(
        "--air-jump-height",
        show_default=False,
        help="Cells an air jump rises [default: the jump height].",
    ),
]
WallJump = Annotated[
    bool | None,
    typer.Option(
        "--wall-jump/--no-wall-jump",
        show_default=False,
        help="Airborne and touching a solid wall, kick off it, away from it [default: no].",
    ),
]
WallJumpHeight = Annotated[
    float | None,
    typer.Option(
        "--wall-jump-height",
        show_default=False,
        help="Cells a wall kick rises [default: the jump height].",
    ),
]
WallJumpSpeed = Annotated[
    float | None,
    typer.Option(
        "--wall-jump-speed",
        show_default=False,
        help="Cells/s a wall kick moves away from the wall, at most [default: the run speed].",
    ),
]
WallSlideSpeed = Annotated[
    float | None,
    typer.Option(
        "--wall-slide-speed",
        show_default=False,
        help="Cells/s the agent falls at, at most, while touching a wall (with --wall-jump) [default: no slide].",
    ),
]
Wrap = Annotated[
    str | None,
    typer.Option(
        "--wrap",
        show_default=False,
        help="Leaving one side of the map enters the opposite one: none, horizontal, vertical, both [default: none].",
    ),
]
GoalSpec = Annotated[
    list[str] | None,
    typer.Option(
        "--goal",
        metavar="SPEC",
        show_default=False,
        help="Goal: a cell X,Y, a marker, column:X, row:Y, edge:left|right|top|bottom, "
        "rect:X0,Y0,X1,Y1, 'A else B'; repeat for any of several [default: the legend's goal].",
    ),
]
SpawnSpec = Annotated[
    str | None,
    typer.Option(
        "--spawn",
        metavar="SPEC",
        show_default=False,
        help="Spawn: a cell X,Y, a marker, a placement (leftmost, ..., column0-floor), "
        "'A else B' [default: the legend's spawn].",
    ),
]

TileSize = Annotated[
    int | None,
    typer.Option(
        "--tile-size", metavar="PIXELS",
        min=1,
        show_default=False,
        help="PNG levels: pixels per cell side [default: 1].",
    ),
]
MaxStates = Annotated[
    int,
    typer.Option(
        "--max-states", metavar="N",
        min=1,
        help="Stop a search after this many expanded states; the answer is then 'unknown'.",
    ),
]
Format = Annotated[
    str, typer.Option("--format", "-f", metavar="NAME", help=f"Output format: {', '.join(reporting.names())}.")
]
Profile = Annotated[
    str | None,
    typer.Option(
        "--profile", metavar="NAME",
        help="Physics profile: a [profiles.NAME] of the configuration, or built in: "
        f"{', '.join(presets.PROFILES)} [default: the configuration's [physics]].",
    ),
]
Profiles = Annotated[
    list[str] | None,
    typer.Option(
        "--profile", metavar="NAME",
        help="Physics profile: a [profiles.NAME] of the configuration, 'default' (the "
        f"configuration's [physics]), or built in: {', '.join(presets.PROFILES)}. Repeat it to "
        "check every level under each profile (findings name their profile; failing under "
        "any fails the run) [default: the configuration's profile, else [physics]].",
    ),
]
LegendName = Annotated[
    str | None,
    typer.Option(
        "--legend", metavar="NAME",
        help=f"Text legend: {', '.join(legend_names())} [default: the configuration's [legend], else 'default'].",
    ),
]
ConfigFileOpt = Annotated[
    Path | None,
    typer.Option(
        "--config", metavar="FILE",
        help="Use this configuration file for every level [default: the nearest paastar.toml or pyproject.toml [tool.paastar]].",
    ),
]
NoConfig = Annotated[
    bool,
    typer.Option(
        "--no-config", help="Read no configuration file: built-in defaults and flags only."
    ),
]


def parse_cell(text: str | None, what: str) -> Cell | None:
    """``X,Y`` as a cell; None for None; a usage error naming the flag otherwise."""
    if text is None:
        return None
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (int(parts[0]), int(parts[1]))
    except ValueError:
        raise UsageError(f"{what} must be X,Y in cells (for example 3,12), got {text!r}") from None


def warn(level: Level) -> None:
    """Print a level's load warnings on stderr."""
    for w in level.warnings:
        typer.echo(f"warning: {w}", err=True)


def build_problem(
    level: Level,
    agent: str,
    jump_height: float | None,
    jump_distance: float | None,
    gravity: float | None,
    run_speed: float | None,
    jump_speed: float | None,
    factor: int,
    bottom: str,
) -> Problem:
    """A problem from explicit physics flags (no configuration)."""
    from ..body import parse_agent
    from ..levels import BottomEdge
    from ..search.problem import Problem

    try:
        body = parse_agent(agent)
        physics = resolve_profile(jump_height, jump_distance, gravity, run_speed, jump_speed)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if bottom not in BottomEdge.ALL:
        raise UsageError(f"--bottom must be one of {', '.join(BottomEdge.ALL)}, got {bottom!r}")
    return Problem(level, physics, body, factor, bottom)


# The options every level command shares with the configuration, by parameter name.
SHARED_OPTIONS = (
    "profile", "legend", "agent", "jump_height", "jump_distance", "gravity", "run_speed",
    "jump_speed", "factor", "bottom", "tile_size",
    "top", "jump_height_min", "air_control", "max_fall_speed", "coyote_time", "run_acceleration",
)
# The moves' settings (search/moves.py): commands without them pass None (not given).
MOVE_OPTIONS = (
    "climb_speed", "drop_through", "wrap", "spring_height",
    "air_jumps", "air_jump_height", "wall_jump", "wall_jump_height", "wall_jump_speed", "wall_slide_speed",
)


# The options that say what model a level is checked under (profile, physics, moves, legend,
# settings files, arcs, markers): a command that checks levels the way ``check`` does takes
# them from ``check``'s own signature with :func:`options_of`, so they cannot drift apart.
MODEL_OPTIONS = (
    *SHARED_OPTIONS, *MOVE_OPTIONS, "spawn", "goal", "all_pairs", "config", "no_config", "trajectory", "margin",
)


def options_of(source: Callable[..., Any], names: Sequence[str]) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Give the decorated command the parameters ``names`` of the command ``source``: the
    same option, type, default and help. The decorated function takes them as keyword
    arguments (``**model``); Typer reads the combined signature. A name ``source`` lacks,
    or that the decorated function declares itself, is an error when the module loads."""
    borrowed = inspect.signature(source, eval_str=True).parameters

    def decorate(fn: Callable[..., Any]) -> Callable[..., Any]:
        own = inspect.signature(fn, eval_str=True)
        params = [p for p in own.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD]
        have = {p.name for p in params}
        missing = [n for n in names if n not in borrowed or n in have]
        if missing:
            raise TypeError(f"options_of({source.__name__}): cannot borrow {', '.join(missing)}")
        extra = [borrowed[n].replace(kind=inspect.Parameter.KEYWORD_ONLY) for n in names]
        params = [p.replace(kind=inspect.Parameter.KEYWORD_ONLY) if p.default is not p.empty else p for p in params]

        @functools.wraps(fn)
        def command(*args: Any, **kwargs: Any) -> Any:
            return fn(*args, **kwargs)

        command.__signature__ = own.replace(parameters=[*params, *extra])  # type: ignore[attr-defined]
        command.__annotations__ = {p.name: p.annotation for p in [*params, *extra]} | {"return": own.return_annotation}
        return command

    return decorate


def shared_options(params: dict[str, Any], **extra: Any) -> CommandLine:
    """:func:`command_line` from a command's parameters (pass ``locals()``), so each command
    does not spell out the shared options a second time."""
    moves = {k: params.get(k) for k in MOVE_OPTIONS}
    return command_line(**{k: params.get(k) for k in SHARED_OPTIONS}, **moves, **extra)


def command_line(
    *,
    profile: str | list[str] | None = None,
    legend: str | None = None,
    fail_on: tuple[str, ...] | None = None,
    spawn: Any = None,
    goal: Any = None,
    **physics: Any,
) -> CommandLine:
    """The flags the user gave, checked once before any file is read: an agent that does not
    parse, two flags of one pair, a bad --bottom, --wrap, --spawn or --goal or an unknown
    --legend are usage errors."""
    from ..body import parse_agent
    from ..config import CommandLine
    from ..config.schema import check_physics_value, check_spec
    from ..levels import BottomEdge

    for role, value in (("spawn", spawn), ("goal", goal)):
        if value is not None:
            try:
                check_spec(value, role)
            except ValueError as exc:
                raise UsageError(f"--{role}: {exc}") from None
    for key in (
        "climb_speed", "wrap", "spring_height",
        "air_jumps", "air_jump_height", "wall_jump_height", "wall_jump_speed", "wall_slide_speed",
    ):
        if physics.get(key) is not None:
            try:
                check_physics_value(key, physics[key])
            except ValueError as exc:
                raise UsageError(f"--{key.replace('_', '-')}: {exc}") from None
    agent = physics.get("agent")
    bottom = physics.get("bottom")
    try:
        if agent is not None:
            parse_agent(agent)
        given = {
            k: physics.get(k)
            for k in ("jump_height", "jump_distance", "gravity", "run_speed", "jump_speed")
        }
        if any(v is not None for v in given.values()):
            resolve_profile(**given)
        from ..config.schema import FLAGS as _FLAGS
        from ..config.schema import check_physics_value

        for key in ("top", "jump_height_min", "air_control", "max_fall_speed", "coyote_time", "run_acceleration"):
            if physics.get(key) is not None:
                try:
                    check_physics_value(key, physics[key])
                except ValueError as exc:
                    raise ValueError(f"{_FLAGS[key]}: {exc}") from None
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if bottom is not None and bottom not in BottomEdge.ALL:
        raise UsageError(f"--bottom must be one of {', '.join(BottomEdge.ALL)}, got {bottom!r}")
    if legend is not None and legend not in legend_names():
        raise UsageError(
            f"--legend: unknown built-in legend {legend!r} (built-in: {', '.join(legend_names())})"
        )
    if isinstance(goal, list):
        goal = goal[0] if len(goal) == 1 else tuple(goal)
    profiles = None
    if isinstance(profile, list):  # check's --profile, repeatable
        if len(set(profile)) != len(profile):
            raise UsageError(f"--profile: a profile is named twice ({', '.join(profile)})")
        if len(profile) > 1:
            profiles, profile = tuple(profile), None
        else:
            profile = profile[0] if profile else None
    return CommandLine.from_flags(
        profile=profile, legend=legend, fail_on=fail_on, spawn=spawn, goal=goal, profiles=profiles,
        **physics
    )


Trajectory = Annotated[
    str,
    typer.Option(
        "--trajectory", metavar="exact|paper",
        help="Jump arcs: 'exact' (the body swept along the true parabola; no false positives "
        "measured, docs/verification.md) or 'paper' (the paper's grid lines through take-off, "
        "apex and landing).",
    ),
]
Margin = Annotated[
    float,
    typer.Option(
        "--margin", metavar="CELLS",
        min=0.0,
        help="Require this much slack, in cells: jumps are judged with jump height and distance "
        "this much smaller ('beatable without frame-perfect jumps?').",
    ),
]
Verify = Annotated[
    bool,
    typer.Option("--verify", help="Replay the paths behind the verdicts in the frame-stepped simulator."),
]


def get_reporter(name: str) -> reporting.Reporter:
    """The ``--format`` reporter; a usage error naming the known formats otherwise."""
    try:
        return reporting.get(name)
    except KeyError as exc:
        raise UsageError(str(exc.args[0])) from None


def check_output(out: Path, inputs: list[Path]) -> None:
    """Never overwrite what the user gave us (any output file)."""
    target = out.resolve()
    for p in inputs:
        if p.exists() and p.resolve() == target:
            raise UsageError(f"{out}: refusing to overwrite the input level with an image")


def check_image_output(out: Path, inputs: list[Path], flag: str = "--image") -> None:
    """An image target: a ``.png`` name, never an input, never a file paastar did not
    write (see :func:`paastar_cli.pipeline.check_image_target`)."""
    from ..pipeline import check_image_target

    check_image_target(out, inputs, flag)


def fail(exc: PaastarError) -> typer.Exit:
    """Print ``error: ...`` for ``exc`` and return the exit to raise (code 2)."""
    from ..analysis.messages import xy_text

    typer.echo(f"error: {xy_text(str(exc))}", err=True)
    return typer.Exit(EXIT_ERROR)


def echo_warnings(warnings) -> None:
    """Print load warnings on stderr, one ``warning: ...`` line each."""
    for w in warnings:
        typer.echo(f"warning: {w}", err=True)

# What a LEVEL argument may be, for every command's help (keep beside LEVEL_SUFFIXES).
LEVEL_FORMATS = "text (.txt), PNG (.png), Tiled (.tmx, .tmj), LDtk (.ldtk, world.ldtk#Level), Godot 4 TileMap (.tscn) or Ogmo (.json) levels"
