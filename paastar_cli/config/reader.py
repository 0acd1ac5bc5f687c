"""Reading one configuration file: TOML parsing with ``file:line:col`` errors, then the
validation of every table into a frozen :class:`ConfigFile` whose values are
:class:`~paastar_cli.config.schema.Sourced` (value, where it was written). Unknown keys are
errors, never ignored; every message is one line ``FILE: dotted.key: message``.
"""

from __future__ import annotations

import os
import re
import stat
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import presets
from ..errors import ConfigError
from ..levels.image import format_rgb
from .globs import glob_regex
from .legends import legend_names, marker_chars
from .schema import (
    DEFAULT_LEGEND_NAME,
    DEFAULT_PROFILE,
    EDITOR_FORMATS,
    EDITOR_KEYS,
    MARKERS,
    OVERRIDE_KEYS,
    PAIRS,
    PHYSICS_KEYS,
    PYPROJECT,
    TILE_CLASSES,
    TOP_KEYS,
    Sourced,
    _marker,
    _members,
    check_editor_value,
    check_physics_value,
    check_spec,
    parse_fail_on,
    show,
)


@dataclass(frozen=True)
class PhysicsTable:
    """A file's ``[physics]`` table: its values and its preset, each with its source."""

    values: Mapping[str, Sourced] = field(default_factory=dict)
    preset: Sourced | None = None


@dataclass(frozen=True)
class LegendTable:
    """A file's ``[legend]`` table: its preset, text characters and PNG colours, each with its
    source."""

    preset: Sourced | None = None
    text: Mapping[str, Sourced] = field(default_factory=dict)  # class -> chars; marker -> str
    png: Mapping[str, Sourced] = field(
        default_factory=dict
    )  # class -> colours; marker -> rgb | str


@dataclass(frozen=True)
class Override:
    """One ``[[overrides]]`` entry: its ``files`` globs and the settings it changes."""

    patterns: tuple[str, ...]
    label: str  # its source text: override FILE files="glob"
    profile: Sourced | None = None
    fail_on: Sourced | None = None
    physics: Mapping[str, Sourced] = field(default_factory=dict)
    legend: LegendTable | None = None
    spawn: Sourced | None = None  # a spawn spec (paastar_cli/goals.py)
    goal: Sourced | None = None  # a goal spec
    editors: Mapping[str, Mapping[str, Sourced]] = field(default_factory=dict)  # [ldtk] ...

    def matches(self, relative: str | None, name: str) -> bool:
        """Whether the entry's globs match a level (``relative`` path to the file's folder, or its
        ``name``)."""
        for p in self.patterns:
            if "/" in p:
                if relative is not None and glob_regex(p).match(relative):
                    return True
            elif glob_regex(p).match(name):
                return True
        return False


@dataclass(frozen=True)
class ConfigFile:
    """One validated configuration file: where it is, how it is shown, and its tables."""

    path: Path  # absolute
    display: str  # as messages show it
    prefix: str  # "" for paastar.toml, "tool.paastar" for pyproject.toml
    fail_on: Sourced | None = None
    profile: Sourced | None = None
    scheduler: Sourced | None = None  # check --scheduler (run-level: not in overrides)
    physics: PhysicsTable = field(default_factory=PhysicsTable)
    profiles: Mapping[str, PhysicsTable] = field(default_factory=dict)
    legend: LegendTable | None = None
    editors: Mapping[str, Mapping[str, Sourced]] = field(default_factory=dict)  # format -> key
    overrides: tuple[Override, ...] = ()
    spawn: Sourced | None = None  # a spawn spec for every level (over the legend's)
    goal: Sourced | None = None  # a goal spec for every level

    @property
    def folder(self) -> Path:
        """The folder the file's globs are relative to."""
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
            elif c == "scheduler":
                if not isinstance(v, str) or not v.strip():
                    raise self.error(
                        self.key(k), f"must be a Dask scheduler address or \"local\", got {v!r}"
                    )
                kw["scheduler"] = self.sourced(v.strip(), "", k)
            elif c == "physics":
                kw["physics"] = self.physics_table(v, k)
            elif c == "profiles" and isinstance(v, list):
                # profiles = ["a", "b"]: the profiles to check every level under. TOML cannot
                # also hold [profiles.NAME] tables then; a file that defines its own profiles
                # lists them as profile = ["a", "b"].
                if "profile" in top:
                    raise self.error(
                        self.key(k), f"give {top['profile'][0]} or {k} = [...], not both"
                    )
                kw["profile"] = self.sourced(self.profile_name(v, self.key(k), top), "", k)
            elif c == "profiles":
                kw["profiles"] = self.profiles(v, k)
            elif c == "legend":
                kw["legend"] = self.legend(v, k)
            elif c == "overrides":
                kw["overrides"] = self.overrides(v, k, top)
            elif c in ("spawn", "goal"):
                kw[c] = self.sourced(self.spec(v, c, self.key(k)), "", k)
            elif c in EDITOR_FORMATS:
                kw.setdefault("editors", {})[c] = self.editor_table(v, k)
            else:
                hint = " — physics settings go in [physics]" if c in PHYSICS_KEYS else ""
                raise self.unknown("", k, TOP_KEYS, hint)
        return ConfigFile(path=self.path, display=self.display, prefix=self.prefix, **kw)

    def spec(self, value: Any, role: str, keypath: str) -> Any:
        try:
            return check_spec(value, role)
        except ValueError as exc:
            raise self.error(keypath, str(exc)) from None

    def fail_on(self, value: Any, keypath: str) -> tuple[str, ...]:
        try:
            if not isinstance(value, (str, list)):
                raise ValueError(f"must be a list of categories, got {value!r}")
            return parse_fail_on(value)
        except ValueError as exc:
            raise self.error(keypath, str(exc)) from None

    def profile_name(
        self, value: Any, keypath: str, top: dict[str, tuple[str, Any]]
    ) -> str | tuple[str, ...]:
        """A profile name, or a list of them (each level is then checked under every one:
        ``check`` only; the other commands ask for ``--profile NAME``), kept as a tuple."""
        known = [DEFAULT_PROFILE]
        if "profiles" in top and isinstance(top["profiles"][1], dict):
            known += list(top["profiles"][1])
        known += [p for p in presets.PROFILES if p not in known]
        names = value if isinstance(value, list) else [value]
        if isinstance(value, list) and not value:
            raise self.error(keypath, "must name at least one profile, got []")
        for name in names:
            if not isinstance(name, str) or name not in known:
                raise self.error(keypath, f"unknown profile {name!r} (known: {', '.join(known)})")
        if len(set(names)) != len(names):
            raise self.error(keypath, f"names a profile twice: {show(tuple(names))}")
        return tuple(names) if isinstance(value, list) else value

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
                f"must be a table of profiles ([{self.key(table)}.NAME]) or a list of profile "
                f"names to check every level under, got {value!r}",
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

    def editor_table(self, value: Any, table: str, source: str | None = None) -> dict[str, Sourced]:
        """``[ldtk]``, ``[godot]`` or ``[ogmo]``: layer, values, spawn, goal."""
        out: dict[str, Sourced] = {}
        for c, (k, v) in self.entries(value, table).items():
            if c not in EDITOR_KEYS:
                raise self.unknown(table, k, EDITOR_KEYS)
            try:
                out[c] = self.sourced(check_editor_value(c, v), table, k, source)
            except ValueError as exc:
                raise self.error(self.key(table, k), str(exc)) from None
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
                value = _members(v, colour) if c in TILE_CLASSES else _marker(v, colour, c)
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
        chars = {c: marker_chars(out[c].value, colour) for c in MARKERS if c in out}
        for c, ms in chars.items():
            for m in ms:
                if m in owner:
                    raise self.error(
                        self.key(table, entries[c][0]),
                        f"{name(m)} is also a tile in {self.key(table, owner[m])}",
                    )
        if "spawn" in chars and "goal" in chars:
            for v in chars["goal"]:
                if v in chars["spawn"]:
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
                elif c in ("spawn", "goal"):
                    kw[c] = self.sourced(self.spec(v, c, self.key(path, k)), path, k, label)
                elif c in EDITOR_FORMATS:
                    kw.setdefault("editors", {})[c] = self.editor_table(v, f"{path}.{k}", label)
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


MAX_CONFIG_BYTES = 4 * 1024 * 1024  # a configuration (or pyproject.toml) larger than this is refused


def _parse_toml(path: Path, display: str) -> dict[str, Any]:
    try:
        st = os.stat(path)
        if stat.S_ISREG(st.st_mode) and st.st_size > MAX_CONFIG_BYTES:
            raise ConfigError(f"{display}: {st.st_size:,} bytes; paastar reads at most {MAX_CONFIG_BYTES:,}")
        if not stat.S_ISREG(st.st_mode) and not stat.S_ISDIR(st.st_mode):
            # a FIFO would block the read forever; a device could be endless
            raise ConfigError(f"{display}: not a regular file")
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
    except RecursionError:
        # tomllib parses nested arrays and inline tables recursively: `a = [[[...]]]` 500 deep
        # overflows the stack (issue 17). No real configuration nests beyond a few levels.
        raise ConfigError(f"{display}: invalid TOML: values nested too deeply") from None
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
