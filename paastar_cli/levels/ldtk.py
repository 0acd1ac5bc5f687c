"""LDtk projects (``.ldtk``), with levels embedded or saved separately (``.ldtkl``).

Read against LDtk's own JSON documentation (docs/JSON_DOC.md in deepnight/ldtk, version 1.5.3)
with the standard library's JSON parser; no LDtk package is needed.

* **Versions.** ``jsonVersion`` from :data:`MIN_VERSION` (1.0.0, when ``intGridCsv`` became the
  only IntGrid encoding) up to, not including, :data:`MAX_VERSION` (1.6.0): the 1.x schema this
  reader was written against. A file outside the range is an error naming its version.
* **Levels.** A project is a world of levels; each is checked and reported as
  ``world.ldtk#Level_0`` (its identifier). Multi-world projects (``worlds``) are read the same
  way. A level saved separately is read from its ``externalRelPath``, which must stay inside
  the project's folder. A ``.ldtkl`` file given by itself is read through its project (the
  ``.ldtk`` next to its folder that lists it).
* **Collision.** The IntGrid layer named ``collision`` (case-insensitive; configurable), else
  the first IntGrid layer of the level. The grid is that layer's ``__cWid`` x ``__cHei``
  cells. Value ``0`` is empty; another value takes the class its identifier in
  ``defs.layers[].intGridValues`` names (``solid``, ``one_way``, ``hazard``, ``empty``,
  ``ladder``; see :mod:`~paastar_cli.levels.editor`), else SOLID. The configuration's
  ``values`` (by value, ``{2 = "ladder"}``, or by identifier, ``{dirt = "solid"}``) wins.
* **Spawn and goal.** Entities named ``spawn`` and ``goal`` (case-insensitive; configurable,
  e.g. ``Player`` and ``Door``) in any Entities layer, placed by the foot rule of
  :mod:`~paastar_cli.levels.editor` from ``px``, ``__pivot``, ``width``/``height`` and the layer
  offsets.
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
    identifier_class,
    number,
    read_json,
    resolve_class,
)
from .model import Level, Tile

SUFFIXES = (".ldtk", ".ldtkl")
MIN_VERSION = (1, 0, 0)
MAX_VERSION = (1, 6, 0)  # exclusive
SUPPORTED = "1.0.0 to 1.5.x"
DEFAULT_LAYER = "collision"


def _version(label: str, raw: Any) -> tuple[int, ...]:
    m = re.fullmatch(r"\s*(\d+)\.(\d+)(?:\.(\d+))?\S*\s*", raw) if isinstance(raw, str) else None
    if m is None:
        raise LevelError(f"{label}: LDtk jsonVersion {raw!r} is not a version number")
    version = tuple(int(g or 0) for g in m.groups())
    if not (MIN_VERSION <= version < MAX_VERSION):
        raise LevelError(
            f"{label}: LDtk jsonVersion {raw} is not supported (paastar reads {SUPPORTED})"
        )
    return version


def _project(path: Path) -> dict[str, Any]:
    label = str(path)
    data = read_json(path, label)
    if not isinstance(data, dict):
        raise LevelError(f"{label}: not an LDtk project (the top level is not an object)")
    if "jsonVersion" not in data:
        raise LevelError(f"{label}: not an LDtk project (no 'jsonVersion' key)")
    _version(label, data["jsonVersion"])
    return data


def _levels(label: str, data: dict[str, Any]) -> list[dict[str, Any]]:
    worlds = data.get("worlds") or []
    if not isinstance(worlds, list):
        raise LevelError(f"{label}: 'worlds' is not a list")
    raw = [lv for w in worlds if isinstance(w, dict) for lv in as_list(w.get("levels"))] if worlds else data.get("levels")
    if not isinstance(raw, list) or not all(isinstance(lv, dict) for lv in raw):
        raise LevelError(f"{label}: 'levels' is not a list of levels")
    if not raw:
        raise LevelError(f"{label}: the project has no levels")
    seen: set[str] = set()
    for i, lv in enumerate(raw):
        ident = lv.get("identifier")
        if not isinstance(ident, str) or not ident:
            raise LevelError(f"{label}: level {i} has no identifier")
        if ident in seen:
            raise LevelError(f"{label}: two levels named {ident!r}")
        seen.add(ident)
    return raw


def level_names(path: str | Path) -> list[str]:
    """The identifiers of a project's levels, in the file's order (a ``.ldtkl`` has one)."""
    path = Path(path)
    if path.suffix.lower() == ".ldtkl":
        return [project_of(path)[1]]
    return [lv["identifier"] for lv in _levels(str(path), _project(path))]


def project_of(level_file: Path) -> tuple[Path, str]:
    """The project that lists ``level_file`` (a ``.ldtkl``) and the level's identifier there."""
    label = str(level_file)
    data = read_json(level_file, label)
    if not isinstance(data, dict) or "layerInstances" not in data:
        raise LevelError(f"{label}: not an LDtk level file (no 'layerInstances')")
    candidates = [level_file.parent.parent / f"{level_file.parent.name}.ldtk"]
    candidates += sorted(p for p in level_file.parent.parent.glob("*.ldtk") if p not in candidates)
    target = level_file.resolve()
    for project in candidates:
        if not project.is_file():
            continue
        try:
            pdata = _project(project)
            levels = _levels(str(project), pdata)
        except LevelError:
            continue
        for lv in levels:
            rel = lv.get("externalRelPath")
            if isinstance(rel, str) and (project.parent / rel).resolve() == target:
                return project, lv["identifier"]
    raise LevelError(
        f"{label}: no LDtk project lists this level (looked for {candidates[0].name} and other "
        f".ldtk files in {level_file.parent.parent})"
    )


def _external(label: str, project: Path, lv: dict[str, Any]) -> list[Any]:
    rel = lv.get("externalRelPath")
    ident = lv["identifier"]
    if not isinstance(rel, str) or not rel:
        raise LevelError(f"{label}: level {ident!r} has no layers and no externalRelPath")
    root = project.parent.resolve()
    if Path(rel).is_absolute():
        raise LevelError(f"{label}: externalRelPath {rel!r} is absolute; LDtk writes paths relative to the project")
    target = (project.parent / rel).resolve()
    if not target.is_relative_to(root):
        raise LevelError(f"{label}: externalRelPath {rel!r} points outside the project's folder {root}")
    data = read_json(target, f"{label}: level file {project.parent / rel}")
    if not isinstance(data, dict):
        raise LevelError(f"{label}: level file {rel}: the top level is not an object")
    if data.get("identifier") not in (None, ident) and data.get("iid") != lv.get("iid"):
        raise LevelError(
            f"{label}: level file {rel} holds level {data.get('identifier')!r}, the project expects {ident!r}"
        )
    layers = data.get("layerInstances")
    if not isinstance(layers, list):
        raise LevelError(f"{label}: level file {rel} has no layerInstances list")
    return layers


def _int_grid_classes(
    label: str, layer_def: dict[str, Any] | None, options: EditorOptions, warnings: dict[int, str]
) -> dict[int, Tile]:
    """Value -> class for the values the layer's definition names; others are resolved lazily.
    ``warnings`` gets a warning per value whose class is only a stand-in (``ladder``)."""
    out: dict[int, Tile] = {}
    for entry in as_list((layer_def or {}).get("intGridValues")):
        if not isinstance(entry, dict) or isinstance(entry.get("value"), bool) or not isinstance(entry.get("value"), int):
            continue
        value, ident = entry["value"], entry.get("identifier")
        ident_s = str(ident) if ident else ""
        chosen = options.value_class(str(value), ident_s)
        if chosen is not None:
            tile, warn = resolve_class(chosen, f"{label}: values")
        else:
            found = identifier_class(ident_s)
            tile, warn = found if found is not None else (Tile.SOLID, None)
        if warn:
            warnings[value] = f"{label}: IntGrid value {value} ({ident_s or 'no identifier'}): {warn}"
        out[value] = tile
    return out


def _level(project: Path, data: dict[str, Any], lv: dict[str, Any], options: EditorOptions) -> Level:
    ident = lv["identifier"]
    label = f"{project}#{ident}"
    layers = lv.get("layerInstances")
    if layers is None:
        layers = _external(label, project, lv)
    if not isinstance(layers, list) or not all(isinstance(li, dict) for li in layers):
        raise LevelError(f"{label}: layerInstances is not a list of layers")
    grids = [li for li in layers if li.get("__type") == "IntGrid"]
    if not grids:
        names = ", ".join(repr(li.get("__identifier")) for li in layers) or "none"
        raise LevelError(f"{label}: no IntGrid layer to read collision from (layers: {names})")
    wanted = (options.layer or DEFAULT_LAYER).strip().lower()
    named = [li for li in grids if str(li.get("__identifier", "")).strip().lower() == wanted]
    if not named and options.layer is not None:
        names = ", ".join(repr(li.get("__identifier")) for li in grids)
        raise LevelError(f"{label}: no IntGrid layer named {options.layer!r} (IntGrid layers: {names})")
    layer = named[0] if named else grids[0]
    lname = layer.get("__identifier")
    what = f"IntGrid layer {lname!r}"
    w = number(label, layer.get("__cWid"), f"{what} __cWid", integer=True)
    h = number(label, layer.get("__cHei"), f"{what} __cHei", integer=True)
    gs = number(label, layer.get("__gridSize"), f"{what} __gridSize", integer=True)
    if gs < 1:
        raise LevelError(f"{label}: {what} has grid size {gs}")
    check_cells(label, int(w), int(h), what)
    w, h = int(w), int(h)
    csv = layer.get("intGridCsv")
    if not isinstance(csv, list):
        raise LevelError(f"{label}: {what} has no intGridCsv list (LDtk 1.0+ writes one)")
    if len(csv) != w * h:
        raise LevelError(f"{label}: {what} has {len(csv)} values; {w} x {h} needs {w * h}")
    if not all(type(v) is int for v in csv):  # numpy would quietly turn "1" or 1.5 into 1
        raise LevelError(f"{label}: {what} has values that are not whole numbers")
    try:
        values = np.array(csv, dtype=np.int64).reshape(h, w)
    except OverflowError:
        raise LevelError(f"{label}: {what} has values that are too large") from None
    if values.size and values.min() < 0:
        raise LevelError(f"{label}: {what} has a negative value {int(values.min())}")

    warnings: list[str] = []
    defs = as_dict(data.get("defs"))
    layer_defs = {
        d["uid"]: d for d in as_list(defs.get("layers")) if isinstance(d, dict) and isinstance(d.get("uid"), int)
    }
    uid = layer.get("layerDefUid")
    layer_def = layer_defs.get(uid) if isinstance(uid, int) else None
    if layer_def is None:  # older files: match by identifier
        layer_def = next((d for d in layer_defs.values() if d.get("identifier") == lname), None)
    stand_ins: dict[int, str] = {}
    classes = _int_grid_classes(label, layer_def, options, stand_ins)
    tiles = np.zeros((h, w), dtype=np.uint8)
    for value in np.unique(values).tolist():
        if value == 0:
            continue
        if value in stand_ins:  # only for values the level uses
            warnings.append(stand_ins[value])
        tile = classes.get(value)
        if tile is None:
            chosen = options.value_class(str(value))
            tile = resolve_class(chosen, f"{label}: values")[0] if chosen else Tile.SOLID
        tiles[values == value] = tile

    ox = number(label, layer.get("__pxTotalOffsetX", 0), f"{what} __pxTotalOffsetX")
    oy = number(label, layer.get("__pxTotalOffsetY", 0), f"{what} __pxTotalOffsetY")
    marks = Markers(label, options)
    for li in layers:
        if li.get("__type") != "Entities":
            continue
        ex = number(label, li.get("__pxTotalOffsetX", 0), "entity layer __pxTotalOffsetX")
        ey = number(label, li.get("__pxTotalOffsetY", 0), "entity layer __pxTotalOffsetY")
        for ent in as_list(li.get("entityInstances")):
            if not isinstance(ent, dict):
                continue
            role = marks.role(ent.get("__identifier"))
            if role is None:
                continue
            name = ent.get("__identifier")
            px = ent.get("px")
            if not (isinstance(px, list) and len(px) == 2):
                raise LevelError(f"{label}: entity {name!r} has no px position")
            x = number(label, px[0], f"entity {name!r} px[0]")
            y = number(label, px[1], f"entity {name!r} px[1]")
            pivot = ent.get("__pivot")
            if not (isinstance(pivot, list) and len(pivot) == 2):
                pivot = [0.5, 1.0]  # LDtk's default pivot: bottom-centre
            pvx = number(label, pivot[0], f"entity {name!r} __pivot[0]")
            pvy = number(label, pivot[1], f"entity {name!r} __pivot[1]")
            ew = number(label, ent.get("width", 0), f"entity {name!r} width")
            eh = number(label, ent.get("height", 0), f"entity {name!r} height")
            fx = x + ex + (0.5 - pvx) * ew - ox
            fy = y + ey + (1.0 - pvy) * eh - oy
            cell = foot_cell(fx, fy, gs, gs)
            marks.add(role, cell, f"entity {name!r} at ({x:g}, {y:g}) px in layer {li.get('__identifier')!r}")
    spawn, goal, mark_warnings = marks.finish(tiles, w, h)
    warnings.extend(mark_warnings)
    return Level(tiles=tiles, source=label, spawn=spawn, goal=goal, warnings=tuple(dict.fromkeys(warnings)))


def load_ldtk_levels(path: str | Path, options: EditorOptions = DEFAULT_OPTIONS) -> list[tuple[str, Level]]:
    """Every level of a project as ``(identifier, Level)``, in the file's order."""
    path = Path(path)
    if path.suffix.lower() == ".ldtkl":
        project, ident = project_of(path)
        return [(ident, load_ldtk(project, ident, options))]
    data = _project(path)
    return [(lv["identifier"], _level(path, data, lv, options)) for lv in _levels(str(path), data)]


def load_ldtk(path: str | Path, identifier: str | None = None, options: EditorOptions = DEFAULT_OPTIONS) -> Level:
    """One level of a project: ``identifier``, or the only level when it is ``None``. A
    ``.ldtkl`` file is its own level (``identifier`` must then be its own or ``None``)."""
    path = Path(path)
    if path.suffix.lower() == ".ldtkl":
        project, ident = project_of(path)
        if identifier not in (None, ident):
            raise LevelError(f"{path}: this level file holds {ident!r}, not {identifier!r}")
        path, identifier = project, ident
    data = _project(path)
    levels = _levels(str(path), data)
    if identifier is None:
        if len(levels) > 1:
            names = ", ".join(lv["identifier"] for lv in levels)
            raise LevelError(
                f"{path}: the project has {len(levels)} levels ({names}); name one as "
                f"{path}#{levels[0]['identifier']}"
            )
        return _level(path, data, levels[0], options)
    for lv in levels:
        if lv["identifier"] == identifier:
            return _level(path, data, lv, options)
    names = ", ".join(lv["identifier"] for lv in levels)
    raise LevelError(f"{path}: no level {identifier!r} in the project (levels: {names})")
