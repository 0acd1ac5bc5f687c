"""Configuration: discovery, validation, and the merge of every source into one
:class:`Settings` per level, each value recording where it came from.

Discovery (as yamllint's ``find_project_config_filepath``): from each level file's folder up
to the filesystem root, the first folder holding ``paastar.toml``, or a ``pyproject.toml``
with a ``[tool.paastar]`` table, gives the configuration; ``paastar.toml`` wins when a folder
has both. Only the nearest file counts — files are not merged up the tree. ``--config FILE``
names the file for every level instead, ``--no-config`` uses none.

The schema (in ``pyproject.toml`` the same under ``[tool.paastar]``). Keys are the command
line's flag names; ``jump_height`` and ``jump-height`` are the same key::

    fail-on = ["goal", "softlock"]    # or "goal,softlock"
    profile = "swim"                  # the profile for every level (default: [physics])
    legend = "vglc-smb"               # a built-in legend, or a [legend] table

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

    [profiles.swim]                   # named profiles: [physics], then these keys
    jump_height = 6.0                 # (a profile may have its own preset)

    [legend]                          # a class key replaces that class's characters
    preset = "vglc-smb"               # optional: start from a built-in legend
    solid = ["#", "X"]
    empty = [".", "-", " "]
    one_way = ["="]
    hazard = ["^"]
    spawn = "S"                       # a character, "none", or leftmost | rightmost | bottom | top
    goal = "G"

    [legend.png]                      # PNG colours; unlisted colours: dark solid, light empty
    solid = ["#000000"]
    spawn = "#00ff00"

    [[overrides]]                     # for the levels matching a glob, later ones win
    files = "levels/water/*.txt"      # or a list; relative to this file's folder
    profile = "swim"                  # and/or physics keys, legend, fail-on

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
import os
import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import presets
from .body import parse_agent
from .errors import ConfigError, PaastarError, UsageError  # noqa: F401 (ConfigError re-exported)
from .levels.image import PngLegend, format_rgb, parse_rgb
from .levels.model import BottomEdge, Tile
from .levels.text import DEFAULT_LEGEND, TextLegend
from .physics import (
    DEFAULT_GRAVITY,
    DEFAULT_JUMP_DISTANCE,
    DEFAULT_JUMP_HEIGHT,
    DEFAULT_JUMP_HEIGHT_MIN,
    PhysicsProfile,
    resolve_profile,
)
from .physics import AIR_CONTROLS, DEFAULT_AIR_CONTROL
from .levels.model import TopEdge

CONFIG_FILE = "paastar.toml"
PYPROJECT = "pyproject.toml"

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
    "top",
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
    # The rows above a level are sky, as in most platformers (Super Mario Bros. among them);
    # a level that wants a ceiling draws it, or says top = "solid" (the paper's reading).
    "top": TopEdge.OPEN,
}
# Each replaces the other: the higher layer's wins.
PAIRS = (("jump_height", "jump_speed"), ("jump_distance", "run_speed"))
FLAGS = {key: "--" + key.replace("_", "-") for key in PHYSICS_KEYS}

TILE_CLASSES: dict[str, Tile] = {
    "solid": Tile.SOLID,
    "empty": Tile.EMPTY,
    "one_way": Tile.ONE_WAY,
    "hazard": Tile.HAZARD,
}
MARKERS = ("spawn", "goal")
TOP_KEYS = ("fail_on", "profile", "physics", "profiles", "legend", "overrides")
OVERRIDE_KEYS = ("files", "profile", "legend", "fail_on")
DEFAULT_PROFILE = "default"  # the name of the [physics] table as a profile
DEFAULT_LEGEND_NAME = "default"  # the built-in default legend, as a legend name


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
    if key == "coyote_time":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            raise ValueError(f"must be a number of seconds >= 0, got {value!r}")
        return float(value)
    raise KeyError(key)


def parse_fail_on(values: str | Iterable[str]) -> tuple[str, ...]:
    """``--fail-on`` categories from a list and/or comma-separated strings; ``ValueError``
    naming the bad one.

    >>> parse_fail_on(["goal,softlock"]), parse_fail_on("unreachable")
    (('goal', 'softlock'), ('unreachable',))
    """
    from .analysis.rules import FAIL_ON_CHOICES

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


def _marker(value: Any, colour: bool) -> Any:
    """A marker setting: a character (or a colour), ``"none"`` or a placement."""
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
    raise ValueError(f"must be one character, {choices}; got {value!r}")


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
    """
    if value is None:
        return "unset"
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


# Globs ------------------------------------------------------------------------------------


def glob_regex(pattern: str) -> re.Pattern[str]:
    """A ``files`` glob as a regular expression over ``/``-separated relative paths.

    >>> one = glob_regex("levels/*.txt")
    >>> bool(one.match("levels/a.txt")), bool(one.match("levels/w/a.txt"))
    (True, False)
    >>> bool(glob_regex("levels/**/*.txt").match("levels/a.txt"))
    True
    >>> bool(glob_regex("**/w/*").match("x/y/w/a.png"))
    True
    """
    out: list[str] = []
    i = 0
    while i < len(pattern):
        c = pattern[i]
        if pattern.startswith("**/", i):
            out.append("(?:.*/)?")
            i += 3
            continue
        if pattern.startswith("**", i):
            out.append(".*")
            i += 2
            continue
        if c == "*":
            out.append("[^/]*")
        elif c == "?":
            out.append("[^/]")
        elif c == "[" and "]" in pattern[i + 2 :]:
            j = pattern.index("]", i + 2)
            body = pattern[i + 1 : j]
            if body.startswith("!"):
                body = "^" + body[1:]
            out.append("[" + body.replace("\\", "\\\\") + "]")
            i = j + 1
            continue
        else:
            out.append(re.escape(c))
        i += 1
    return re.compile("".join(out) + r"\Z")


# The validated file -------------------------------------------------------------------------


@dataclass(frozen=True)
class PhysicsTable:
    values: Mapping[str, Sourced] = field(default_factory=dict)
    preset: Sourced | None = None


@dataclass(frozen=True)
class LegendTable:
    preset: Sourced | None = None
    text: Mapping[str, Sourced] = field(default_factory=dict)  # class -> chars; marker -> str
    png: Mapping[str, Sourced] = field(
        default_factory=dict
    )  # class -> colours; marker -> rgb | str


@dataclass(frozen=True)
class Override:
    patterns: tuple[str, ...]
    label: str  # its source text: override FILE files="glob"
    profile: Sourced | None = None
    fail_on: Sourced | None = None
    physics: Mapping[str, Sourced] = field(default_factory=dict)
    legend: LegendTable | None = None

    def matches(self, relative: str | None, name: str) -> bool:
        for p in self.patterns:
            if "/" in p:
                if relative is not None and glob_regex(p).match(relative):
                    return True
            elif glob_regex(p).match(name):
                return True
        return False


@dataclass(frozen=True)
class ConfigFile:
    path: Path  # absolute
    display: str  # as messages show it
    prefix: str  # "" for paastar.toml, "tool.paastar" for pyproject.toml
    fail_on: Sourced | None = None
    profile: Sourced | None = None
    physics: PhysicsTable = field(default_factory=PhysicsTable)
    profiles: Mapping[str, PhysicsTable] = field(default_factory=dict)
    legend: LegendTable | None = None
    overrides: tuple[Override, ...] = ()

    @property
    def folder(self) -> Path:
        return self.path.parent


class _Reader:
    """Validates one file's table, building messages and sources."""

    def __init__(self, path: Path, display: str, prefix: str) -> None:
        self.path, self.display, self.prefix = path, display, prefix

    def key(self, *parts: str) -> str:
        return ".".join(p for p in (self.prefix, *parts) if p)

    def table_name(self, table: str) -> str:
        return self.key(table)

    def source(self, table: str, key: str) -> str:
        name = self.table_name(table)
        return f"{self.display}:[{name}].{key}" if name else f"{self.display}:{key}"

    def error(self, keypath: str, message: str) -> ConfigError:
        return ConfigError(f"{self.display}: {keypath}: {message}")

    def entries(self, table: Any, path: str) -> dict[str, tuple[str, Any]]:
        """``canonical key -> (key as written, value)``; both spellings of one key is an error."""
        if not isinstance(table, dict):
            raise self.error(self.key(path) or "(top level)", f"must be a table, got {table!r}")
        out: dict[str, tuple[str, Any]] = {}
        for k, v in table.items():
            c = k.replace("-", "_")
            if c in out:
                raise self.error(self.key(path, k), f"given twice, as {out[c][0]!r} and {k!r}")
            out[c] = (k, v)
        return out

    def unknown(self, path: str, written: str, known: Iterable[str], hint: str = "") -> ConfigError:
        names = ", ".join(k.replace("_", "-") if k == "fail_on" else k for k in known)
        return self.error(self.key(path, written), f"unknown key (known: {names}){hint}")

    def sourced(self, value: Any, table: str, written: str, source: str | None = None) -> Sourced:
        return Sourced(
            value, source or self.source(table, written), (self.display, self.key(table, written))
        )

    # Tables ------------------------------------------------------------------------------

    def read(self, data: dict[str, Any]) -> ConfigFile:
        top = self.entries(data, "")
        kw: dict[str, Any] = {}
        for c, (k, v) in top.items():
            if c == "fail_on":
                kw["fail_on"] = self.sourced(self.fail_on(v, self.key(k)), "", k)
            elif c == "profile":
                kw["profile"] = self.sourced(self.profile_name(v, self.key(k), top), "", k)
            elif c == "physics":
                kw["physics"] = self.physics_table(v, k)
            elif c == "profiles":
                kw["profiles"] = self.profiles(v, k)
            elif c == "legend":
                kw["legend"] = self.legend(v, k)
            elif c == "overrides":
                kw["overrides"] = self.overrides(v, k, top)
            else:
                hint = " — physics settings go in [physics]" if c in PHYSICS_KEYS else ""
                raise self.unknown("", k, TOP_KEYS, hint)
        return ConfigFile(path=self.path, display=self.display, prefix=self.prefix, **kw)

    def fail_on(self, value: Any, keypath: str) -> tuple[str, ...]:
        try:
            if not isinstance(value, (str, list)):
                raise ValueError(f"must be a list of categories, got {value!r}")
            return parse_fail_on(value)
        except ValueError as exc:
            raise self.error(keypath, str(exc)) from None

    def profile_name(self, value: Any, keypath: str, top: dict[str, tuple[str, Any]]) -> str:
        known = [DEFAULT_PROFILE]
        if "profiles" in top and isinstance(top["profiles"][1], dict):
            known += list(top["profiles"][1])
        known += [p for p in presets.PROFILES if p not in known]
        if not isinstance(value, str) or value not in known:
            raise self.error(keypath, f"unknown profile {value!r} (known: {', '.join(known)})")
        return value

    def physics_values(
        self, entries: Mapping[str, tuple[str, Any]], table: str, source: str | None = None
    ) -> dict[str, Sourced]:
        values: dict[str, Sourced] = {}
        for c, (k, v) in entries.items():
            try:
                values[c] = self.sourced(check_physics_value(c, v), table, k, source)
            except ValueError as exc:
                raise self.error(self.key(table, k), str(exc)) from None
        for a, b in PAIRS:
            if a in values and b in values:
                raise self.error(
                    self.key(table, entries[b][0]),
                    f"give {entries[a][0]} or {entries[b][0]}, not both ({b} replaces {a})",
                )
        return values

    def physics_table(self, value: Any, table: str) -> PhysicsTable:
        entries = self.entries(value, table)
        preset = None
        if "preset" in entries:
            k, v = entries.pop("preset")
            if not isinstance(v, str) or v not in presets.PROFILES:
                raise self.error(
                    self.key(table, k),
                    f"unknown built-in profile {v!r} (built-in: {', '.join(presets.PROFILES)})",
                )
            preset = self.sourced(v, table, k)
        for c, (k, _) in entries.items():
            if c not in PHYSICS_KEYS:
                raise self.unknown(table, k, ("preset", *PHYSICS_KEYS))
        return PhysicsTable(self.physics_values(entries, table), preset)

    def profiles(self, value: Any, table: str) -> dict[str, PhysicsTable]:
        if not isinstance(value, dict):
            raise self.error(
                self.key(table),
                f"must be a table of profiles ([{self.key(table)}.NAME]), got {value!r}",
            )
        out: dict[str, PhysicsTable] = {}
        for name, body in value.items():
            if name == DEFAULT_PROFILE:
                raise self.error(
                    self.key(table, name),
                    f"'{DEFAULT_PROFILE}' names the [physics] table; choose another name",
                )
            if not isinstance(body, dict):
                raise self.error(
                    self.key(table, name), f"must be a table of physics settings, got {body!r}"
                )
            out[name] = self.physics_table(body, f"{table}.{name}")
        return out

    def legend(self, value: Any, table: str, source: str | None = None) -> LegendTable:
        if isinstance(value, str):
            return LegendTable(preset=self.legend_preset(value, table, "", source))
        entries = self.entries(value, table)
        preset = None
        png: dict[str, Sourced] = {}
        for c, (k, v) in entries.items():
            if c == "preset":
                preset = self.legend_preset(v, table, k, source)
            elif c == "png":
                png = self.legend_classes(
                    self.entries(v, f"{table}.{k}"), f"{table}.{k}", colour=True, source=source
                )
        rest = {c: e for c, e in entries.items() if c not in ("preset", "png")}
        text = self.legend_classes(rest, table, colour=False, source=source)
        return LegendTable(preset, text, png)

    def legend_preset(self, value: Any, table: str, written: str, source: str | None) -> Sourced:
        keypath = self.key(table, written) if written else self.key(table)
        if not isinstance(value, str) or (
            value not in presets.LEGENDS and value != DEFAULT_LEGEND_NAME
        ):
            raise self.error(
                keypath,
                f"unknown built-in legend {value!r} (built-in: {', '.join(legend_names())})",
            )
        return Sourced(
            value,
            source or (self.source(table, written) if written else self.source("", table)),
            (self.display, keypath),
        )

    def legend_classes(
        self, entries: Mapping[str, tuple[str, Any]], table: str, colour: bool, source: str | None
    ) -> dict[str, Sourced]:
        out: dict[str, Sourced] = {}
        owner: dict[Any, str] = {}  # member -> the class key that has it
        known = (*TILE_CLASSES, *MARKERS) if colour else ("preset", *TILE_CLASSES, *MARKERS, "png")

        def name(m: Any) -> str:
            return format_rgb(m) if colour else repr(m)

        for c, (k, v) in entries.items():
            if c not in TILE_CLASSES and c not in MARKERS:
                raise self.unknown(table, k, known)
            try:
                value = _members(v, colour) if c in TILE_CLASSES else _marker(v, colour)
            except ValueError as exc:
                raise self.error(self.key(table, k), str(exc)) from None
            if c in TILE_CLASSES:
                for m in value:
                    if m in owner:
                        raise self.error(
                            self.key(table, k), f"{name(m)} is also in {self.key(table, owner[m])}"
                        )
                    owner[m] = k
            out[c] = self.sourced(value, table, k, source)
        for c in MARKERS:
            if c in out and out[c].value in owner:
                m = out[c].value
                raise self.error(
                    self.key(table, entries[c][0]),
                    f"{name(m)} is also a tile in {self.key(table, owner[m])}",
                )
        if "spawn" in out and "goal" in out and out["spawn"].value == out["goal"].value:
            v = out["spawn"].value
            if v not in presets.PLACEMENTS and v != presets.NO_MARKER:
                raise self.error(
                    self.key(table, entries["goal"][0]), f"{name(v)} is also the spawn marker"
                )
        return out

    def overrides(
        self, value: Any, table: str, top: dict[str, tuple[str, Any]]
    ) -> tuple[Override, ...]:
        if not isinstance(value, list):
            raise self.error(
                self.key(table),
                f"must be an array of tables ([[{self.key(table)}]]), got {value!r}",
            )
        out: list[Override] = []
        for i, body in enumerate(value, start=1):
            path = f"{table}[{i}]"
            entries = self.entries(body, path)
            if "files" not in entries:
                raise self.error(self.key(path), 'needs files = "GLOB" (or a list of globs)')
            k, files = entries.pop("files")
            if isinstance(files, str):
                files = [files]
            if not (
                isinstance(files, list)
                and files
                and all(isinstance(f, str) and f.strip() for f in files)
            ):
                raise self.error(
                    self.key(path, k), f"must be a glob or a list of globs, got {files!r}"
                )
            patterns = []
            for f in files:
                f = f.strip().replace("\\", "/")
                while f.startswith("./"):
                    f = f[2:]
                if f.startswith("/") or re.match(r"^[A-Za-z]:", f):
                    raise self.error(
                        self.key(path, k),
                        f"globs are relative to the configuration's folder, got {f!r}",
                    )
                patterns.append(f)
            shown = show(patterns[0]) if len(patterns) == 1 else show(tuple(patterns))
            label = f"override {self.display} files={shown}"
            kw: dict[str, Any] = {}
            physics: dict[str, tuple[str, Any]] = {}
            for c, (k, v) in entries.items():
                if c == "profile":
                    kw["profile"] = self.sourced(
                        self.profile_name(v, self.key(path, k), top), path, k, label
                    )
                elif c == "fail_on":
                    kw["fail_on"] = self.sourced(self.fail_on(v, self.key(path, k)), path, k, label)
                elif c == "legend":
                    kw["legend"] = self.legend(v, f"{path}.{k}", source=label)
                elif c in PHYSICS_KEYS:
                    physics[c] = (k, v)
                else:
                    raise self.unknown(path, k, ("files", *OVERRIDE_KEYS[1:], *PHYSICS_KEYS))
            out.append(
                Override(
                    tuple(patterns), label, physics=self.physics_values(physics, path, label), **kw
                )
            )
        return tuple(out)


def _display(path: Path, cwd: Path | None = None) -> str:
    """``path`` relative to the working folder when it is inside it, else absolute."""
    cwd = Path(os.path.abspath(cwd or Path.cwd()))
    for base in (cwd, cwd.resolve()):
        try:
            return path.relative_to(base).as_posix()
        except ValueError:
            pass
    return str(path)


def _parse_toml(path: Path, display: str) -> dict[str, Any]:
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(f"{display}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{display}: is a directory, not a configuration file") from None
    except OSError as exc:
        raise ConfigError(f"{display}: cannot read ({exc.strerror or exc})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{display}: not UTF-8 text") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = " ".join(str(exc).split())
        m = re.match(r"^(.*) \(at line (\d+), column (\d+)\)$", msg)
        if m:
            raise ConfigError(
                f"{display}:{m.group(2)}:{m.group(3)}: invalid TOML: {m.group(1)}"
            ) from None
        raise ConfigError(f"{display}: invalid TOML: {msg}") from None


def load_config(path: str | Path, cwd: Path | None = None) -> ConfigFile | None:
    """Read and validate one configuration file: ``paastar.toml`` (any other name is read
    the same way) or ``pyproject.toml``, whose ``[tool.paastar]`` it reads — ``None`` when a
    ``pyproject.toml`` has none."""
    path = Path(os.path.abspath(path))
    display = _display(path, cwd)
    data = _parse_toml(path, display)
    if path.name == PYPROJECT:
        tool = data.get("tool")
        if not isinstance(tool, dict) or "paastar" not in tool:
            return None
        data = tool["paastar"]
        if not isinstance(data, dict):
            raise ConfigError(f"{display}: tool.paastar: must be a table, got {data!r}")
        return _Reader(path, display, "tool.paastar").read(data)
    return _Reader(path, display, "").read(data)


def find_config(
    start: str | Path, cwd: Path | None = None, cache: dict[Path, ConfigFile | None] | None = None
) -> ConfigFile | None:
    """The nearest configuration for a level at ``start`` (a file or a folder): walking up
    from its folder, the first ``paastar.toml``, or ``pyproject.toml`` with
    ``[tool.paastar]``."""
    start = Path(os.path.abspath(start))
    folder = start if start.is_dir() else start.parent
    seen: list[Path] = []
    found: ConfigFile | None = None
    for d in (folder, *folder.parents):
        if cache is not None and d in cache:
            found = cache[d]
            break
        seen.append(d)
        if (d / CONFIG_FILE).is_file():
            found = load_config(d / CONFIG_FILE, cwd)
            break
        if (d / PYPROJECT).is_file():
            found = load_config(d / PYPROJECT, cwd)
            if found is not None:
                break
    if cache is not None:
        for d in seen:
            cache[d] = found
    return found


# Merging ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CommandLine:
    """What the command line gave: only flags that were given (``None`` = not given)."""

    physics: Mapping[str, Any] = field(default_factory=dict)  # canonical key -> value
    profile: str | None = None
    legend: str | None = None
    fail_on: tuple[str, ...] | None = None

    @classmethod
    def from_flags(
        cls,
        *,
        profile: str | None = None,
        legend: str | None = None,
        fail_on: tuple[str, ...] | None = None,
        **physics: Any,
    ) -> CommandLine:
        unknown = set(physics) - set(PHYSICS_KEYS)
        if unknown:
            raise TypeError(f"not physics keys: {', '.join(sorted(unknown))}")
        return cls({k: v for k, v in physics.items() if v is not None}, profile, legend, fail_on)


class _Physics:
    def __init__(self) -> None:
        self.values = {k: Sourced(v, "default") for k, v in PHYSICS_DEFAULTS.items()}

    def apply(self, values: Mapping[str, Sourced]) -> None:
        for key, s in values.items():
            for a, b in PAIRS:
                other = b if key == a else a if key == b else None
                if other is not None and self.values[other].value is not None:
                    self.values[other] = Sourced(None, f"replaced by {key} from {s.source}")
            self.values[key] = s

    def preset(self, name: str, selected_by: Sourced) -> None:
        source = f"preset:{name} via {selected_by.source}"
        self.apply({k: Sourced(v, source) for k, v in presets.profile(name).values.items()})


class _Legend:
    """The legend being merged: text classes and markers, PNG classes and markers."""

    def __init__(self) -> None:
        classes: dict[str, list[str]] = {c: [] for c in TILE_CLASSES}
        by_tile = {t: c for c, t in TILE_CLASSES.items()}
        for ch, tile in DEFAULT_LEGEND.tiles.items():
            classes[by_tile[Tile(tile)]].append(ch)
        self.name = Sourced("default", "default")
        self.text: dict[str, Sourced] = {
            c: Sourced(tuple(v), "default") for c, v in classes.items()
        }
        self.text["spawn"] = Sourced(DEFAULT_LEGEND.spawn, "default")
        self.text["goal"] = Sourced(DEFAULT_LEGEND.goal, "default")
        self.png: dict[str, Sourced] = {c: Sourced((), "default") for c in TILE_CLASSES}
        self.png["spawn"] = Sourced(PngLegend().spawn, "default")
        self.png["goal"] = Sourced(PngLegend().goal, "default")
        self.order: dict[tuple[str, str], int] = {}
        self._n = 0

    def preset(self, name: str, source: str, where: tuple[str, str] | None) -> None:
        if name == DEFAULT_LEGEND_NAME:
            fresh = _Legend()
            for c in (*TILE_CLASSES, *MARKERS):
                self._set(
                    self.text, "text", c, Sourced(fresh.text[c].value, f"default via {source}")
                )
            self.name = Sourced(name, source, where)
            return
        p = presets.legend(name)
        src = f"preset:{name} via {source}"
        self.name = Sourced(name, source, where)
        for c in TILE_CLASSES:
            self._set(self.text, "text", c, Sourced(tuple(p.classes.get(c, ())), src))
        self._set(self.text, "text", "spawn", Sourced(p.spawn, src))
        self._set(self.text, "text", "goal", Sourced(p.goal, src))

    def table(self, t: LegendTable) -> None:
        if t.preset is not None:
            self.preset(t.preset.value, t.preset.source, t.preset.where)
        for part, values, store in (("text", t.text, self.text), ("png", t.png, self.png)):
            for c, s in values.items():
                if c in TILE_CLASSES:
                    moved = set(s.value)
                    for other in TILE_CLASSES:
                        old = store[other]
                        if other != c and moved & set(old.value):
                            kept = tuple(m for m in old.value if m not in moved)
                            store[other] = Sourced(kept, old.source, old.where)
                self._set(store, part, c, s)

    def _set(self, store: dict[str, Sourced], part: str, key: str, s: Sourced) -> None:
        self._n += 1
        self.order[(part, key)] = self._n
        store[key] = s

    def check(self) -> None:
        """A marker that is also a tile, or spawn and goal alike, is an error; it names the
        setting made later (the one from a file, when the other is a default or a preset)."""
        for part, store, label in (("text", self.text, "legend"), ("png", self.png, "legend.png")):
            colour = part == "png"
            for marker in MARKERS:
                m = store[marker].value
                if m in presets.PLACEMENTS or m == presets.NO_MARKER:
                    continue
                clashes = [c for c in TILE_CLASSES if m in store[c].value]
                if marker == "goal" and store["spawn"].value == m:
                    clashes.append("spawn")
                for c in clashes:
                    mine, theirs = store[marker], store[c]
                    order = self.order.get
                    blame_marker = order((part, marker), 0) >= order((part, c), 0)
                    if theirs.where is None:
                        blame_marker = True
                    elif mine.where is None:
                        blame_marker = False
                    culprit, other = (mine, theirs) if blame_marker else (theirs, mine)
                    what = "the spawn marker" if c == "spawn" else f"a {c.replace('_', '-')} tile"
                    shown = format_rgb(m) if colour else repr(m)
                    msg = (
                        f"{shown} is both the {marker} marker and {what} "
                        f"(the other from {other.source})"
                    )
                    if culprit.where is None:
                        raise ConfigError(f"{label}: {msg}")
                    raise ConfigError(f"{culprit.where[0]}: {culprit.where[1]}: {msg}")


@dataclass(frozen=True)
class Settings:
    """Everything a command needs for one level, each value with its source. Keys:
    ``profile``, ``physics.<key>``, ``legend``, ``legend.<class|marker>``,
    ``legend.png.<class|marker>``, ``fail-on``."""

    level: str
    config: str | None  # the configuration file, as displayed
    values: Mapping[str, Sourced]

    def __getitem__(self, key: str) -> Any:
        return self.values[key].value

    def physics_value(self, key: str) -> Any:
        return self.values[f"physics.{key}"].value

    @property
    def physics(self) -> PhysicsProfile:
        """The physics profile the ``physics.*`` values give (``settings["profile"]`` is the
        name of the profile they came from)."""
        v = self.physics_value
        return resolve_profile(
            v("jump_height"), v("jump_distance"), v("gravity"), v("run_speed"), v("jump_speed"),
            jump_height_min=v("jump_height_min"),
            air_control=v("air_control"),
            max_fall_speed=v("max_fall_speed"),
            coyote_time=v("coyote_time"),
        )

    @property
    def top(self) -> str:
        return str(self.physics_value("top"))

    @property
    def agent(self) -> tuple[int, int]:
        return parse_agent(self.physics_value("agent"))

    @property
    def factor(self) -> int:
        return int(self.physics_value("factor"))

    @property
    def bottom(self) -> str:
        return str(self.physics_value("bottom"))

    @property
    def tile_size(self) -> int:
        return int(self.physics_value("tile_size"))

    @property
    def fail_on(self) -> tuple[str, ...]:
        return tuple(self["fail-on"])

    def text_legend(self) -> TextLegend:
        tiles = {ch: TILE_CLASSES[c] for c in TILE_CLASSES for ch in self[f"legend.{c}"]}
        return MarkerLegend(
            tiles=tiles, spawn=_char(self["legend.spawn"]), goal=_char(self["legend.goal"])
        )

    def png_legend(self) -> PngLegend:
        tiles = {rgb: TILE_CLASSES[c] for c in TILE_CLASSES for rgb in self[f"legend.png.{c}"]}
        return PngLegend(
            tiles=tiles,
            spawn=_colour(self["legend.png.spawn"]),
            goal=_colour(self["legend.png.goal"]),
        )

    def placements(self, png: bool) -> tuple[str | None, str | None]:
        """The spawn and goal placements (``leftmost``, ...) the legend asks for, else ``None``."""
        prefix = "legend.png." if png else "legend."
        return tuple(  # type: ignore[return-value]
            v if v in presets.PLACEMENTS else None
            for v in (self[prefix + "spawn"], self[prefix + "goal"])
        )


def legend_names() -> list[str]:
    """The legend names ``legend =`` and ``--legend`` take: ``default`` and the presets."""
    return [DEFAULT_LEGEND_NAME, *presets.LEGENDS]


def _char(marker: str) -> str:
    return marker if len(marker) == 1 else ""  # "" never matches a character: no marker


def _colour(marker: Any) -> tuple[int, int, int] | None:
    return marker if isinstance(marker, tuple) else None


@dataclass(frozen=True)
class MarkerLegend(TextLegend):
    """A text legend whose spawn or goal may be absent (``""``: placed, or none)."""

    def describe(self) -> str:
        text = super().describe()
        for marker, name in ((self.spawn, "spawn"), (self.goal, "goal")):
            if not marker:  # the base class would show an empty marker as " spawn"
                text = text.replace(f",  {name}", "")
        return text


def resolve(
    level: str | Path, config: ConfigFile | None, cli: CommandLine | None = None
) -> Settings:
    """Merge defaults, ``config`` and the command line into the settings for ``level``."""
    cli = cli or CommandLine()
    level_path = Path(level)
    overrides: list[Override] = []
    if config is not None:
        try:
            relative: str | None = (
                Path(os.path.abspath(level_path)).relative_to(config.folder).as_posix()
            )
        except ValueError:
            relative = None
        overrides = [o for o in config.overrides if o.matches(relative, level_path.name)]

    # Which profile.
    chosen = Sourced(DEFAULT_PROFILE, "default")
    if config is not None and config.profile is not None:
        chosen = config.profile
    for o in overrides:
        if o.profile is not None:
            chosen = o.profile
    if cli.profile is not None:
        chosen = Sourced(cli.profile, "command line (--profile)")
    profiles = config.profiles if config is not None else {}
    name = chosen.value
    if name != DEFAULT_PROFILE and name not in profiles and name not in presets.PROFILES:
        known = [DEFAULT_PROFILE, *profiles, *(p for p in presets.PROFILES if p not in profiles)]
        where = (
            f" in {config.display} or built in"
            if config is not None
            else " built in (no configuration file found)"
        )
        raise UsageError(f"--profile: no profile {name!r}{where} (known: {', '.join(known)})")

    physics = _Physics()
    if config is not None:
        if config.physics.preset is not None:
            physics.preset(config.physics.preset.value, config.physics.preset)
        physics.apply(config.physics.values)
    if name != DEFAULT_PROFILE:
        if name in profiles:
            table = profiles[name]
            if table.preset is not None:
                physics.preset(table.preset.value, table.preset)
            physics.apply(table.values)
        else:
            physics.preset(name, chosen)
    for o in overrides:
        physics.apply(o.physics)
    physics.apply({k: Sourced(v, f"command line ({FLAGS[k]})") for k, v in cli.physics.items()})

    legend = _Legend()
    if config is not None and config.legend is not None:
        legend.table(config.legend)
    for o in overrides:
        if o.legend is not None:
            legend.table(o.legend)
    if cli.legend is not None:
        legend.preset(cli.legend, "command line (--legend)", None)
    legend.check()

    from .analysis.rules import DEFAULT_FAIL_ON

    fail_on = Sourced(DEFAULT_FAIL_ON, "default")
    if config is not None and config.fail_on is not None:
        fail_on = config.fail_on
    for o in overrides:
        if o.fail_on is not None:
            fail_on = o.fail_on
    if cli.fail_on is not None:
        fail_on = Sourced(cli.fail_on, "command line (--fail-on)")

    values: dict[str, Sourced] = {"profile": chosen}
    values.update({f"physics.{k}": physics.values[k] for k in PHYSICS_KEYS})
    values["legend"] = legend.name
    values.update({f"legend.{k}": legend.text[k] for k in (*TILE_CLASSES, *MARKERS)})
    values.update({f"legend.png.{k}": legend.png[k] for k in (*TILE_CLASSES, *MARKERS)})
    values["fail-on"] = fail_on
    return Settings(
        level=str(level), config=config.display if config is not None else None, values=values
    )


class Resolver:
    """Settings for many levels: finds (and caches) each level's configuration, or uses the
    one given by ``--config``, or none with ``--no-config``."""

    def __init__(
        self, config: str | Path | None = None, isolated: bool = False, cwd: Path | None = None
    ) -> None:
        if config is not None and isolated:
            raise UsageError("give --config FILE or --no-config, not both")
        self.cwd = cwd
        self.isolated = isolated
        self.explicit: ConfigFile | None = None
        if config is not None:
            path = Path(config)
            if not path.exists():
                raise UsageError(f"--config: {path}: no such file")
            found = load_config(path, cwd)
            if found is None:
                raise UsageError(f"--config: {path}: has no [tool.paastar] table")
            self.explicit = found
        self._cache: dict[Path, ConfigFile | None] = {}

    def config_for(self, level: str | Path) -> ConfigFile | None:
        if self.isolated:
            return None
        if self.explicit is not None:
            return self.explicit
        return find_config(level, self.cwd, self._cache)

    def resolve(self, level: str | Path, cli: CommandLine | None = None) -> Settings:
        return resolve(level, self.config_for(level), cli)


__all__ = [
    "CONFIG_FILE",
    "PHYSICS_KEYS",
    "CommandLine",
    "ConfigError",
    "ConfigFile",
    "MarkerLegend",
    "Resolver",
    "Settings",
    "Sourced",
    "check_physics_value",
    "find_config",
    "glob_regex",
    "load_config",
    "parse_fail_on",
    "resolve",
    "show",
]
