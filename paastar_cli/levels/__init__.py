"""Loading levels: text (one character per cell), PNG (one tile per cell) and Tiled maps.

:func:`load_level` picks the format from the file's first bytes, not its name: a file
starting with the PNG signature is an image, anything else is text, except that a file
named ``*.png`` or in another image format is refused as "not a PNG image", and a file
named ``*.tmx`` or ``*.tmj`` is a Tiled map (:mod:`paastar_cli.levels.tiled`; needs
pytiled-parser, imported only then).

Level editors' files go by their names: ``*.ldtk`` / ``*.ldtkl`` are LDtk
(:mod:`~paastar_cli.levels.ldtk`), ``*.tscn`` a Godot 4 scene
(:mod:`~paastar_cli.levels.godot`), and ``*.json`` an Ogmo Editor 3 level
(:mod:`~paastar_cli.levels.ogmo`) or, if it is one, a Tiled JSON map. An LDtk project holds
several levels: ``world.ldtk#Level_0`` names one (:func:`split_level_name`), and
:func:`world_members` lists a project's levels by those names, which is how ``check`` reports
every level of a world.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

from ..errors import LevelError, PaastarError
from .editor import DEFAULT_OPTIONS, EditorOptions
from .image import PNG_SIGNATURE, load_png, save_png, sniff_image_format
from .model import BottomEdge, Level, Tile
from .text import DEFAULT_LEGEND, TextLegend, load_text, parse_text, to_text

__all__ = [
    "DEFAULT_LEGEND",
    "EDITOR_SUFFIXES",
    "BottomEdge",
    "EditorOptions",
    "Level",
    "TextLegend",
    "Tile",
    "is_level_file",
    "load_level",
    "load_png",
    "load_text",
    "parse_text",
    "save_png",
    "split_level_name",
    "to_text",
    "world_members",
]


# Suffix -> editor format (the key of its options in ``load_level``'s ``editors``).
EDITOR_SUFFIXES = {".ldtk": "ldtk", ".ldtkl": "ldtk", ".tscn": "godot", ".json": "ogmo"}
_WORLD_SUFFIXES = (".ldtk", ".ldtkl")


def split_level_name(path: str | Path) -> tuple[Path, str | None]:
    """``world.ldtk#Level_0`` -> ``(Path('world.ldtk'), 'Level_0')``; any other path, or a
    file that exists under its full name, -> ``(path, None)``.

    >>> split_level_name("maps/world.ldtk#Level_0")
    (PosixPath('maps/world.ldtk'), 'Level_0')
    >>> split_level_name("level.txt")
    (PosixPath('level.txt'), None)
    """
    text = str(path)
    base, sep, ident = text.rpartition("#")
    if sep and ident and Path(base).suffix.lower() in _WORLD_SUFFIXES and not Path(text).exists():
        return Path(base), ident
    return Path(text), None


def world_members(path: str | Path) -> list[str]:
    """The names to check for ``path``: ``world.ldtk#<identifier>`` for each level of an LDtk
    project, else the path itself (also when the project cannot be read: loading it then
    reports why). A separate ``.ldtkl`` level file is named through its project, so giving
both never checks a level twice."""
    p = Path(path)
    if p.suffix.lower() not in _WORLD_SUFFIXES or not p.is_file():
        return [str(path)]
    from .ldtk import level_names, project_of

    try:
        if p.suffix.lower() == ".ldtkl":  # a separate level file: its project's name for it
            project, ident = project_of(p)
            return [f"{project}#{ident}"]
        return [f"{path}#{name}" for name in level_names(p)]
    except PaastarError:
        return [str(path)]


def is_level_file(path: Path) -> bool:
    """Whether a file found in a directory is a level: Godot scenes only with a TileMapLayer
    or TileMap node, ``.json`` only when it is an Ogmo level, LDtk's separate ``.ldtkl`` files
    never (their project lists them); every other file yes."""
    suffix = path.suffix.lower()
    if suffix == ".ldtkl":
        return False
    if suffix == ".tscn":
        try:
            text = path.read_bytes().decode("utf-8", errors="replace")
        except OSError:
            return True
        return bool(re.search(r'^\[node\b[^\]]*\btype="(TileMapLayer|TileMap)"', text, re.MULTILINE))
    if suffix == ".json":
        return _json_kind(path) == "ogmo"
    return True


def _json_kind(path: Path) -> str:
    """'ogmo' or 'tiled' for a ``.json`` file, judged by its first 64 KiB."""
    try:
        with path.open("rb") as f:
            head = f.read(65536).decode("utf-8", errors="replace")
    except OSError:
        return "ogmo"  # the loader reports the error
    if '"ogmoVersion"' in head:
        return "ogmo"
    if '"tiledversion"' in head or re.search(r'"type"\s*:\s*"map"', head):
        return "tiled"
    return "unknown"


def load_level(
    path: str | Path,
    tile_size: int = 1,
    legend: TextLegend = DEFAULT_LEGEND,
    editors: Mapping[str, EditorOptions] | None = None,
) -> Level:
    """Load a text, PNG, Tiled or level-editor level. ``tile_size`` applies to PNG only,
    ``legend`` to text only, ``editors`` (format name -> :class:`EditorOptions`) to the
    editors' formats."""
    path, ident = split_level_name(path)
    fmt = EDITOR_SUFFIXES.get(path.suffix.lower())
    if fmt is not None:
        options = (editors or {}).get(fmt, DEFAULT_OPTIONS)
        if fmt == "ldtk":
            from .ldtk import load_ldtk

            return load_ldtk(path, ident, options)
        if fmt == "godot":
            from .godot import load_godot

            return load_godot(path, options)
        kind = _json_kind(path)
        if kind == "tiled":
            from .tiled import load_tiled

            return load_tiled(path)
        if kind == "unknown" and path.is_file():
            raise LevelError(f"{path}: not an Ogmo Editor 3 level (no 'ogmoVersion') or a Tiled map")
        from .ogmo import load_ogmo

        return load_ogmo(path, options)
    try:
        with path.open("rb") as f:
            head = f.read(len(PNG_SIGNATURE) + 4)
    except FileNotFoundError:
        raise LevelError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LevelError(f"{path}: is a directory, not a level file") from None
    except OSError as exc:
        raise LevelError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if path.suffix.lower() in (".tmx", ".tmj"):
        from .tiled import load_tiled

        return load_tiled(path)
    if head.startswith(PNG_SIGNATURE):
        return load_png(path, tile_size)
    fmt = sniff_image_format(head)
    if fmt is not None:
        raise LevelError(f"{path}: not a PNG image (it is a {fmt} file)")
    if path.suffix.lower() == ".png":
        raise LevelError(f"{path}: not a PNG image")
    return load_text(path, legend)
