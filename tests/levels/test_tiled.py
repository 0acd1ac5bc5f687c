"""Tiled maps (.tmx / .tmj): collision layer and tile properties, spawn/goal objects, the
shipped example, and the errors for bad files."""

from __future__ import annotations

import base64
import json
import zlib
from pathlib import Path

import numpy as np
import pytest

from paastar_cli.errors import LevelError
from paastar_cli.levels import Tile, load_level
from paastar_cli.levels.tiled import load_tiled

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "tiled"
T = 16

# Test tileset: gid 1 ground (solid), 2 one-way, 3 spikes (hazard), 4 plain (no properties),
# 5 solid = false.
TSX = """\
<?xml version="1.0" encoding="UTF-8"?>
<tileset version="1.10" tiledversion="1.10.2" name="t" tilewidth="16" tileheight="16" tilecount="5" columns="5">
 <image source="t.png" width="80" height="16"/>
 <tile id="0"><properties><property name="solid" type="bool" value="true"/></properties></tile>
 <tile id="1"><properties><property name="one-way" type="bool" value="true"/></properties></tile>
 <tile id="2"><properties><property name="Hazard" type="bool" value="true"/></properties></tile>
 <tile id="4"><properties><property name="solid" type="bool" value="false"/></properties></tile>
</tileset>
"""
GIDS = {".": 0, "#": 1, "=": 2, "^": 3, "d": 4, "o": 5}


def sketch(text: str) -> list[list[int]]:
    return [[GIDS[c] for c in row] for row in text.split()]


def point(name: str, cell_x: float, floor_y: float) -> str:
    """A point object at the middle of column ``cell_x`` on the horizontal grid line ``floor_y``
    (so it marks the cell in row ``floor_y - 1``)."""
    x, y = cell_x * T + 8, floor_y * T
    return f'<object id="{{id}}" name="{name}" x="{x:g}" y="{y:g}"><point/></object>'


def write_tmx(
    tmp_path: Path,
    layers: dict[str, str],
    objects: list[str] = (),
    name: str = "map.tmx",
    tileset: str | None = TSX,
    header: str = 'orientation="orthogonal"',
) -> Path:
    grids = {k: sketch(v) for k, v in layers.items()}
    h = len(next(iter(grids.values())))
    w = len(next(iter(grids.values()))[0])
    body = []
    if tileset is not None:
        (tmp_path / "t.tsx").write_text(tileset)
    body.append(' <tileset firstgid="1" source="t.tsx"/>')
    for i, (lname, grid) in enumerate(grids.items(), start=1):
        csv = ",\n".join(",".join(map(str, row)) for row in grid)
        body.append(
            f' <layer id="{i}" name="{lname}" width="{w}" height="{h}">\n'
            f'  <data encoding="csv">\n{csv}\n</data>\n </layer>'
        )
    objs = "\n".join("  " + o.replace("{id}", str(i)) for i, o in enumerate(objects, start=1))
    body.append(f' <objectgroup id="{len(grids) + 1}" name="objects">\n{objs}\n </objectgroup>')
    text = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<map version="1.10" tiledversion="1.10.2" {header} renderorder="right-down" '
        f'width="{w}" height="{h}" tilewidth="{T}" tileheight="{T}" infinite="0" '
        f'nextlayerid="{len(grids) + 2}" nextobjectid="{len(objects) + 1}">\n'
        + "\n".join(body)
        + "\n</map>\n"
    )
    path = tmp_path / name
    path.write_text(text)
    return path


def classes(level) -> list[str]:
    return ["".join(".#=^"[t] for t in row) for row in level.tiles]


# --- the shipped example ---------------------------------------------------------------


def test_example_tmx_and_tmj_give_the_same_level():
    a = load_level(EXAMPLE / "level.tmx")
    b = load_level(EXAMPLE / "level.tmj")
    assert (a.width, a.height) == (30, 12)
    assert np.array_equal(a.tiles, b.tiles)
    assert (a.spawn, a.goal) == (b.spawn, b.goal) == ((1, 10), (26, 4))
    assert a.warnings == b.warnings == ()


def test_example_cells_are_as_authored():
    level = load_tiled(EXAMPLE / "level.tmx")
    t = level.tiles
    assert t[11].tolist() == [Tile.SOLID] * 30  # the ground row
    assert [t[10, x] for x in (7, 8, 9)] == [Tile.HAZARD] * 3  # spikes
    assert [t[8, x] for x in range(16, 22)] == [Tile.ONE_WAY] * 6  # the platform
    assert t[8, 15] == Tile.SOLID and t[8, 22] == Tile.SOLID  # walls either side
    assert t[5:11, 15].tolist() == [Tile.SOLID] * 4 + [Tile.EMPTY] * 2  # doorway under the wall
    # Decoration tiles (the 'decoration' layer) do not collide.
    assert t[10, 3] == Tile.EMPTY and t[4, 24] == Tile.EMPTY
    assert (t == Tile.ONE_WAY).sum() == 6 and (t == Tile.HAZARD).sum() == 3


def test_example_goal_needs_the_one_way_platform():
    """The shipped map is valid under the default physics, and only because the platform is
    one-way: jumped up through from the room below, then stood on."""
    from paastar_cli.analysis.levelcheck import check_level
    from paastar_cli.commands.common import build_problem
    from paastar_cli.levels import Level

    def goal_status(level):
        problem = build_problem(level, "1x1", None, None, None, None, None, 1, "floor")
        return check_level(problem, level.spawn, level.goal).goal_status

    level = load_tiled(EXAMPLE / "level.tmx")
    assert goal_status(level) == "reachable"
    for replacement in (Tile.EMPTY, Tile.SOLID):
        tiles = level.tiles.copy()
        tiles[tiles == Tile.ONE_WAY] = replacement
        assert goal_status(Level(tiles, spawn=level.spawn, goal=level.goal)) == "unreachable"


# --- collision layer and properties ----------------------------------------------------

MIXED = """\
.....
.d=^.
#d#o#
"""


def test_collision_layer_solid_unless_properties_say_otherwise(tmp_path):
    # In the collision layer a plain tile is solid; one-way, hazard and solid=false win.
    path = write_tmx(tmp_path, {"Collision": MIXED})  # the name matches case-insensitively
    assert classes(load_tiled(path)) == [".....", ".#=^.", "###.#"]


def test_without_collision_layer_solidity_comes_from_the_solid_property(tmp_path):
    path = write_tmx(tmp_path, {"ground": MIXED})
    level = load_tiled(path)
    # Plain tiles ('d') do not collide now; one-way and hazard still come from properties.
    assert classes(level) == [".....", "..=^.", "#.#.#"]
    assert level.warnings == ()


def test_properties_in_every_layer_beside_the_collision_layer(tmp_path):
    collision = """\
    ###.
    ...."""
    deco = """\
    ^=#=
    ..##"""
    level = load_tiled(write_tmx(tmp_path, {"collision": collision, "deco": deco}))
    # hazard beats the collision layer's solid; a one-way over a solid stays solid; another
    # layer's 'solid' property does not add solidity when there is a collision layer.
    assert classes(level) == ["^##=", "...."]


def test_properties_combine_across_layers_without_collision_layer(tmp_path):
    a = """\
    #=.^
    ...."""
    b = """\
    =#^#
    .=.."""
    level = load_tiled(write_tmx(tmp_path, {"a": a, "b": b}))
    assert classes(level) == ["##^^", ".=.."]


def test_custom_collision_layer_name(tmp_path):
    walls = """\
    d...
    dddd"""
    collision = """\
    ....
    ...."""
    path = write_tmx(tmp_path, {"walls": walls, "collision": collision})
    assert classes(load_tiled(path, collision_layer="WALLS")) == ["#...", "####"]
    assert classes(load_tiled(path)) == ["....", "...."]  # the default still reads 'collision'


def test_custom_collision_layer_must_exist(tmp_path):
    path = write_tmx(tmp_path, {"ground": "#\n#"})
    with pytest.raises(LevelError) as info:
        load_tiled(path, collision_layer="walls")
    msg = str(info.value)
    assert msg.startswith(f"{path}: ") and "'walls'" in msg and "'ground'" in msg


def test_no_solid_tiles_at_all_warns(tmp_path):
    level = load_tiled(write_tmx(tmp_path, {"art": "dd\n.."}))
    assert classes(level) == ["..", ".."]
    assert len(level.warnings) == 1 and "every cell is empty" in level.warnings[0]


def test_non_bool_property_is_ignored_with_a_warning(tmp_path):
    tsx = TSX.replace('name="solid" type="bool" value="true"', 'name="solid" value="true"')
    level = load_tiled(write_tmx(tmp_path, {"ground": "#."}, tileset=tsx))
    assert classes(level) == [".."]
    assert any("'solid' is 'true', not a bool" in w for w in level.warnings)


def test_flip_flags_are_cleared(tmp_path):
    path = write_tmx(tmp_path, {"ground": "#=."})
    flipped = 1 | 0x80000000 | 0x20000000  # ground, flipped horizontally and diagonally
    text = path.read_text().replace("\n1,2,0\n", f"\n{flipped},{2 | 0x40000000},0\n")
    path.write_text(text)
    assert classes(load_tiled(path)) == ["#=."]


def test_base64_zlib_layer_data(tmp_path):
    path = write_tmx(tmp_path, {"collision": "#d\n.="})
    raw = b"".join(g.to_bytes(4, "little") for g in (1, 4, 0, 2))
    data = base64.b64encode(zlib.compress(raw)).decode()
    text = path.read_text()
    start = text.index('<data encoding="csv">')
    end = text.index("</data>", start)
    text = text[:start] + f'<data encoding="base64" compression="zlib">{data}' + text[end:]
    path.write_text(text)
    assert classes(load_tiled(path)) == ["##", ".="]


def test_embedded_tileset_in_json(tmp_path):
    tmj = json.loads((EXAMPLE / "level.tmj").read_text())
    tmj["tilesets"] = [
        {
            "columns": 2,
            "firstgid": 1,
            "image": "x.png",
            "imageheight": 16,
            "imagewidth": 32,
            "margin": 0,
            "name": "inline",
            "spacing": 0,
            "tilecount": 2,
            "tileheight": 16,
            "tilewidth": 16,
            "tiles": [
                {"id": 1, "properties": [{"name": "one_way", "type": "bool", "value": True}]}
            ],
        }
    ]
    tmj["layers"][0]["data"] = [min(g, 2) for g in tmj["layers"][0]["data"]]  # only 2 tiles now
    tmj["layers"][1]["data"] = [0] * (30 * 12)
    path = tmp_path / "inline.tmj"
    path.write_text(json.dumps(tmj))
    level = load_tiled(path)
    example = load_tiled(EXAMPLE / "level.tmj")
    # gid 3 (spikes) became gid 2 (one-way) here; everything else is as in the example
    expected = example.tiles.copy()
    expected[expected == Tile.HAZARD] = Tile.ONE_WAY
    assert np.array_equal(level.tiles, expected)
    assert (level.spawn, level.goal) == (example.spawn, example.goal)


def test_infinite_map_reads_the_box_around_its_tiles(tmp_path):
    chunk = [[0] * 16 for _ in range(16)]
    chunk[15] = [1] * 16  # floor on the chunk's last row
    chunk[14][3] = 3  # a spike
    flat = ",".join(str(g) for row in chunk for g in row)
    (tmp_path / "t.tsx").write_text(TSX)
    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<map version="1.10" tiledversion="1.10.2" orientation="orthogonal" renderorder="right-down" width="30" height="20" tilewidth="16" tileheight="16" infinite="1" nextlayerid="3" nextobjectid="2">
 <tileset firstgid="1" source="t.tsx"/>
 <layer id="1" name="collision" width="30" height="20">
  <data encoding="csv">
   <chunk x="-16" y="-32" width="16" height="16">
{flat}
</chunk>
  </data>
 </layer>
 <objectgroup id="2" name="o">
  <object id="1" name="spawn" x="{-16 * 16 + 1 * 16 + 4}" y="{-17 * 16}"><point/></object>
 </objectgroup>
</map>
"""
    path = tmp_path / "inf.tmx"
    path.write_text(text)
    level = load_tiled(path)
    # Non-empty tiles span chunk rows 14..15 and all 16 columns.
    assert (level.width, level.height) == (16, 2)
    assert classes(level) == ["...^" + "." * 12, "#" * 16]
    assert level.spawn == (1, 0)  # Tiled tile (-15, -18)
    assert any("cell (0, 0) is Tiled tile (-16, -18)" in w for w in level.warnings)


# --- spawn and goal --------------------------------------------------------------------

ROOM = """\
#....#
#....#
######"""


def test_point_on_a_floor_line_marks_the_cell_standing_on_it(tmp_path):
    objects = [point("Spawn", 1, 2), point("GOAL", 4, 1.5)]  # names are case-insensitive
    level = load_tiled(write_tmx(tmp_path, {"collision": ROOM}, objects))
    assert level.spawn == (1, 1)  # y = 32 is the top edge of the floor row 2
    assert level.goal == (4, 1)  # y = 24: inside row 1


def test_rectangle_and_tile_objects_use_their_bottom_left_corner(tmp_path):
    objects = [
        '<object id="{id}" name="spawn" x="16" y="16" width="16" height="16"/>',  # covers (1, 1)
        '<object id="{id}" name="goal" gid="4" x="64" y="32" width="16" height="16"/>',
    ]
    level = load_tiled(write_tmx(tmp_path, {"collision": ROOM}, objects))
    assert (level.spawn, level.goal) == ((1, 1), (4, 1))


def test_objects_named_otherwise_are_ignored(tmp_path):
    level = load_tiled(write_tmx(tmp_path, {"collision": ROOM}, [point("coin", 2, 2)]))
    assert level.spawn is None and level.goal is None


def test_two_spawns(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, [point("spawn", 1, 2), point("spawn", 3, 2)])
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: two spawn objects")
    assert "object id 1" in msg and "object id 2" in msg and "\n" not in msg


def test_spawn_in_solid(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, [point("spawn", 2, 3)])  # inside the floor
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: spawn inside a solid") and "cell (2, 2)" in msg


def test_spawn_outside_the_map(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, [point("spawn", 2, 0)])  # above row 0
    with pytest.raises(LevelError, match=r"outside the map: it marks cell \(2, -1\)"):
        load_tiled(path)


def test_spawn_and_goal_in_one_cell(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, [point("spawn", 2, 2), point("goal", 2, 1.5)])
    with pytest.raises(LevelError, match="same cell"):
        load_tiled(path)


# --- bad files -------------------------------------------------------------------------


def test_malformed_xml_gives_line_and_column(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM})
    lines = path.read_text().splitlines()
    assert lines[3].startswith(" <layer ")
    lines[3] = ' <layer id="1" name="collision" width="6" height="3"<data>'  # unclosed tag
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}:4:")
    assert msg.split(":")[2].isdigit()
    assert "malformed XML" in msg and "\n" not in msg


def test_malformed_json_gives_line_and_column(tmp_path):
    path = tmp_path / "bad.tmj"
    path.write_text('{\n "height":12,\n "width":30,,\n}\n')
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    assert str(info.value).startswith(f"{path}:3:13: malformed JSON")


def test_malformed_external_tileset_names_it_with_line_and_column(tmp_path):
    path = write_tmx(
        tmp_path, {"collision": ROOM}, tileset=TSX.replace("</tileset>", "</tilesett>")
    )
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: tileset {tmp_path / 't.tsx'}:8:")
    assert "malformed XML" in msg


def test_missing_tileset_file(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, tileset=None)
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: tileset 't.tsx' not found") and "\n" not in msg


def test_missing_map_file(tmp_path):
    with pytest.raises(LevelError, match="no such file"):
        load_level(tmp_path / "nope.tmx")


def test_gid_in_no_tileset(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM})
    path.write_text(path.read_text().replace("1,0,0,0,0,1,\n", "1,0,0,9,0,1,\n", 1))
    with pytest.raises(
        LevelError, match=r"layer 'collision', cell \(3, 0\): tile GID 9 is in none"
    ):
        load_tiled(path)


def test_wrong_tile_count_in_a_layer(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM})
    path.write_text(path.read_text().replace("1,1,1,1,1,1\n", "1,1,1,1,1\n"))
    with pytest.raises(LevelError, match=r"layer 'collision' has 17 tiles; 6 x 3 needs 18"):
        load_tiled(path)


def test_map_too_big_is_refused_from_the_header(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM})
    path.write_text(
        path.read_text().replace(
            'width="6" height="3" tilewidth', 'width="5000" height="5000" tilewidth'
        )
    )
    with pytest.raises(
        LevelError, match=r"map is 5000 x 5000 tiles; paastar reads at most 16,000,000"
    ):
        load_tiled(path)


def test_non_orthogonal_map(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM}, header='orientation="isometric"')
    with pytest.raises(LevelError, match="isometric map; paastar reads orthogonal"):
        load_tiled(path)


def test_a_tileset_is_not_a_map(tmp_path):
    path = tmp_path / "t.tmx"
    path.write_text(TSX)
    with pytest.raises(LevelError, match="is a Tiled tileset"):
        load_tiled(path)


def test_pytiled_parser_errors_become_one_line_level_errors(tmp_path):
    path = write_tmx(tmp_path, {"collision": ROOM})
    path.write_text(path.read_text().replace(' nextobjectid="1"', ""))
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: cannot read the Tiled map") and "'nextobjectid'" in msg
    assert "\n" not in msg


# --- load_level dispatch ---------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".tmx", ".TMX", ".tmj"])
def test_load_level_dispatches_on_extension(tmp_path, suffix):
    src = EXAMPLE / ("level.tmj" if suffix == ".tmj" else "level.tmx")
    path = tmp_path / f"copy{suffix}"
    path.write_bytes(src.read_bytes())
    (tmp_path / "tiles.tsx").write_bytes((EXAMPLE / "tiles.tsx").read_bytes())
    level = load_level(path)
    assert level.source == str(path)
    assert np.array_equal(level.tiles, load_tiled(EXAMPLE / "level.tmx").tiles)


def test_the_same_xml_named_txt_is_read_as_text(tmp_path):
    path = tmp_path / "level.txt"
    path.write_bytes((EXAMPLE / "level.tmx").read_bytes())
    with pytest.raises(LevelError, match="unknown character"):
        load_level(path)


def test_a_ladder_property_makes_ladder_cells(tmp_path):
    # The embedded-tileset map above, with tile 2 a ladder instead of a one-way platform.
    tmj = json.loads((EXAMPLE / "level.tmj").read_text())
    tmj["tilesets"] = [
        {
            "columns": 2, "firstgid": 1, "image": "x.png", "imageheight": 16, "imagewidth": 32,
            "margin": 0, "name": "inline", "spacing": 0, "tilecount": 2, "tileheight": 16,
            "tilewidth": 16,
            "tiles": [{"id": 1, "properties": [{"name": "Ladder", "type": "bool", "value": True}]}],
        }
    ]
    tmj["layers"][0]["data"] = [min(g, 2) for g in tmj["layers"][0]["data"]]
    tmj["layers"][1]["data"] = [0] * (30 * 12)
    path = tmp_path / "ladder.tmj"
    path.write_text(json.dumps(tmj))
    level = load_tiled(path)
    example = load_tiled(EXAMPLE / "level.tmj")
    was = (example.tiles == Tile.ONE_WAY) | (example.tiles == Tile.HAZARD)
    assert was.any() and (level.tiles[was] == Tile.LADDER).all()
    assert (level.tiles[~was] == example.tiles[~was]).all()
