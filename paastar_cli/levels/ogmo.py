"""Ogmo Editor 3 levels (``.json``), with their project (``.ogmo``) when it is found.

* **Versions.** ``ogmoVersion`` 3.x (Ogmo Editor 2's XML ``.oel`` levels are another format).
* **Project.** The ``.ogmo`` file in the level's folder or one of the five folders above it
  (Ogmo's default ``directoryDepth``) whose ``levelPaths`` hold the level, else the nearest
  one. It gives the grid layers' legends and the entities' default size and origin; a level
  loads without it.
* **Collision.** The layer named ``collision`` (case-insensitive; configurable), else the first
  grid layer, else the first tile layer. The grid is that layer's ``gridCellsX`` x
  ``gridCellsY`` cells.

  - A grid layer (``grid``, or ``grid2D`` when the project's ``arrayMode`` is 2D): ``"0"`` is
    empty, any other value is solid unless the configuration's ``values`` maps it
    (``{"a" = "one_way"}``). With the project, a value not in the layer's legend is an error.
    Rows of ``grid2D`` shorter than ``gridCellsX`` (Ogmo writes them for levels resized
    smaller) are padded with empty cells and a warning.
  - A tile layer (``data`` / ``data2D`` tile ids, ``dataCoords`` / ``dataCoords2D`` tileset
    coordinates): ``-1`` is empty, any other tile is solid unless ``values`` maps its id
    (``{"5" = "hazard"}``) or, for coordinates, ``"x,y"``.
* **Spawn and goal.** Entities named ``spawn`` / ``goal`` (case-insensitive; configurable) in
  any entity layer, placed by the foot rule of :mod:`~paastar_cli.levels.editor` from ``x``,
  ``y``, the origin and the size (the level's values, else the project's entity definition).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import LevelError
from .editor import (
    DEFAULT_OPTIONS,
    EditorOptions,
    Markers,
    as_dict,
    as_list,
    check_cells,
    foot_cell,
    number,
    read_json,
    resolve_class,
)
from .model import Level, Tile

SUFFIXES = (".json",)
PROJECT_SUFFIX = ".ogmo"
DEFAULT_LAYER = "collision"
SUPPORTED = "3.x"
_SEARCH_DEPTH = 5


def _find_project(level: Path) -> Path | None:
    target = level.resolve()
    folders = [level.parent, *list(level.parent.parents)[:_SEARCH_DEPTH]]
    nearest = None
    for folder in folders:
        for project in sorted(folder.glob(f"*{PROJECT_SUFFIX}")):
            if not project.is_file():
                continue
            nearest = nearest or project
            try:
                data = read_json(project)
            except LevelError:
                continue
            for rel in as_list(data.get("levelPaths")) if isinstance(data, dict) else []:
                if isinstance(rel, str) and target.is_relative_to((project.parent / rel).resolve()):
                    return project
    return nearest


def _kind(layer: dict[str, Any]) -> str | None:
    for key, kind in (("grid", "grid"), ("grid2D", "grid"), ("data", "tile"), ("data2D", "tile"),
                      ("dataCoords", "tile"), ("dataCoords2D", "tile"), ("entities", "entity"), ("decals", "decal")):
        if key in layer:
            return kind
    return None


def _cells_1d(label: str, what: str, layer: dict[str, Any], w: int, h: int, warnings: list[str]) -> list[Any]:
    """The layer's cells as one row-major list, from whichever array the layer holds."""
    for key in ("grid", "data", "dataCoords"):
        if key in layer:
            data = layer[key]
            if not isinstance(data, list):
                raise LevelError(f"{label}: {what} {key!r} is not a list")
            if len(data) != w * h:
                raise LevelError(f"{label}: {what} has {len(data)} cells in {key!r}; {w} x {h} needs {w * h}")
            return data
    for key, empty in (("grid2D", "0"), ("data2D", -1), ("dataCoords2D", [-1])):
        if key in layer:
            rows = layer[key]
            if not isinstance(rows, list) or not all(isinstance(r, list) for r in rows):
                raise LevelError(f"{label}: {what} {key!r} is not a list of rows")
            if len(rows) != h:
                raise LevelError(f"{label}: {what} has {len(rows)} rows in {key!r}; gridCellsY is {h}")
            out: list[Any] = []
            short = []
            for y, row in enumerate(rows):
                if len(row) > w:
                    raise LevelError(f"{label}: {what} row {y} has {len(row)} cells; gridCellsX is {w}")
                if len(row) < w:
                    short.append(y)
                out.extend(row)
                out.extend([empty] * (w - len(row)))
            if short:
                rows_s = f"row {short[0]}" if len(short) == 1 else f"{len(short)} rows ({short[0]}..{short[-1]})"
                warnings.append(
                    f"{label}: {what}: {rows_s} shorter than gridCellsX = {w}, padded with empty cells"
                )
            return out
    raise LevelError(f"{label}: {what} holds no grid or tile data")


def _classify(
    label: str, what: str, kind: str, cells: list[Any], legend: dict[str, Any] | None, options: EditorOptions, w: int
) -> np.ndarray:
    out = np.zeros(len(cells), dtype=np.uint8)
    memo: dict[Any, int] = {}
    for i, v in enumerate(cells):
        if kind == "grid":
            if not isinstance(v, str):
                raise LevelError(f"{label}: {what} cell ({i % w}, {i // w}) is {v!r}, not a grid value string")
            key = v
            if key == "0":
                continue
        elif isinstance(v, list):  # tile coordinates
            if v == [-1]:
                continue
            if len(v) != 2 or not all(isinstance(c, int) and not isinstance(c, bool) and c >= 0 for c in v):
                raise LevelError(f"{label}: {what} cell ({i % w}, {i // w}) is {v!r}, not [x, y] tile coordinates")
            key = f"{v[0]},{v[1]}"
        else:
            if isinstance(v, bool) or not isinstance(v, int) or v < -1:
                raise LevelError(f"{label}: {what} cell ({i % w}, {i // w}) is {v!r}, not a tile id")
            if v == -1:
                continue
            key = str(v)
        if key not in memo:
            if kind == "grid" and legend is not None and key not in legend and key not in options.values:
                raise LevelError(
                    f"{label}: {what} cell ({i % w}, {i // w}) holds {key!r}, which is not in the project's "
                    f"legend for the layer (legend: {', '.join(map(repr, legend))})"
                )
            chosen = options.value_class(key)
            memo[key] = resolve_class(chosen, f"{label}: values")[0] if chosen else Tile.SOLID
        out[i] = memo[key]
    return out


def load_ogmo(path: str | Path, options: EditorOptions = DEFAULT_OPTIONS) -> Level:
    """Load an Ogmo Editor 3 level (see the module docstring for the rules)."""
    path = Path(path)
    label = str(path)
    data = read_json(path, label)
    if not isinstance(data, dict):
        raise LevelError(f"{label}: not an Ogmo level (the top level is not an object)")
    version = data.get("ogmoVersion")
    if version is None:
        raise LevelError(f"{label}: not an Ogmo Editor 3 level (no 'ogmoVersion' key)")
    if not (isinstance(version, str) and re.match(r"^\s*3(\.|$)", version)):
        raise LevelError(f"{label}: ogmoVersion {version!r} is not supported (paastar reads Ogmo Editor {SUPPORTED})")
    layers = data.get("layers")
    if not isinstance(layers, list) or not all(isinstance(ly, dict) for ly in layers):
        raise LevelError(f"{label}: 'layers' is not a list of layers")

    warnings: list[str] = []
    project_path = _find_project(path)
    project: dict[str, Any] = {}
    if project_path is not None:
        pdata = read_json(project_path, f"{label}: project {project_path}")
        project = pdata if isinstance(pdata, dict) else {}
    layer_defs = {str(d.get("name")): d for d in as_list(project.get("layers")) if isinstance(d, dict)}
    entity_defs = {str(d.get("name")): d for d in as_list(project.get("entities")) if isinstance(d, dict)}

    kinds = [(ly, _kind(ly)) for ly in layers]
    wanted = (options.layer or DEFAULT_LAYER).strip().lower()
    named = [ly for ly, k in kinds if k in ("grid", "tile") and str(ly.get("name", "")).strip().lower() == wanted]
    if not named and options.layer is not None:
        names = ", ".join(repr(ly.get("name")) for ly, k in kinds if k in ("grid", "tile")) or "none"
        raise LevelError(f"{label}: no grid or tile layer named {options.layer!r} (grid and tile layers: {names})")
    fallback = [ly for ly, k in kinds if k == "grid"] or [ly for ly, k in kinds if k == "tile"]
    if not named and not fallback:
        raise LevelError(f"{label}: no grid or tile layer to read collision from")
    layer = (named or fallback)[0]
    kind = _kind(layer) or "grid"
    lname = str(layer.get("name"))
    what = f"{kind} layer {lname!r}"
    w = int(number(label, layer.get("gridCellsX"), f"{what} gridCellsX", integer=True))
    h = int(number(label, layer.get("gridCellsY"), f"{what} gridCellsY", integer=True))
    cw = number(label, layer.get("gridCellWidth"), f"{what} gridCellWidth")
    ch = number(label, layer.get("gridCellHeight"), f"{what} gridCellHeight")
    if cw <= 0 or ch <= 0:
        raise LevelError(f"{label}: {what} has cells of {cw:g} x {ch:g} px")
    check_cells(label, w, h, what)
    lw, lh = data.get("width"), data.get("height")
    if isinstance(lw, (int, float)) and isinstance(lh, (int, float)) and (w * cw < lw - cw or h * ch < lh - ch):
        raise LevelError(
            f"{label}: {what} is {w} x {h} cells of {cw:g} x {ch:g} px, but the level is {lw:g} x {lh:g} px"
        )
    cells = _cells_1d(label, what, layer, w, h, warnings)
    legend_def = as_dict(layer_defs.get(lname)).get("legend") if kind == "grid" else None
    legend = legend_def if isinstance(legend_def, dict) else None
    tiles = _classify(label, what, kind, cells, legend, options, w).reshape(h, w)

    ox = number(label, layer.get("offsetX", 0), f"{what} offsetX")
    oy = number(label, layer.get("offsetY", 0), f"{what} offsetY")
    marks = Markers(label, options)
    for ly, k in kinds:
        if k != "entity":
            continue
        ex = number(label, ly.get("offsetX", 0), "entity layer offsetX")
        ey = number(label, ly.get("offsetY", 0), "entity layer offsetY")
        for ent in as_list(ly.get("entities")):
            if not isinstance(ent, dict):
                continue
            role = marks.role(ent.get("name"))
            if role is None:
                continue
            name = str(ent.get("name"))
            d = entity_defs.get(name, {})
            size, origin = as_dict(d.get("size")), as_dict(d.get("origin"))
            x = number(label, ent.get("x"), f"entity {name!r} x")
            y = number(label, ent.get("y"), f"entity {name!r} y")
            ew = number(label, ent.get("width", size.get("x", 0)), f"entity {name!r} width")
            eh = number(label, ent.get("height", size.get("y", 0)), f"entity {name!r} height")
            gx = number(label, ent.get("originX", origin.get("x", 0)), f"entity {name!r} originX")
            gy = number(label, ent.get("originY", origin.get("y", 0)), f"entity {name!r} originY")
            fx = x - gx + ew / 2 + ex - ox
            fy = y - gy + eh + ey - oy
            marks.add(role, foot_cell(fx, fy, cw, ch), f"entity {name!r} (id {ent.get('id')}) at ({x:g}, {y:g}) px")
    spawn, goal, mark_warnings = marks.finish(tiles, w, h)
    warnings.extend(mark_warnings)
    return Level(tiles=tiles, source=label, spawn=spawn, goal=goal, warnings=tuple(dict.fromkeys(warnings)))
