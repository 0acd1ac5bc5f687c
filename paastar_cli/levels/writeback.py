"""Writing tile edits back into a level file in its own format (``paastar fix``).

A :class:`Writer` is made for one level file before any repair is searched: it says which
tile classes it can write (:meth:`Writer.can_write`; the repair search proposes only those)
and turns a list of :class:`~paastar_cli.repair.TileEdit` into the new file's bytes, changing
only the edited tiles. Where the file's tile mapping cannot be inverted — the format is not
written, or a class has no tile to write — :func:`writer_for` (or :meth:`Writer.write` for a
single cell another layer decides) raises :class:`NotWritable`: one line saying why.

* **Text**: the edited characters replaced in place (every other byte kept).
* **PNG**: the edited tiles repainted in their class's first legend colour (pixels kept).
* **Tiled** (``.tmx``, ``.tmj``, Tiled ``.json``), finite orthogonal maps with a tile layer
  named ``collision`` (the loader's rule: that layer alone decides solidity). An edit sets
  that layer's tile: ``empty`` clears it (GID 0); another class gets the GID the layer
  already uses most for that class, else the first tileset tile that reads as it (a tile
  with no properties is solid; ``one_way``, ``hazard``, ``ladder`` bool properties). TMX
  keeps every other byte: CSV and ``<tile>`` data are edited number by number, base64 data
  (uncompressed, zlib or gzip) re-encoded in place. TMJ is written back as JSON with the
  same keys in the same order and only the edited entries of the layer's ``data`` changed
  (semantically identical; whitespace may differ from Tiled's). Not written: maps without a
  ``collision`` layer (solidity from tile properties in any layer: which layer an edit
  belongs to is ambiguous), infinite maps (chunks), zstd data, and a cell where another
  layer's hazard, ladder or one-way tile outranks the class asked for.
* **Ogmo Editor 3**: the collision layer's values at the edited cells (:class:`OgmoWriter`);
  the level is written back as the same JSON, keys in the same order, indented as it was.
* **LDtk**: the collision IntGrid layer's ``intGridCsv`` numbers at the edited cells, every
  other byte kept (:class:`LdtkWriter`); ``autoLayerTiles`` are left for LDtk to rebuild
  from its rules (see the class). A level saved in a ``.ldtkl`` file is written by giving
  that file.
* **Godot 4**: the collision ``TileMapLayer``'s ``tile_map_data`` string re-encoded with the
  edited cells (:class:`GodotWriter`); one layer only, the box kept.
"""

from __future__ import annotations

import base64
import gzip
import json
import re
import zlib
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..errors import LevelError
from .model import Tile

CLASS_NAMES = {Tile.EMPTY: "empty", Tile.SOLID: "solid", Tile.ONE_WAY: "one-way", Tile.HAZARD: "hazard",
               Tile.LADDER: "ladder", Tile.SPRING: "spring"}


class NotWritable(LevelError):
    """The level's format, or one edit, cannot be written back (one line: why)."""


class Edit(Protocol):
    """What a writer needs of an edit (:class:`~paastar_cli.repair.TileEdit` has it)."""

    x: int
    y: int
    to: str
    tile: Tile


class Writer(Protocol):
    """Writes edits back into one level file."""

    def can_write(self, tile: Tile) -> bool:
        """Whether an edit to ``tile`` can be written (the repair proposes only those)."""
        ...

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The file's new bytes with ``edits`` applied; raises :class:`NotWritable`."""
        ...


# Tiled ------------------------------------------------------------------------------------


class TiledWriter:
    """Edits of a finite Tiled map's ``collision`` tile layer (see the module docstring)."""

    def __init__(self, path: Path) -> None:
        from . import tiled as T

        self.path = path
        source = str(path)
        header, names_files = T._precheck(path)
        if header.infinite:
            raise NotWritable(f"{source}: paastar fix does not write infinite Tiled maps (their tiles are in chunks)")
        self.width, self.height = header.width, header.height
        self.text = path.read_bytes().decode("utf-8")
        self.is_xml = T._looks_xml(self.text) if path.suffix.lower() not in (".tmx", ".tmj") else path.suffix.lower() == ".tmx"
        tiled_map = T._parse_map(path, names_files)
        from pytiled_parser import TileLayer

        layers = [(layer, name) for layer, _, _, name in T._walk(tiled_map.layers) if isinstance(layer, TileLayer)]
        wanted = T.DEFAULT_COLLISION_LAYER
        matches = [i for i, (layer, _) in enumerate(layers) if str(layer.name).strip().lower() == wanted]
        if len(matches) != 1:
            raise NotWritable(
                f"{source}: paastar fix writes Tiled maps with one tile layer named {wanted!r}; this map takes "
                "solidity from tile properties in every layer, so which layer an edit belongs to is ambiguous"
            )
        self.index = matches[0]  # among the tile layers, in file order (groups walked)
        grids, _, _ = T._layer_grids(source, tiled_map, header, layers)
        self.tiles = T._Tiles(source, tiled_map.tilesets or {})
        self.grids = grids
        self.collision = grids[self.index]
        # Per cell, the strongest class the other layers give (they only add one-way,
        # hazard and ladder beside a collision layer).
        other = np.zeros((self.height, self.width), dtype=np.uint8)
        for i, ((_, name), gids) in enumerate(zip(layers, grids, strict=True)):
            if i != self.index:
                np.maximum(other, T._classify(source, gids, "overlay", self.tiles, name), out=other)
        self.other_rank = other
        self._rank_of_tile = {int(t): r for r, t in enumerate(T._RANK_TILE.tolist())}
        self.gid_for = self._gids(tiled_map)

    def _gids(self, tiled_map: Any) -> dict[int, int]:
        """Tile class -> the GID an edit to it writes in the collision layer."""
        from . import tiled as T

        out: dict[int, int] = {int(Tile.EMPTY): 0}
        used = Counter(int(g) for g in self.collision.ravel().tolist() if g)
        for gid, _ in sorted(used.items(), key=lambda kv: (-kv[1], kv[0])):
            flags = self.tiles.flags(gid)
            if flags is None:
                continue
            tile = int(T._RANK_TILE[flags.rank("collision")])
            out.setdefault(tile, gid)
        for firstgid in sorted(tiled_map.tilesets or {}):
            ts = tiled_map.tilesets[firstgid]
            for local in range(int(getattr(ts, "tile_count", 0) or 0)):
                flags = self.tiles.flags(firstgid + local)
                if flags is not None:
                    out.setdefault(int(T._RANK_TILE[flags.rank("collision")]), firstgid + local)
        return out

    def can_write(self, tile: Tile) -> bool:
        """Whether some tile of the map's tilesets reads as ``tile`` in the collision layer."""
        return int(tile) in self.gid_for

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The map's text with the collision layer's tiles at the edited cells replaced."""
        source = str(self.path)
        new = self.collision.copy()
        for e in edits:
            if not self.can_write(e.tile):
                raise NotWritable(f"{source}: no tile of the map's tilesets reads as {CLASS_NAMES[Tile(e.tile)]} in the collision layer")
            want = self._rank_of_tile[int(e.tile)]
            if int(self.other_rank[e.y, e.x]) > want:
                raise NotWritable(
                    f"{source}: cell {e.x},{e.y}: another tile layer puts a stronger tile there; "
                    f"the collision layer alone cannot make it {CLASS_NAMES[Tile(e.tile)]}"
                )
            new[e.y, e.x] = self.gid_for[int(e.tile)]
        changed = {(int(y), int(x)): int(new[y, x]) for y, x in np.argwhere(new != self.collision)}
        if self.is_xml:
            return _tmx_with(self.text, self.index, changed, self.width, source).encode("utf-8")
        return _tmj_with(self.text, self.index, changed, self.width, source).encode("utf-8")


_LAYER = re.compile(r"<layer\b[^>]*?(/?)>", re.S)
_DATA = re.compile(r"<data\b([^>]*)>(.*?)</data>", re.S)
_NUMBER = re.compile(r"\d+")
_TILE = re.compile(r"<tile\b([^>]*?)/>")


def _attrs(tag_body: str) -> dict[str, str]:
    import xml.etree.ElementTree as ET

    return dict(ET.fromstring(f"<x {tag_body}/>").attrib)


def _tmx_with(text: str, index: int, changed: dict[tuple[int, int], int], width: int, source: str) -> str:
    """The TMX text with the ``index``-th tile layer's tiles at ``changed`` (row, col) set."""
    layers = list(_LAYER.finditer(text))
    if index >= len(layers) or layers[index].group(1):
        raise NotWritable(f"{source}: the collision layer has no <data> to edit")
    data = _DATA.search(text, layers[index].end())
    nxt = layers[index + 1].start() if index + 1 < len(layers) else len(text)
    if data is None or data.start() > nxt:
        raise NotWritable(f"{source}: the collision layer has no <data> to edit")
    attrs = _attrs(data.group(1))
    body_start, body = data.start(2), data.group(2)
    enc, comp = attrs.get("encoding", "").strip(), attrs.get("compression", "").strip()
    flat = {r * width + c: gid for (r, c), gid in changed.items()}
    if enc == "csv":
        pieces, last = [], 0
        for i, m in enumerate(_NUMBER.finditer(body)):
            if i in flat:
                pieces += [body[last:m.start()], str(flat[i])]
                last = m.end()
        new_body = "".join(pieces) + body[last:]
    elif enc == "base64":
        new_body = _base64_with(body, comp, flat, source)
    elif enc == "":
        pieces, last = [], 0
        for i, m in enumerate(_TILE.finditer(body)):
            if i in flat:
                tag = f'<tile gid="{flat[i]}"/>' if flat[i] else "<tile/>"
                pieces += [body[last:m.start()], tag]
                last = m.end()
        new_body = "".join(pieces) + body[last:]
    else:
        raise NotWritable(f"{source}: the collision layer's data encoding {enc!r} is not written")
    return text[:body_start] + new_body + text[body_start + len(body):]


def _base64_with(body: str, comp: str, flat: dict[int, int], source: str) -> str:
    """Base64 layer data (``comp``: '', zlib or gzip) with tiles ``flat`` set, the text's
    leading and trailing whitespace kept."""
    raw = base64.b64decode("".join(body.split()))
    if comp == "zlib":
        raw = zlib.decompress(raw)
    elif comp == "gzip":
        raw = gzip.decompress(raw)
    elif comp:
        raise NotWritable(f"{source}: the collision layer's {comp} data is not written (only uncompressed, zlib, gzip)")
    gids = np.frombuffer(raw, dtype="<u4").copy()
    for i, gid in flat.items():
        gids[i] = gid
    out = gids.astype("<u4").tobytes()
    if comp == "zlib":
        out = zlib.compress(out)
    elif comp == "gzip":
        out = gzip.compress(out, mtime=0)
    lead = body[: len(body) - len(body.lstrip())]
    trail = body[len(body.rstrip()):]
    return lead + base64.b64encode(out).decode("ascii") + trail


def _tmj_with(text: str, index: int, changed: dict[tuple[int, int], int], width: int, source: str) -> str:
    doc = json.loads(text)
    found: list[dict] = []

    def walk(layers: Any) -> None:
        for layer in layers if isinstance(layers, list) else []:
            if isinstance(layer, dict):
                if layer.get("type") == "group":
                    walk(layer.get("layers"))
                elif layer.get("type") == "tilelayer":
                    found.append(layer)

    walk(doc.get("layers"))
    layer = found[index]
    flat = {r * width + c: gid for (r, c), gid in changed.items()}
    data = layer.get("data")
    if isinstance(data, list):
        for i, gid in flat.items():
            data[i] = gid
    elif isinstance(data, str) and layer.get("encoding") == "base64":
        layer["data"] = _base64_with(data, str(layer.get("compression", "") or ""), flat, source)
    else:
        raise NotWritable(f"{source}: the collision layer has no tile data to edit")
    indent = 1 if "\n " in text[:200] else None
    out = json.dumps(doc, indent=indent, ensure_ascii=False)
    return out + ("\n" if text.endswith("\n") else "")


# Ogmo -------------------------------------------------------------------------------------


class OgmoWriter:
    """Edits of an Ogmo Editor 3 level's collision layer (the loader's choice: the layer
    named by the configuration or ``collision``, else the first grid layer, else the first
    tile layer). ``empty`` writes the layer's empty value (``"0"``, ``-1``, ``[-1]``);
    another class the value the layer already uses most for it, else a value the project's
    legend or the configuration's ``values`` gives that class (an unmapped non-empty value
    is solid). The level is written back as the same JSON (keys in the same order), only the
    edited cells' values changed."""

    def __init__(self, path: Path, options: Any) -> None:
        from . import ogmo as O
        from .editor import as_dict, read_json, resolve_class

        self.path, self.options = path, options
        label = str(path)
        self.doc = read_json(path, label)
        self.text = path.read_bytes().decode("utf-8")
        layers = self.doc["layers"]
        kinds = [(ly, O._kind(ly)) for ly in layers]
        wanted = (options.layer or O.DEFAULT_LAYER).strip().lower()
        named = [ly for ly, k in kinds if k in ("grid", "tile") and str(ly.get("name", "")).strip().lower() == wanted]
        fallback = [ly for ly, k in kinds if k == "grid"] or [ly for ly, k in kinds if k == "tile"]
        self.layer = (named or fallback)[0]
        self.kind = O._kind(self.layer) or "grid"
        self.w, self.h = int(self.layer["gridCellsX"]), int(self.layer["gridCellsY"])
        self.key = next(k for k in ("grid", "data", "dataCoords", "grid2D", "data2D", "dataCoords2D") if k in self.layer)
        cells = O._cells_1d(label, "layer", self.layer, self.w, self.h, [])
        empty = {"grid": "0", "grid2D": "0", "data": -1, "data2D": -1, "dataCoords": [-1], "dataCoords2D": [-1]}[self.key]

        def key_of(v: Any) -> str | None:
            if v == empty:
                return None
            return f"{v[0]},{v[1]}" if isinstance(v, list) else str(v)

        def class_of(k: str) -> int:
            chosen = options.value_class(k)
            return int(resolve_class(chosen, f"{label}: values")[0]) if chosen else int(Tile.SOLID)

        self.value_for: dict[int, Any] = {int(Tile.EMPTY): empty}
        used = Counter(json.dumps(v) for v in cells if key_of(v) is not None)
        for raw, _ in sorted(used.items(), key=lambda kv: (-kv[1], kv[0])):
            seen = json.loads(raw)
            self.value_for.setdefault(class_of(key_of(seen) or ""), seen)
        # Values the level does not use yet: the project's legend, then the configuration.
        candidates: list[str] = []
        project = O._find_project(path)
        if project is not None and self.kind == "grid":
            pdata = read_json(project, f"{label}: project {project}")
            defs = {str(d.get("name")): d for d in (pdata.get("layers") or []) if isinstance(d, dict)}
            legend = as_dict(defs.get(str(self.layer.get("name")))).get("legend")
            candidates += [k for k in (legend or {}) if k != "0"]
        candidates += list(options.values)
        for k in candidates:
            if self.kind == "grid":
                v: Any = k
            elif self.key.startswith("dataCoords"):
                try:
                    v = [int(p) for p in k.split(",")]
                except ValueError:
                    continue
            else:
                try:
                    v = int(k)
                except ValueError:
                    continue
            self.value_for.setdefault(class_of(k), v)

    def can_write(self, tile: Tile) -> bool:
        """Whether some value of the layer reads as ``tile``."""
        return int(tile) in self.value_for

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The level's JSON with the collision layer's edited cells set."""
        for e in edits:
            if not self.can_write(e.tile):
                raise NotWritable(f"{self.path}: no value of the collision layer reads as {CLASS_NAMES[Tile(e.tile)]}")
            value = self.value_for[int(e.tile)]
            data = self.layer[self.key]
            if self.key.endswith("2D"):
                row = data[e.y]
                pad = self.value_for[int(Tile.EMPTY)]
                while len(row) <= e.x:  # a short row (a level resized smaller) padded empty
                    row.append(pad)
                row[e.x] = value
            else:
                data[e.y * self.w + e.x] = value
        return _json_like(self.text, self.doc).encode("utf-8")


def _json_like(text: str, doc: Any) -> str:
    """``doc`` as JSON indented the way ``text`` is (tabs, N spaces, or one line)."""
    m = re.search(r"\n([ \t]+)\S", text)
    indent: str | int | None = None if m is None else m.group(1)
    out = json.dumps(doc, indent=indent, ensure_ascii=False)
    return out + ("\n" if text.endswith("\n") else "")


# LDtk -------------------------------------------------------------------------------------


class LdtkWriter:
    """Edits of one LDtk level's collision IntGrid layer (the loader's choice: the IntGrid
    layer named by the configuration or ``collision``, else the first IntGrid layer).

    ``empty`` writes 0; another class the IntGrid value the layer already uses most for it,
    else the first value of the layer's definition (``defs.layers[].intGridValues``) that
    reads as it (identifier or configuration ``values``). Only the edited numbers of that
    layer's ``intGridCsv`` change: every other byte of the file is kept. A level saved in
    its own ``.ldtkl`` file is written by giving that file (the project's file does not hold
    its tiles).

    Auto-layer tiles (``autoLayerTiles`` of the IntGrid layer and of AutoLayers built from
    it) are LDtk's rendering of the IntGrid through the project's rules; paastar does not
    run those rules, so they are left as they were. LDtk re-runs a layer's rules when its
    IntGrid is edited in the editor; until the level is opened and re-saved in LDtk, a game
    that draws ``autoLayerTiles`` shows the old tiles at the edited cells while its
    collision (``intGridCsv``) is the repaired one."""

    def __init__(self, path: Path, ident: str | None, options: Any) -> None:
        from . import ldtk as L
        from .editor import as_dict, as_list, read_json, resolve_class

        label = f"{path}#{ident}" if ident else str(path)
        self.path = path
        if path.suffix.lower() == ".ldtkl":
            project, own = L.project_of(path)
            if ident not in (None, own):
                raise NotWritable(f"{path}: this level file holds {own!r}, not {ident!r}")
            pdata = L._project(project)
            self.text = path.read_bytes().decode("utf-8")
            doc = read_json(path, label)
            level = doc
        else:
            pdata = L._project(path)
            levels = L._levels(str(path), pdata)
            if ident is None:
                if len(levels) > 1:
                    raise NotWritable(f"{path}: the project has {len(levels)} levels; name one as {path}#{levels[0]['identifier']}")
                level = levels[0]
            else:
                found = [lv for lv in levels if lv["identifier"] == ident]
                if not found:
                    raise NotWritable(f"{path}: no level {ident!r} in the project")
                level = found[0]
            if level.get("layerInstances") is None:
                rel = level.get("externalRelPath")
                raise NotWritable(
                    f"{label}: the level is saved in its own file {rel!r}; give that file to paastar fix "
                    f"(paastar fix {path.parent / str(rel)} --write OUT)"
                )
            self.text = path.read_bytes().decode("utf-8")
            doc = pdata
        grids = [li for li in as_list(level.get("layerInstances")) if isinstance(li, dict) and li.get("__type") == "IntGrid"]
        if not grids:
            raise NotWritable(f"{label}: no IntGrid layer to write")
        wanted = (options.layer or L.DEFAULT_LAYER).strip().lower()
        named = [li for li in grids if str(li.get("__identifier", "")).strip().lower() == wanted]
        layer = named[0] if named else grids[0]
        self.layer, self.label = layer, label
        self.w = int(layer["__cWid"])
        # The layer's place among the file's ``intGridCsv`` arrays, in text order (a JSON
        # object's keys load in the file's order, so a walk of the document meets them so).
        holders: list[dict] = []

        def walk(node: Any) -> None:
            if isinstance(node, dict):
                if "intGridCsv" in node:
                    holders.append(node)
                for v in node.values():
                    walk(v)
            elif isinstance(node, list):
                for v in node:
                    walk(v)

        walk(doc)
        self.index = next(i for i, h in enumerate(holders) if h is layer)
        self.csv = list(layer["intGridCsv"])
        defs = as_dict(pdata.get("defs"))
        layer_defs = [d for d in as_list(defs.get("layers")) if isinstance(d, dict)]
        layer_def = next((d for d in layer_defs if d.get("uid") == layer.get("layerDefUid")), None)
        if layer_def is None:
            layer_def = next((d for d in layer_defs if d.get("identifier") == layer.get("__identifier")), None)
        classes = L._int_grid_classes(label, layer_def, options, {})

        def class_of(value: int) -> int:
            if value in classes:
                return int(classes[value])
            chosen = options.value_class(str(value))
            return int(resolve_class(chosen, f"{label}: values")[0]) if chosen else int(Tile.SOLID)

        self.value_for: dict[int, int] = {int(Tile.EMPTY): 0}
        used = Counter(v for v in self.csv if v)
        for value, _ in sorted(used.items(), key=lambda kv: (-kv[1], kv[0])):
            self.value_for.setdefault(class_of(value), value)
        for value in sorted(classes):  # values the definition names, in value order
            if value > 0:
                self.value_for.setdefault(class_of(value), value)

    def can_write(self, tile: Tile) -> bool:
        """Whether some IntGrid value of the layer reads as ``tile``."""
        return int(tile) in self.value_for

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The file's text with the layer's ``intGridCsv`` numbers at the edited cells set."""
        flat: dict[int, int] = {}
        for e in edits:
            if not self.can_write(e.tile):
                raise NotWritable(f"{self.label}: no IntGrid value of the layer reads as {CLASS_NAMES[Tile(e.tile)]}")
            flat[e.y * self.w + e.x] = self.value_for[int(e.tile)]
        arrays = list(_INT_GRID_CSV.finditer(self.text))
        if len(arrays) <= self.index:
            raise NotWritable(f"{self.label}: the layer's intGridCsv was not found in the file's text")
        m = arrays[self.index]
        body_start = m.end()
        body_end = self.text.index("]", body_start)
        body = self.text[body_start:body_end]
        pieces, last = [], 0
        for i, num in enumerate(_NUMBER.finditer(body)):
            if i in flat:
                pieces += [body[last:num.start()], str(flat[i])]
                last = num.end()
        new_body = "".join(pieces) + body[last:]
        return (self.text[:body_start] + new_body + self.text[body_end:]).encode("utf-8")


_INT_GRID_CSV = re.compile(r'"intGridCsv"\s*:\s*\[')


# Godot 4 ----------------------------------------------------------------------------------


class GodotWriter:
    """Edits of a Godot 4 scene's one collision ``TileMapLayer`` (the loader's choice: the
    layer named by the configuration or ``collision``, else every layer with physics — only
    one may be chosen). ``empty`` removes the cell from ``tile_map_data``; another class sets
    the cell to the tile (source, atlas coordinates, alternative) the layer already uses most
    for it, else the first tile of the TileSet that reads as it (its polygons, the ``hazard``
    custom data, ``[godot] values`` for a whole source or atlas tile). Only the
    ``PackedByteArray`` string of that layer changes (the cells kept in their order, a new
    cell appended); every other byte of the scene is kept. Not written: a scene whose
    collision comes from several layers, the older ``TileMap`` node, scene format 3 (bytes
    as a list), and an edit that would move the map's box (Godot's grid is the box around
    its tiles: removing an edge's last tile would shift every cell)."""

    def __init__(self, path: Path, options: Any) -> None:
        from . import godot as G

        self.path, self.label = path, str(path)
        level, layout = G._load(path, options)
        self.text = path.read_bytes().decode("utf-8")
        if len(layout.placed) != 1:
            names = ", ".join(repr(ly.name) for ly, _, _ in layout.placed)
            raise NotWritable(f"{path}: paastar fix writes one collision TileMapLayer; collision here comes from {names} "
                              "(name one 'collision', or set [godot] layer)")
        layer, dx, dy = layout.placed[0]
        if layer.data_line is None:
            raise NotWritable(f"{path}: layer {layer.name!r} is an older TileMap layer or has no tile_map_data; "
                              "paastar fix writes TileMapLayer nodes' tile_map_data")
        line = self.text.splitlines(keepends=True)[layer.data_line - 1]
        m = re.search(r'PackedByteArray\("([A-Za-z0-9+/=]*)"\)', line)
        if m is None:
            raise NotWritable(f"{path}:{layer.data_line}: tile_map_data is not a base64 PackedByteArray (scene format 4); not written")
        start = sum(len(x) for x in self.text.splitlines(keepends=True)[: layer.data_line - 1])
        self.span = (start + m.start(1), start + m.end(1))
        self.layer, self.shift = layer, (layout.lo[0] - dx, layout.lo[1] - dy)
        self.layout, self.size = layout, (level.width, level.height)
        ts = layer.tile_set

        def class_of(key: tuple[int, int, int, int]) -> int | None:
            src, ax, ay, _ = key
            if src in ts.scene_sources:
                return None
            forced = layout.overrides.get((src, ax, ay), layout.overrides.get((src,)))
            if forced is not None:
                return int(forced)
            if src not in ts.sources:
                return None
            return int(ts.classify(*key))

        self.key_for: dict[int, tuple[int, int, int, int] | None] = {int(Tile.EMPTY): None}
        used = Counter(tuple(int(v) for v in row) for row in layer.cells[:, 2:].tolist())
        for key, _ in sorted(used.items(), key=lambda kv: (-kv[1], kv[0])):
            c = class_of(key)  # type: ignore[arg-type]
            if c is not None and c != int(Tile.EMPTY):
                self.key_for.setdefault(c, key)  # type: ignore[arg-type]
        for key in sorted(set(ts.polygons) | set(ts.hazards)):
            c = class_of(key)
            if c is not None and c != int(Tile.EMPTY):
                self.key_for.setdefault(c, key)

    def can_write(self, tile: Tile) -> bool:
        """Whether some tile of the layer's TileSet reads as ``tile``."""
        return int(tile) in self.key_for

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The scene's text with the layer's ``tile_map_data`` cells at the edits set."""
        import struct

        cells = {(int(r[0]), int(r[1])): tuple(int(v) for v in r[2:]) for r in self.layer.cells.tolist()}
        for e in edits:
            if not self.can_write(e.tile):
                raise NotWritable(f"{self.label}: no tile of the layer's TileSet reads as {CLASS_NAMES[Tile(e.tile)]}")
            at = (e.x + self.shift[0], e.y + self.shift[1])
            key = self.key_for[int(e.tile)]
            if key is None:
                cells.pop(at, None)
            else:
                cells[at] = key
        dx, dy = self.layout.lo[0] - self.shift[0], self.layout.lo[1] - self.shift[1]
        xs = [x + dx for x, _ in cells] + [m[0] for m in self.layout.marks]
        ys = [y + dy for _, y in cells] + [m[1] for m in self.layout.marks]
        box = (min(xs, default=0), min(ys, default=0), max(xs, default=-1) - min(xs, default=0) + 1,
               max(ys, default=-1) - min(ys, default=0) + 1)
        if box != (*self.layout.lo, *self.size):
            raise NotWritable(f"{self.label}: the edits would change the map's box (Godot's grid is the box around its "
                              "tiles; removing an edge's last tile shifts every cell); apply them in the editor")
        raw = bytearray(struct.pack("<H", 0))
        for (x, y), (src, ax, ay, alt) in cells.items():  # dict order: old cells in place, new ones last
            raw += struct.pack("<hhHHHH", x, y, src, ax, ay, alt)
        a, b = self.span
        return (self.text[:a] + base64.b64encode(bytes(raw)).decode("ascii") + self.text[b:]).encode("utf-8")


# Choosing a writer --------------------------------------------------------------------------


class CallbackWriter:
    """A writer from two functions (text and PNG levels: :mod:`paastar_cli.pipeline`)."""

    def __init__(self, classes: Iterable[int], write) -> None:
        self.classes = {int(c) for c in classes}
        self._write = write

    def can_write(self, tile: Tile) -> bool:
        """Whether ``tile`` is one of the classes the level's legend can write."""
        return int(tile) in self.classes

    def write(self, edits: Sequence[Edit]) -> bytes:
        """The new file's bytes, from the writing function."""
        return self._write(edits)


def editor_writer(path: Path, editors: Any = None) -> Writer:
    """The writer of a Tiled map or an editor's level file, or :class:`NotWritable`
    (``editors``: format name -> :class:`~paastar_cli.levels.editor.EditorOptions`)."""
    from . import EDITOR_SUFFIXES, _json_kind, split_level_name

    base, ident = split_level_name(path)
    suffix = base.suffix.lower()
    if suffix in (".tmx", ".tmj") or (suffix == ".json" and _json_kind(base) == "tiled"):
        return TiledWriter(base)
    fmt = EDITOR_SUFFIXES.get(suffix)
    if fmt == "ogmo":
        from .editor import DEFAULT_OPTIONS

        return OgmoWriter(base, (editors or {}).get("ogmo", DEFAULT_OPTIONS))
    if fmt == "ldtk":
        from .editor import DEFAULT_OPTIONS

        return LdtkWriter(base, ident, (editors or {}).get("ldtk", DEFAULT_OPTIONS))
    if fmt == "godot":
        from .editor import DEFAULT_OPTIONS

        return GodotWriter(base, (editors or {}).get("godot", DEFAULT_OPTIONS))
    raise NotWritable(f"{path}: paastar fix cannot write this kind of level")
