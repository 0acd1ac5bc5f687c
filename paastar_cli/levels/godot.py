"""Godot 4 scenes (``.tscn``): the tile map layers, the TileSet's physics, and spawn/goal nodes.

The text scene format is read by a small parser of its own (sections, ``key = value``
properties, Godot's value syntax); nothing in the scene is executed, imported or instanced.

* **Layers.** The ``TileMapLayer`` node named ``collision`` (case-insensitive; configurable),
  else every ``TileMapLayer`` whose tiles have physics. Cells come from ``tile_map_data``
  (``PackedByteArray``, base64 in scene format 4, a list of bytes in format 3): a u16 format
  version (0, the only one Godot writes), then 12 bytes per cell, little-endian: i16 x, i16 y,
  u16 source id, u16 atlas x, u16 atlas y, u16 alternative (its bits 12-14 are the cell's
  flip-h / flip-v / transpose). The older ``TileMap`` node's ``layer_N/tile_data``
  (``PackedInt32Array``, three ints a cell holding the same 12 bytes, TileMap ``format = 2``)
  is read too, each layer by its ``layer_N/name``. Disabled layers (``enabled = false``,
  ``collision_enabled = false``) are skipped.
* **The grid** is the box around every used cell of the layers read (and the markers), one
  cell a tile of the TileSet's ``tile_size`` (16 x 16 px by default); a warning says which
  Godot cell is cell (0, 0).
* **Tile classes** come from the TileSet's physics layers: the collision polygons of a tile
  (``X:Y/ALT/physics_layer_N/polygon_M/points``, in pixels about the tile's centre, transformed
  by the cell's flip/transpose bits as Godot does). **Partial polygons**: the tile is SOLID
  when its non-one-way polygons cover at least half of the tile's area or at least half of its
  top edge (measured on a 16 x 16 grid of sample points); a tile whose one-way polygons
  (``one_way = true``) cover any of it is ONE_WAY; otherwise EMPTY. A tile whose custom data
  layer named ``hazard`` (a bool layer of the TileSet) is true is HAZARD, whatever its polygons. So a slab 54 px thick in a
  64 px tile is solid, a 10 px bump on the floor of a tile is not.
* **Spawn and goal**: a node named ``spawn`` / ``goal`` (case-insensitive; configurable), a
  ``Marker2D`` or any ``Node2D`` (a type ending in ``2D``, or an instanced scene; a plain
  ``Node`` or ``Control`` of that name is not a marker): its position (summed through its parents; rotation and scale
  are ignored) marks a cell by the foot rule of :mod:`~paastar_cli.levels.editor`.
* **Configured values** (``[godot] values``) replace what the polygons say: ``"2"`` for every
  tile of TileSet source 2, ``"2:0,1"`` for its atlas tile (0, 1), e.g. ``{"5" = "hazard"}``
  for a spikes source.
* **Resources**: ``res://`` paths resolve against the folder holding ``project.godot`` (looked
  for from the scene's folder upward), else the scene's folder; relative paths against the
  file that names them. A path that leaves that folder, or an absolute path, is an error.
  Only TileSet resources are read (embedded as a sub-resource or in a ``.tres`` file).

Moving platforms, physics bodies outside tile maps and instanced scenes are not read (a
warning counts them): paastar judges the tile map.
"""

from __future__ import annotations

import base64
import binascii
import bisect
import math
import re
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import LevelError, located
from .editor import (
    DEFAULT_OPTIONS,
    EditorOptions,
    Markers,
    check_cells,
    decode_utf8,
    foot_cell,
    read_bytes,
    resolve_class,
)
from .model import Level, Tile

SUFFIXES = (".tscn",)
DEFAULT_LAYER = "collision"
DEFAULT_TILE_SIZE = (16, 16)
TILE_MAP_DATA_FORMATS = (0,)
SCENE_FORMATS = (3, 4)
_FLIP_H, _FLIP_V, _TRANSPOSE = 1 << 12, 1 << 13, 1 << 14
_SAMPLES = 16
_MAX_DEPTH = 64
_BODY_TYPES = ("StaticBody2D", "AnimatableBody2D", "RigidBody2D", "CharacterBody2D", "CollisionShape2D", "CollisionPolygon2D")


# --- the text resource format ---------------------------------------------------------------


@dataclass(frozen=True)
class Ctor:
    """A constructor value: ``Vector2(1, 2)`` -> ``Ctor('Vector2', (1, 2))``."""

    name: str
    args: tuple[Any, ...]


@dataclass
class Section:
    """One ``[tag attr=value ...]`` section of a ``.tscn`` file and its ``key = value`` properties."""

    tag: str
    attrs: dict[str, Any]
    line: int
    props: dict[str, tuple[Any, int, int]] = field(default_factory=dict)  # key -> (value, line, col)

    def get(self, key: str, default: Any = None) -> Any:
        """The value of property ``key``, or ``default`` when the section has none."""
        entry = self.props.get(key)
        return default if entry is None else entry[0]


class _Parser:
    """Godot's text resource syntax (``[tag attr=value]`` headers and ``key = value``)."""

    _NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)")
    _IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")

    def __init__(self, text: str, label: str) -> None:
        self.text = text
        self.label = label
        self.pos = 0
        self.lines = [0] + [m.end() for m in re.finditer("\n", text)]

    def where(self, pos: int | None = None) -> tuple[int, int]:
        pos = self.pos if pos is None else pos
        line = bisect.bisect_right(self.lines, pos)
        return line, pos - self.lines[line - 1] + 1

    def error(self, msg: str, pos: int | None = None) -> LevelError:
        line, col = self.where(pos)
        return LevelError(f"{located(self.label, line, col)}: {msg}")

    def skip(self, newlines: bool = True) -> None:
        t = self.text
        while self.pos < len(t):
            c = t[self.pos]
            if c in " \t\r" or (newlines and c == "\n"):
                self.pos += 1
            elif c == ";" and newlines:
                end = t.find("\n", self.pos)
                self.pos = len(t) if end < 0 else end
            else:
                break

    def sections(self) -> list[Section]:
        out: list[Section] = []
        t = self.text
        while True:
            self.skip()
            if self.pos >= len(t):
                return out
            if t[self.pos] == "[":
                out.append(self.header())
                continue
            if not out:
                raise self.error("expected a [section] header")
            start = self.pos
            if t[self.pos] == '"':
                key = self.string()
            else:
                end = t.find("=", self.pos)
                nl = t.find("\n", self.pos)
                if end < 0 or (0 <= nl < end):
                    raise self.error("expected 'key = value'")
                key = t[self.pos : end].strip()
                self.pos = end
            self.skip(newlines=False)
            if not t.startswith("=", self.pos):
                raise self.error("expected '=' after the key", start)
            self.pos += 1
            self.skip(newlines=False)
            line, col = self.where()
            value = self.value(0)
            out[-1].props[key] = (value, line, col)

    def header(self) -> Section:
        line, _ = self.where()
        self.pos += 1
        m = self._IDENT.match(self.text, self.pos)
        if m is None:
            raise self.error("expected a section name after '['")
        tag = m.group()
        self.pos = m.end()
        attrs: dict[str, Any] = {}
        while True:
            self.skip(newlines=False)
            if self.text.startswith("]", self.pos):
                self.pos += 1
                return Section(tag, attrs, line)
            m = self._IDENT.match(self.text, self.pos)
            if m is None:
                raise self.error(f"malformed [{tag}] header")
            self.pos = m.end()
            self.skip(newlines=False)
            if not self.text.startswith("=", self.pos):
                raise self.error(f"expected '=' after {m.group()!r} in the [{tag}] header")
            self.pos += 1
            self.skip(newlines=False)
            attrs[m.group()] = self.value(0)

    def string(self) -> str:
        t = self.text
        start = self.pos
        self.pos += 1
        parts = []
        while True:
            end = self.pos
            while end < len(t) and t[end] not in '"\\':
                end += 1
            parts.append(t[self.pos : end])
            if end >= len(t):
                raise self.error("unterminated string", start)
            if t[end] == '"':
                self.pos = end + 1
                return "".join(parts)
            esc = t[end + 1 : end + 2]
            if esc == "u":
                try:
                    parts.append(chr(int(t[end + 2 : end + 6], 16)))
                except ValueError:
                    raise self.error("bad \\u escape in a string", end) from None
                self.pos = end + 6
            else:
                parts.append({"n": "\n", "t": "\t", "r": "\r"}.get(esc, esc))
                self.pos = end + 2

    def value(self, depth: int) -> Any:
        if depth > _MAX_DEPTH:
            raise self.error("value nested too deeply")
        self.skip()
        t = self.text
        if self.pos >= len(t):
            raise self.error("unexpected end of file: a value is missing")
        c = t[self.pos]
        if c == '"':
            return self.string()
        if c in "&^" and t.startswith('"', self.pos + 1):  # StringName, NodePath
            self.pos += 1
            return self.string()
        if c == "[":
            return self.sequence("]", depth)
        if c == "{":
            self.pos += 1
            out: dict[Any, Any] = {}
            while True:
                self.skip()
                if t.startswith("}", self.pos):
                    self.pos += 1
                    return out
                key = self.value(depth + 1)
                self.skip()
                if not t.startswith(":", self.pos):
                    raise self.error("expected ':' in a dictionary")
                self.pos += 1
                v = self.value(depth + 1)
                try:
                    out[key] = v
                except TypeError:
                    out[repr(key)] = v
                self.skip()
                if t.startswith(",", self.pos):
                    self.pos += 1
        m = self._NUMBER.match(t, self.pos)
        if m is not None and (c in "+-.0123456789"):
            self.pos = m.end()
            s = m.group()
            return float(s) if any(ch in s for ch in ".eE") else int(s)
        m = self._IDENT.match(t, self.pos)
        if m is None:
            raise self.error(f"unexpected character {c!r} in a value")
        name = m.group()
        self.pos = m.end()
        if name in ("true", "false"):
            return name == "true"
        if name == "null":
            return None
        if name in ("inf", "inf_neg", "nan"):
            return {"inf": math.inf, "inf_neg": -math.inf, "nan": math.nan}[name]
        if t.startswith("[", self.pos):  # typed container: Array[int]([...])
            self.sequence("]", depth)
        if t.startswith("(", self.pos):
            return Ctor(name, tuple(self.sequence(")", depth)))
        return Ctor(name, ())

    def sequence(self, close: str, depth: int) -> list[Any]:
        self.pos += 1
        items: list[Any] = []
        while True:
            self.skip()
            if self.text.startswith(close, self.pos):
                self.pos += 1
                return items
            items.append(self.value(depth + 1))
            self.skip()
            if self.text.startswith(":", self.pos):  # Object(Type, "key": value)
                self.pos += 1
                items.append(self.value(depth + 1))
                self.skip()
            if self.text.startswith(",", self.pos):
                self.pos += 1
            elif not self.text.startswith(close, self.pos):
                raise self.error(f"expected ',' or {close!r}")


@dataclass
class _Resource:
    """A parsed ``.tscn`` / ``.tres`` file."""

    path: Path
    label: str
    sections: list[Section]
    ext: dict[str, str]  # id -> path
    sub: dict[str, Section]  # id -> section
    main: Section | None  # [resource] of a .tres


def _parse_file(path: Path, label: str) -> _Resource:
    text = decode_utf8(read_bytes(path, label), label)
    parser = _Parser(text, label)
    try:
        sections = parser.sections()
    except RecursionError:
        raise LevelError(f"{label}: value nested too deeply") from None
    if not sections:
        raise LevelError(f"{label}: empty file (no [gd_scene] or [gd_resource] header)")
    ext = {str(s.attrs.get("id")): str(s.attrs.get("path", "")) for s in sections if s.tag == "ext_resource"}
    sub = {str(s.attrs.get("id")): s for s in sections if s.tag == "sub_resource"}
    main = next((s for s in sections if s.tag == "resource"), None)
    return _Resource(path, label, sections, ext, sub, main)


def _project_root(scene: Path) -> Path:
    for folder in [scene.parent, *scene.parent.parents]:
        if (folder / "project.godot").is_file():
            return folder
    return scene.parent


def _resolve(label: str, root: Path, referrer: Path, ref: str) -> Path:
    """A resource path named in ``referrer`` as a file inside the project ``root``."""
    if ref.startswith("res://"):
        target = root / ref[len("res://") :]
    elif ref.startswith(("user://", "uid://")) or Path(ref).is_absolute() or re.match(r"^[A-Za-z]:[\\/]", ref):
        raise LevelError(f"{label}: resource path {ref!r} is outside the project (paastar reads res:// and relative paths)")
    else:
        target = referrer.parent / ref
    resolved = target.resolve()
    if not resolved.is_relative_to(root.resolve()):
        raise LevelError(f"{label}: resource path {ref!r} points outside the project folder {root}")
    return resolved


# --- the tile set ---------------------------------------------------------------------------


@dataclass
class _TileSet:
    tile_size: tuple[int, int]
    # (source, atlas x, atlas y, alternative) -> [(points, one_way)]
    polygons: dict[tuple[int, int, int, int], list[tuple[np.ndarray, bool]]]
    sources: set[int]
    scene_sources: set[int]
    # (source, atlas x, atlas y, alternative) whose custom data layer "hazard" is true
    hazards: set[tuple[int, int, int, int]] = field(default_factory=set)
    cache: dict[tuple[int, int, int, int], int] = field(default_factory=dict)

    def has_physics(self) -> bool:
        return any(self.polygons.values()) or bool(self.hazards)

    def classify(self, source: int, ax: int, ay: int, alt: int) -> int:
        key = (source, ax, ay, alt)
        if key not in self.cache:
            self.cache[key] = self._classify(source, ax, ay, alt)
        return self.cache[key]

    def _classify(self, source: int, ax: int, ay: int, alt: int) -> int:
        if (source, ax, ay, alt & 0x0FFF) in self.hazards:
            return Tile.HAZARD
        polys = self.polygons.get((source, ax, ay, alt & 0x0FFF), [])
        if not polys:
            return Tile.EMPTY
        tw, th = self.tile_size
        xs = (np.arange(_SAMPLES) + 0.5) / _SAMPLES * tw - tw / 2
        ys = (np.arange(_SAMPLES) + 0.5) / _SAMPLES * th - th / 2
        px, py = np.meshgrid(xs, ys)  # [row, col], row 0 at the top
        solid = np.zeros(px.shape, dtype=bool)
        one_way = np.zeros(px.shape, dtype=bool)
        for points, is_one_way in polys:
            pts = points.copy()
            if alt & _TRANSPOSE:
                pts = pts[:, ::-1].copy()
            if alt & _FLIP_H:
                pts[:, 0] = -pts[:, 0]
            if alt & _FLIP_V:
                pts[:, 1] = -pts[:, 1]
            inside = _inside(pts, px, py)
            (one_way if is_one_way else solid)[...] |= inside
        if solid.mean() >= 0.5 or solid[0].mean() >= 0.5:
            return Tile.SOLID
        if one_way.any():
            return Tile.ONE_WAY
        return Tile.EMPTY


def _inside(pts: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test of every sample point."""
    inside = np.zeros(px.shape, dtype=bool)
    n = len(pts)
    for i in range(n):
        x1, y1 = pts[i]
        x2, y2 = pts[(i + 1) % n]
        if y1 == y2:
            continue
        crosses = (py >= min(y1, y2)) & (py < max(y1, y2))
        xcross = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (px < xcross)
    return inside


_CUSTOM_KEY = re.compile(r"^(\d+):(\d+)/(\d+)/custom_data_(\d+)$")
_TILE_KEY = re.compile(r"^(\d+):(\d+)/(\d+)/physics_layer_(\d+)/polygon_(\d+)/(points|one_way)$")


def _vec2(label: str, value: Any, what: str, line: int, col: int) -> tuple[float, float]:
    if not (isinstance(value, Ctor) and value.name in ("Vector2", "Vector2i") and len(value.args) == 2):
        raise LevelError(f"{located(label, line, col)}: {what} is not a Vector2")
    x, y = value.args
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in (x, y)):
        raise LevelError(f"{located(label, line, col)}: {what} has a coordinate that is not a finite number")
    return float(x), float(y)


def _tile_set(res: _Resource, section: Section, root: Path, label: str) -> _TileSet:
    size = DEFAULT_TILE_SIZE
    entry = section.props.get("tile_size")
    if entry is not None:
        w, h = _vec2(res.label, entry[0], "tile_size", entry[1], entry[2])
        if w < 1 or h < 1 or w != int(w) or h != int(h):
            raise LevelError(f"{located(res.label, entry[1], entry[2])}: tile_size {w:g} x {h:g} is not a positive whole size")
        size = (int(w), int(h))
    polygons: dict[tuple[int, int, int, int], list[tuple[np.ndarray, bool]]] = {}
    sources: set[int] = set()
    scene_sources: set[int] = set()
    hazards: set[tuple[int, int, int, int]] = set()
    # A custom data layer named "hazard" (any case): tiles where it is true are hazards.
    hazard_layers = {
        int(m.group(1))
        for key, (value, _, _) in section.props.items()
        if (m := re.fullmatch(r"custom_data_layer_(\d+)/name", key))
        and isinstance(value, str) and value.strip().lower() == "hazard"
    }
    for key, (value, line, col) in section.props.items():
        m = re.fullmatch(r"sources/(\d+)", key)
        if m is None:
            continue
        sid = int(m.group(1))
        src_res, src = _lookup(res, value, root, label, line, col)
        kind = src.attrs.get("type") if src.tag != "resource" else src_res.sections[0].attrs.get("type")
        if kind == "TileSetScenesCollectionSource":
            scene_sources.add(sid)
            continue
        sources.add(sid)
        shapes: dict[tuple[int, int, int, int, int], dict[str, Any]] = {}
        for pkey, (pvalue, pline, pcol) in src.props.items():
            hm = _CUSTOM_KEY.match(pkey)
            if hm is not None and int(hm.group(4)) in hazard_layers and pvalue is True:
                hazards.add((sid, int(hm.group(1)), int(hm.group(2)), int(hm.group(3))))
            pm = _TILE_KEY.match(pkey)
            if pm is None:
                continue
            ax, ay, alt, layer, poly, what = pm.groups()
            shapes.setdefault((int(ax), int(ay), int(alt), int(layer), int(poly)), {})[what] = (pvalue, pline, pcol)
        for (ax, ay, alt, _layer, _poly), props in sorted(shapes.items()):
            if "points" not in props:
                continue
            pvalue, pline, pcol = props["points"]
            if not (isinstance(pvalue, Ctor) and pvalue.name == "PackedVector2Array"):
                raise LevelError(f"{located(src_res.label, pline, pcol)}: polygon points are not a PackedVector2Array")
            nums = pvalue.args
            if len(nums) % 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in nums):
                raise LevelError(f"{located(src_res.label, pline, pcol)}: polygon points are not pairs of finite numbers")
            if len(nums) < 6:
                continue  # fewer than 3 points: no area
            pts = np.array(nums, dtype=float).reshape(-1, 2)
            one_way = bool(props.get("one_way", (False,))[0] is True)
            polygons.setdefault((sid, ax, ay, alt), []).append((pts, one_way))
    return _TileSet(size, polygons, sources, scene_sources, hazards)


def _lookup(res: _Resource, ref: Any, root: Path, label: str, line: int, col: int) -> tuple[_Resource, Section]:
    """The section a ``SubResource("id")`` or ``ExtResource("id")`` names (an external file's
    ``[resource]``)."""
    if isinstance(ref, Ctor) and ref.name == "SubResource" and ref.args:
        sec = res.sub.get(str(ref.args[0]))
        if sec is None:
            raise LevelError(f"{located(res.label, line, col)}: SubResource({ref.args[0]!r}) is not in the file")
        return res, sec
    if isinstance(ref, Ctor) and ref.name == "ExtResource" and ref.args:
        rel = res.ext.get(str(ref.args[0]))
        if rel is None:
            raise LevelError(f"{located(res.label, line, col)}: ExtResource({ref.args[0]!r}) is not declared in the file")
        target = _resolve(f"{located(res.label, line, col)}", root, res.path, rel)
        other = _parse_file(target, f"{label}: resource {rel}" if res.label == label else f"{res.label}: resource {rel}")
        if other.main is None:
            raise LevelError(f"{other.label}: not a resource file (no [resource] section)")
        return other, other.main
    raise LevelError(f"{located(res.label, line, col)}: expected SubResource(...) or ExtResource(...)")


# --- cells ----------------------------------------------------------------------------------


def _tile_map_data(label: str, value: Any, line: int, col: int) -> np.ndarray:
    """``(n, 6)`` int array of cells from a TileMapLayer's ``tile_map_data``."""
    here = located(label, line, col)
    if not (isinstance(value, Ctor) and value.name == "PackedByteArray"):
        raise LevelError(f"{here}: tile_map_data is not a PackedByteArray")
    if len(value.args) == 1 and isinstance(value.args[0], str):
        try:
            raw = base64.b64decode(value.args[0], validate=True)
        except (binascii.Error, ValueError):
            raise LevelError(f"{here}: tile_map_data is not valid base64") from None
    else:
        if not all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 255 for v in value.args):
            raise LevelError(f"{here}: tile_map_data holds values that are not bytes (0-255)")
        raw = bytes(value.args)
    if not raw:
        return np.zeros((0, 6), dtype=np.int64)
    if len(raw) < 2:
        raise LevelError(f"{here}: tile_map_data is {len(raw)} byte; it starts with a 2-byte format version")
    (version,) = struct.unpack_from("<H", raw, 0)
    if version not in TILE_MAP_DATA_FORMATS:
        raise LevelError(
            f"{here}: tile_map_data format version {version} is not supported (paastar reads "
            f"{', '.join(map(str, TILE_MAP_DATA_FORMATS))})"
        )
    body = len(raw) - 2
    if body % 12:
        raise LevelError(
            f"{here}: tile_map_data is {len(raw)} bytes: 2 + 12 per cell does not divide "
            f"(truncated? {body // 12} whole cells and {body % 12} bytes left over)"
        )
    cells = np.frombuffer(raw, dtype="<u2", offset=2).reshape(-1, 6).astype(np.int64)
    cells[:, :2] = np.where(cells[:, :2] >= 0x8000, cells[:, :2] - 0x10000, cells[:, :2])
    return cells


def _old_tile_data(label: str, value: Any, line: int, col: int) -> np.ndarray:
    here = located(label, line, col)
    if not (isinstance(value, Ctor) and value.name == "PackedInt32Array"):
        raise LevelError(f"{here}: tile_data is not a PackedInt32Array")
    ints = value.args
    if not all(isinstance(v, int) and not isinstance(v, bool) and -(2**31) <= v < 2**32 for v in ints):
        raise LevelError(f"{here}: tile_data holds values that are not 32-bit integers")
    if len(ints) % 3:
        raise LevelError(f"{here}: tile_data has {len(ints)} integers; three a cell does not divide (truncated?)")
    raw = np.array([v & 0xFFFFFFFF for v in ints], dtype="<u4").tobytes()
    cells = np.frombuffer(raw, dtype="<u2").reshape(-1, 6).astype(np.int64)
    cells[:, :2] = np.where(cells[:, :2] >= 0x8000, cells[:, :2] - 0x10000, cells[:, :2])
    return cells


@dataclass
class _Layer:
    name: str
    node: str
    cells: np.ndarray
    tile_set: _TileSet
    offset: tuple[float, float]  # pixels
    data_line: int | None = None  # the line of a TileMapLayer's tile_map_data (None: TileMap or none)


@dataclass
class _Layout:
    """How a scene's cells were placed on the grid (for writing edits back)."""

    placed: list[tuple[_Layer, int, int]]  # layer, its offset in whole tiles
    lo: tuple[int, int]  # the Godot cell that is grid cell (0, 0)
    marks: list[tuple[int, int]]  # the markers' Godot cells
    overrides: dict[tuple[int, ...], Tile]


# --- the loader -----------------------------------------------------------------------------


def _value_overrides(label: str, options: EditorOptions) -> dict[tuple[int, ...], Tile]:
    """``[godot] values``: ``"SOURCE"`` (every tile of a TileSet source) or ``"SOURCE:X,Y"``
    (one atlas tile, any alternative) -> class, replacing what its polygons say."""
    out: dict[tuple[int, ...], Tile] = {}
    for key, name in options.values.items():
        m = re.fullmatch(r"\s*(\d+)\s*(?::\s*(\d+)\s*,\s*(\d+)\s*)?", key)
        if m is None:
            raise LevelError(
                f"{label}: values key {key!r} is not a TileSet source id or SOURCE:X,Y atlas "
                'coordinates (for example "2" or "2:0,1")'
            )
        tile = resolve_class(name, f"{label}: values")[0]
        out[tuple(int(g) for g in m.groups() if g is not None)] = tile
    return out


def _node_path(sec: Section) -> tuple[str, str | None]:
    name = str(sec.attrs.get("name", ""))
    parent = sec.attrs.get("parent")
    if parent is None:
        return ".", None
    parent = str(parent)
    return (name if parent == "." else f"{parent}/{name}"), parent


def load_godot(path: str | Path, options: EditorOptions = DEFAULT_OPTIONS) -> Level:
    """Load a Godot 4 scene (see the module docstring for the rules)."""
    return _load(path, options)[0]


def _load(path: str | Path, options: EditorOptions = DEFAULT_OPTIONS) -> tuple[Level, _Layout]:
    path = Path(path)
    label = str(path)
    scene = _parse_file(path, label)
    head = scene.sections[0]
    if head.tag != "gd_scene":
        kind = f"[{head.tag}]" + (f" {head.attrs.get('type')}" if head.attrs.get("type") else "")
        raise LevelError(f"{located(label, head.line)}: not a Godot scene (it starts with {kind})")
    fmt = head.attrs.get("format")
    if fmt not in SCENE_FORMATS:
        hint = " (a Godot 3 scene)" if fmt in (1, 2) else ""
        raise LevelError(
            f"{located(label, head.line)}: scene format {fmt!r}{hint} is not supported "
            f"(paastar reads Godot 4 scenes, format {' or '.join(map(str, SCENE_FORMATS))})"
        )
    root = _project_root(path)
    warnings: list[str] = []

    positions: dict[str, tuple[float, float]] = {}
    odd_transform: set[str] = set()
    nodes: list[tuple[Section, str]] = []
    for sec in scene.sections:
        if sec.tag != "node":
            continue
        npath, parent = _node_path(sec)
        base = positions.get(parent, (0.0, 0.0)) if parent is not None else (0.0, 0.0)
        if parent is not None and parent in odd_transform:
            odd_transform.add(npath)
        entry = sec.props.get("position")
        x, y = _vec2(label, entry[0], "position", entry[1], entry[2]) if entry else (0.0, 0.0)
        positions[npath] = (base[0] + x, base[1] + y)
        if sec.get("rotation", 0) not in (0, 0.0) or sec.get("scale") not in (None, Ctor("Vector2", (1, 1))):
            odd_transform.add(npath)
        nodes.append((sec, npath))

    tile_sets: dict[tuple[int, str], _TileSet] = {}

    def tile_set_of(sec: Section) -> _TileSet:
        entry = sec.props.get("tile_set")
        if entry is None:
            raise LevelError(f"{located(label, sec.line)}: {sec.attrs.get('type')} {sec.attrs.get('name')!r} has no tile_set")
        key = (entry[1], repr(entry[0]))
        if key not in tile_sets:
            res, tsec = _lookup(scene, entry[0], root, label, entry[1], entry[2])
            tile_sets[key] = _tile_set(res, tsec, root, label)
        return tile_sets[key]

    layers: list[_Layer] = []
    ignored = {"bodies": 0, "instances": 0}
    for sec, npath in nodes:
        node_type = sec.attrs.get("type")
        name = str(sec.attrs.get("name", ""))
        if "instance" in sec.attrs:
            ignored["instances"] += 1
        if node_type in _BODY_TYPES:
            ignored["bodies"] += 1
        if node_type == "TileMapLayer":
            if sec.get("enabled", True) is False or sec.get("collision_enabled", True) is False:
                continue
            entry = sec.props.get("tile_map_data")
            cells = _tile_map_data(label, *entry) if entry else np.zeros((0, 6), dtype=np.int64)
            layers.append(_Layer(name, npath, cells, tile_set_of(sec), positions[npath], entry[1] if entry else None))
        elif node_type == "TileMap":
            tmfmt = sec.get("format", 1)
            has_layers = [k for k in sec.props if re.fullmatch(r"layer_\d+/tile_data", k)]
            if has_layers and tmfmt != 2:
                raise LevelError(
                    f"{located(label, sec.line)}: TileMap {name!r} data format {tmfmt!r} is not supported "
                    "(paastar reads Godot 4's format = 2)"
                )
            if sec.get("collision_enabled", True) is False:
                continue
            for key in sorted(has_layers, key=lambda k: int(k.split("/")[0][6:])):
                n = key.split("/")[0]
                if sec.get(f"{n}/enabled", True) is False:
                    continue
                value, line, col = sec.props[key]
                lname = str(sec.get(f"{n}/name", "") or n)
                layers.append(
                    _Layer(lname, f"{npath}:{n}", _old_tile_data(label, value, line, col), tile_set_of(sec), positions[npath])
                )
    if not layers:
        raise LevelError(f"{label}: no TileMapLayer or TileMap node in the scene")
    wanted = (options.layer or DEFAULT_LAYER).strip().lower()
    named = [ly for ly in layers if ly.name.strip().lower() == wanted]
    if options.layer is not None and not named:
        names = ", ".join(repr(ly.name) for ly in layers)
        raise LevelError(f"{label}: no tile map layer named {options.layer!r} (layers: {names})")
    chosen = named[:1] if named else [ly for ly in layers if ly.tile_set.has_physics()]
    if not chosen:
        raise LevelError(
            f"{label}: no tile map layer has physics (no collision polygons in its TileSet) and none "
            f"is named {wanted!r}; name the collision layer in the configuration"
        )
    tw, th = chosen[0].tile_set.tile_size
    for ly in chosen[1:]:
        if ly.tile_set.tile_size != (tw, th):
            raise LevelError(
                f"{label}: layers {chosen[0].name!r} and {ly.name!r} have different tile sizes "
                f"({tw}x{th} and {ly.tile_set.tile_size[0]}x{ly.tile_set.tile_size[1]} px)"
            )
    for ly in chosen:
        if ly.node in odd_transform:
            warnings.append(f"{label}: layer {ly.name!r} (or a parent) is rotated or scaled; read unrotated and unscaled")

    # Each layer's cells in a common frame of whole tiles.
    placed: list[tuple[_Layer, int, int]] = []
    for ly in chosen:
        dx, dy = ly.offset[0] / tw, ly.offset[1] / th
        if not (float(dx).is_integer() and float(dy).is_integer()):
            warnings.append(
                f"{label}: layer {ly.name!r} is placed at ({ly.offset[0]:g}, {ly.offset[1]:g}) px, not on the "
                f"{tw}x{th} grid; its cells are rounded to the nearest tile"
            )
        placed.append((ly, round(dx), round(dy)))

    marks = Markers(label, options)
    mark_px: list[tuple[str, float, float, str]] = []
    for sec, npath in nodes:
        role = marks.role(sec.attrs.get("name"))
        node_type = str(sec.attrs.get("type", ""))
        # A 2-D node (Marker2D, Node2D, Area2D, ...) or an instanced scene; a plain Node or a
        # Control has no place in the level.
        if role is None or (node_type and not node_type.endswith("2D")):
            continue
        x, y = positions[npath]
        if npath in odd_transform:
            warnings.append(f"{label}: {role} node {npath!r} (or a parent) is rotated or scaled; only positions are read")
        mark_px.append((role, x, y, f"node {npath!r} ({sec.attrs.get('type', 'instance')}) at ({x:g}, {y:g}) px"))
    mark_cells = [(role, foot_cell(x, y, tw, th), desc) for role, x, y, desc in mark_px]

    lo_x = min([int((ly.cells[:, 0] + dx).min()) for ly, dx, _ in placed if len(ly.cells)] + [c[0] for _, c, _ in mark_cells], default=None)
    if lo_x is None:
        raise LevelError(f"{label}: the tile map layers are empty")
    hi_x = max([int((ly.cells[:, 0] + dx).max()) for ly, dx, _ in placed if len(ly.cells)] + [c[0] for _, c, _ in mark_cells])
    lo_y = min([int((ly.cells[:, 1] + dy).min()) for ly, _, dy in placed if len(ly.cells)] + [c[1] for _, c, _ in mark_cells])
    hi_y = max([int((ly.cells[:, 1] + dy).max()) for ly, _, dy in placed if len(ly.cells)] + [c[1] for _, c, _ in mark_cells])
    width, height = hi_x - lo_x + 1, hi_y - lo_y + 1
    check_cells(label, width, height, "the tile map's bounding box")

    overrides = _value_overrides(label, options)
    rank_of = {Tile.EMPTY: 0, Tile.ONE_WAY: 1, Tile.SOLID: 2, Tile.HAZARD: 3}
    tile_of = np.array([Tile.EMPTY, Tile.ONE_WAY, Tile.SOLID, Tile.HAZARD], dtype=np.uint8)
    rank = np.zeros((height, width), dtype=np.uint8)
    unknown = 0
    scenes = 0
    for ly, dx, dy in placed:
        if not len(ly.cells):
            continue
        keys, inverse = np.unique(ly.cells[:, 2:], axis=0, return_inverse=True)
        ranks = np.zeros(len(keys), dtype=np.uint8)
        for i, (src, ax, ay, alt) in enumerate(keys.tolist()):
            if src in ly.tile_set.scene_sources:
                scenes += int((inverse.reshape(-1) == i).sum())
                continue
            forced = overrides.get((src, ax, ay), overrides.get((src,)))
            if forced is not None:
                ranks[i] = rank_of[forced]
                continue
            if src not in ly.tile_set.sources:
                unknown += int((inverse.reshape(-1) == i).sum())
                continue
            ranks[i] = rank_of[Tile(ly.tile_set.classify(src, ax, ay, alt))]
        cell_rank = ranks[inverse.reshape(-1)]
        cx = ly.cells[:, 0] + dx - lo_x
        cy = ly.cells[:, 1] + dy - lo_y
        np.maximum.at(rank, (cy, cx), cell_rank)
    grid = tile_of[rank]
    if unknown:
        warnings.append(f"{label}: {unknown} cells use a TileSet source that does not exist; read as empty")
    if scenes:
        warnings.append(f"{label}: {scenes} cells hold scene tiles, which paastar does not instance; read as empty")
    if ignored["bodies"] or ignored["instances"]:
        warnings.append(
            f"{label}: {ignored['bodies']} physics nodes outside tile maps and {ignored['instances']} instanced "
            "scenes (moving platforms, enemies, ...) are not read; only the tile map is judged"
        )
    warnings.append(f"{label}: the grid is the {width} x {height}-tile box around the tiles; cell (0, 0) is Godot cell ({lo_x}, {lo_y})")
    for role, (mx, my), desc in mark_cells:
        marks.add(role, (mx - lo_x, my - lo_y), desc)
    spawn, goal, mark_warnings = marks.finish(grid, width, height)
    warnings.extend(mark_warnings)
    level = Level(tiles=grid, source=label, spawn=spawn, goal=goal, warnings=tuple(dict.fromkeys(warnings)))
    return level, _Layout(placed, (lo_x, lo_y), [c for _, c, _ in mark_cells], overrides)
