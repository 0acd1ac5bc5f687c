"""LDtk projects: IntGrid collision by identifier, entity markers, worlds of several levels
(``world.ldtk#Level_0``), separate ``.ldtkl`` files, the pinned jsonVersion, hostile files,
the shipped example and the real samples in ../shared/corpus/editors/ldtk."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paastar_cli.cli import app
from paastar_cli.commands.inputs import expand
from paastar_cli.errors import LevelError
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.levels import EditorOptions, Tile, load_level, world_members
from paastar_cli.levels.ldtk import load_ldtk, load_ldtk_levels

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "ldtk" / "world.ldtk"
CORPUS = ROOT.parent / "shared" / "corpus" / "editors" / "ldtk"
ENV = {"COLUMNS": "200", "NO_COLOR": "1", "TERM": "dumb"}
runner = CliRunner()


def project(levels: dict[str, tuple[str, list[tuple[str, int, int]]]], values=None, version="1.5.3") -> dict:
    """A minimal project: each level is (sketch, [(entity, x px, y px)]) with ``#`` = 1,
    ``=`` = 2, ``^`` = 3 in an IntGrid layer 'Collision' of 16 px cells."""
    values = values or [(1, "walls"), (2, "one_way"), (3, "Hazard")]
    out_levels = []
    for ident, (sketch, ents) in levels.items():
        rows = sketch.split()
        w, h = len(rows[0]), len(rows)
        csv = [{"#": 1, "=": 2, "^": 3, "4": 4}.get(c, 0) for row in rows for c in row]
        out_levels.append({
            "identifier": ident, "iid": ident, "uid": len(out_levels), "pxWid": w * 16, "pxHei": h * 16,
            "externalRelPath": None,
            "layerInstances": [
                {"__identifier": "Entities", "__type": "Entities", "__cWid": w, "__cHei": h, "__gridSize": 16,
                 "__pxTotalOffsetX": 0, "__pxTotalOffsetY": 0, "layerDefUid": 2, "intGridCsv": [],
                 "entityInstances": [
                     {"__identifier": n, "__pivot": [0.5, 1], "px": [x, y], "width": 16, "height": 16}
                     for n, x, y in ents]},
                {"__identifier": "Collision", "__type": "IntGrid", "__cWid": w, "__cHei": h, "__gridSize": 16,
                 "__pxTotalOffsetX": 0, "__pxTotalOffsetY": 0, "layerDefUid": 1, "intGridCsv": csv,
                 "entityInstances": []},
            ],
        })
    return {
        "__header__": {"fileType": "LDtk Project JSON", "app": "LDtk", "appVersion": version},
        "jsonVersion": version,
        "defs": {"layers": [
            {"identifier": "Collision", "type": "IntGrid", "uid": 1, "gridSize": 16,
             "intGridValues": [{"value": v, "identifier": i} for v, i in values]},
            {"identifier": "Entities", "type": "Entities", "uid": 2, "gridSize": 16, "intGridValues": []},
        ]},
        "levels": out_levels,
        "worlds": [],
    }


LEVEL = """
......
..=...
.#..^.
######
"""


def write(tmp_path: Path, data: dict, name: str = "world.ldtk") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(data))
    return p


def test_values_map_to_classes_by_identifier(tmp_path: Path) -> None:
    p = write(tmp_path, project({"Level_0": (LEVEL, [("Spawn", 8, 48), ("goal", 88, 16)])}))
    level = load_ldtk(p)
    assert level.tiles.tolist() == [
        [0, 0, 0, 0, 0, 0],
        [0, 0, Tile.ONE_WAY, 0, 0, 0],
        [0, Tile.SOLID, 0, 0, Tile.HAZARD, 0],
        [Tile.SOLID] * 6,
    ]
    # Entities with a bottom pivot on a tile's top edge mark the cell above it.
    assert level.spawn == (0, 2) and level.goal == (5, 0)
    assert level.source == f"{p}#Level_0"


def test_configured_values_win_by_value_or_identifier(tmp_path: Path) -> None:
    p = write(tmp_path, project({"Level_0": (LEVEL, [])}))
    by_value = load_ldtk(p, options=EditorOptions(values={"2": "solid"}))
    assert by_value.tiles[1, 2] == Tile.SOLID
    by_ident = load_ldtk(p, options=EditorOptions(values={"HAZARD": "empty", "walls": "one-way"}))
    assert by_ident.tiles[2, 4] == Tile.EMPTY and by_ident.tiles[3, 0] == Tile.ONE_WAY
    with pytest.raises(LevelError, match="unknown tile class 'lava'"):
        EditorOptions(values={"3": "lava"})


def test_a_value_without_a_definition_is_solid(tmp_path: Path) -> None:
    p = write(tmp_path, project({"L": ("4.\n..", [])}))
    assert load_ldtk(p).tiles[0, 0] == Tile.SOLID


def test_ladder_is_a_ladder(tmp_path: Path) -> None:
    p = write(tmp_path, project({"L": ("4.\n##", [])}, values=[(1, "dirt"), (4, "ladder")]))
    level = load_ldtk(p)
    assert level.tiles[0, 0] == Tile.LADDER
    assert not any("ladder" in w for w in level.warnings)


def test_collision_layer_by_name_else_first_intgrid(tmp_path: Path) -> None:
    data = project({"L": (LEVEL, [])})
    data["levels"][0]["layerInstances"][1]["__identifier"] = "Terrain"
    p = write(tmp_path, data)
    assert load_ldtk(p).tiles[3].all()  # no layer named collision: the first IntGrid layer
    other = copy.deepcopy(data["levels"][0]["layerInstances"][1])
    other["__identifier"] = "COLLISION"
    other["intGridCsv"] = [0] * len(other["intGridCsv"])
    data["levels"][0]["layerInstances"].append(other)
    p = write(tmp_path, data)
    assert not load_ldtk(p).tiles.any()  # the layer named collision (any case) wins
    assert load_ldtk(p, options=EditorOptions(layer="terrain")).tiles[3].all()
    with pytest.raises(LevelError, match="no IntGrid layer named 'Walls'"):
        load_ldtk(p, options=EditorOptions(layer="Walls"))


def test_markers_by_configured_names_first_of_several_wins(tmp_path: Path) -> None:
    ents = [("Player", 8, 48), ("Door", 88, 48), ("Door", 40, 16)]
    p = write(tmp_path, project({"L": (LEVEL, ents)}))
    level = load_ldtk(p, options=EditorOptions(spawn="player", goal="DOOR"))
    assert level.spawn == (0, 2) and level.goal == (5, 2)
    assert any("2 goal markers named 'DOOR'" in w for w in level.warnings)
    assert load_ldtk(p).spawn is None  # the default names are spawn and goal


@pytest.mark.parametrize(
    "ents, message",
    [
        ([("Spawn", 24, 48)], "spawn inside a solid"),
        ([("Spawn", 8, 200)], "outside the level"),
        ([("Spawn", 8, 48), ("Goal", 8, 48)], "spawn and goal mark the same cell"),
    ],
)
def test_bad_markers(tmp_path: Path, ents, message: str) -> None:
    p = write(tmp_path, project({"L": (LEVEL, ents)}))
    with pytest.raises(LevelError, match=message):
        load_ldtk(p)


def test_a_world_is_every_level_by_identifier(tmp_path: Path) -> None:
    p = write(tmp_path, project({"Level_0": (LEVEL, []), "Level_1": (LEVEL, [])}))
    assert world_members(p) == [f"{p}#Level_0", f"{p}#Level_1"]
    assert [n for n, _ in load_ldtk_levels(p)] == ["Level_0", "Level_1"]
    assert load_level(f"{p}#Level_1").source == f"{p}#Level_1"
    with pytest.raises(LevelError, match=r"2 levels \(Level_0, Level_1\); name one as .*#Level_0"):
        load_level(p)
    with pytest.raises(LevelError, match="no level 'Nope'"):
        load_level(f"{p}#Nope")
    # A directory lists the project as its levels.
    assert [str(x) for x in expand([tmp_path])] == [f"{p}#Level_0", f"{p}#Level_1"]


@pytest.mark.parametrize("version", ["0.9.3", "1.6.0", "2.0.0"])
def test_versions_outside_the_range_are_refused_by_name(tmp_path: Path, version: str) -> None:
    p = write(tmp_path, project({"L": (LEVEL, [])}, version=version))
    with pytest.raises(LevelError, match=rf"jsonVersion {version} is not supported \(paastar reads 1.0.0 to 1.5.x\)"):
        load_ldtk(p)


@pytest.mark.parametrize("version", ["1.0.0", "1.3.4", "1.5.3"])
def test_versions_in_the_range_load(tmp_path: Path, version: str) -> None:
    assert load_ldtk(write(tmp_path, project({"L": (LEVEL, [])}, version=version))).width == 6


def _mutate(data: dict, how: str) -> dict:
    layer = data["levels"][0]["layerInstances"][1]
    if how == "short csv":
        layer["intGridCsv"] = layer["intGridCsv"][:-3]
    elif how == "text in csv":
        layer["intGridCsv"][0] = "1"
    elif how == "negative":
        layer["intGridCsv"][0] = -1
    elif how == "huge":
        layer["__cWid"] = 100_000
        layer["__cHei"] = 100_000
    elif how == "no version":
        del data["jsonVersion"]
    elif how == "bad version":
        data["jsonVersion"] = "latest"
    elif how == "no levels":
        data["levels"] = []
    elif how == "no intgrid":
        data["levels"][0]["layerInstances"] = data["levels"][0]["layerInstances"][:1]
    elif how == "same identifier":
        data["levels"].append(copy.deepcopy(data["levels"][0]))
    return data


@pytest.mark.parametrize(
    "how, message",
    [
        ("short csv", r"has 21 values; 6 x 4 needs 24"),
        ("text in csv", "not whole numbers"),
        ("negative", "negative value"),
        ("huge", "paastar reads at most"),
        ("no version", "not an LDtk project"),
        ("bad version", "'latest' is not a version number"),
        ("no levels", "no levels"),
        ("no intgrid", "no IntGrid layer"),
        ("same identifier", "two levels named 'L'"),
    ],
)
def test_malformed_projects_give_one_line_errors(tmp_path: Path, how: str, message: str) -> None:
    p = write(tmp_path, _mutate(project({"L": (LEVEL, [])}), how))
    with pytest.raises(LevelError, match=message) as err:
        load_level(f"{p}#L" if how != "no levels" else p)
    assert "\n" not in str(err.value) and str(p) in str(err.value)


def test_json_syntax_errors_are_located(tmp_path: Path) -> None:
    p = tmp_path / "w.ldtk"
    p.write_text('{\n  "jsonVersion": "1.5.3",\n  "levels": [,]\n}')
    with pytest.raises(LevelError, match=rf"^{p}:3:14: malformed JSON"):
        load_level(p)


def _separate(tmp_path: Path, rel: str = "world/Level_0.ldtkl") -> Path:
    data = project({"Level_0": (LEVEL, [("Spawn", 8, 48)])})
    lv = data["levels"][0]
    body = {"identifier": "Level_0", "iid": "Level_0", "layerInstances": lv["layerInstances"]}
    lv["layerInstances"] = None
    lv["externalRelPath"] = rel
    (tmp_path / "world").mkdir()
    (tmp_path / "world" / "Level_0.ldtkl").write_text(json.dumps(body))
    return write(tmp_path, data)


def test_separate_level_files(tmp_path: Path) -> None:
    p = _separate(tmp_path)
    level = load_level(f"{p}#Level_0")
    assert level.spawn == (0, 2) and level.tiles[3].all()
    # A .ldtkl given by itself is read, and named, through its project, so a project and its
    # level file together check the level once.
    ldtkl = tmp_path / "world" / "Level_0.ldtkl"
    assert load_level(ldtkl).source == f"{p}#Level_0"
    assert [str(x) for x in expand([p, ldtkl])] == [f"{p}#Level_0"]
    assert [str(x) for x in expand([tmp_path])] == [f"{p}#Level_0"]  # .ldtkl skipped in folders


def test_separate_level_paths_stay_inside_the_project(tmp_path: Path) -> None:
    inner = tmp_path / "proj"
    inner.mkdir()
    p = _separate(inner, rel="../outside.ldtkl")
    (tmp_path / "outside.ldtkl").write_text("{}")
    with pytest.raises(LevelError, match="points outside the project's folder"):
        load_level(f"{p}#Level_0")


def test_an_orphan_ldtkl_says_so(tmp_path: Path) -> None:
    (tmp_path / "lost").mkdir()
    f = tmp_path / "lost" / "x.ldtkl"
    f.write_text(json.dumps({"identifier": "x", "layerInstances": []}))
    with pytest.raises(LevelError, match="no LDtk project lists this level"):
        load_level(f)


def test_the_example_world() -> None:
    levels = dict(load_ldtk_levels(EXAMPLE))
    assert list(levels) == ["Level_0", "Level_1"]
    l0 = levels["Level_0"]
    assert l0.spawn == (3, 8) and l0.goal == (18, 4)
    assert (l0.tiles == Tile.ONE_WAY).sum() == 7 and (l0.tiles == Tile.HAZARD).sum() == 3


def test_check_reports_every_level_of_the_example_world() -> None:
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code == EXIT_FAIL, r.output
    files = {f["path"].rsplit("#", 1)[1]: f for f in json.loads(r.stdout)["files"]}
    assert files["Level_0"]["goal_reachable"] is True
    assert files["Level_1"]["goal_reachable"] is False  # its goal is 5 cells up, a jump is 4


def test_one_bad_level_does_not_stop_the_others(tmp_path: Path) -> None:
    data = project({"Good": (LEVEL, [("Spawn", 8, 48)]), "Bad": (LEVEL, [("Spawn", 24, 48)])})
    p = write(tmp_path, data)
    r = runner.invoke(app, ["check", str(p), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code == EXIT_ERROR
    assert f"error: {p}#Bad: spawn inside a solid" in r.stderr
    files = {f["path"]: f for f in json.loads(r.stdout)["files"]}
    assert list(files) == [f"{p}#Good", f"{p}#Bad"]
    assert files[f"{p}#Good"]["ok"] and "goal_reachable" in files[f"{p}#Good"]
    assert not files[f"{p}#Bad"]["ok"] and "spawn inside a solid" in files[f"{p}#Bad"]["error"]


# --- the real samples (skipped without ../shared) --------------------------------------------

needs_corpus = pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/corpus/editors is absent")

# The configuration the README documents for LDtk's platformer sample: its entities are
# Player and Door; its IntGrid identifiers dirt and stone are solid by default and ladder is
# a ladder.
SAMPLE_OPTIONS = EditorOptions(spawn="Player", goal="Door")


@needs_corpus
def test_the_platformer_sample_loads_every_level() -> None:
    levels = dict(load_ldtk_levels(CORPUS / "Typical_2D_platformer_example.ldtk", SAMPLE_OPTIONS))
    assert list(levels) == ["Your_typical_2D_platformer", "Top", "Bottom", "World_Level_3"]
    first = levels["Your_typical_2D_platformer"]
    assert (first.width, first.height) == (53, 21)
    # LDtk's own __grid for the Player is [11, 12] and for the first Door [27, 17].
    assert first.spawn == (11, 12) and first.goal == (27, 17)
    assert levels["Bottom"].spawn is None  # no Player there: checked in all-pairs mode


@needs_corpus
def test_the_separate_files_sample_loads_through_its_project() -> None:
    project_file = CORPUS / "SeparateLevelFiles.ldtk"
    levels = load_ldtk_levels(project_file)
    assert [n for n, _ in levels] == ["World_Level_0", "World_Level_1", "World_Level_2"]
    assert all(lv.width == 15 and lv.height == 15 and lv.tiles.any() for _, lv in levels)
    single = load_level(CORPUS / "SeparateLevelFiles" / "World_Level_1.ldtkl")
    assert single.source == f"{project_file}#World_Level_1"


# The same, as the configuration the README documents (used with --config).
SAMPLE_TOML = """\
[ldtk]
spawn = "Player"
goal = "Door"
values = {dirt = "solid", stone = "solid", ladder = "empty"}
"""


@needs_corpus
def test_the_platformer_sample_checks_with_the_documented_configuration(tmp_path: Path) -> None:
    config = tmp_path / "paastar.toml"
    config.write_text(SAMPLE_TOML)
    target = CORPUS / "Typical_2D_platformer_example.ldtk"
    r = runner.invoke(app, ["check", str(target), "--config", str(config), "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    files = {f["path"].rsplit("#", 1)[1]: f for f in json.loads(r.stdout)["files"]}
    assert list(files) == ["Your_typical_2D_platformer", "Top", "Bottom", "World_Level_3"]
    first = files["Your_typical_2D_platformer"]
    assert first["spawn"] == [11, 12] and first["goal"] == [27, 17] and first["mode"] == "spawn"
    assert first["goal_status"] in ("reachable", "unreachable")
    assert files["Bottom"]["mode"] == "all-pairs" and all(f["ok"] is not None for f in files.values())
    assert "ladder" not in r.stderr  # mapped to empty explicitly: no stand-in warning


@needs_corpus
def test_every_sample_level_checks() -> None:
    r = runner.invoke(app, ["check", str(CORPUS), "--no-config", "--format", "json"], env=ENV)
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    paths = [f["path"] for f in json.loads(r.stdout)["files"]]
    assert len(paths) == 7 and all("#" in p for p in paths)


def test_the_pre_commit_hooks_match_the_editor_formats() -> None:
    import re

    yaml = pytest.importorskip("yaml")
    hooks = {h["id"]: h for h in yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())}

    def matches(hook: str, path: str) -> bool:
        return re.search(hooks[hook]["files"], path) is not None

    assert matches("paastar-check", "levels/world.ldtk") and matches("paastar-check", "levels/w/L_0.LDTKL")
    # Godot projects and repositories hold scenes and JSON that are not levels: their own
    # hooks, narrowed by the user, not the default one.
    assert not matches("paastar-check", "player.tscn") and not matches("paastar-check", "package.json")
    assert matches("paastar-check-godot", "levels/level.tscn")
    assert matches("paastar-check-ogmo", "levels/level.json")
    assert {h["entry"] for h in hooks.values()} == {"paastar check"}


# --- configuration ----------------------------------------------------------------------------


def test_the_ldtk_table_configures_the_loader(tmp_path: Path) -> None:
    ents = [("Player", 8, 48), ("Door", 88, 48)]
    p = write(tmp_path, project({"L": (LEVEL, ents)}))
    (tmp_path / "paastar.toml").write_text(
        '[ldtk]\nspawn = "player"\ngoal = "Door"\nvalues = {2 = "solid", hazard = "empty"}\n'
    )
    level = load_level_configured(f"{p}#L")
    assert level.spawn == (0, 2) and level.goal == (5, 2)
    assert level.tiles[1, 2] == Tile.SOLID and level.tiles[2, 4] == Tile.EMPTY
    r = runner.invoke(app, ["config", f"{p}#L"], env=ENV)
    assert r.exit_code == EXIT_OK, r.output
    assert 'values = {2 = "solid", hazard = "empty"}' in r.stdout and "paastar.toml:[ldtk].values" in r.stdout


def test_overrides_match_the_world_file_of_a_level(tmp_path: Path) -> None:
    p = write(tmp_path, project({"L": (LEVEL, [("Hero", 8, 48)])}))
    (tmp_path / "paastar.toml").write_text('[[overrides]]\nfiles = "*.ldtk"\nldtk = {spawn = "Hero"}\n')
    assert load_level_configured(f"{p}#L").spawn == (0, 2)


@pytest.mark.parametrize(
    "toml, message",
    [
        ('[ldtk]\nvalues = {2 = "lava"}\n', "ldtk.values: '2': unknown tile class 'lava'"),
        ('[ldtk]\nlayr = "x"\n', r"ldtk.layr: unknown key \(known: layer, values, spawn, goal\)"),
        ("[godot]\nspawn = 3\n", "godot.spawn: must be a name"),
        ('[ogmo]\nvalues = "solid"\n', "ogmo.values: must be a table"),
    ],
)
def test_bad_format_tables_are_config_errors(tmp_path: Path, toml: str, message: str) -> None:
    from paastar_cli.errors import ConfigError

    (tmp_path / "paastar.toml").write_text(toml)
    with pytest.raises(ConfigError, match=message):
        load_level_configured(tmp_path / "x.ldtk")


def load_level_configured(target):
    from paastar_cli.pipeline import load_configured, resolver

    target = Path(target)
    return load_configured(target, resolver(None, False).resolve(target, None))


# --- CI formats -------------------------------------------------------------------------------


def test_github_annotations_name_the_world_file_and_the_level() -> None:
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--format", "github"], env=ENV)
    import re

    lines = r.stdout.splitlines()
    assert len(lines) == 3, r.stdout
    for ln in lines:  # the file property is the world file itself
        assert re.search(r"file=([^,]*)", ln).group(1).endswith("examples/ldtk/world.ldtk"), ln
    assert all(",line=" not in ln for ln in lines)  # cells are no lines of a JSON file
    # The goal finding carries its explanation after the verdict (issue 12).
    assert any("::Level_1: goal 13,1 cannot be reached from the spawn 2,7; " in ln for ln in lines)


def test_sarif_for_a_world_is_valid_and_names_the_level() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    schema_file = ROOT.parent / "shared" / "schemas" / "sarif-schema-2.1.0.json"
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--format", "sarif"], env=ENV)
    doc = json.loads(r.stdout)
    if schema_file.is_file():
        jsonschema.Draft4Validator(json.loads(schema_file.read_text())).validate(doc)
    results = doc["runs"][0]["results"]
    assert results
    for res in results:
        loc = res["locations"][0]
        assert "%23" not in loc["physicalLocation"]["artifactLocation"]["uri"]
        assert "region" not in loc["physicalLocation"]
        assert loc["logicalLocations"][0]["name"].startswith("Level_1 cell ")


def test_image_dir_names_each_level_of_a_world(tmp_path: Path) -> None:
    r = runner.invoke(app, ["check", str(EXAMPLE), "--no-config", "--image-dir", str(tmp_path)], env=ENV)
    assert r.exit_code == EXIT_FAIL, r.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["world-Level_0.png", "world-Level_1.png"]


def test_multi_world_projects_read_every_world(tmp_path: Path) -> None:
    data = project({"A": (LEVEL, []), "B": (LEVEL, [])})
    data["worlds"] = [{"identifier": "W1", "levels": data["levels"][:1]},
                      {"identifier": "W2", "levels": data["levels"][1:]}]
    data["levels"] = []
    p = write(tmp_path, data)
    assert world_members(p) == [f"{p}#A", f"{p}#B"]
    assert load_level(f"{p}#B").tiles[3].all()


def test_diff_compares_a_world_level_with_its_committed_version(tmp_path: Path) -> None:
    import shutil
    import subprocess

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    p = write(tmp_path, project({"L": (LEVEL, [("Spawn", 8, 48), ("Goal", 88, 16)])}))
    env = {"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t", "HOME": str(tmp_path), "PATH": "/usr/bin:/bin"}
    for args in (["init", "-q"], ["add", "."], ["commit", "-qm", "level"]):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, env=env)
    # Wall the spawn in (a wall up to the top edge): the goal is no longer reachable.
    walled = ".#....\n.#=...\n.#..^.\n######"
    data = project({"L": (walled, [("Spawn", 8, 48), ("Goal", 88, 16)])})
    write(tmp_path, data)
    # (--top solid: with the default open sky the agent jumps over a wall that ends at the
    # top edge, issue 10)
    r = runner.invoke(
        app, ["diff", "--rev", "HEAD", f"{p}#L", "--no-config", "--format", "json", "--top", "solid"], env=ENV
    )
    assert r.exit_code == EXIT_FAIL, r.output
    doc = json.loads(r.stdout)
    assert doc["old"] == f"{p}#L@HEAD" and "PAA001" in {c["rule"] for c in doc["regressions"]}


@pytest.mark.parametrize(
    "path, junk",
    [
        (("defs",), []),
        (("defs", "layers"), 5),
        (("levels", 0, "layerInstances", 0, "entityInstances"), 3.5),
        (("levels", 0, "layerInstances", 1, "layerDefUid"), [1]),
        (("worlds",), [{"levels": 7}]),
    ],
)
def test_wrongly_typed_parts_never_crash(tmp_path: Path, path, junk) -> None:
    # Found by fuzzing the example with values of the wrong type: each is read as absent or
    # is a one-line LevelError, never a traceback.
    data = project({"L": (LEVEL, [("Spawn", 8, 48)])})
    target = data
    for k in path[:-1]:
        target = target[k]
    target[path[-1]] = junk
    p = write(tmp_path, data)
    try:
        load_level(f"{p}#L")
    except LevelError as exc:
        assert "\n" not in str(exc)
