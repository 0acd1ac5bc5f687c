"""Ogmo Editor 3 levels: grid and tile collision layers, the project's legend and entity
definitions, markers, hostile files, the shipped example and the real sample in
../shared/corpus/editors/ogmo."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paastar_cli.cli import app
from paastar_cli.commands.inputs import expand
from paastar_cli.errors import LevelError
from paastar_cli.exitcodes import EXIT_FAIL, EXIT_OK
from paastar_cli.levels import EditorOptions, Tile, load_level
from paastar_cli.levels.ogmo import load_ogmo

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "ogmo" / "levels" / "level.json"
CORPUS = ROOT.parent / "shared" / "corpus" / "editors" / "ogmo"
ENV = {"COLUMNS": "200", "NO_COLOR": "1", "TERM": "dumb"}
runner = CliRunner()

SKETCH = """
.....
..a..
.1...
11111
"""


def grid_layer(name: str, sketch: str, two_d: bool = False, cell: int = 16) -> dict:
    rows = sketch.split()
    layer = {"name": name, "_eid": "1", "offsetX": 0, "offsetY": 0, "gridCellWidth": cell, "gridCellHeight": cell,
             "gridCellsX": len(rows[0]), "gridCellsY": len(rows)}
    chars = [["0" if c == "." else c for c in row] for row in rows]
    if two_d:
        layer["grid2D"] = chars
    else:
        layer["grid"] = [c for row in chars for c in row]
    return layer


def entity_layer(ents: list[dict]) -> dict:
    return {"name": "things", "_eid": "2", "offsetX": 0, "offsetY": 0, "gridCellWidth": 16, "gridCellHeight": 16,
            "gridCellsX": 5, "gridCellsY": 4, "entities": ents}


def level(layers: list[dict], version: str = "3.4.0", size: tuple[int, int] = (80, 64)) -> dict:
    return {"ogmoVersion": version, "width": size[0], "height": size[1], "offsetX": 0, "offsetY": 0, "layers": layers}


def write(folder: Path, data: dict, name: str = "level.json") -> Path:
    p = folder / name
    p.write_text(json.dumps(data))
    return p


def test_grid_values_and_entities(tmp_path: Path) -> None:
    ents = [{"name": "Spawn", "id": 0, "x": 0, "y": 32, "width": 16, "height": 16},
            {"name": "goal", "id": 1, "x": 64, "y": 32, "width": 16, "height": 16}]
    lv = load_ogmo(write(tmp_path, level([grid_layer("collision", SKETCH), entity_layer(ents)])))
    assert lv.tiles.tolist() == [[0] * 5, [0, 0, 1, 0, 0], [0, 1, 0, 0, 0], [1] * 5]
    # The box's foot (bottom-centre) sits on row 3's top edge: the cell above it, row 2.
    assert lv.spawn == (0, 2) and lv.goal == (4, 2)


def test_configured_values_and_grid2d(tmp_path: Path) -> None:
    p = write(tmp_path, level([grid_layer("Collision", SKETCH, two_d=True)]))
    lv = load_ogmo(p, EditorOptions(values={"a": "one_way", "1": "hazard"}))
    assert lv.tiles[1, 2] == Tile.ONE_WAY and lv.tiles[3, 0] == Tile.HAZARD


def test_collision_layer_by_name_else_first_grid_else_first_tile(tmp_path: Path) -> None:
    other = grid_layer("decor", ".....\n.....\n.....\n.....")
    coll = grid_layer("COLLISION", SKETCH)
    assert load_ogmo(write(tmp_path, level([other, coll]))).tiles[3].all()
    assert not load_ogmo(write(tmp_path, level([other, grid_layer("walls", SKETCH)]))).tiles.any()
    tiles = {"name": "tiles", "_eid": "3", "offsetX": 0, "offsetY": 0, "gridCellWidth": 16, "gridCellHeight": 16,
             "gridCellsX": 3, "gridCellsY": 1, "tileset": "t", "data": [-1, 0, 7]}
    lv = load_ogmo(write(tmp_path, level([tiles], size=(48, 16))), EditorOptions(values={"7": "one-way"}))
    assert lv.tiles.tolist() == [[0, Tile.SOLID, Tile.ONE_WAY]]
    with pytest.raises(LevelError, match=r"no grid or tile layer named 'nope' \(grid and tile layers: 'tiles'\)"):
        load_ogmo(write(tmp_path, level([tiles], size=(48, 16))), EditorOptions(layer="nope"))


def test_tile_coordinates(tmp_path: Path) -> None:
    tiles = {"name": "collision", "_eid": "3", "offsetX": 0, "offsetY": 0, "gridCellWidth": 16, "gridCellHeight": 16,
             "gridCellsX": 3, "gridCellsY": 1, "tileset": "t", "dataCoords2D": [[[-1], [0, 0], [2, 1]]]}
    lv = load_ogmo(write(tmp_path, level([tiles], size=(48, 16))), EditorOptions(values={"2,1": "hazard"}))
    assert lv.tiles.tolist() == [[0, Tile.SOLID, Tile.HAZARD]]


def test_the_project_gives_legend_and_entity_sizes(tmp_path: Path) -> None:
    project = {"ogmoVersion": "3.4.0", "levelPaths": ["levels"],
               "layers": [{"definition": "grid", "name": "collision", "legend": {"0": "#0000", "1": "#000f"}}],
               "entities": [{"name": "spawn", "size": {"x": 16, "y": 32}, "origin": {"x": 8, "y": 32}}]}
    (tmp_path / "game.ogmo").write_text(json.dumps(project))
    (tmp_path / "levels").mkdir()
    ents = [{"name": "spawn", "id": 0, "x": 8, "y": 48}]  # origin at its feet, size from the project
    p = write(tmp_path / "levels", level([grid_layer("collision", SKETCH.replace("a", ".")), entity_layer(ents)]))
    assert load_ogmo(p).spawn == (0, 2)
    bad = write(tmp_path / "levels", level([grid_layer("collision", SKETCH)]), "bad.json")
    with pytest.raises(LevelError, match=r"cell \(2, 1\) holds 'a', which is not in the project's legend"):
        load_ogmo(bad)
    assert load_ogmo(bad, EditorOptions(values={"a": "solid"})).tiles[1, 2] == Tile.SOLID


def test_short_grid2d_rows_are_padded_with_a_warning(tmp_path: Path) -> None:
    layer = grid_layer("collision", SKETCH, two_d=True)
    layer["grid2D"][3] = ["1", "1"]
    lv = load_ogmo(write(tmp_path, level([layer])))
    assert lv.tiles[3].tolist() == [1, 1, 0, 0, 0]
    assert any("row 3 shorter than gridCellsX = 5" in w for w in lv.warnings)


def _broken(how: str) -> dict:
    layer = grid_layer("collision", SKETCH)
    data = level([layer])
    if how == "sizes":
        layer["grid"] = layer["grid"][:-2]
    elif how == "wide":
        layer.pop("grid")
        layer["grid2D"] = [["0"] * 6] * 4
    elif how == "rows":
        layer.pop("grid")
        layer["grid2D"] = [["0"] * 5] * 3
    elif how == "level size":
        data["width"] = 800
    elif how == "version":
        data["ogmoVersion"] = "2.1"
    elif how == "not ogmo":
        del data["ogmoVersion"]
    elif how == "number in grid":
        layer["grid"][0] = 1
    elif how == "cells":
        layer["gridCellsX"] = 10_000
        layer["gridCellsY"] = 10_000
    elif how == "no layer":
        data["layers"] = []
    elif how == "spawn in wall":
        data["layers"].append(entity_layer([{"name": "spawn", "id": 4, "x": 0, "y": 48, "width": 16, "height": 16}]))
    return data


@pytest.mark.parametrize(
    "how, message",
    [
        ("sizes", r"has 18 cells in 'grid'; 5 x 4 needs 20"),
        ("wide", "row 0 has 6 cells; gridCellsX is 5"),
        ("rows", "has 3 rows in 'grid2D'; gridCellsY is 4"),
        ("level size", r"is 5 x 4 cells of 16 x 16 px, but the level is 800 x 64 px"),
        ("version", r"ogmoVersion '2.1' is not supported \(paastar reads Ogmo Editor 3.x\)"),
        ("not ogmo", "no 'ogmoVersion'"),
        ("number in grid", "not a grid value string"),
        ("cells", "paastar reads at most"),
        ("no layer", "no grid or tile layer"),
        ("spawn in wall", "spawn inside a solid"),
    ],
)
def test_malformed_levels_give_one_line_errors(tmp_path: Path, how: str, message: str) -> None:
    p = write(tmp_path, _broken(how))
    with pytest.raises(LevelError, match=message) as err:
        load_level(p)
    assert "\n" not in str(err.value) and str(p) in str(err.value)


def test_json_that_is_neither_ogmo_nor_tiled(tmp_path: Path) -> None:
    p = tmp_path / "package.json"
    p.write_text('{"name": "game"}')
    with pytest.raises(LevelError, match="not an Ogmo Editor 3 level"):
        load_level(p)
    level_file = write(tmp_path, level([grid_layer("collision", SKETCH)]))
    assert expand([tmp_path]) == [level_file]  # a folder lists only the Ogmo levels


def test_json_syntax_errors_are_located(tmp_path: Path) -> None:
    p = tmp_path / "l.json"
    p.write_text('{"ogmoVersion": "3.4.0",\n "layers": [}')
    with pytest.raises(LevelError, match=rf"^{p}:2:13: malformed JSON"):
        load_level(p)


def test_the_example() -> None:
    lv = load_level(EXAMPLE)
    assert (lv.width, lv.height) == (20, 9) and lv.spawn == (2, 7) and lv.goal == (14, 2)
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code == EXIT_OK, r.output
    assert json.loads(r.stdout)["files"][0]["goal_reachable"] is True


# --- the real sample (skipped without ../shared) ---------------------------------------------

needs_corpus = pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/corpus/editors is absent")

# The documented configuration for Ogmo's sample: its grid layers are grid_1D and grid_2D (no
# "collision" layer), its entities Dude and Grom.
SAMPLE_OPTIONS = EditorOptions(layer="grid_2D", spawn="Dude", goal="Grom")


@needs_corpus
def test_the_sample_loads_by_default_and_with_its_configuration() -> None:
    default = load_level(CORPUS / "uno.json")  # the first grid layer, grid_1D
    assert (default.width, default.height) == (20, 15) and default.tiles.sum() == 4
    lv = load_level(CORPUS / "uno.json", editors={"ogmo": SAMPLE_OPTIONS})
    assert (lv.width, lv.height) == (40, 30)  # 8 px cells
    # Dude: 16 x 16 at (112, 96), origin 0: foot (120, 112) -> cell (15, 13). Grom: origin
    # (8, 0) from the project, at (144, 80): foot (144, 96) -> cell (18, 11).
    assert lv.spawn == (15, 13) and lv.goal == (18, 11)
    assert any("shorter than gridCellsX" in w for w in lv.warnings)  # Ogmo wrote short rows


@needs_corpus
def test_the_sample_checks() -> None:
    r = runner.invoke(app, ["check", str(CORPUS), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    files = json.loads(r.stdout)["files"]
    assert [Path(f["path"]).name for f in files] == ["uno.json"] and files[0]["ok"]


SAMPLE_TOML = """\
[ogmo]
layer = "grid_2D"
spawn = "Dude"
goal = "Grom"
"""


@needs_corpus
def test_the_sample_checks_with_the_documented_configuration(tmp_path: Path) -> None:
    config = tmp_path / "paastar.toml"
    config.write_text(SAMPLE_TOML)
    r = runner.invoke(app, ["check", str(CORPUS / "uno.json"), "--config", str(config), "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    (f,) = json.loads(r.stdout)["files"]
    assert (f["width"], f["height"], f["spawn"], f["goal"]) == (40, 30, [15, 13], [18, 11])
    assert f["mode"] == "spawn" and f["goal_status"] in ("reachable", "unreachable")


def test_the_ogmo_table_maps_values_and_names(tmp_path: Path) -> None:
    from paastar_cli.pipeline import load_configured, resolver

    ents = [{"name": "Hero", "id": 0, "x": 0, "y": 32, "width": 16, "height": 16}]
    p = write(tmp_path, level([grid_layer("walls", SKETCH), entity_layer(ents)]))
    (tmp_path / "paastar.toml").write_text('[ogmo]\nlayer = "walls"\nspawn = "hero"\nvalues = {a = "one_way"}\n')
    lv = load_configured(p, resolver(None, False).resolve(p, None))
    assert lv.spawn == (0, 2) and lv.tiles[1, 2] == Tile.ONE_WAY


def test_wrongly_typed_parts_never_crash(tmp_path: Path) -> None:
    # Found by fuzzing: optional arrays of the wrong type are read as absent.
    (tmp_path / "p.ogmo").write_text(json.dumps({"ogmoVersion": "3.4.0", "layers": 5, "entities": {"a": 1}}))
    data = level([grid_layer("collision", SKETCH), entity_layer([])])
    data["layers"][1]["entities"] = 3
    assert load_ogmo(write(tmp_path, data)).tiles[3].all()
