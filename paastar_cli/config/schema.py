"""The configuration schema: the keys a ``paastar.toml`` (or ``[tool.paastar]``) takes, their
value checks, and how a value is spelled back in TOML (:func:`show`) and JSON (:func:`plain`).

Discovery (as yamllint's ``find_project_config_filepath``): from each level file's folder up
to the filesystem root, the first folder holding ``paastar.toml``, or a ``pyproject.toml``
with a ``[tool.paastar]`` table, gives the configuration; ``paastar.toml`` wins when a folder
has both. Only the nearest file counts — files are not merged up the tree. ``--config FILE``
names the file for every level instead, ``--no-config`` uses none.

The schema (in ``pyproject.toml`` the same under ``[tool.paastar]``). Keys are the command
line's flag names; ``jump_height`` and ``jump-height`` are the same key::

    fail-on = ["goal", "softlock"]    # or "goal,softlock"
    goal = "edge:right"               # the goal for every level, over the legend's (a goal
    spawn = "leftmost"                # or spawn spec, as in [legend]); overrides may set them
    profile = "swim"                  # the profile for every level (default: [physics]);
                                      # a list ["swim", "default"]: check runs every level
                                      # under each (profiles = [...] too, in a file without
                                      # [profiles.NAME] tables); overrides may set either
    legend = "vglc-smb"               # a built-in legend, or a [legend] table
    scheduler = "tcp://host:8786"     # check --scheduler: a Dask scheduler, or "local"; a
                                      # run-level key, read from --config or the first level's

    [physics]                         # the default profile
    preset = "smb-small-mario"        # optional: start from a built-in profile
    jump_height = 4.0                 # cells; or jump_speed (cells/s), not both
    jump_distance = 6.0               # cells; or run_speed (cells/s), not both
    gravity = 50.0                    # cells/s^2
    agent = "1x1"                     # WxH cells
    factor = 1                        # 1..8
    bottom = "floor"                  # floor | pit
    top = "open"                      # open | solid (sky or a ceiling above the map)
    tile_size = 1                     # PNG pixels per cell
    jump_height_min = 1.0             # cells: the lowest jump (= jump_height: fixed impulse)
    air_control = "steer"             # none | steer | full
    max_fall_speed = "none"           # cells/s, or "none"
    coyote_time = 0.0                 # s a jump may start after walking off a ledge
    run_acceleration = "none"         # cells/s² on the ground ("none": instant top speed)
    climb_speed = 4.0                 # cells/s up and down a ladder (the simulator's clock)
    drop_through = false              # down + jump falls through a one-way platform
    spring_height = 7.0               # cells a spring tile throws the agent up
    wrap = "none"                     # none | horizontal | vertical | both (leave one side,
                                      # enter the opposite one)
    air_jumps = 0                     # jumps in mid-air before landing again (1: double jump)
    air_jump_height = "none"          # cells an air jump rises ("none": the jump height)
    wall_jump = false                 # kick off a wall, away from it, while airborne
    wall_jump_height = "none"         # cells a kick rises ("none": the jump height)
    wall_jump_speed = "none"          # cells/s, the kick's horizontal speed ("none": run speed)
    wall_slide_speed = "none"         # cells/s, the fall along a wall ("none": no slide)

    [profiles.swim]                   # named profiles: [physics], then these keys
    jump_height = 6.0                 # (a profile may have its own preset)

    [legend]                          # a class key replaces that class's characters
    preset = "vglc-smb"               # optional: start from a built-in legend
    solid = ["#", "X"]
    empty = [".", "-", " "]
    one_way = ["="]
    hazard = ["^"]
    ladder = ["|"]
    spawn = "S"                       # a spawn spec: a character, X,Y, a placement
                                      # (leftmost | rightmost | bottom | top | columnN-floor),
                                      # "none", or alternatives: ["M", "column0-floor"]
    goal = "G"                        # a goal spec (paastar_cli/goals.py): a character, X,Y,
                                      # column:X, row:Y, edge:SIDE, rect:X0,Y0,X1,Y1, a
                                      # placement, "A else B", a list (any of them)

    [legend.png]                      # PNG colours; unlisted colours: dark solid, light empty
    solid = ["#000000"]
    spawn = "#00ff00"

    [ldtk]                            # LDtk projects; [godot] and [ogmo] take the same keys
    layer = "Collisions"              # the collision layer; "auto": named collision, else the
                                      # format's fallback (LDtk: the first IntGrid layer)
    values = {2 = "ladder", dirt = "solid"}   # tile value or identifier -> tile class
    spawn = "Player"                  # the entity (Godot: node) that marks the spawn
    goal = "Door"

    [[overrides]]                     # for the levels matching a glob, later ones win
    files = "levels/water/*.txt"      # or a list; relative to this file's folder
    profile = "swim"                  # and/or physics keys, legend, fail-on, goal, spawn, [ldtk] ...

Precedence, lowest first: defaults; ``[physics]`` (after its preset); the selected profile
(``--profile``, else the last matching override's ``profile``, else the top-level
``profile``; a config profile after its preset, or a built-in profile); each matching
override's own keys, in file order; the command line. A value for one of the pairs
``jump_height``/``jump_speed`` and ``jump_distance``/``run_speed`` replaces the other from a
lower layer. ``--legend NAME`` replaces the whole text legend.

An override's ``files`` glob is matched against the level's path relative to the
configuration's folder: ``*`` and ``?`` stay within a folder, ``**`` crosses folders; a
pattern without ``/`` matches the file name in any folder (as ``.gitignore`` does).

Every problem is a :class:`ConfigError` with one line ``FILE: key: message`` naming the file
and the dotted key (``tool.paastar.physics.jump_height`` in ``pyproject.toml``); unknown keys
are errors, never ignored (as yamllint's ``validate_rule_conf``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from .. import presets
from ..body import parse_agent
from ..levels.image import format_rgb, parse_rgb
from ..levels.model import BottomEdge, Tile, TopEdge
from ..physics import (
    AIR_CONTROLS,
    DEFAULT_AIR_CONTROL,
    DEFAULT_GRAVITY,
    DEFAULT_JUMP_DISTANCE,
    DEFAULT_JUMP_HEIGHT,
    DEFAULT_JUMP_HEIGHT_MIN,
)

CONFIG_FILE = "paastar.toml"
PYPROJECT = "pyproject.toml"

# The moves of issue 11 (paastar_cli/search/moves.py), set like the physics keys.
MOVE_KEYS = (
    "climb_speed", "drop_through", "wrap", "spring_height",
    "air_jumps", "air_jump_height", "wall_jump", "wall_jump_height", "wall_jump_speed",
    "wall_slide_speed",
)
MOVE_DEFAULTS: dict[str, Any] = {
    "climb_speed": 4.0,  # cells/s; only the simulator's clock reads it
    "drop_through": False,
    "wrap": "none",
    "spring_height": 7.0,  # cells a spring throws the agent up: twice the default jump
    # Off by default: the paper's character has neither; a level checked with them on
    # accepts routes a character without them cannot take (search/filters/air_jump.py,
    # wall_jump.py). Unset heights and speeds follow the jump (a double jump or a kick as
    # high as the jump, a kick as fast as the run): no game number to copy.
    "air_jumps": 0,
    "air_jump_height": None,  # cells; None: the jump height
    "wall_jump": False,
    "wall_jump_height": None,  # cells; None: the jump height
    "wall_jump_speed": None,  # cells/s; None: the run speed
    "wall_slide_speed": None,  # cells/s; None: a wall does not slow a fall (no slide)
}
BOOLEAN_KEYS = ("drop_through", "wall_jump")  # --X / --no-X on the command line
# Unset (None, "none" in a file) means the fallback named above.
OPTIONAL_MOVE_KEYS = {
    "air_jump_height": "cells",
    "wall_jump_height": "cells",
    "wall_jump_speed": "cells/s",
    "wall_slide_speed": "cells/s",
}

PHYSICS_KEYS = (
    "jump_height",
    "jump_distance",
    "gravity",
    "run_speed",
    "jump_speed",
    "agent",
    "factor",
    "bottom",
    "tile_size",
    # issue 10's mechanics (documented in paastar_cli/physics.py)
    "jump_height_min",
    "air_control",
    "max_fall_speed",
    "coyote_time",
    "run_acceleration",
    "top",
    *MOVE_KEYS,
)
PHYSICS_DEFAULTS: dict[str, Any] = {
    "jump_height": DEFAULT_JUMP_HEIGHT,
    "jump_distance": DEFAULT_JUMP_DISTANCE,
    "gravity": DEFAULT_GRAVITY,
    "run_speed": None,  # derived from jump_distance
    "jump_speed": None,  # derived from jump_height
    "agent": "1x1",
    "factor": 1,
    "bottom": BottomEdge.FLOOR,
    "tile_size": 1,
    # A variable jump by default (nearly every platformer has one): raising jump_height
    # never takes a reachable target away (tests/search/test_monotonic.py).
    "jump_height_min": DEFAULT_JUMP_HEIGHT_MIN,
    "air_control": DEFAULT_AIR_CONTROL,
    "max_fall_speed": None,  # no terminal velocity (the paper's parabola)
    "coyote_time": 0.0,
    "run_acceleration": None,  # instant top speed (the paper's)
    # The rows above a level are sky, as in most platformers (Super Mario Bros. among them);
    # a level that wants a ceiling draws it, or says top = "solid" (the paper's reading).
    "top": TopEdge.OPEN,
    **MOVE_DEFAULTS,
}
# Each replaces the other: the higher layer's wins.
PAIRS = (("jump_height", "jump_speed"), ("jump_distance", "run_speed"))
FLAGS = {key: "--" + key.replace("_", "-") for key in PHYSICS_KEYS}

TILE_CLASSES: dict[str, Tile] = {
    "solid": Tile.SOLID,
    "empty": Tile.EMPTY,
    "one_way": Tile.ONE_WAY,
    "hazard": Tile.HAZARD,
    "ladder": Tile.LADDER,
    "spring": Tile.SPRING,
}
MARKERS = ("spawn", "goal")
# The level editors' tables: how their layers, values and entity names map to paastar's.
EDITOR_FORMATS = ("ldtk", "godot", "ogmo")
EDITOR_KEYS = ("layer", "values", "spawn", "goal")
AUTO_LAYER = "auto"  # the format's own rule: the layer named collision, else its fallback
EDITOR_DEFAULTS: dict[str, Any] = {"layer": AUTO_LAYER, "values": {}, "spawn": "spawn", "goal": "goal"}
TOP_KEYS = (
    "fail_on", "profile", "scheduler", "physics", "profiles", "legend", *EDITOR_FORMATS, "overrides",
    "spawn", "goal",
)
OVERRIDE_KEYS = ("files", "profile", "legend", "fail_on", *EDITOR_FORMATS, "spawn", "goal")
from .names import DEFAULT_LEGEND_NAME, DEFAULT_PROFILE  # noqa: E402,F401 (re-exported)


@dataclass(frozen=True)
class Sourced:
    """A setting and where it came from: ``default``, ``preset:NAME via SOURCE``,
    ``FILE:[table].key``, ``override FILE files="glob"`` or ``command line (--flag)``.
    ``where`` is ``(file, dotted key)`` when it came from a configuration file."""

    value: Any
    source: str
    where: tuple[str, str] | None = None


# Values ----------------------------------------------------------------------------------


def _positive(value: Any, unit: str) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or value <= 0
    ):
        raise ValueError(f"must be a positive number of {unit}, got {value!r}")
    return float(value)


def _whole(value: Any, lo: int, hi: int | None, what: str) -> int:
    if (
        isinstance(value, bool)
        or not isinstance(value, int)
        or value < lo
        or (hi is not None and value > hi)
    ):
        raise ValueError(f"must be {what}, got {value!r}")
    return value


def check_physics_value(key: str, value: Any) -> Any:
    """The value of physics key ``key`` (canonical spelling), normalised; ``ValueError``
    with a message that does not repeat the key otherwise.

    >>> check_physics_value("jump_height", 4)
    4.0
    >>> check_physics_value("jump_height", "x")
    Traceback (most recent call last):
    ...
    ValueError: must be a positive number of cells, got 'x'
    """
    if key in ("jump_height", "jump_distance"):
        return _positive(value, "cells")
    if key == "gravity":
        return _positive(value, "cells/s²")
    if key in ("run_speed", "jump_speed"):
        return _positive(value, "cells/s")
    if key == "agent":
        try:
            if not isinstance(value, str):
                raise ValueError
            w, h = parse_agent(value)
        except ValueError:
            raise ValueError(
                f'must be WxH in whole cells (for example "1x2"), got {value!r}'
            ) from None
        return f"{w}x{h}"
    if key == "factor":
        return _whole(value, 1, 8, "a whole number from 1 to 8")
    if key == "tile_size":
        return _whole(value, 1, None, "a whole number of pixels, at least 1")
    if key == "bottom":
        if value not in BottomEdge.ALL:
            raise ValueError(f"must be one of {', '.join(BottomEdge.ALL)}, got {value!r}")
        return value
    if key == "top":
        if value not in TopEdge.ALL:
            raise ValueError(f"must be one of {', '.join(TopEdge.ALL)}, got {value!r}")
        return value
    if key == "jump_height_min":
        return _positive(value, "cells")
    if key == "air_control":
        if value not in AIR_CONTROLS:
            raise ValueError(f"must be one of {', '.join(AIR_CONTROLS)}, got {value!r}")
        return value
    if key == "max_fall_speed":
        if value is None or value == "none":
            return None
        return _positive(value, "cells/s")
    if key == "run_acceleration":
        if value is None or value == "none":
            return None
        return _positive(value, "cells/s²")
    if key == "coyote_time":
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or value < 0
        ):
            raise ValueError(f"must be a number of seconds >= 0, got {value!r}")
        from ..physics import MAX_COYOTE_TIME

        if value > MAX_COYOTE_TIME:
            raise ValueError(f"must be at most {MAX_COYOTE_TIME:g} seconds, got {value!r}")
        return float(value)
    if key == "climb_speed":
        return _positive(value, "cells/s")
    if key == "spring_height":
        return _positive(value, "cells")
    if key == "air_jumps":
        from ..search.filters.air_jump import MAX_AIR_JUMPS

        return _whole(value, 0, MAX_AIR_JUMPS, f"a whole number from 0 to {MAX_AIR_JUMPS}")
    if key in OPTIONAL_MOVE_KEYS:
        if value is None or value == "none":
            return None
        return _positive(value, OPTIONAL_MOVE_KEYS[key])
    if key in BOOLEAN_KEYS:
        if not isinstance(value, bool):
            raise ValueError(f"must be true or false, got {value!r}")
        return value
    if key == "wrap":
        from ..search.filters.wrap import WRAPS

        if value not in WRAPS:
            raise ValueError(f"must be one of {', '.join(WRAPS)}, got {value!r}")
        return value
    raise KeyError(key)


def check_spec(value: Any, role: str) -> Any:
    """A goal or spawn spec (:mod:`paastar_cli.goals`) as written: a string, or a list of
    strings (kept as a tuple); ``ValueError`` with the parser's message otherwise.

    >>> check_spec(["M", "column0-floor"], "spawn")
    ('M', 'column0-floor')
    >>> check_spec("edge:up", "goal")
    Traceback (most recent call last):
    ...
    ValueError: goal 'edge:up': the side must be one of left, right, top, bottom
    """
    from ..goals import GoalError, parse_spec

    if not isinstance(value, (str, list, tuple)):
        raise ValueError(f"must be a {role} spec (a string or a list of strings), got {value!r}")
    try:
        parse_spec(list(value) if isinstance(value, tuple) else value, role)
    except GoalError as exc:
        raise ValueError(str(exc)) from None
    return value if isinstance(value, str) else tuple(value)


def check_editor_value(key: str, value: Any) -> Any:
    """The value of an editor table's key (``layer``, ``values``, ``spawn``, ``goal``),
    normalised; ``ValueError`` with a message that does not repeat the key otherwise.

    >>> check_editor_value("values", {"2": "ladder", "Dirt": "solid"})
    {'2': 'ladder', 'Dirt': 'solid'}
    >>> check_editor_value("values", {"2": "lava"})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: '2': unknown tile class 'lava' (classes: empty, solid, one_way, hazard, ...)
    """
    from ..errors import LevelError
    from ..levels.editor import class_names, resolve_class

    if key in ("layer", "spawn", "goal"):
        if not isinstance(value, str) or not value.strip():
            raise ValueError(f"must be a name (a non-empty string), got {value!r}")
        return value
    if key == "values":
        if not isinstance(value, dict):
            raise ValueError(
                'must be a table of value or identifier -> tile class, for example '
                f'{{2 = "ladder", dirt = "solid"}}; got {value!r}'
            )
        for k, v in value.items():
            if not isinstance(v, str):
                raise ValueError(f"{k!r}: must be a tile class ({', '.join(class_names())}), got {v!r}")
            try:
                resolve_class(v)
            except LevelError as exc:  # reworded for the configuration
                raise ValueError(f"{k!r}: {str(exc).split(': ', 1)[-1]}") from None
        return dict(value)
    raise KeyError(key)


def parse_fail_on(values: str | Iterable[str]) -> tuple[str, ...]:
    """``--fail-on`` categories from a list and/or comma-separated strings; ``ValueError``
    naming the bad one.

    >>> parse_fail_on(["goal,softlock"]), parse_fail_on("unreachable")
    (('goal', 'softlock'), ('unreachable',))
    """
    from ..analysis.rules import FAIL_ON_CHOICES

    if isinstance(values, str):
        values = [values]
    out: list[str] = []
    for v in values:
        if not isinstance(v, str):
            raise ValueError(f"takes {', '.join(FAIL_ON_CHOICES)}; got {v!r}")
        for part in v.split(","):
            part = part.strip()
            if part not in FAIL_ON_CHOICES:
                raise ValueError(f"takes {', '.join(FAIL_ON_CHOICES)}; got {part!r}")
            if part not in out:
                out.append(part)
    if not out:
        raise ValueError(f"takes {', '.join(FAIL_ON_CHOICES)}; got none")
    if "none" in out and len(out) > 1:
        raise ValueError("none cannot be combined with other categories")
    return tuple(out)


def _marker(value: Any, colour: bool, role: str = "goal") -> Any:
    """A marker setting: a character (or a colour), ``"none"`` or a placement; in a text
    legend also any spawn or goal spec (:func:`check_spec`: ``["M", "column0-floor"]``)."""
    if isinstance(value, str) and (value == presets.NO_MARKER or value in presets.PLACEMENTS):
        return value
    choices = f'"{presets.NO_MARKER}", or one of {", ".join(presets.PLACEMENTS)}'
    if colour:
        try:
            return parse_rgb(value)
        except ValueError:
            raise ValueError(f'must be a colour like "#00ff00", {choices}; got {value!r}') from None
    if isinstance(value, str) and len(value) == 1 and value not in "\r\n":
        return value
    if isinstance(value, (str, list)) and value:
        return check_spec(value, role)
    raise ValueError(f"must be one character, {choices}, or a {role} spec; got {value!r}")


def _members(value: Any, colour: bool) -> tuple[Any, ...]:
    """A tile class's characters (or colours): a list."""
    what = 'a list of colours like "#000000"' if colour else "a list of single characters"
    if not isinstance(value, list):
        raise ValueError(f"must be {what}, got {value!r}")
    out: list[Any] = []
    for item in value:
        if colour:
            try:
                item = parse_rgb(item)
            except ValueError:
                raise ValueError(f"must be {what}, got {item!r}") from None
        elif not (isinstance(item, str) and len(item) == 1 and item not in "\r\n"):
            raise ValueError(f"must be {what}, got {item!r}")
        if item not in out:
            out.append(item)
    return tuple(out)


def show(value: Any) -> str:
    """A setting as it is written in a configuration file (TOML), colours as ``#rrggbb``.

    >>> show(4.0), show("1x1"), show(("#", "X")), show((0, 255, 0)), show(None)
    ('4.0', '"1x1"', '["#", "X"]', '"#00ff00"', 'unset')
    >>> show({"2": "ladder", "Dirt Wall": "solid"})
    '{2 = "ladder", "Dirt Wall" = "solid"}'
    """
    if value is None:
        return "unset"
    if isinstance(value, dict):  # an inline table: {2 = "ladder", dirt = "solid"}
        def key(k: str) -> str:
            return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else show(k)

        return "{" + ", ".join(f"{key(str(k))} = {show(v)}" for k, v in value.items()) + "}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if (
        isinstance(value, tuple)
        and len(value) == 3
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        return f'"{format_rgb(value)}"'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(show(v) for v in value) + "]"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(value)


def plain(value: Any) -> Any:
    """A setting as JSON: colours as ``#rrggbb``, tuples as lists."""
    if (
        isinstance(value, tuple)
        and len(value) == 3
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        return format_rgb(value)
    if isinstance(value, (tuple, list)):
        return [plain(v) for v in value]
    return value
