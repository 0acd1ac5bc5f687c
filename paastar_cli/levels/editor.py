"""What the level-editor loaders (LDtk, Godot, Ogmo) share: the names they look for, tile class
names, JSON reading with ``line:col`` errors, and the rule that turns a marker's position in
pixels into a cell.

**Marker rule** (the same as for Tiled objects): a spawn or goal marks the cell holding its
*foot*, the bottom-centre of its box (a point is its own foot), taken just above the foot:
column ``floor(x / cell_width)``, row ``ceil(y / cell_height) - 1``. A marker standing on the
top edge of a floor tile therefore marks the cell on that floor, not the floor itself, which is
also where LDtk's own ``__grid`` puts an entity with a bottom pivot.

**Several markers with one name** (real levels have several doors): the first in the file's
order is used and a warning names how many others were ignored.

**Class names** are the lower-case names of :class:`~paastar_cli.levels.model.Tile`
(``empty``, ``solid``, ``one_way``, ``hazard``, ``ladder``, ``spring``; ``one-way`` and
``oneway`` too). An editor's ``Ladder`` IntGrid value is a ladder (climbed,
``paastar_cli/search/filters/ladder.py``).
"""

from __future__ import annotations

import json
import math
import os
import stat
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import LevelError, located
from .model import Cell, Tile
from .text import MAX_CELLS

_EPS = 1e-9  # in cells: float noise at cell edges

# Names that are class names but have no class yet: read as EMPTY with a warning (none left:
# ladders have their class and mechanics now).
_PENDING_CLASSES: dict[str, str] = {}


@dataclass(frozen=True)
class EditorOptions:
    """How an editor's level is read; each field has a configuration key of the same name in
    the format's table (``[ldtk]``, ``[godot]``, ``[ogmo]``).

    ``layer``: the collision layer's name (case-insensitive); ``None`` is the format's default
    (a layer named ``collision``, else the format's fallback). ``values``: tile value or
    identifier -> class name, overriding the file's own identifiers. ``spawn`` / ``goal``: the
    entity (LDtk, Ogmo) or node (Godot) names that mark them, case-insensitive.
    """

    layer: str | None = None
    values: Mapping[str, str] = field(default_factory=dict)
    spawn: str = "spawn"
    goal: str = "goal"

    def __post_init__(self) -> None:
        normal = {}
        for k, v in dict(self.values).items():
            resolve_class(str(v), f"value {k!r}")  # fail early on an unknown class name
            normal[str(k).strip()] = str(v)
        object.__setattr__(self, "values", normal)

    def value_class(self, key: str, identifier: str | None = None) -> str | None:
        """The class name configured for a tile value ``key`` (matched exactly: Ogmo's grid
        characters ``a`` and ``A`` differ), else for its ``identifier`` (LDtk's names, matched
        case-insensitively), else ``None``."""
        if key in self.values:
            return self.values[key]
        if identifier:
            wanted = identifier.strip().lower()
            for k, v in self.values.items():
                if k.lower() == wanted:
                    return v
        return None


DEFAULT_OPTIONS = EditorOptions()


def class_names() -> list[str]:
    """The class names a value may be mapped to.

    >>> class_names()[:4]
    ['empty', 'solid', 'one_way', 'hazard']
    """
    names = [t.name.lower() for t in Tile]
    return names + [n for n in _PENDING_CLASSES if n not in names]


def resolve_class(name: str, what: str = "value") -> tuple[Tile, str | None]:
    """``(tile class, warning or None)`` for a class name; an unknown name is a LevelError.

    >>> resolve_class("One-Way")
    (<Tile.ONE_WAY: 2>, None)
    """
    key = name.strip().lower().replace("-", "_")
    if key == "oneway":
        key = "one_way"
    members = {t.name.lower(): t for t in Tile}
    if key in members:
        return members[key], None
    if key in _PENDING_CLASSES:
        return Tile.EMPTY, f"{key!r} cells are read as empty: paastar has no {key} mechanics yet"
    raise LevelError(
        f"{what}: unknown tile class {name!r} (classes: {', '.join(class_names())})"
    )


def identifier_class(identifier: str | None) -> tuple[Tile, str | None] | None:
    """The class an editor's own identifier names (``solid``, ``one_way``, ``hazard``,
    ``ladder``, ...), or ``None`` when it names none (the caller then reads it as solid)."""
    if not identifier:
        return None
    try:
        return resolve_class(identifier)
    except LevelError:
        return None


MAX_EDITOR_FILE_BYTES = 64 * 1024 * 1024  # a level, project or resource file larger than this is refused


def read_bytes(path: Path, where: str | None = None) -> bytes:
    """The file's bytes; every OS error is a one-line LevelError. Only regular files of at
    most :data:`MAX_EDITOR_FILE_BYTES` are read (issue 17): a level names its tilesets and
    projects, and a FIFO would block the read forever, a device never end."""
    label = where or str(path)
    try:
        st = os.stat(path)
        if stat.S_ISDIR(st.st_mode):
            raise LevelError(f"{label}: is a directory, not a level file")
        real = os.path.realpath(path)
        if not stat.S_ISREG(st.st_mode) or any(real == r or real.startswith(r + "/") for r in ("/proc", "/sys", "/dev")):
            raise LevelError(f"{label}: not a regular file (a device, FIFO, socket or system file); paastar reads only regular files")
        if st.st_size > MAX_EDITOR_FILE_BYTES:
            raise LevelError(f"{label}: {st.st_size:,} bytes; paastar reads at most {MAX_EDITOR_FILE_BYTES:,}")
        return path.read_bytes()
    except FileNotFoundError:
        raise LevelError(f"{label}: no such file") from None
    except IsADirectoryError:
        raise LevelError(f"{label}: is a directory, not a level file") from None
    except OSError as exc:
        raise LevelError(f"{label}: cannot read ({exc.strerror or exc})") from None


def decode_utf8(raw: bytes, label: str) -> str:
    """``raw`` as UTF-8 text (a byte-order mark dropped); a :class:`LevelError` naming ``label``
    otherwise."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise LevelError(f"{located(label, line, col)}: not UTF-8 text") from None


def read_json(path: Path, label: str | None = None) -> Any:
    """A JSON file parsed by the standard library; syntax errors give ``file:line:col``."""
    label = label or str(path)
    text = decode_utf8(read_bytes(path, label), label)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise LevelError(f"{located(label, exc.lineno, exc.colno)}: malformed JSON ({exc.msg})") from None
    except RecursionError:
        raise LevelError(f"{label}: malformed JSON (nested too deeply)") from None


def as_list(value: Any) -> list[Any]:
    """``value`` when it is a list, else an empty list: optional arrays of a file that may
    hold anything (``null``, a number) are read as absent rather than trusted."""
    return value if isinstance(value, list) else []


def as_dict(value: Any) -> dict[str, Any]:
    """``value`` when it is an object, else an empty one (see :func:`as_list`)."""
    return value if isinstance(value, dict) else {}


def check_cells(label: str, width: int, height: int, what: str = "level") -> None:
    """Refuse an empty level or one larger than :data:`MAX_CELLS` cells, naming ``label``."""
    if width < 1 or height < 1:
        raise LevelError(f"{label}: empty {what} ({width} x {height} cells)")
    if width * height > MAX_CELLS:
        raise LevelError(
            f"{label}: {what} is {width} x {height} cells; paastar reads at most {MAX_CELLS:,} cells"
        )


def number(label: str, value: Any, what: str, *, integer: bool = False) -> float:
    """A JSON number, or a LevelError naming what it should have been."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LevelError(f"{label}: {what} is {value!r}, not a number")
    if integer and not (isinstance(value, int) or float(value).is_integer()):
        raise LevelError(f"{label}: {what} is {value!r}, not a whole number")
    if not math.isfinite(value):
        raise LevelError(f"{label}: {what} is {value!r}, not a finite number")
    return int(value) if integer else float(value)


def foot_cell(x: float, y: float, cell_w: float, cell_h: float) -> Cell:
    """The cell a foot at pixel ``(x, y)`` marks (see the module docstring).

    >>> foot_cell(184, 208, 16, 16)   # LDtk's Player: bottom-centre on row 13's top edge
    (11, 12)
    >>> foot_cell(8, 7.5, 16, 16)
    (0, 0)
    """
    qx, qy = x / cell_w, y / cell_h
    # A finite pixel over a tiny cell can still overflow to inf (found by fuzzing: 1e308 px):
    # such a foot is far outside any map, and the callers' bounds checks say so.
    far = 2.0**62
    qx = qx if math.isfinite(qx) else (far if not qx < 0 else -far)
    qy = qy if math.isfinite(qy) else (far if not qy < 0 else -far)
    return (math.floor(qx + _EPS), math.ceil(qy - _EPS) - 1)


@dataclass
class Markers:
    """Collects spawn/goal candidates in file order; the first of each name wins."""

    label: str
    options: EditorOptions
    found: dict[str, tuple[Cell, str]] = field(default_factory=dict)
    extra: dict[str, int] = field(default_factory=dict)

    def role(self, name: str | None) -> str | None:
        """``"spawn"`` or ``"goal"`` when an entity called ``name`` is that marker (case-
        insensitive), else None."""
        key = str(name or "").strip().lower()
        if key and key == self.options.spawn.strip().lower():
            return "spawn"
        if key and key == self.options.goal.strip().lower():
            return "goal"
        return None

    def add(self, role: str, cell: Cell, desc: str) -> None:
        """Record a marker found at ``cell``; a second one of the same role is counted, not kept."""
        if role in self.found:
            self.extra[role] = self.extra.get(role, 0) + 1
        else:
            self.found[role] = (cell, desc)

    def finish(self, tiles: Any, width: int, height: int) -> tuple[Cell | None, Cell | None, list[str]]:
        """Spawn, goal and warnings, after checking each is inside the grid and not solid."""
        warnings = []
        for role, n in self.extra.items():
            name = self.options.spawn if role == "spawn" else self.options.goal
            warnings.append(
                f"{self.label}: {n + 1} {role} markers named {name!r}; using the first "
                f"({self.found[role][1]}), {n} ignored"
            )
        for role, (cell, desc) in self.found.items():
            x, y = cell
            if not (0 <= x < width and 0 <= y < height):
                raise LevelError(
                    f"{self.label}: {role} {desc} is outside the level: it marks cell ({x}, {y}) "
                    f"of a {width} x {height} grid"
                )
            if tiles[y, x] == Tile.SOLID:
                raise LevelError(
                    f"{self.label}: {role} inside a solid: {desc} marks cell ({x}, {y}), which is "
                    "solid (a marker on a tile's top edge marks the cell above it)"
                )
        spawn = self.found.get("spawn", (None, ""))[0]
        goal = self.found.get("goal", (None, ""))[0]
        if spawn is not None and spawn == goal:
            raise LevelError(f"{self.label}: spawn and goal mark the same cell {spawn}")
        return spawn, goal, warnings
