"""Tiled maps: ``.tmx`` (XML) and ``.tmj`` (JSON), read with pytiled-parser.

The grid is the map's width x height in tiles, one cell a tile; only orthogonal maps are
read. A cell's class comes from the tile layers:

* **Collision layer.** The tile layer named ``collision_layer`` (default ``collision``;
  matched case-insensitively, also inside group layers). When it exists it alone decides
  solidity: a cell holding any tile there is SOLID, unless that tile's properties say
  otherwise (below). When the default name is absent, solidity comes from tiles whose
  tileset tile has the bool property ``solid`` = true, in any tile layer. A name passed
  explicitly must exist.
* **Tile properties** (bool custom properties of the tileset's tile, names matched
  case-insensitively): ``hazard`` = true makes the cell HAZARD, ``ladder`` = true makes it
  LADDER and ``one_way`` (or ``one-way``) = true makes it ONE_WAY, in whichever tile layer
  the tile is placed; in the collision layer they override the layer's plain solidity, and
  so does ``solid`` = false. On one tile, hazard beats ladder beats one-way beats solid. A
  property with one of these names that is not a bool is ignored with a warning.
* **Several layers on one cell**: the strongest class wins, HAZARD > SOLID > LADDER >
  ONE_WAY > EMPTY. Layer visibility is ignored (collision layers are often hidden in the editor), and
  so are tile-layer offsets (with a warning).

Spawn and goal are the objects named ``spawn`` and ``goal`` (case-insensitive) in any
object layer, normally point objects. An object marks the cell containing its *foot*, the
bottom-left corner of its box (a point is its own foot; Tiled already anchors tile objects
at the bottom-left; rotation is ignored), taken just above the foot: column
``floor(x / tilewidth)``, row ``ceil(y / tileheight) - 1``. So a point placed on the top
edge of a floor tile marks the cell standing on that floor, not the floor itself. Object
layer (and group) offsets are applied.

Infinite maps are read: the grid is the bounding box of all non-empty tiles of all tile
layers, and a warning says which Tiled tile is cell (0, 0).

Every problem raises :class:`~paastar_cli.errors.LevelError` with one line starting with the
map's path; XML and JSON syntax errors give ``line:col`` (of the map, or of the external
tileset that has them). The map header is checked (size against
:data:`~paastar_cli.levels.text.MAX_CELLS`, orientation) before pytiled-parser reads the
layers.
"""

from __future__ import annotations

import base64
import binascii
import bisect
import contextlib
import io
import json
import math
import os
import re
import stat
import xml.etree.ElementTree as ET
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import LevelError, located
from .model import Cell, Level, Tile
from .text import MAX_CELLS

DEFAULT_COLLISION_LAYER = "collision"
SUFFIXES = (".tmx", ".tmj")

# Tiled keeps flip/rotation flags in the four high bits of a GID (Tiled docs, "Global Tile
# IDs"); pytiled-parser 2.2 leaves them in layer data, so they are cleared here.
_GID_MASK = 0x0FFFFFFF

# Ranks for combining layers: the strongest class on a cell wins.
_EMPTY, _ONE_WAY, _LADDER, _SOLID, _HAZARD = 0, 1, 2, 3, 4
_RANK_TILE = np.array([Tile.EMPTY, Tile.ONE_WAY, Tile.LADDER, Tile.SOLID, Tile.HAZARD], dtype=np.uint8)

# What a map may make us read (issue 17, "decompression before trust"): the map file and each
# file it names (tilesets, object templates) at most these many bytes, and the tile data of
# all its layers and chunks together at most MAX_LAYER_TILES tiles, each layer's compressed
# data inflated only up to the size its header declares.
MAX_MAP_BYTES = 64 * 1024 * 1024
MAX_REFERENCED_BYTES = 16 * 1024 * 1024
MAX_LAYER_TILES = 4 * MAX_CELLS
# Pseudo-file systems whose entries may look like regular files (/proc/self/environ does).
_PSEUDO_ROOTS = ("/proc", "/sys", "/dev")

_PROPERTY_NAMES = {
    "solid": "solid", "one_way": "one_way", "one-way": "one_way", "hazard": "hazard",
    "ladder": "ladder",
}
_EPS = 1e-9  # in tiles: absorbs float noise in object coordinates at tile edges


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


# --- reading and syntax checks (before pytiled-parser sees the files) ----------------------


def _where(
    source: str, path: Path, line: int | None = None, col: int | None = None, what: str = "tileset"
) -> str:
    """Message prefix: the map's own ``path:line:col``, or for a file the map refers to, the
    map's path and then that file's ``path:line:col``."""
    here = located(str(path), line, col)
    return here if str(path) == source else f"{source}: {what} {here}"


def _regular_file(path: Path, source: str, limit: int, what: str = "tileset") -> None:
    """A file the map names must be a regular file (no device, FIFO, socket or /proc entry)
    of at most ``limit`` bytes; checked before it is opened, so a FIFO never blocks us."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise LevelError(f"{_where(source, path, what=what)}: no such file") from None
    except OSError as exc:
        raise LevelError(f"{_where(source, path, what=what)}: cannot read ({exc.strerror or exc})") from None
    if stat.S_ISDIR(st.st_mode):
        raise LevelError(f"{_where(source, path, what=what)}: is a directory, not a file")
    real = os.path.realpath(path)
    if not stat.S_ISREG(st.st_mode) or any(
        real == root or real.startswith(root + os.sep) for root in _PSEUDO_ROOTS
    ):
        raise LevelError(
            f"{_where(source, path, what=what)}: not a regular file (a device, FIFO, socket or system "
            "file); paastar reads only regular files"
        )
    if st.st_size > limit:
        raise LevelError(
            f"{_where(source, path, what=what)}: {st.st_size:,} bytes; paastar reads at most {limit:,} "
            "bytes from a Tiled file"
        )


def _read(path: Path, source: str, what: str = "tileset") -> str:
    _regular_file(path, source, MAX_MAP_BYTES if str(path) == source else MAX_REFERENCED_BYTES, what)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise LevelError(f"{_where(source, path, what=what)}: no such file") from None
    except IsADirectoryError:
        raise LevelError(f"{_where(source, path, what=what)}: is a directory, not a file") from None
    except OSError as exc:
        raise LevelError(f"{_where(source, path, what=what)}: cannot read ({exc.strerror or exc})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise LevelError(f"{_where(source, path, line, col, what)}: not UTF-8 text") from None


def _xml_error(exc: ET.ParseError) -> tuple[int | None, int | None, str]:
    """Line, 1-based column and message of an expat error."""
    line, col = getattr(exc, "position", (None, None))
    msg = re.sub(r":\s*line \d+, column \d+\s*$", "", str(exc))
    return line, None if col is None else col + 1, _one_line(msg)


def _parse_syntax(path: Path, text: str, is_xml: bool, source: str, what: str = "tileset") -> Any:
    """``text`` parsed as XML (the root element) or JSON; syntax errors become LevelErrors
    located in ``path``."""
    if is_xml:
        try:
            return ET.fromstring(text)
        except ET.ParseError as exc:
            line, col, msg = _xml_error(exc)
            raise LevelError(f"{_where(source, path, line, col, what)}: malformed XML ({msg})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        where = _where(source, path, exc.lineno, exc.colno, what)
        raise LevelError(f"{where}: malformed JSON ({exc.msg})") from None
    except RecursionError:
        raise LevelError(f"{_where(source, path, what=what)}: malformed JSON (nested too deeply)") from None


def _looks_xml(text: str) -> bool:
    return text.lstrip("\ufeff \t\r\n").startswith("<")


@dataclass(frozen=True)
class _Header:
    orientation: str
    width: int
    height: int
    tilewidth: int
    tileheight: int
    infinite: bool


def _int_field(source: str, raw: Any, name: str, is_xml: bool) -> int:
    what = "attribute" if is_xml else "key"
    if raw is None:
        raise LevelError(f"{source}: the map has no {name!r} {what}")
    if is_xml:
        try:
            return int(raw.strip())
        except ValueError:
            raise LevelError(f"{source}: map {what} {name}={raw!r} is not a whole number") from None
    if isinstance(raw, bool) or not isinstance(raw, int):
        raise LevelError(f"{source}: map {what} {name}={raw!r} is not a whole number")
    return raw


def _header(source: str, root: Any, is_xml: bool) -> _Header:
    if is_xml:
        if root.tag == "tileset":
            raise LevelError(f"{source}: this is a Tiled tileset (<tileset>), not a map")
        if root.tag != "map":
            raise LevelError(f"{source}: root element is <{root.tag}>, not a Tiled <map>")
        attrs = root.attrib
        infinite = attrs.get("infinite", "0").strip() == "1"
    else:
        if not isinstance(root, dict):
            raise LevelError(f"{source}: not a Tiled JSON map (the top level is not an object)")
        kind = root.get("type", "map")
        if kind == "tileset":
            raise LevelError(f'{source}: this is a Tiled tileset ("type": "tileset"), not a map')
        if kind != "map":
            raise LevelError(f'{source}: not a Tiled JSON map ("type" is {kind!r})')
        attrs = root
        infinite = bool(root.get("infinite", False))
    orientation = attrs.get("orientation", "orthogonal")
    h = _Header(
        orientation=str(orientation),
        width=_int_field(source, attrs.get("width"), "width", is_xml),
        height=_int_field(source, attrs.get("height"), "height", is_xml),
        tilewidth=_int_field(source, attrs.get("tilewidth"), "tilewidth", is_xml),
        tileheight=_int_field(source, attrs.get("tileheight"), "tileheight", is_xml),
        infinite=infinite,
    )
    if h.orientation != "orthogonal":
        raise LevelError(f"{source}: {h.orientation} map; paastar reads orthogonal Tiled maps only")
    if h.tilewidth < 1 or h.tileheight < 1:
        raise LevelError(f"{source}: tile size {h.tilewidth} x {h.tileheight} pixels is empty")
    if not h.infinite:
        if h.width < 1 or h.height < 1:
            raise LevelError(f"{source}: empty map ({h.width} x {h.height} tiles)")
        _check_cells(source, h.width, h.height, "map")
    return h


def _check_cells(source: str, width: int, height: int, what: str) -> None:
    if width * height > MAX_CELLS:
        raise LevelError(
            f"{source}: {what} is {width} x {height} tiles; paastar reads at most "
            f"{MAX_CELLS:,} cells"
        )


def _external_tilesets(root: Any, is_xml: bool) -> list[str]:
    if is_xml:
        return [ts.attrib["source"] for ts in root.findall("tileset") if "source" in ts.attrib]
    refs = root.get("tilesets") or []
    if not isinstance(refs, list):
        return []
    return [
        ts["source"] for ts in refs if isinstance(ts, dict) and isinstance(ts.get("source"), str)
    ]


def _templates(root: Any, is_xml: bool) -> list[str]:
    """The object templates the map's objects name."""
    if is_xml:
        return sorted({o.attrib["template"] for o in root.iter("object") if o.attrib.get("template")})
    out: set[str] = set()

    def walk(layers: Any) -> None:
        for layer in layers if isinstance(layers, list) else []:
            if not isinstance(layer, dict):
                continue
            walk(layer.get("layers"))
            for obj in layer.get("objects") or [] if isinstance(layer.get("objects"), list) else []:
                if isinstance(obj, dict) and isinstance(obj.get("template"), str) and obj["template"]:
                    out.add(obj["template"])

    walk(root.get("layers"))
    return sorted(out)


def _referenced(path: Path, ref: str, source: str, what: str) -> Any:
    """Check and parse a file the map names (``what``: tileset, template); its syntax errors
    are located in it, and nothing of its content appears in a message."""
    ref_path = path.parent / ref
    if not os.path.lexists(ref_path):
        raise LevelError(f"{source}: {what} {ref!r} not found (no such file {ref_path})")
    text = _read(ref_path, source, what)
    is_xml = _looks_xml(text)
    return ref_path, _parse_syntax(ref_path, text, is_xml, source, what), is_xml


def _precheck(path: Path) -> tuple[_Header, bool]:
    """Syntax of the map and of the files it names (tilesets, templates, and the tilesets
    the templates name), the map header, and each tile layer's declared size against its
    data (decoded with a cap) — all before pytiled-parser reads anything."""
    source = str(path)
    text = _read(path, source)
    suffix = path.suffix.lower()
    is_xml = suffix == ".tmx" if suffix in SUFFIXES else _looks_xml(text)
    root = _parse_syntax(path, text, is_xml, source)
    header = _header(source, root, is_xml)
    tilesets, templates = _external_tilesets(root, is_xml), _templates(root, is_xml)
    for ref in tilesets:
        _referenced(path, ref, source, "tileset")
    for ref in templates:
        t_path, t_root, t_xml = _referenced(path, ref, source, "template")
        if t_xml:
            t_refs = [ts.attrib.get("source") for ts in t_root.findall("tileset")]
        else:
            ts = t_root.get("tileset") if isinstance(t_root, dict) else None
            t_refs = [ts.get("source")] if isinstance(ts, dict) else []
        for t_ref in t_refs:
            if isinstance(t_ref, str) and t_ref:
                _referenced(t_path, t_ref, source, "tileset")
    _check_layer_data(source, root, is_xml, header)
    return header, bool(tilesets or templates)


# --- tile data, checked against the declared sizes before anything decodes it -------------


def _tile_layers_raw(root: Any, is_xml: bool):
    """``(name, width, height, encoding, compression, payload)`` for each tile layer's data
    and each chunk of it, straight from the parsed file (``payload`` is the base64 text or
    None for CSV / JSON arrays)."""
    if is_xml:
        for layer in root.iter("layer"):
            name = layer.attrib.get("name", "")
            data = layer.find("data")
            if data is None:
                continue
            enc, comp = data.attrib.get("encoding", ""), data.attrib.get("compression", "")
            chunks = data.findall("chunk")
            if chunks:
                for c in chunks:
                    yield (f"{name}' chunk '{c.attrib.get('x')},{c.attrib.get('y')}",
                           c.attrib.get("width"), c.attrib.get("height"), enc, comp, c.text or "")
            else:
                yield name, layer.attrib.get("width"), layer.attrib.get("height"), enc, comp, data.text or ""
        return

    def walk(layers: Any):
        for layer in layers if isinstance(layers, list) else []:
            if not isinstance(layer, dict):
                continue
            if layer.get("type") == "group":
                yield from walk(layer.get("layers"))
                continue
            if layer.get("type") != "tilelayer":
                continue
            name = str(layer.get("name", ""))
            enc, comp = layer.get("encoding", "") or "", layer.get("compression", "") or ""
            chunks = layer.get("chunks")
            if isinstance(chunks, list) and chunks:
                for c in chunks:
                    if isinstance(c, dict):
                        yield (f"{name}' chunk '{c.get('x')},{c.get('y')}", c.get("width"),
                               c.get("height"), enc, comp, c.get("data"))
            else:
                yield name, layer.get("width"), layer.get("height"), enc, comp, layer.get("data")

    yield from walk(root.get("layers"))


def _whole_attr(value: Any) -> int | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if isinstance(value, str) and value.strip().lstrip("-").isdigit():
        return int(value.strip())
    return None


def _check_layer_data(source: str, root: Any, is_xml: bool, header: _Header) -> None:
    """Each tile layer (and chunk) declares its size; its base64 data must decode to exactly
    4 bytes a tile of it, inflated at most that far (a 30 x 12 layer whose zlib data inflates
    to 400 MB is refused after 1,441 bytes), and all of them together hold at most
    :data:`MAX_LAYER_TILES` tiles."""
    total = 0
    for name, w_raw, h_raw, enc, comp, payload in _tile_layers_raw(root, is_xml):
        w = _whole_attr(w_raw) if w_raw is not None else header.width
        h = _whole_attr(h_raw) if h_raw is not None else header.height
        if w is None or h is None or w < 0 or h < 0:
            raise LevelError(f"{source}: layer '{name}' has size {_kind_of(w_raw)} x {_kind_of(h_raw)}; "
                             "it must be whole numbers of tiles")
        _check_cells(source, w, h, f"layer '{name}'")
        total += w * h
        if total > MAX_LAYER_TILES:
            raise LevelError(
                f"{source}: the map's tile layers hold more than {MAX_LAYER_TILES:,} tiles "
                "together; paastar reads at most that many"
            )
        if str(enc).strip() != "base64" or not isinstance(payload, str):
            continue  # CSV text or a JSON array: no bigger than the file itself
        try:
            raw = base64.b64decode("".join(payload.split()), validate=True)
        except (binascii.Error, ValueError):
            raise LevelError(f"{source}: layer '{name}': its data is not valid base64") from None
        need = 4 * w * h
        comp = str(comp).strip()
        if comp in ("zlib", "gzip"):
            d = zlib.decompressobj(zlib.MAX_WBITS | (16 if comp == "gzip" else 0))
            try:
                out = d.decompress(raw, need + 1)
            except zlib.error:
                raise LevelError(f"{source}: layer '{name}': its {comp} data is corrupt") from None
            if len(out) > need or d.unconsumed_tail:
                raise LevelError(
                    f"{source}: layer '{name}': its {comp} data inflates past the {w} x {h} "
                    f"tiles ({need:,} bytes) the layer declares"
                )
        elif comp == "":
            out = raw
        else:
            continue  # zstd and the like: pytiled-parser says what it cannot read
        if len(out) != need:
            raise LevelError(
                f"{source}: layer '{name}' has {len(out) // 4:,} tiles of data; {w} x {h} "
                f"needs {w * h:,}"
            )


def _kind_of(value: Any) -> str:
    return "missing" if value is None else _kind(value)


# --- pytiled-parser -------------------------------------------------------------------------


def _describe(exc: BaseException, names_files: bool = False) -> str:
    """What went wrong inside pytiled-parser, in a line. When the map names other files
    (tilesets, templates) an exception's own text may quote their content, so only its type
    is shown then."""
    if isinstance(exc, KeyError):
        return f"missing attribute or key {exc.args[0]!r}" if exc.args else "missing attribute"
    if isinstance(exc, FileNotFoundError):
        return f"{exc.filename}: no such file (referenced by the map)"
    if isinstance(exc, ET.ParseError):
        line, col, msg = _xml_error(exc)
        return f"malformed XML in a file the map refers to, line {line}, column {col}: {msg}"
    if isinstance(exc, json.JSONDecodeError):
        return (
            f"malformed JSON in a file the map refers to, line {exc.lineno}, column "
            f"{exc.colno}: {exc.msg}"
        )
    text = _one_line(str(exc))
    if names_files:
        return f"{type(exc).__name__} in the map or a file it names"
    return f"{type(exc).__name__}: {text[:200]}" if text else type(exc).__name__


def _parse_map(path: Path, names_files: bool = True) -> Any:
    try:
        import pytiled_parser
    except ImportError:  # pragma: no cover - depends on the environment
        raise LevelError(
            f"{path}: reading Tiled maps needs pytiled-parser (pip install pytiled-parser)"
        ) from None
    try:
        # pytiled-parser 2.2 prints a debug line while resolving some object templates;
        # keep stdout clean for the JSON/SARIF reporters.
        with contextlib.redirect_stdout(io.StringIO()):
            return pytiled_parser.parse_map(path)
    except LevelError:
        raise
    except MemoryError:
        raise LevelError(f"{path}: out of memory reading the Tiled map") from None
    except Exception as exc:  # noqa: BLE001 - pytiled-parser signals bad data with many types
        raise LevelError(f"{path}: cannot read the Tiled map ({_describe(exc, names_files)})") from None


# --- tiles ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Flags:
    solid: bool | None = None
    one_way: bool = False
    hazard: bool = False
    ladder: bool = False

    def rank(self, role: str) -> int:
        """``role``: 'collision' (the collision layer), 'props' (no collision layer: any
        layer), 'overlay' (another layer beside a collision layer: only one-way/hazard)."""
        if self.hazard:
            return _HAZARD
        if self.ladder:
            return _LADDER
        if self.one_way:
            return _ONE_WAY
        if role == "collision":
            return _EMPTY if self.solid is False else _SOLID
        if role == "props" and self.solid:
            return _SOLID
        return _EMPTY


class _Tiles:
    """GID -> tile flags, with the warnings about misspelled property types."""

    def __init__(self, source: str, tilesets: dict[int, Any]) -> None:
        self.source = source
        for firstgid, ts in tilesets.items():
            # Tiled writes firstgid as a whole number >= 1; a null, string or fraction would
            # otherwise fail deep in the GID look-up (sorted/bisect on mixed types).
            name = getattr(ts, "name", None)
            if not _is_whole(firstgid) or firstgid < 1:
                raise LevelError(
                    f"{source}: tileset {name!r} has firstgid {firstgid!r}; Tiled's firstgid "
                    "is a whole number >= 1"
                )
            count = getattr(ts, "tile_count", 0)
            if not _is_whole(count) or count < 0:
                raise LevelError(
                    f"{source}: tileset {name!r} has tilecount {count!r}; it must be a whole "
                    "number >= 0"
                )
        self.tilesets = tilesets
        self.firstgids = sorted(tilesets)
        self.cache: dict[int, _Flags | None] = {}
        self.warnings: list[str] = []

    def flags(self, gid: int) -> _Flags | None:
        """``None`` when ``gid`` is in no tileset."""
        if gid not in self.cache:
            self.cache[gid] = self._lookup(gid)
        return self.cache[gid]

    def _lookup(self, gid: int) -> _Flags | None:
        i = bisect.bisect_right(self.firstgids, gid) - 1
        if i < 0:
            return None
        ts = self.tilesets[self.firstgids[i]]
        local = gid - ts.firstgid
        tile = (ts.tiles or {}).get(local)
        if tile is None:
            return _Flags() if 0 <= local < ts.tile_count else None
        values: dict[str, bool] = {}
        for name, value in (tile.properties or {}).items():
            key = _PROPERTY_NAMES.get(str(name).strip().lower())
            if key is None:
                continue
            if not isinstance(value, bool):
                self.warnings.append(
                    f"{self.source}: tileset {ts.name!r} tile {local}: property {name!r} is "
                    f"{value!r}, not a bool; ignored (make it a bool property in Tiled)"
                )
                continue
            values[key] = values.get(key, False) or value
        return _Flags(
            solid=values.get("solid"),
            one_way=values.get("one_way", False),
            hazard=values.get("hazard", False),
            ladder=values.get("ladder", False),
        )


def _walk(layers: list[Any], ox: float = 0.0, oy: float = 0.0, group: str = ""):
    """Leaf layers in draw order, with offsets accumulated through groups."""
    from pytiled_parser import LayerGroup

    for layer in layers or []:
        dx = float(layer.offset[0]) if layer.offset is not None else 0.0
        dy = float(layer.offset[1]) if layer.offset is not None else 0.0
        name = f"{group}/{layer.name}" if group else layer.name
        if isinstance(layer, LayerGroup):
            yield from _walk(layer.layers or [], ox + dx, oy + dy, name)
        else:
            yield layer, ox + dx, oy + dy, name


def _grid(source: str, rows: Any, width: int, height: int, what: str) -> np.ndarray:
    """A pytiled-parser row list as a ``(height, width)`` array of GIDs with flags cleared."""
    rows = rows or []
    count = sum(len(r) for r in rows)
    if count != width * height or len(rows) != height or any(len(r) != width for r in rows):
        raise LevelError(
            f"{source}: {what} has {count} tiles; {width} x {height} needs {width * height}"
        )
    try:
        gids = np.array(rows, dtype=np.int64).reshape(height, width)
    except (ValueError, OverflowError, TypeError):
        raise LevelError(f"{source}: {what} has tile ids that are not 32-bit numbers") from None
    if gids.size and (gids.min() < 0 or gids.max() > 0xFFFFFFFF):
        raise LevelError(f"{source}: {what} has tile ids that are not 32-bit numbers")
    return gids & _GID_MASK


def _layer_grids(source: str, tiled_map: Any, header: _Header, tile_layers: list[tuple[Any, str]]):
    """``(grids, origin, warnings)``: one GID array per tile layer, all the same shape, and the
    Tiled tile coordinates of cell (0, 0)."""
    w, h = header.width, header.height
    if not header.infinite:
        grids = []
        for layer, name in tile_layers:
            if layer.chunks:
                raise LevelError(f"{source}: layer {name!r} has chunks but the map is not infinite")
            if layer.size is not None and (layer.size.width, layer.size.height) != (w, h):
                raise LevelError(
                    f"{source}: layer {name!r} is {layer.size.width} x {layer.size.height} "
                    f"tiles; the map is {w} x {h}"
                )
            if layer.data is None:
                grids.append(np.zeros((h, w), dtype=np.int64))
            else:
                grids.append(_grid(source, layer.data, w, h, f"layer {name!r}"))
        return grids, (0, 0), []

    # Infinite map: chunks anywhere on the plane; the grid is the box around the tiles.
    chunked: list[list[tuple[int, int, np.ndarray]]] = []
    x0 = y0 = math.inf
    x1 = y1 = -math.inf
    for layer, name in tile_layers:
        pieces = []
        for chunk in layer.chunks or []:
            cx, cy = int(chunk.coordinates[0]), int(chunk.coordinates[1])
            cw, ch = int(chunk.size[0]), int(chunk.size[1])
            what = f"layer {name!r} chunk at ({cx}, {cy})"
            if cw < 1 or ch < 1:
                continue
            _check_cells(source, cw, ch, what)
            arr = _grid(source, chunk.data, cw, ch, what)
            ys, xs = np.nonzero(arr)
            if len(xs):
                x0, x1 = min(x0, cx + int(xs.min())), max(x1, cx + int(xs.max()))
                y0, y1 = min(y0, cy + int(ys.min())), max(y1, cy + int(ys.max()))
            pieces.append((cx, cy, arr))
        chunked.append(pieces)
    if x0 is math.inf:
        raise LevelError(f"{source}: infinite map with no tiles in any tile layer")
    bw, bh = int(x1 - x0 + 1), int(y1 - y0 + 1)
    _check_cells(source, bw, bh, "the tiles' bounding box")
    grids = []
    for pieces in chunked:
        grid = np.zeros((bh, bw), dtype=np.int64)
        for cx, cy, arr in pieces:
            # Clip the chunk to the box (it may stick out with empty cells).
            gx0, gy0 = max(cx, int(x0)), max(cy, int(y0))
            gx1, gy1 = min(cx + arr.shape[1], int(x1) + 1), min(cy + arr.shape[0], int(y1) + 1)
            if gx0 < gx1 and gy0 < gy1:
                part = arr[gy0 - cy : gy1 - cy, gx0 - cx : gx1 - cx]
                dst = grid[gy0 - int(y0) : gy1 - int(y0), gx0 - int(x0) : gx1 - int(x0)]
                np.copyto(dst, part, where=part != 0)
        grids.append(grid)
    warning = (
        f"{source}: infinite map: read as the {bw} x {bh}-tile box around its tiles; cell "
        f"(0, 0) is Tiled tile ({int(x0)}, {int(y0)})"
    )
    return grids, (int(x0), int(y0)), [warning]


def _classify(source: str, gids: np.ndarray, role: str, tiles: _Tiles, name: str) -> np.ndarray:
    values, inverse = np.unique(gids, return_inverse=True)
    ranks = np.zeros(len(values), dtype=np.uint8)
    for i, gid in enumerate(values.tolist()):
        if gid == 0:
            continue
        flags = tiles.flags(gid)
        if flags is None:
            ys, xs = np.nonzero(gids == gid)
            raise LevelError(
                f"{source}: layer {name!r}, cell ({int(xs[0])}, {int(ys[0])}): tile GID {gid} "
                "is in none of the map's tilesets"
            )
        ranks[i] = flags.rank(role)
    return ranks[inverse.reshape(gids.shape)]


# --- objects --------------------------------------------------------------------------------


def _is_whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _kind(value: Any) -> str:
    """What a JSON value is, for a message (the value itself only when it is short)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    text = repr(value)
    return text if len(text) <= 24 else f"a {type(value).__name__}"


def _num(source: str, obj: Any, what: str, value: Any) -> float:
    """A coordinate as a float; Tiled writes numbers, so null, strings, lists and objects
    are errors (JSON maps reach us unchecked by pytiled-parser)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        name = str(getattr(obj, "name", "") or "").strip() or "an"
        raise LevelError(
            f"{source}: {name} object (id {getattr(obj, 'id', '?')}) has {what} "
            f"{_kind(value)}, not a number"
        )
    return float(value)


def _foot(obj: Any, source: str = "map") -> tuple[float, float]:
    """Bottom-left corner of the object's box, in pixels (see the module docstring)."""
    from pytiled_parser.tiled_object import Point, Polygon, Polyline
    from pytiled_parser.tiled_object import Tile as TileObject

    x = _num(source, obj, "x", obj.coordinates[0])
    y = _num(source, obj, "y", obj.coordinates[1])
    if isinstance(obj, (Point, TileObject)):
        return x, y
    if isinstance(obj, (Polygon, Polyline)) and obj.points:
        xs = [_num(source, obj, "a point x", p[0]) for p in obj.points]
        ys = [_num(source, obj, "a point y", p[1]) for p in obj.points]
        return x + min(xs), y + max(ys)
    height = _num(source, obj, "height", obj.size[1]) if obj.size is not None else 0.0
    return x, y + height


def _markers(
    source: str,
    object_layers: list[tuple[Any, float, float, str]],
    header: _Header,
    origin: tuple[int, int],
    shape: tuple[int, int],
) -> dict[str, tuple[Cell, str]]:
    found: dict[str, tuple[Cell, str]] = {}
    tw, th = header.tilewidth, header.tileheight
    rows, cols = shape
    for layer, ox, oy, lname in object_layers:
        for obj in layer.tiled_objects or []:
            name = str(obj.name or "").strip().lower()
            if name not in ("spawn", "goal"):
                continue
            fx, fy = _foot(obj, source)
            fx, fy = fx + ox, fy + oy
            if not (math.isfinite(fx) and math.isfinite(fy)):
                raise LevelError(f"{source}: {name} object (id {obj.id}) has no finite position")
            cx = math.floor(fx / tw + _EPS) - origin[0]
            cy = math.ceil(fy / th - _EPS) - 1 - origin[1]
            desc = f"object id {obj.id} at ({fx:g}, {fy:g}) px in layer {lname!r}"
            if not (0 <= cx < cols and 0 <= cy < rows):
                raise LevelError(
                    f"{source}: {name} {desc} is outside the map: it marks cell ({cx}, {cy}) "
                    f"of a {cols} x {rows} grid"
                )
            if name in found:
                raise LevelError(f"{source}: two {name} objects: {found[name][1]} and {desc}")
            found[name] = ((cx, cy), desc)
    return found


# --- the loader -----------------------------------------------------------------------------


def load_tiled(path: str | Path, collision_layer: str | None = None) -> Level:
    """Load a Tiled map (see the module docstring for the rules).

    ``collision_layer`` names the tile layer that holds collision; ``None`` means the layer
    named ``collision`` if there is one, else the ``solid`` tile property.
    """
    path = Path(path)
    source = str(path)
    header, names_files = _precheck(path)
    tiled_map = _parse_map(path, names_files)
    warnings: list[str] = []

    leaves = list(_walk(tiled_map.layers))
    from pytiled_parser import ObjectLayer, TileLayer

    tile_layers = [(layer, name) for layer, _, _, name in leaves if isinstance(layer, TileLayer)]
    object_layers = [leaf for leaf in leaves if isinstance(leaf[0], ObjectLayer)]
    for layer, ox, oy, name in leaves:
        if isinstance(layer, TileLayer) and (ox or oy):
            warnings.append(
                f"{source}: tile layer {name!r} is drawn offset by ({ox:g}, {oy:g}) px; "
                "paastar reads tiles at their grid position"
            )

    wanted = (collision_layer or DEFAULT_COLLISION_LAYER).strip().lower()

    def named(layer: Any) -> bool:
        return str(layer.name).strip().lower() == wanted

    matches = [i for i, (layer, _) in enumerate(tile_layers) if named(layer)]
    others = [n for layer, _, _, n in leaves if not isinstance(layer, TileLayer) and named(layer)]
    if len(matches) > 1:
        names = " and ".join(repr(tile_layers[i][1]) for i in matches)
        raise LevelError(f"{source}: two tile layers named {wanted!r} ({names}); rename one")
    if not matches and collision_layer is not None:
        if others:
            raise LevelError(
                f"{source}: layer {others[0]!r} is not a tile layer; paastar reads collision "
                "from a tile layer"
            )
        names = ", ".join(repr(name) for _, name in tile_layers) or "none"
        raise LevelError(
            f"{source}: no tile layer named {collision_layer!r} (tile layers: {names})"
        )
    if not matches and others:
        warnings.append(
            f"{source}: layer {others[0]!r} is not a tile layer and is ignored; collision comes "
            "from the 'solid' tile property"
        )
    collision = matches[0] if matches else None

    grids, origin, grid_warnings = _layer_grids(source, tiled_map, header, tile_layers)
    warnings.extend(grid_warnings)
    if grids:
        shape = grids[0].shape
    else:
        shape = (header.height, header.width)
    tiles = _Tiles(source, tiled_map.tilesets or {})
    rank = np.zeros(shape, dtype=np.uint8)
    for i, ((_, name), gids) in enumerate(zip(tile_layers, grids, strict=True)):
        if collision is None:
            role = "props"
        else:
            role = "collision" if i == collision else "overlay"
        np.maximum(rank, _classify(source, gids, role, tiles, name), out=rank)
    warnings.extend(tiles.warnings)
    grid = _RANK_TILE[rank]
    if collision is None and not grid.any():
        warnings.append(
            f"{source}: no tile layer named {DEFAULT_COLLISION_LAYER!r} and no tile with a "
            "true 'solid', 'one_way' or 'hazard' property: every cell is empty"
        )

    marks = _markers(source, object_layers, header, origin, shape)
    for name, (cell, desc) in marks.items():
        if grid[cell[1], cell[0]] == Tile.SOLID:
            raise LevelError(
                f"{source}: {name} inside a solid: {desc} marks cell ({cell[0]}, {cell[1]}), "
                "which is solid (a point on a tile's top edge marks the cell above it)"
            )
    if "spawn" in marks and "goal" in marks and marks["spawn"][0] == marks["goal"][0]:
        raise LevelError(f"{source}: spawn and goal objects mark the same cell {marks['spawn'][0]}")
    return Level(
        tiles=grid,
        source=source,
        spawn=marks["spawn"][0] if "spawn" in marks else None,
        goal=marks["goal"][0] if "goal" in marks else None,
        warnings=tuple(dict.fromkeys(warnings)),
    )
