"""``paastar fix`` writes Tiled maps, Ogmo, LDtk and Godot 4 levels back in their own format (paastar_cli/levels/writeback.py):
the written map loads with exactly the suggested edits, and everything else is kept (TMX
byte for byte outside the edited numbers; TMJ as the same JSON). Formats whose tile mapping
is not inverted are one error line, exit 2, and nothing is written."""

from __future__ import annotations

import base64
import gzip
import json
import re
import shutil
import zlib
from pathlib import Path

import numpy as np
import pytest

from paastar_cli.levels import load_level
from paastar_cli.levels.model import Tile
from paastar_cli.levels.writeback import NotWritable, TiledWriter

ROOT = Path(__file__).resolve().parents[2]
TILED = ROOT / "examples" / "tiled"
EDITORS = ROOT.parent / "shared" / "corpus" / "editors"

# The example map's one-way platform (row 8, columns 16..21) taken away: the block on the
# right is then 6 cells above the floor, too high for the default 4-cell jump.
PLATFORM_ROW = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,2,2,2,2,2,2,1,1,1,1,1,1,1,1,"
BROKEN_ROW = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,1,1,1,1,1,1,1,1,"


def _copy(tmp_path: Path) -> Path:
    for f in TILED.iterdir():
        shutil.copy(f, tmp_path / f.name)
    return tmp_path


def _broken_tmx(tmp_path: Path) -> Path:
    d = _copy(tmp_path)
    text = (d / "level.tmx").read_text()
    assert PLATFORM_ROW in text
    (d / "broken.tmx").write_text(text.replace(PLATFORM_ROW, BROKEN_ROW, 1))
    return d / "broken.tmx"


def _encoded(tmx: Path, compression: str) -> Path:
    """``tmx`` with the collision layer's CSV re-encoded as base64 (``compression``: '',
    zlib, gzip)."""
    text = tmx.read_text()
    m = re.search(r'(<layer id="1" name="collision"[^>]*>\s*)<data encoding="csv">(.*?)</data>', text, re.S)
    assert m
    gids = np.array([int(n) for n in re.findall(r"\d+", m.group(2))], dtype="<u4").tobytes()
    if compression == "zlib":
        gids = zlib.compress(gids)
    elif compression == "gzip":
        gids = gzip.compress(gids, mtime=0)
    attr = f' compression="{compression}"' if compression else ""
    data = f'<data encoding="base64"{attr}>\n   {base64.b64encode(gids).decode()}\n  </data>'
    out = tmx.with_name(f"b64{compression}.tmx")
    out.write_text(text[: m.start()] + m.group(1) + data + text[m.end():])
    return out


def _fixed(cli, level: Path, out: Path) -> list[tuple[int, int]]:
    r = cli.expect(0, "fix", level, "--write", out)
    assert "the repaired level passes" in r.stdout, r.stdout
    before, after = load_level(level).tiles, load_level(out).tiles
    changed = sorted((int(x), int(y)) for y, x in np.argwhere(before != after))
    assert 1 <= len(changed) <= 3
    cli.expect(0, "check", out)
    return changed


def _edits_in(stdout: str) -> list[tuple[int, int]]:
    return sorted((int(x), int(y)) for x, y in re.findall(r"(\d+),(\d+) '[a-z-]+' -> '[a-z-]+'", stdout))


def test_tmx_csv_only_the_edited_numbers_change(cli, tmp_path: Path) -> None:
    broken = _broken_tmx(tmp_path)
    original = broken.read_bytes()
    cli.expect(1, "check", broken)
    out = tmp_path / "fixed.tmx"
    r = cli("fix", broken, "--write", out)
    changed = _fixed(cli, broken, out)
    assert changed == _edits_in(r.stdout)
    a, b = broken.read_text(), out.read_text()
    # Byte for byte the same but for one digit per edited cell (GIDs 0 -> 1 here).
    assert len(a) == len(b)
    diff = [i for i, (p, q) in enumerate(zip(a, b, strict=True)) if p != q]
    assert len(diff) == len(changed)
    lines = a[: diff[0]].count("\n")
    assert "<data encoding=\"csv\">" in "".join(a.splitlines(keepends=True)[lines - 12 : lines])
    assert broken.read_bytes() == original  # the input is untouched


@pytest.mark.parametrize("compression", ["", "zlib", "gzip"])
def test_tmx_base64_data_is_re_encoded_in_place(cli, tmp_path: Path, compression: str) -> None:
    level = _encoded(_broken_tmx(tmp_path), compression)
    out = tmp_path / "fixed.tmx"
    _fixed(cli, level, out)
    a, b = level.read_text(), out.read_text()
    data = re.compile(r"<data[^>]*>.*?</data>", re.S)
    assert data.split(a, maxsplit=1) == data.split(b, maxsplit=1)  # all but the collision data byte-identical
    assert re.search(r"<data[^>]*>", a).group(0) == re.search(r"<data[^>]*>", b).group(0)


def test_tmj_is_the_same_json_but_the_edited_tiles(cli, tmp_path: Path) -> None:
    d = _copy(tmp_path)
    doc = json.loads((d / "level.tmj").read_text())
    data = doc["layers"][0]["data"]
    for x in range(16, 22):
        data[8 * 30 + x] = 0
    broken = d / "broken.tmj"
    broken.write_text(json.dumps(doc, indent=1))
    out = tmp_path / "fixed.tmj"
    changed = _fixed(cli, broken, out)
    new = json.loads(out.read_text())
    got = new["layers"][0].pop("data")
    want = doc["layers"][0].pop("data")
    assert new == doc  # every other key and value, in the same order
    assert list(new) == list(doc)
    diff = sorted((i % 30, i // 30) for i, (p, q) in enumerate(zip(want, got, strict=True)) if p != q)
    assert diff == changed and all(got[y * 30 + x] == 1 for x, y in changed)  # the layer's solid GID


def test_writer_picks_a_gid_of_the_class_and_refuses_the_others(tmp_path: Path) -> None:
    w = TiledWriter(_broken_tmx(tmp_path))
    # tiles.tsx: 1 solid (no properties), 2 one-way, 3 hazard, 4 decoration (solid false).
    assert w.gid_for[int(Tile.SOLID)] == 1 and w.gid_for[int(Tile.ONE_WAY)] == 2 and w.gid_for[int(Tile.HAZARD)] == 3
    assert w.gid_for[int(Tile.EMPTY)] == 0
    assert not w.can_write(Tile.LADDER) and not w.can_write(Tile.SPRING)


def test_a_map_without_a_collision_layer_is_not_written(cli, tmp_path: Path) -> None:
    broken = _broken_tmx(tmp_path)
    renamed = broken.with_name("props.tmx")
    renamed.write_text(broken.read_text().replace('name="collision"', 'name="ground"'))
    out = tmp_path / "out.tmx"
    r = cli.expect(2, "fix", renamed, "--write", out)
    [line] = [ln for ln in r.output.splitlines() if ln.strip()]
    assert line.startswith(f"error: {renamed}: paastar fix writes Tiled maps with one tile layer named 'collision'")
    assert not out.exists()
    with pytest.raises(NotWritable):
        TiledWriter(renamed)


# Godot 4 ------------------------------------------------------------------------------------

GODOT = ROOT / "examples" / "godot"


def _cells_of(scene: Path) -> dict[tuple[int, int], tuple[int, ...]]:
    m = re.search(r'tile_map_data = PackedByteArray\("([^"]*)"\)', scene.read_text())
    assert m
    raw = base64.b64decode(m.group(1))
    assert raw[:2] == b"\0\0"
    cells = np.frombuffer(raw, dtype="<i2", offset=2).reshape(-1, 6)
    return {(int(c[0]), int(c[1])): tuple(int(v) & 0xFFFF for v in c[2:]) for c in cells}


def _broken_godot(tmp_path: Path) -> Path:
    """The example scene with its one-way platform (13..14, 6) taken out of tile_map_data
    by hand (the goal's block is then 6 cells up, a jump reaches 4)."""
    d = tmp_path / "godot"
    shutil.copytree(GODOT, d)
    scene = d / "levels" / "level.tscn"
    text = scene.read_text()
    m = re.search(r'tile_map_data = PackedByteArray\("([^"]*)"\)', text)
    assert m
    raw = base64.b64decode(m.group(1))
    rows = [raw[2 + i : 14 + i] for i in range(0, len(raw) - 2, 12)]
    # Grid (13, 6) and (14, 6) are Godot cells (11, 2) and (12, 2): the box starts at (-2, -4).
    keep = [r for r in rows if np.frombuffer(r[:4], dtype="<i2").tolist() not in ([11, 2], [12, 2])]
    assert len(keep) == len(rows) - 2
    broken = scene.with_name("broken.tscn")
    broken.write_text(text[: m.start(1)] + base64.b64encode(raw[:2] + b"".join(keep)).decode() + text[m.end(1):])
    return broken


def test_godot_fix_changes_only_the_layers_tile_map_data(cli, tmp_path: Path) -> None:
    broken = _broken_godot(tmp_path)
    original = broken.read_bytes()
    cli.expect(1, "check", broken)
    out = broken.with_name("fixed.tscn")
    r = cli("fix", broken, "--write", out)
    changed = _fixed(cli, broken, out)
    assert changed == _edits_in(r.stdout)
    data = re.compile(r'PackedByteArray\("[^"]*"\)')
    assert data.split(broken.read_text()) == data.split(out.read_text())  # every other byte kept
    old, new = _cells_of(broken), _cells_of(out)
    assert list(new)[: len(old)] == list(old)  # the old cells in their order, new ones appended
    diff = {k for k in set(old) | set(new) if old.get(k) != new.get(k)}
    assert sorted((x + 2, y + 4) for x, y in diff) == changed
    assert all(new[(x - 2, y - 4)] == (0, 0, 0, 0) for x, y in changed)  # the layer's solid tile
    assert broken.read_bytes() == original


def test_godot_writer_keeps_the_box_and_refuses_what_it_cannot_write(tmp_path: Path) -> None:
    from paastar_cli.levels.writeback import GodotWriter, editor_writer
    from paastar_cli.repair import TileEdit

    scene = _broken_godot(tmp_path)
    w = editor_writer(scene)
    assert isinstance(w, GodotWriter)
    assert w.write([]) == scene.read_bytes()  # nothing edited: the same bytes
    # tileset.tres: atlas (0, 0) solid, (1, 0) one-way; no hazard or ladder tile.
    assert w.key_for == {int(Tile.EMPTY): None, int(Tile.SOLID): (0, 0, 0, 0), int(Tile.ONE_WAY): (0, 1, 0, 0)}
    assert not w.can_write(Tile.HAZARD)
    out = scene.with_name("edited.tscn")
    out.write_bytes(w.write([TileEdit(13, 6, "empty", "one-way", Tile.ONE_WAY), TileEdit(9, 8, "solid", "empty", Tile.EMPTY)]))
    before, after = load_level(scene), load_level(out)
    assert sorted((int(x), int(y)) for y, x in np.argwhere(before.tiles != after.tiles)) == [(9, 8), (13, 6)]
    assert after.tiles[6, 13] == Tile.ONE_WAY and after.tiles[8, 9] == Tile.EMPTY
    # Clearing the whole left wall would shift every cell one column: refused.
    with pytest.raises(NotWritable, match="change the map's box"):
        w.write([TileEdit(0, y, "solid", "empty", Tile.EMPTY) for y in range(11)])


def test_godot_scene_with_two_collision_layers_is_refused_in_one_line(cli, tmp_path: Path) -> None:
    """Collision from two unnamed layers: which one an edit belongs to is ambiguous."""
    scene = _broken_godot(tmp_path)
    text = scene.read_text()
    m = re.search(r'\[node name="Collision" type="TileMapLayer"[^\n]*\n(?:[^\[\n][^\n]*\n)*', text)
    assert m
    layer = m.group(0)
    two = text.replace(layer, layer.replace('"Collision"', '"Ground"') + "\n" + layer.replace('"Collision"', '"Walls"'), 1)
    scene.write_text(two)
    cli.expect(1, "check", scene)  # it loads: collision from both layers
    out = scene.with_name("out.tscn")
    r = cli.expect(2, "fix", scene, "--write", out)
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "paastar fix writes one collision TileMapLayer" in lines[0], r.output
    assert "Traceback" not in r.output and not out.exists()


@pytest.mark.skipif(not EDITORS.is_dir(), reason="no ../shared/corpus/editors")
def test_godot_editor_saved_scene_round_trips(tmp_path: Path) -> None:
    """Godot's own saved platformer scene: an edit written back changes that cell only."""
    from paastar_cli.levels.writeback import editor_writer
    from paastar_cli.repair import TileEdit

    d = tmp_path / "godot"
    shutil.copytree(EDITORS / "godot-platformer", d)
    scene = d / "level" / "level.tscn"
    before = load_level(scene)
    w = editor_writer(scene)
    assert w.write([]) == scene.read_bytes()
    ys, xs = np.nonzero(before.tiles == Tile.EMPTY)
    spots = [(int(xs[i]), int(ys[i])) for i in (len(xs) // 3, len(xs) // 2)]
    out = scene.with_name("edited.tscn")
    out.write_bytes(w.write([TileEdit(x, y, "empty", "solid", Tile.SOLID) for x, y in spots]))
    after = load_level(out)
    assert sorted((int(c), int(r)) for r, c in np.argwhere(after.tiles != before.tiles)) == sorted(spots)
    assert (after.spawn, after.goal) == (before.spawn, before.goal)


def _first_level(project: Path) -> str:
    from paastar_cli.levels import world_members

    return world_members(project)[0]


# LDtk ---------------------------------------------------------------------------------------

LDTK = ROOT / "examples" / "ldtk" / "world.ldtk"


def _csv_of(doc: dict, ident: str) -> list[int]:
    [lv] = [lv for lv in doc["levels"] if lv["identifier"] == ident]
    return next(li for li in lv["layerInstances"] if li["__type"] == "IntGrid")["intGridCsv"]


def test_ldtk_fix_changes_only_the_edited_intgrid_numbers(cli, tmp_path: Path) -> None:
    project = tmp_path / "world.ldtk"
    shutil.copy(LDTK, project)
    original = project.read_bytes()
    level = f"{project}#Level_1"
    cli.expect(1, "check", level)
    out = tmp_path / "fixed.ldtk"
    r = cli.expect(0, "fix", level, "--write", out)
    assert "the repaired level passes" in r.stdout, r.stdout
    edits = _edits_in(r.stdout)
    assert 1 <= len(edits) <= 3
    before, after = load_level(level), load_level(f"{out}#Level_1")
    assert sorted((int(x), int(y)) for y, x in np.argwhere(before.tiles != after.tiles)) == edits
    assert (after.spawn, after.goal) == (before.spawn, before.goal)
    assert np.array_equal(load_level(f"{out}#Level_0").tiles, load_level(f"{project}#Level_0").tiles)
    cli.expect(0, "check", f"{out}#Level_1")
    # Every byte the same but for the edited cells' numbers (one digit each: 0 -> 1 here).
    a, b = original.decode(), out.read_text()
    assert len(a) == len(b)
    diff = [i for i, (p, q) in enumerate(zip(a, b, strict=True)) if p != q]
    assert len(diff) == len(edits)
    old, new = json.loads(a), json.loads(b)
    w = 20
    changed = sorted((i % w, i // w) for i, (p, q) in enumerate(zip(_csv_of(old, "Level_1"), _csv_of(new, "Level_1"), strict=True)) if p != q)
    assert changed == edits and all(_csv_of(new, "Level_1")[y * w + x] == 1 for x, y in edits)  # solid is value 1
    assert project.read_bytes() == original  # the input is untouched


def test_ldtk_in_place_writes_the_project_file_not_a_hash_path(cli, tmp_path: Path) -> None:
    project = tmp_path / "world.ldtk"
    shutil.copy(LDTK, project)
    before = load_level(f"{project}#Level_1").tiles
    cli.expect(2, "fix", f"{project}#Level_1", "--write", project)  # never over the input
    assert project.read_bytes() == LDTK.read_bytes()
    cli.expect(0, "fix", f"{project}#Level_1", "--in-place")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["world.ldtk"]
    after = load_level(f"{project}#Level_1").tiles
    assert 1 <= int((before != after).sum()) <= 3


def test_ldtk_writer_maps_classes_to_the_layers_values(tmp_path: Path) -> None:
    from paastar_cli.levels.writeback import LdtkWriter, editor_writer
    from paastar_cli.repair import TileEdit

    w = editor_writer(f"{LDTK}#Level_1")
    assert isinstance(w, LdtkWriter)
    # The definition: 1 solid, 2 one_way, 3 hazard; Level_1 uses no hazard, the definition gives it.
    assert w.value_for == {int(Tile.EMPTY): 0, int(Tile.SOLID): 1, int(Tile.ONE_WAY): 2, int(Tile.HAZARD): 3}
    assert not w.can_write(Tile.LADDER)
    with pytest.raises(NotWritable, match="no IntGrid value of the layer reads as ladder"):
        w.write([TileEdit(0, 0, "empty", "ladder", Tile.LADDER)])
    out = tmp_path / "edited.ldtk"
    out.write_bytes(w.write([TileEdit(0, 0, "empty", "hazard", Tile.HAZARD), TileEdit(3, 8, "solid", "empty", Tile.EMPTY)]))
    before, after = load_level(f"{LDTK}#Level_1").tiles, load_level(f"{out}#Level_1").tiles
    assert sorted((int(x), int(y)) for y, x in np.argwhere(before != after)) == [(0, 0), (3, 8)]
    assert after[0, 0] == Tile.HAZARD and after[8, 3] == Tile.EMPTY


@pytest.mark.skipif(not EDITORS.is_dir(), reason="no ../shared/corpus/editors")
def test_ldtk_editor_saved_projects_round_trip(tmp_path: Path) -> None:
    """LDtk's own sample projects: an edit written back changes that cell only, in every
    level; autoLayerTiles and every other byte outside the intGridCsv numbers are kept."""
    from paastar_cli.levels.writeback import editor_writer
    from paastar_cli.repair import TileEdit

    d = tmp_path / "ldtk"
    shutil.copytree(EDITORS / "ldtk", d)
    levels = [f"{d / 'Typical_2D_platformer_example.ldtk'}#{n}" for n in ("Your_typical_2D_platformer", "Top", "Bottom")]
    levels += [str(p) for p in sorted((d / "SeparateLevelFiles").glob("*.ldtkl"))]
    assert len(levels) >= 5
    for name in levels:
        base = Path(name.split("#")[0])
        before = load_level(name)
        ys, xs = np.nonzero(before.tiles == Tile.EMPTY)
        x, y = int(xs[len(xs) // 2]), int(ys[len(ys) // 2])
        w = editor_writer(name)
        assert w.can_write(Tile.SOLID) and w.can_write(Tile.EMPTY)
        original = base.read_bytes()
        data = w.write([TileEdit(x, y, "empty", "solid", Tile.SOLID)])
        base.write_bytes(data)  # over the copy: a .ldtkl is a level only where its project lists it
        try:
            after = load_level(name)
            assert sorted((int(c), int(r)) for r, c in np.argwhere(after.tiles != before.tiles)) == [(x, y)], name
            assert (after.spawn, after.goal) == (before.spawn, before.goal)
            a, b = json.loads(original), json.loads(data)
            assert _without_csv(a) == _without_csv(b), name  # autoLayerTiles included
            assert re.sub(rb"\d+", b"", original) == re.sub(rb"\d+", b"", data)  # only numbers changed
        finally:
            base.write_bytes(original)


def _without_csv(node):
    if isinstance(node, dict):
        return {k: (None if k == "intGridCsv" else _without_csv(v)) for k, v in node.items()}
    if isinstance(node, list):
        return [_without_csv(v) for v in node]
    return node


@pytest.mark.skipif(not EDITORS.is_dir(), reason="no ../shared/corpus/editors")
def test_ldtk_separate_level_named_through_its_project_is_refused(cli, tmp_path: Path) -> None:
    d = tmp_path / "ldtk"
    shutil.copytree(EDITORS / "ldtk", d)
    out = tmp_path / "out.ldtk"
    r = cli("fix", f"{d / 'SeparateLevelFiles.ldtk'}#World_Level_1", "--write", out, "--fail-on", "unreachable")
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert r.exit_code == 2 and len(lines) == 1 and "is saved in its own file" in lines[0], r.output
    assert not out.exists()


def _broken_ogmo(tmp_path: Path) -> Path:
    d = tmp_path / "ogmo"
    shutil.copytree(ROOT / "examples" / "ogmo", d)
    level = d / "levels" / "level.json"
    doc = json.loads(level.read_text())
    [layer] = [ly for ly in doc["layers"] if ly["name"] == "collision"]
    for x, y in [(7, 5), (8, 5), (9, 5), (7, 6), (7, 7)]:  # the stepping block: G is 5 rows up
        layer["grid"][y * layer["gridCellsX"] + x] = "0"
    broken = d / "levels" / "broken.json"
    broken.write_text(json.dumps(doc, indent=2) + "\n")
    return broken


def test_ogmo_grid_layer_is_the_same_json_but_the_edited_cells(cli, tmp_path: Path) -> None:
    broken = _broken_ogmo(tmp_path)
    cli.expect(1, "check", broken)
    out = broken.with_name("fixed.json")
    changed = _fixed(cli, broken, out)
    doc, new = json.loads(broken.read_text()), json.loads(out.read_text())
    layer = next(ly for ly in new["layers"] if ly["name"] == "collision")
    old = next(ly for ly in doc["layers"] if ly["name"] == "collision")
    w = old["gridCellsX"]
    diff = sorted((i % w, i // w) for i, (p, q) in enumerate(zip(old["grid"], layer["grid"], strict=True)) if p != q)
    assert diff == changed and all(layer["grid"][y * w + x] == "1" for x, y in changed)
    layer["grid"], old["grid"] = [], []
    assert new == doc and list(new) == list(doc)
    assert out.read_text().startswith('{\n  "ogmoVersion"')  # indented as the input was


@pytest.mark.skipif(not EDITORS.is_dir(), reason="no ../shared/corpus/editors")
def test_ogmo_editor_saved_level_round_trips(tmp_path: Path) -> None:
    """Ogmo's own uno.json (with its project): one edit written back changes that cell only."""
    from paastar_cli.levels.editor import DEFAULT_OPTIONS
    from paastar_cli.levels.writeback import OgmoWriter
    from paastar_cli.repair import TileEdit

    d = tmp_path / "ogmo"
    shutil.copytree(EDITORS / "ogmo", d)
    level = d / "uno.json"
    before = load_level(level)
    ys, xs = np.nonzero(before.tiles == Tile.EMPTY)
    x, y = int(xs[len(xs) // 2]), int(ys[len(ys) // 2])
    w = OgmoWriter(level, DEFAULT_OPTIONS)
    assert w.can_write(Tile.SOLID) and w.can_write(Tile.EMPTY)
    out = d / "edited.json"
    out.write_bytes(w.write([TileEdit(x, y, "empty", "solid", Tile.SOLID)]))
    after = load_level(out)
    assert sorted((int(c), int(r)) for r, c in np.argwhere(after.tiles != before.tiles)) == [(x, y)]
    assert after.tiles[y, x] == Tile.SOLID and (after.spawn, after.goal) == (before.spawn, before.goal)
