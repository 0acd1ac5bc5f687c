"""``paastar config LEVEL``: the settings a level gets, and where each one came from.

The table format is itself a configuration file: TOML with the resolved values, each
followed by a comment naming its source (``default``, ``preset:NAME via ...``,
``FILE:[table].key``, ``override FILE files="glob"`` or ``command line (--flag)``), so what
it shows can be copied into ``paastar.toml``. ``--format json`` gives the same as
``{"level", "config", "settings": {key: {"value", "source"}}, "physics": {...}}``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, TextIO

import typer

from ..config import EDITOR_FORMATS, EDITOR_KEYS, PHYSICS_KEYS, TILE_CLASSES, Settings, plain, show
from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_OK
from .check import fail_on_categories
from .common import (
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
    Gravity,
    JumpDistance,
    JumpHeight,
    JumpHeightMin,
    JumpSpeed,
    LegendName,
    MaxFallSpeed,
    NoConfig,
    Profile,
    RunAcceleration,
    RunSpeed,
    SpringHeight,
    TileSize,
    Top,
    WallJump,
    WallJumpHeight,
    WallJumpSpeed,
    WallSlideSpeed,
    Wrap,
    fail,
    resolver,
    shared_options,
)

FORMATS = ("table", "json")
PNG_NOTE = "unlisted colours: dark opaque pixels are solid, light or transparent ones empty"


def _derived(settings: Settings) -> dict[str, float]:
    try:
        p = settings.physics
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return {
        "jump_height": p.jump_height,
        "jump_distance": p.jump_distance,
        "gravity": p.gravity,
        "run_speed": p.run_speed,
        "jump_speed": p.jump_speed,
        "air_time": p.air_time,
    }


def write_json(settings: Settings, out: TextIO) -> None:
    doc = {
        "level": settings.level,
        "config": settings.config,
        "settings": {
            k: {"value": plain(s.value), "source": s.source} for k, s in settings.values.items()
        },
        "physics": _derived(settings),
    }
    json.dump(doc, out, indent=2, ensure_ascii=False)
    out.write("\n")


def write_table(settings: Settings, out: TextIO) -> None:
    rows: list[tuple[str, str]] = []  # (TOML line, source comment); "" source: a plain line

    def line(text: str, source: str = "") -> None:
        rows.append((text, source))

    def setting(key: str, name: str) -> None:
        s = settings.values[key]
        if s.value is None:
            line(f"# {name} unset", s.source)
        else:
            line(f"{name} = {show(s.value)}", s.source)

    line(f"# paastar settings for {settings.level}")
    line(f"# configuration: {settings.config or 'none found (built-in defaults and flags)'}")
    setting("profile", "profile")
    stepped = settings.values.get("stepped")
    if stepped is not None and stepped.value is not None:
        line(
            f"# stepped like the game: the per-tick rules {stepped.value} decide every verdict; "
            "the [physics] values below only place markers and draw",
            stepped.source,
        )
    setting("fail-on", "fail-on")
    for role in ("spawn", "goal"):
        s = settings.values.get(role)
        if s is not None and s.value is not None:
            line(f"{role} = {show(s.value)}", s.source)
        else:
            line(f"# {role}: the legend's", "default")
    line("")
    line("[physics]")
    for k in PHYSICS_KEYS:
        setting(f"physics.{k}", k)
    d = _derived(settings)
    line(
        f"# gives: jump height {d['jump_height']:.3g} cells, "
        f"jump distance {d['jump_distance']:.3g} cells, gravity {d['gravity']:.3g} cells/s², "
        f"run {d['run_speed']:.3g} cells/s, jump {d['jump_speed']:.3g} cells/s, "
        f"air time {d['air_time']:.3g} s"
    )
    line("")
    line("[legend]")
    setting("legend", "preset")
    for k in (*TILE_CLASSES, "spawn", "goal"):
        setting(f"legend.{k}", k)
    line("")
    line("[legend.png]")
    line(f"# {PNG_NOTE}")
    for k in (*TILE_CLASSES, "spawn", "goal"):
        setting(f"legend.png.{k}", k)
    for fmt in EDITOR_FORMATS:
        line("")
        line(f"[{fmt}]")
        for k in EDITOR_KEYS:
            setting(f"{fmt}.{k}", k)

    width = min(44, max((len(t) for t, src in rows if src), default=0))
    for text, source in rows:
        if source:
            out.write(f"{text.ljust(width)}  # {source}\n")
        else:
            out.write(f"{text}\n")


def config(
    level: Annotated[
        Path,
        typer.Argument(
            metavar="LEVEL",
            help="A level (or a folder of levels; it need not exist yet).",
            show_default=False,
        ),
    ],
    profile: Profile = None,
    legend: LegendName = None,
    fail_on: Annotated[
        list[str] | None,
        typer.Option(
            "--fail-on",
            help="As for check: goal, softlock, unreachable, replay, none [default: goal,softlock,replay].",
        ),
    ] = None,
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
    fmt: Annotated[
        str, typer.Option("--format", "-f", help=f"Output format: {', '.join(FORMATS)}.")
    ] = "table",
    config_file: ConfigFileOpt = None,
    no_config: NoConfig = False,
) -> None:
    """Show the settings LEVEL gets — from the nearest paastar.toml or pyproject.toml
    [tool.paastar], built-in presets and the flags given here — and where each came from.

    Exit code 0, or 2 when the configuration (or a flag) is invalid.
    """
    try:
        if fmt not in FORMATS:
            raise UsageError(f"--format must be one of {', '.join(FORMATS)}, got {fmt!r}")
        cli = shared_options(locals(), fail_on=fail_on_categories(fail_on))
        settings = resolver(config_file, no_config).resolve(level, cli)
        _derived(settings)  # an impossible profile is an error before anything is printed
    except PaastarError as exc:
        raise fail(exc) from None
    (write_json if fmt == "json" else write_table)(settings, sys.stdout)
    raise typer.Exit(EXIT_OK)
