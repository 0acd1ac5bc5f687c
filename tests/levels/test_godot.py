"""Godot 4 scenes: tile_map_data and the older TileMap layers, the TileSet's physics polygons
and the partial-polygon rule, flip bits, spawn/goal nodes, res:// resolution, hostile files,
the shipped example and the real platformer demo in ../shared/corpus/editors."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paastar_cli.cli import app
from paastar_cli.commands.inputs import expand
from paastar_cli.errors import LevelError
from paastar_cli.exitcodes import EXIT_FAIL, EXIT_OK
from paastar_cli.levels import EditorOptions, Tile, load_level
from paastar_cli.levels.godot import load_godot

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "godot" / "levels" / "level.tscn"
CORPUS = ROOT.parent / "shared" / "corpus" / "editors" / "godot-platformer"
ENV = {"COLUMNS": "200", "NO_COLOR": "1", "TERM": "dumb"}
runner = CliRunner()
T = 16
FLIP_H, FLIP_V, TRANSPOSE = 1 << 12, 1 << 13, 1 << 14

# Atlas tiles of the test TileSet (16 px, points about the tile's centre):
# 0 full block; 1 a 4 px slab at the top (not one-way); 2 a 4 px bump at the bottom;
# 3 the bottom half; 4 a one-way plank (4 px, top); 5 no physics (decoration).
POLYGONS = {
    0: ("-8, -8, 8, -8, 8, 8, -8, 8", False),
    1: ("-8, -8, 8, -8, 8, -4, -8, -4", False),
    2: ("-8, 4, 8, 4, 8, 8, -8, 8", False),
    3: ("-8, 0, 8, 0, 8, 8, -8, 8", False),
    4: ("-8, -8, 8, -8, 8, -4, -8, -4", True),
}


def tileset_text(tile: int = T) -> str:
    lines = ['[gd_resource type="TileSet" load_steps=2 format=3]', "",
             '[sub_resource type="TileSetAtlasSource" id="atlas"]', f"texture_region_size = Vector2i({tile}, {tile})"]
    for ax in range(6):
        lines.append(f"{ax}:0/0 = 0")
        if ax in POLYGONS:
            pts, one_way = POLYGONS[ax]
            lines.append(f"{ax}:0/0/physics_layer_0/polygon_0/points = PackedVector2Array({pts})")
            if one_way:
                lines.append(f"{ax}:0/0/physics_layer_0/polygon_0/one_way = true")
    lines += ["", "[resource]", f"tile_size = Vector2i({tile}, {tile})",
              "physics_layer_0/collision_layer = 1", 'sources/0 = SubResource("atlas")', ""]
    return "\n".join(lines)


def cells_of(sketch: str, origin=(0, 0)) -> list[tuple[int, int, int, int, int, int]]:
    """``0``-``5`` an atlas tile, ``.`` empty; a trailing ``v``/``h``/``t`` is not used here:
    flips are given to :func:`tile_map_data` directly."""
    out = []
    for y, row in enumerate(sketch.split()):
        for x, ch in enumerate(row):
            if ch.isdigit():
                out.append((x + origin[0], y + origin[1], 0, int(ch), 0, 0))
    return out


def tile_map_data(cells, version: int = 0) -> str:
    raw = struct.pack("<H", version) + b"".join(struct.pack("<hhHHHH", *c) for c in cells)
    return base64.b64encode(raw).decode()


def scene(nodes: str, fmt: int = 4, ext: str = 'path="res://tiles.tres"') -> str:
    return (f'[gd_scene load_steps=2 format={fmt}]\n\n[ext_resource type="TileSet" {ext} id="1"]\n\n'
            f'[node name="Level" type="Node2D"]\n\n{nodes}')


def layer(name: str, data: str, extra: str = "") -> str:
    return (f'[node name="{name}" type="TileMapLayer" parent="."]\n'
            f'tile_map_data = PackedByteArray("{data}")\ntile_set = ExtResource("1")\n{extra}\n')


def marker(name: str, x: float, y: float, parent: str = ".") -> str:
    return f'[node name="{name}" type="Marker2D" parent="{parent}"]\nposition = Vector2({x}, {y})\n\n'


def project_dir(tmp_path: Path) -> Path:
    (tmp_path / "project.godot").write_text("config_version=5\n")
    (tmp_path / "tiles.tres").write_text(tileset_text())
    return tmp_path


def write_scene(folder: Path, text: str, name: str = "level.tscn") -> Path:
    p = folder / name
    p.write_text(text)
    return p


GROUND = """
......
......
000000
"""


def test_cells_and_markers(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    nodes = layer("Ground", tile_map_data(cells_of(GROUND))) + marker("Spawn", 8, 32) + marker("goal", 88, 32)
    level = load_godot(write_scene(d, scene(nodes)))
    # The grid is the box around the tiles and the markers (a Godot layer has no size).
    assert level.tiles.tolist() == [[0] * 6, [Tile.SOLID] * 6]
    assert level.spawn == (0, 0) and level.goal == (5, 0)


def test_partial_polygons_follow_the_documented_rule(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    level = load_godot(write_scene(d, scene(layer("L", tile_map_data(cells_of("012345"))))))
    assert level.tiles[0].tolist() == [
        Tile.SOLID,  # full
        Tile.SOLID,  # covers the top edge (a thin slab you stand on and bump into)
        Tile.EMPTY,  # a 4 px bump at the bottom: neither the top edge nor half the tile
        Tile.SOLID,  # exactly half the tile
        Tile.ONE_WAY,  # a one-way polygon
        Tile.EMPTY,  # no physics
    ]


def test_flip_bits_transform_the_polygons(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    cells = [(0, 0, 0, 2, 0, FLIP_V), (1, 0, 0, 1, 0, FLIP_V), (2, 0, 0, 2, 0, TRANSPOSE), (3, 0, 0, 2, 0, FLIP_H)]
    level = load_godot(write_scene(d, scene(layer("L", tile_map_data(cells)))))
    # The bottom bump flipped vertically is a top slab; the top slab flipped is a bottom bump;
    # transposed, the bump is a wall strip on the right (not half, not the top edge... but it
    # touches the top edge only over a quarter); flipped horizontally it is unchanged.
    assert level.tiles[0].tolist() == [Tile.SOLID, Tile.EMPTY, Tile.EMPTY, Tile.EMPTY]


def test_the_layer_named_collision_else_every_layer_with_physics(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    deco = tile_map_data(cells_of("5555"))
    walls = tile_map_data(cells_of("0..0"))
    floor = tile_map_data(cells_of("....\n4444"))
    nodes = layer("Decor", deco) + layer("Walls", walls) + layer("Floor", floor)
    both = load_godot(write_scene(d, scene(nodes)))
    assert both.tiles.tolist() == [[1, 0, 0, 1], [2, 2, 2, 2]]
    named = load_godot(write_scene(d, scene(layer("COLLISION", walls) + layer("Floor", floor))))
    assert named.tiles.tolist() == [[1, 0, 0, 1]]
    assert load_godot(write_scene(d, scene(nodes)), EditorOptions(layer="floor")).tiles.tolist() == [[2] * 4]
    with pytest.raises(LevelError, match=r"no tile map layer named 'Nope' \(layers: 'Decor', 'Walls', 'Floor'\)"):
        load_godot(write_scene(d, scene(nodes)), EditorOptions(layer="Nope"))


def test_disabled_layers_are_skipped(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    nodes = layer("A", tile_map_data(cells_of("0."))) + layer("B", tile_map_data(cells_of(".0")), "enabled = false")
    assert load_godot(write_scene(d, scene(nodes))).tiles.tolist() == [[1]]  # B's cell is not read


def test_positions_add_up_through_parents_and_layer_offsets(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    nodes = (layer("L", tile_map_data(cells_of(GROUND, origin=(-3, -10))), "position = Vector2(32, 0)")
             + '[node name="Markers" type="Node2D" parent="."]\nposition = Vector2(-16, -160)\n\n'
             + marker("Spawn", 24, 32, parent="Markers"))
    level = load_godot(write_scene(d, scene(nodes)))
    # The layer's cells are Godot cells x -1..4 (shifted 2 by its position), y -8; the
    # marker's foot is at (8, -128) px, Godot cell (0, -9): cell (1, 0) of the box.
    assert level.tiles.tolist() == [[0] * 6, [1] * 6] and level.spawn == (1, 0)
    assert any("cell (0, 0) is Godot cell (-1, -9)" in w for w in level.warnings)


def test_markers_outside_the_tiles_grow_the_grid(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    level = load_godot(write_scene(d, scene(layer("L", tile_map_data(cells_of("00"))) + marker("Goal", 8, -32))))
    assert (level.width, level.height) == (2, 4) and level.goal == (0, 0)


def test_older_tilemap_layers(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    def ints(cells):
        raw = b"".join(struct.pack("<hhHHHH", *c) for c in cells)
        return ", ".join(str(v) for v in struct.unpack(f"<{len(raw) // 4}i", raw))
    nodes = ('[node name="Map" type="TileMap" parent="."]\ntile_set = ExtResource("1")\nformat = 2\n'
             f'layer_0/name = "Deco"\nlayer_0/tile_data = PackedInt32Array({ints(cells_of("5555"))})\n'
             f'layer_1/name = "collision"\nlayer_1/tile_data = PackedInt32Array({ints(cells_of("0..0", origin=(-1, -1)))})\n\n')
    level = load_godot(write_scene(d, scene(nodes, fmt=3)))
    assert level.tiles.tolist() == [[1, 0, 0, 1]]


def test_format_3_writes_bytes_as_numbers(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    raw = base64.b64decode(tile_map_data(cells_of("00")))
    nodes = (f'[node name="L" type="TileMapLayer" parent="."]\ntile_map_data = PackedByteArray({", ".join(map(str, raw))})\n'
             'tile_set = ExtResource("1")\n')
    assert load_godot(write_scene(d, scene(nodes, fmt=3))).tiles.tolist() == [[1, 1]]


def test_an_embedded_tileset_and_a_scene_in_a_subfolder(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    (d / "levels").mkdir()
    # res:// resolves against the folder holding project.godot, not the scene's folder.
    p = write_scene(d / "levels", scene(layer("L", tile_map_data(cells_of("0.0")))))
    assert load_godot(p).tiles.tolist() == [[1, 0, 1]]
    embedded = tileset_text().replace("[resource]", '[sub_resource type="TileSet" id="ts"]')
    embedded = embedded.split("\n", 1)[1]  # no gd_resource header inside a scene
    text = ("[gd_scene format=4]\n" + embedded + '\n[node name="Level" type="Node2D"]\n\n'
            + layer("L", tile_map_data(cells_of("00"))).replace('ExtResource("1")', 'SubResource("ts")'))
    assert load_godot(write_scene(tmp_path, text, "embedded.tscn")).tiles.tolist() == [[1, 1]]


def test_nothing_is_executed_or_instanced(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    text = scene(layer("L", tile_map_data(cells_of("00"))) +
                 '[node name="Enemy" parent="." instance=ExtResource("9")]\n')
    text = text.replace('[node name="Level"', '[ext_resource type="Script" path="res://missing.gd" id="8"]\n'
                        '[ext_resource type="PackedScene" path="res://missing.tscn" id="9"]\n\n[node name="Level"')
    level = load_godot(write_scene(d, text))
    assert level.tiles.tolist() == [[1, 1]]
    assert any("1 instanced scenes" in w for w in level.warnings)


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda s: s.replace('PackedByteArray("', 'PackedByteArray("!!'), r":\d+:\d+: tile_map_data is not valid base64"),
        (lambda s: s.replace('PackedByteArray("AAA', 'PackedByteArray("AQA'), "format version 1 is not supported"),
        (lambda s: s.replace("format=4", "format=2"), "Godot 3 scene"),
        (lambda s: s.replace("res://tiles.tres", "res://../tiles.tres"), "points outside the project folder"),
        (lambda s: s.replace("res://tiles.tres", "/etc/passwd"), "is outside the project"),
        (lambda s: s.replace("res://tiles.tres", "res://nope.tres"), "no such file"),
        (lambda s: s.replace('ExtResource("1")', 'ExtResource("7")'), r'ExtResource\(\'7\'\) is not declared'),
        (lambda s: s.replace("[gd_scene", "[gd_resource"), "not a Godot scene"),
        (lambda s: s + '\n[node name="X" type="Node2D" parent="."]\nposition = Vector2(1, "a', "unterminated string"),
        (lambda s: s + "\nfoo = " + "[" * 200 + "]" * 200, "nested too deeply"),
        (lambda s: s.replace('type="TileMapLayer"', 'type="Node2D"'), "no TileMapLayer or TileMap node"),
    ],
)
def test_hostile_scenes_give_one_line_errors(tmp_path: Path, mutate, message: str) -> None:
    (tmp_path / "proj").mkdir()
    d = project_dir(tmp_path / "proj")
    (tmp_path / "tiles.tres").write_text(tileset_text())  # outside the project: must not be read
    text = mutate(scene(layer("L", tile_map_data(cells_of("00")))))
    with pytest.raises(LevelError, match=message) as err:
        load_level(write_scene(d, text))
    assert "\n" not in str(err.value) and str(d / "level.tscn") in str(err.value)


def test_truncated_and_oversized_data(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    good = base64.b64decode(tile_map_data(cells_of("00")))
    cut = base64.b64encode(good[:-5]).decode()
    with pytest.raises(LevelError, match=r"is 21 bytes: 2 \+ 12 per cell does not divide \(truncated\? 1 whole cells and 7"):
        load_godot(write_scene(d, scene(layer("L", cut))))
    far = tile_map_data([(-32768, -32768, 0, 0, 0, 0), (32767, 32767, 0, 0, 0, 0)])
    with pytest.raises(LevelError, match="paastar reads at most"):
        load_godot(write_scene(d, scene(layer("L", far))))


def test_bad_polygons_are_located_in_the_tileset(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    (d / "tiles.tres").write_text(tileset_text().replace("PackedVector2Array(-8, -8, 8, -8, 8, 8, -8, 8)",
                                                         "PackedVector2Array(-8, -8, 8)"))
    with pytest.raises(LevelError, match=r"resource res://tiles.tres:6:\d+: polygon points are not pairs"):
        load_godot(write_scene(d, scene(layer("L", tile_map_data(cells_of("00"))))))


def test_a_marker_inside_a_solid_is_an_error(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    with pytest.raises(LevelError, match="spawn inside a solid"):
        load_godot(write_scene(d, scene(layer("L", tile_map_data(cells_of(GROUND))) + marker("Spawn", 8, 40))))


def test_folders_list_only_scenes_with_a_tile_map(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    level = write_scene(d, scene(layer("L", tile_map_data(cells_of("00")))))
    write_scene(d, '[gd_scene format=3]\n\n[node name="Player" type="CharacterBody2D"]\n', "player.tscn")
    assert expand([d]) == [level]


def test_the_example() -> None:
    level = load_level(EXAMPLE)
    assert (level.width, level.height) == (26, 11)
    assert level.spawn == (2, 9) and level.goal == (21, 3)
    assert (level.tiles == Tile.ONE_WAY).sum() == 2
    assert not level.tiles[9, 16:22].any()  # grass tufts: 6 px bumps, not solid
    assert level.tiles[4, 18:23].all()  # half blocks: solid by the half rule
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code == EXIT_OK, r.output
    assert json.loads(r.stdout)["files"][0]["goal_reachable"] is True


# --- the real demo (skipped without ../shared) ------------------------------------------------

needs_corpus = pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/corpus/editors is absent")


@needs_corpus
def test_the_platformer_demo_loads() -> None:
    level = load_level(CORPUS / "level" / "level.tscn")
    # Its one TileMapLayer (named TileMapLayer) has physics, so it is read; 64 px tiles.
    assert (level.width, level.height) == (35, 24)
    assert level.spawn is None and level.goal is None  # the player lives in another scene
    assert (level.tiles == Tile.SOLID).sum() > 200
    assert (level.tiles == Tile.ONE_WAY).sum() >= 1  # source 9: one-way slope polygons
    assert any("instanced scenes" in w for w in level.warnings)  # moving platforms, coins


@needs_corpus
def test_the_platformer_demo_checks() -> None:
    r = runner.invoke(app, ["check", str(CORPUS), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    files = json.loads(r.stdout)["files"]
    # platform.tscn has no tile map and is not a level; level.tscn is checked in all-pairs mode.
    assert [Path(f["path"]).name for f in files] == ["level.tscn"]
    assert files[0]["mode"] == "all-pairs" and files[0]["ok"]


def test_the_godot_table_names_layer_and_nodes(tmp_path: Path) -> None:
    from paastar_cli.pipeline import load_configured, resolver

    d = project_dir(tmp_path)
    nodes = (layer("Walls", tile_map_data(cells_of("0..0"))) + layer("Floor", tile_map_data(cells_of("....\n4444")))
             + marker("PlayerStart", 24, 16) + marker("Exit", 40, 16))
    p = write_scene(d, scene(nodes))
    (d / "paastar.toml").write_text('[godot]\nlayer = "floor"\nspawn = "PlayerStart"\ngoal = "exit"\n')
    level = load_configured(p, resolver(None, False).resolve(p, None))
    assert level.tiles.tolist() == [[0] * 4, [2] * 4] and level.spawn == (1, 0) and level.goal == (2, 0)


@needs_corpus
def test_the_platformer_demo_checks_with_its_layer_named(tmp_path: Path) -> None:
    config = tmp_path / "paastar.toml"
    config.write_text('[godot]\nlayer = "TileMapLayer"\n')
    target = CORPUS / "level" / "level.tscn"
    r = runner.invoke(app, ["check", str(target), "--config", str(config), "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    (f,) = json.loads(r.stdout)["files"]
    assert (f["width"], f["height"]) == (35, 24) and f["mode"] == "all-pairs"


def test_configured_values_replace_the_polygons(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    p = write_scene(d, scene(layer("L", tile_map_data(cells_of("0245")))))
    level = load_godot(p, EditorOptions(values={"0:5,0": "hazard", "0:2,0": "solid"}))
    assert level.tiles[0].tolist() == [Tile.SOLID, Tile.SOLID, Tile.ONE_WAY, Tile.HAZARD]
    assert load_godot(p, EditorOptions(values={"0": "empty"})).tiles.sum() == 0
    with pytest.raises(LevelError, match="values key 'spikes' is not a TileSet source id"):
        load_godot(p, EditorOptions(values={"spikes": "hazard"}))


def test_a_hazard_custom_data_layer_makes_hazards(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    text = tileset_text().replace('[resource]\n', '[resource]\ncustom_data_layer_0/name = "Hazard"\ncustom_data_layer_0/type = 1\n')
    text = text.replace("5:0/0 = 0\n", "5:0/0 = 0\n5:0/0/custom_data_0 = true\n")
    text = text.replace("0:0/0 = 0\n", "0:0/0 = 0\n0:0/0/custom_data_0 = false\n")
    (d / "tiles.tres").write_text(text)
    level = load_godot(write_scene(d, scene(layer("L", tile_map_data(cells_of("05"))))))
    assert level.tiles[0].tolist() == [Tile.SOLID, Tile.HAZARD]


def test_only_2d_nodes_are_markers(tmp_path: Path) -> None:
    d = project_dir(tmp_path)
    nodes = (layer("L", tile_map_data(cells_of(GROUND))) + '[node name="Goal" type="Node" parent="."]\n\n'
             + '[node name="Spawn" parent="." instance=ExtResource("1")]\nposition = Vector2(8, 32)\n\n')
    level = load_godot(write_scene(d, scene(nodes)))
    assert level.goal is None and level.spawn == (0, 0)
