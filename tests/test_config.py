"""Configuration: discovery (nearest file wins, ``[tool.paastar]``), override globs, the
merge order and its provenance, and the errors that name the file and the key."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from paastar_cli.config import (
    CommandLine,
    ConfigError,
    Resolver,
    find_config,
    glob_regex,
    load_config,
    resolve,
)
from paastar_cli.errors import UsageError
from paastar_cli.levels import Tile


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def settings_for(level: Path, cli: CommandLine | None = None, cwd: Path | None = None):
    return resolve(level, find_config(level, cwd=cwd), cli)


def ancestors_have_config(path: Path) -> bool:
    return find_config(path) is not None


# Discovery --------------------------------------------------------------------------------


def test_nearest_file_wins_walking_up(tmp_path: Path) -> None:
    write(tmp_path / "paastar.toml", "[physics]\njump_height = 3.0\ngravity = 40.0\n")
    write(tmp_path / "game" / "paastar.toml", "[physics]\njump_height = 5.0\n")
    deep = tmp_path / "game" / "world1" / "castle" / "level.txt"
    write(deep, "S.G\n###\n")
    s = settings_for(deep, cwd=tmp_path)
    assert s.config == "game/paastar.toml"
    assert s["physics.jump_height"] == 5.0
    assert s.values["physics.jump_height"].source == "game/paastar.toml:[physics].jump_height"
    # Only the nearest file counts: its parent's gravity is not merged in.
    assert s["physics.gravity"] == 50.0 and s.values["physics.gravity"].source == "default"
    top = write(tmp_path / "top.txt", "S.G\n###\n")
    assert settings_for(top, cwd=tmp_path)["physics.jump_height"] == 3.0


def test_pyproject_tool_paastar_is_found_and_other_pyprojects_are_skipped(tmp_path: Path) -> None:
    write(
        tmp_path / "pyproject.toml",
        """
        [project]
        name = "game"
        [tool.paastar]
        fail-on = ["goal"]
        [tool.paastar.physics]
        jump-height = 4.5
    """,
    )
    write(
        tmp_path / "sub" / "pyproject.toml",
        "[project]\nname = 'sub'\n[tool.ruff]\nline-length = 99\n",
    )
    level = write(tmp_path / "sub" / "l.txt", "S.G\n###\n")
    s = settings_for(level, cwd=tmp_path)
    assert s.config == "pyproject.toml"
    assert s["physics.jump_height"] == 4.5
    assert (
        s.values["physics.jump_height"].source
        == "pyproject.toml:[tool.paastar.physics].jump-height"
    )
    assert s.fail_on == ("goal",)
    assert s.values["fail-on"].source == "pyproject.toml:[tool.paastar].fail-on"


def test_paastar_toml_beats_pyproject_in_the_same_folder(tmp_path: Path) -> None:
    write(tmp_path / "pyproject.toml", "[tool.paastar.physics]\njump_height = 2.0\n")
    write(tmp_path / "paastar.toml", "[physics]\njump_height = 3.0\n")
    level = write(tmp_path / "l.txt", "S.G\n###\n")
    assert settings_for(level)["physics.jump_height"] == 3.0


def test_no_configuration_gives_the_defaults(tmp_path: Path) -> None:
    level = write(tmp_path / "a" / "l.txt", "S.G\n###\n")
    if ancestors_have_config(tmp_path):
        pytest.skip("a configuration file above the temporary folder")
    s = settings_for(level)
    assert s.config is None
    assert {k: v.source for k, v in s.values.items()} == {k: "default" for k in s.values}
    assert s.physics.jump_height == pytest.approx(4.0) and s.physics.jump_distance == pytest.approx(
        6.0
    )
    assert s.fail_on == ("goal", "softlock", "replay")
    assert s.text_legend().tiles["#"] == Tile.SOLID and s.text_legend().spawn == "S"


def test_discovery_from_a_level_that_does_not_exist_yet(tmp_path: Path) -> None:
    write(tmp_path / "paastar.toml", "[physics]\nagent = '2x2'\n")
    assert settings_for(tmp_path / "new" / "dir" / "level.txt").agent == (2, 2)


def test_resolver_caches_and_honours_config_and_no_config(tmp_path: Path) -> None:
    write(tmp_path / "paastar.toml", "[physics]\njump_height = 3.0\n")
    other = write(tmp_path / "elsewhere" / "mine.toml", "[physics]\njump_height = 7.0\n")
    level = write(tmp_path / "l.txt", "S.G\n###\n")
    r = Resolver()
    assert r.resolve(level)["physics.jump_height"] == 3.0
    assert r.config_for(level) is r.config_for(tmp_path / "l2.txt")  # one read per folder
    assert Resolver(config=other).resolve(level)["physics.jump_height"] == 7.0
    assert Resolver(isolated=True).resolve(level)["physics.jump_height"] == 4.0
    with pytest.raises(UsageError, match="not both"):
        Resolver(config=other, isolated=True)
    with pytest.raises(UsageError, match="no such file"):
        Resolver(config=tmp_path / "nope.toml")


# Overrides --------------------------------------------------------------------------------

PROJECT = """
    [physics]
    jump_height = 4.0
    [profiles.swim]
    jump_height = 6.0
    [[overrides]]
    files = "levels/water/*.txt"
    profile = "swim"
    [[overrides]]
    files = ["**/boss/*.txt", "*.png"]
    jump_distance = 9.0
    fail-on = "goal,unreachable"
"""


@pytest.mark.parametrize(
    ("relative", "profile", "distance"),
    [
        ("levels/water/a.txt", "swim", 6.0),
        ("levels/water/deep/a.txt", "default", 6.0),  # * stays within a folder
        ("levels/a.txt", "default", 6.0),
        ("levels/boss/b.txt", "default", 9.0),  # ** crosses folders, none too
        ("x/y/boss/b.txt", "default", 9.0),
        ("anywhere/at/all/c.png", "default", 9.0),  # no "/": the name in any folder
    ],
)
def test_override_globs_are_relative_to_the_config_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, relative: str, profile: str, distance: float
) -> None:
    write(tmp_path / "proj" / "paastar.toml", PROJECT)
    monkeypatch.chdir(tmp_path)  # not the config's folder: globs do not depend on it
    s = settings_for(tmp_path / "proj" / relative)
    assert s["profile"] == profile
    assert s["physics.jump_distance"] == distance


def test_override_provenance_and_later_overrides_win(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        PROJECT
        + """
    [[overrides]]
    files = "levels/water/*.txt"
    jump_height = 6.5
    """,
    )
    s = settings_for(tmp_path / "levels" / "water" / "a.txt", cwd=tmp_path)
    assert s.values["profile"].source == 'override paastar.toml files="levels/water/*.txt"'
    assert s["physics.jump_height"] == 6.5  # the override's own key beats the profile it chose
    assert (
        s.values["physics.jump_height"].source == 'override paastar.toml files="levels/water/*.txt"'
    )
    boss = settings_for(tmp_path / "levels" / "boss" / "b.txt", cwd=tmp_path)
    assert boss.fail_on == ("goal", "unreachable")
    assert boss.values["fail-on"].source == 'override paastar.toml files=["**/boss/*.txt", "*.png"]'


def test_glob_regex() -> None:
    assert glob_regex("a/?.txt").match("a/b.txt") and not glob_regex("a/?.txt").match("a/bc.txt")
    assert glob_regex("a/[!x]*.txt").match("a/y.txt") and not glob_regex("a/[!x]*.txt").match(
        "a/x.txt"
    )
    assert glob_regex("a/**").match("a/b/c/d.txt")


# Profiles, presets and the command line ---------------------------------------------------


def test_profile_selection_order(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        """
        profile = "low"
        [profiles.low]
        jump_height = 2.0
        [profiles.high]
        jump_height = 8.0
        [[overrides]]
        files = "hi/*"
        profile = "high"
    """,
    )
    plain, hi = tmp_path / "a.txt", tmp_path / "hi" / "a.txt"
    assert settings_for(plain)["physics.jump_height"] == 2.0
    assert settings_for(hi)["physics.jump_height"] == 8.0
    cli = CommandLine.from_flags(profile="low")
    assert settings_for(hi, cli)["physics.jump_height"] == 2.0  # the command line wins
    s = settings_for(hi, CommandLine.from_flags(profile="default"))
    assert s["physics.jump_height"] == 4.0 and s["profile"] == "default"
    with pytest.raises(
        UsageError, match="no profile 'nope'.*known: default, low, high, smb-small-mario"
    ):
        settings_for(plain, CommandLine.from_flags(profile="nope"))


def test_builtin_profile_by_flag_and_as_a_base(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        """
        [profiles.mario-low]
        preset = "smb-small-mario"
        jump_height = 4.0
    """,
    )
    level = tmp_path / "a.txt"
    s = settings_for(level, CommandLine.from_flags(profile="smb-small-mario"))
    assert (s["physics.jump_height"], s["physics.jump_distance"], s.factor, s.bottom) == (
        5.0,
        8.5,
        2,
        "pit",
    )
    assert (
        s.values["physics.jump_height"].source
        == "preset:smb-small-mario via command line (--profile)"
    )
    s = settings_for(level, CommandLine.from_flags(profile="mario-low"), cwd=tmp_path)
    assert s["physics.jump_height"] == 4.0 and s["physics.factor"] == 2
    assert (
        s.values["physics.factor"].source
        == "preset:smb-small-mario via paastar.toml:[profiles.mario-low].preset"
    )


def test_command_line_overrides_the_file_and_pairs_replace_each_other(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        """
        fail-on = ["unreachable"]
        [physics]
        jump_height = 3.0
        run_speed = 5.0
        agent = "2x2"
    """,
    )
    level = tmp_path / "a.txt"
    cli = CommandLine.from_flags(jump_speed=20.0, jump_distance=6.0, agent="1x1", fail_on=("goal",))
    s = settings_for(level, cli)
    assert s["physics.jump_height"] is None
    assert (
        s.values["physics.jump_height"].source
        == "replaced by jump_speed from command line (--jump-speed)"
    )
    assert s["physics.run_speed"] is None and s["physics.jump_distance"] == 6.0
    assert s.agent == (1, 1) and s.values["physics.agent"].source == "command line (--agent)"
    assert s.fail_on == ("goal",) and s.values["fail-on"].source == "command line (--fail-on)"
    assert s.physics.jump_speed == pytest.approx(20.0) and s.physics.jump_distance == pytest.approx(
        6.0
    )


def test_both_spellings_of_a_key(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        "fail_on = 'goal'\n[physics]\njump-distance = 7.0\ntile-size = 4\n",
    )
    s = settings_for(tmp_path / "a.png")
    assert s["physics.jump_distance"] == 7.0 and s.tile_size == 4 and s.fail_on == ("goal",)


# Legends ------------------------------------------------------------------------------------


def test_legend_classes_replace_and_move_characters(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        """
        [legend]
        solid = ["#", "X", "="]
        hazard = ["!", "^"]
        spawn = "P"
        [legend.png]
        one_way = ["#0000ff"]
        hazard = ["#f80"]
        goal = "none"
    """,
    )
    s = settings_for(tmp_path / "a.txt")
    legend = s.text_legend()
    assert legend.tiles["="] == Tile.SOLID and legend.tiles["!"] == Tile.HAZARD
    assert "=" not in s["legend.one_way"] and s.values["legend.one_way"].source == "default"
    assert legend.spawn == "P" and legend.goal == "G"
    png = s.png_legend()
    assert png.tiles == {(0, 0, 255): Tile.ONE_WAY, (255, 136, 0): Tile.HAZARD}
    assert png.goal is None and png.spawn == (0, 255, 0)


def test_legend_preset_then_keys(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml", "[legend]\npreset = 'vglc-smb'\nempty = ['-', 'o', 'E', '.']\n"
    )
    s = settings_for(tmp_path / "a.txt", cwd=tmp_path)
    assert s["legend"] == "vglc-smb" and s["legend.spawn"] == "leftmost"
    assert s.values["legend.solid"].source == "preset:vglc-smb via paastar.toml:[legend].preset"
    assert s.values["legend.empty"].source == "paastar.toml:[legend].empty"
    assert s.placements(png=False) == ("leftmost", None)
    assert s.spec("goal").text == "edge:right"
    # --legend replaces the whole text legend
    s = settings_for(tmp_path / "a.txt", CommandLine.from_flags(legend="default"))
    assert s["legend.spawn"] == "S" and "." in s["legend.empty"] and "S" not in s["legend.solid"]


def test_top_level_legend_name_and_override_legend(tmp_path: Path) -> None:
    write(
        tmp_path / "paastar.toml",
        """
        legend = "vglc-megaman"
        [[overrides]]
        files = "smb/*.txt"
        legend = "vglc-smb"
        [[overrides]]
        files = "ki/*.txt"
        [overrides.legend]
        preset = "vglc-kid-icarus"
        goal = "top"
    """,
    )
    assert settings_for(tmp_path / "a.txt")["legend.spawn"] == "P"
    assert settings_for(tmp_path / "smb" / "a.txt")["legend"] == "vglc-smb"
    ki = settings_for(tmp_path / "ki" / "a.txt", cwd=tmp_path)
    assert ki.placements(png=False) == ("bottom", "top")
    assert ki.values["legend.goal"].source == 'override paastar.toml files="ki/*.txt"'


# Errors: one line naming the file and the key ----------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "jumpheight = 3\n",
            "paastar.toml: jumpheight: unknown key (known: fail-on, profile, scheduler, physics, profiles, legend, ldtk, godot, ogmo, overrides, spawn, goal)",
        ),
        (
            "agent = '1x1'\n",
            "paastar.toml: agent: unknown key (known: fail-on, profile, scheduler, physics, profiles, legend, ldtk, godot, ogmo, overrides, spawn, goal) — physics settings go in [physics]",
        ),
        (
            "[physics]\njump_hieght = 3\n",
            "paastar.toml: physics.jump_hieght: unknown key (known: preset, jump_height,",
        ),
        (
            "[legend]\nsolids = ['#']\n",
            "paastar.toml: legend.solids: unknown key (known: preset, solid, empty, one_way, hazard, ladder, spring, spawn, goal, png)",
        ),
        ("[legend.png]\nground = []\n", "paastar.toml: legend.png.ground: unknown key"),
        (
            "[[overrides]]\nfiles = 'a'\nprofil = 'x'\n",
            "paastar.toml: overrides[1].profil: unknown key",
        ),
        ("[profiles.swim]\nhop = 1\n", "paastar.toml: profiles.swim.hop: unknown key"),
        (
            "[physics]\njump_height = 'x'\n",
            "paastar.toml: physics.jump_height: must be a positive number of cells, got 'x'",
        ),
        (
            "[physics]\njump_height = -2\n",
            "paastar.toml: physics.jump_height: must be a positive number of cells, got -2",
        ),
        (
            "[physics]\njump_distance = true\n",
            "paastar.toml: physics.jump_distance: must be a positive number of cells, got True",
        ),
        (
            "[physics]\ngravity = 0\n",
            "paastar.toml: physics.gravity: must be a positive number of cells/s², got 0",
        ),
        (
            "[physics]\nrun_speed = 'fast'\n",
            "paastar.toml: physics.run_speed: must be a positive number of cells/s, got 'fast'",
        ),
        (
            "[physics]\nagent = 2\n",
            'paastar.toml: physics.agent: must be WxH in whole cells (for example "1x2"), got 2',
        ),
        (
            "[physics]\nfactor = 1.5\n",
            "paastar.toml: physics.factor: must be a whole number from 1 to 8, got 1.5",
        ),
        (
            "[physics]\ntile_size = 0\n",
            "paastar.toml: physics.tile_size: must be a whole number of pixels, at least 1, got 0",
        ),
        (
            "[physics]\nbottom = 'lava'\n",
            "paastar.toml: physics.bottom: must be one of floor, pit, got 'lava'",
        ),
        (
            "[physics]\npreset = 'luigi'\n",
            "paastar.toml: physics.preset: unknown built-in profile 'luigi' (built-in: smb-small-mario, mario-ai-small)",
        ),
        (
            "[physics]\njump_height = 3\njump_speed = 9\n",
            "paastar.toml: physics.jump_speed: give jump_height or jump_speed, not both",
        ),
        (
            "[physics]\njump_height = 3\njump-height = 4\n",
            "paastar.toml: physics.jump-height: given twice, as 'jump_height' and 'jump-height'",
        ),
        (
            "fail-on = ['goal', 'bogus']\n",
            "paastar.toml: fail-on: takes goal, softlock, unreachable, replay, none; got 'bogus'",
        ),
        ("fail-on = 3\n", "paastar.toml: fail-on: must be a list of categories, got 3"),
        (
            "profile = 'swim'\n",
            "paastar.toml: profile: unknown profile 'swim' (known: default, smb-small-mario, mario-ai-small)",
        ),
        (
            "[profiles.default]\njump_height = 3\n",
            "paastar.toml: profiles.default: 'default' names the [physics] table",
        ),
        ("legend = 'vglc-zelda'\n", "paastar.toml: legend: unknown built-in legend 'vglc-zelda'"),
        (
            "[legend]\nsolid = '#'\n",
            "paastar.toml: legend.solid: must be a list of single characters, got '#'",
        ),
        (
            "[legend]\nsolid = ['##']\n",
            "paastar.toml: legend.solid: must be a list of single characters, got '##'",
        ),
        (
            "[legend]\nsolid = ['#']\nempty = ['#']\n",
            "paastar.toml: legend.empty: '#' is also in legend.solid",
        ),
        (
            "[legend]\nspawn = 'start'\n",
            "paastar.toml: legend.spawn: spawn 'start': not a cell X,Y, a marker character, a placement (leftmost, rightmost, bottom, top, columnN-floor)",
        ),
        (
            "[legend]\nspawn = 'A'\ngoal = 'A'\n",
            "paastar.toml: legend.goal: 'A' is also the spawn marker",
        ),
        (
            "[legend.png]\nsolid = ['black']\n",
            "paastar.toml: legend.png.solid: must be a list of colours like \"#000000\", got 'black'",
        ),
        (
            "[legend.png]\nspawn = '#000'\nsolid = ['#000000']\n",
            "paastar.toml: legend.png.spawn: #000000 is also a tile in legend.png.solid",
        ),
        (
            "[[overrides]]\nprofile = 'default'\n",
            'paastar.toml: overrides[1]: needs files = "GLOB"',
        ),
        (
            "[[overrides]]\nfiles = []\n",
            "paastar.toml: overrides[1].files: must be a glob or a list of globs, got []",
        ),
        (
            "[[overrides]]\nfiles = '/abs/*.txt'\n",
            "paastar.toml: overrides[1].files: globs are relative to the configuration's folder",
        ),
        (
            "[[overrides]]\nfiles = '*'\njump_height = 'x'\n",
            "paastar.toml: overrides[1].jump_height: must be a positive number of cells, got 'x'",
        ),
        ("overrides = 3\n", "paastar.toml: overrides: must be an array of tables"),
        ("[physics\n", "paastar.toml:1:9: invalid TOML: "),
    ],
)
def test_invalid_config_is_one_line_naming_file_and_key(
    tmp_path: Path, text: str, message: str
) -> None:
    write(tmp_path / "paastar.toml", text)
    with pytest.raises(ConfigError) as err:
        load_config(tmp_path / "paastar.toml", cwd=tmp_path)
    assert str(err.value).startswith(message), str(err.value)
    assert "\n" not in str(err.value)


def test_pyproject_errors_name_the_tool_paastar_key(tmp_path: Path) -> None:
    write(
        tmp_path / "pyproject.toml",
        "[tool.paastar.physics]\njump_height = 'x'\n[tool.paastar.legend]\nbogus = 1\n",
    )
    with pytest.raises(
        ConfigError,
        match=r"^pyproject.toml: tool.paastar.physics.jump_height: must be a positive number of cells, got 'x'$",
    ):
        load_config(tmp_path / "pyproject.toml", cwd=tmp_path)
    write(tmp_path / "pyproject.toml", "[tool]\npaastar = 3\n")
    with pytest.raises(ConfigError, match="^pyproject.toml: tool.paastar: must be a table"):
        load_config(tmp_path / "pyproject.toml", cwd=tmp_path)
    write(tmp_path / "pyproject.toml", "[tool.black]\n")
    assert load_config(tmp_path / "pyproject.toml") is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "[legend]\nspawn = '#'\n",
            "paastar.toml: legend.spawn: '#' is both the spawn marker and a solid tile (the other from default)",
        ),
        (
            "[legend]\nsolid = ['#', 'S']\n",
            "paastar.toml: legend.solid: 'S' is both the spawn marker and a solid tile (the other from default)",
        ),
        (
            "[legend]\ngoal = 'S'\n",
            "paastar.toml: legend.goal: 'S' is both the goal marker and the spawn marker (the other from default)",
        ),
    ],
)
def test_a_marker_that_clashes_with_a_default_is_found_when_merging(
    tmp_path: Path, text: str, message: str
) -> None:
    write(tmp_path / "paastar.toml", text)
    with pytest.raises(ConfigError) as err:
        settings_for(tmp_path / "a.txt", cwd=tmp_path)
    assert str(err.value) == message


def test_conflict_across_layers_names_the_later_setting(tmp_path: Path) -> None:
    write(tmp_path / "paastar.toml", "[legend]\npreset = 'vglc-smb'\nspawn = 'S'\n")
    with pytest.raises(
        ConfigError,
        match=r"^paastar.toml: legend.spawn: 'S' is both the spawn marker and a solid tile \(the other from preset:vglc-smb",
    ):
        settings_for(tmp_path / "a.txt", cwd=tmp_path)


def test_a_file_that_is_not_utf8_or_not_readable(tmp_path: Path) -> None:
    (tmp_path / "paastar.toml").write_bytes(b"\xff\xfe[physics]\n")
    with pytest.raises(ConfigError, match="^paastar.toml: not UTF-8 text$"):
        load_config(tmp_path / "paastar.toml", cwd=tmp_path)
    (tmp_path / "d" / "paastar.toml").mkdir(parents=True)
    with pytest.raises(ConfigError, match="is a directory"):
        load_config(tmp_path / "d" / "paastar.toml", cwd=tmp_path)


# The PNG colour legend --------------------------------------------------------------------


def _png(path: Path, rows: list[list[tuple[int, int, int]]]) -> Path:
    import numpy as np
    from PIL import Image

    Image.fromarray(np.asarray(rows, dtype=np.uint8)).save(path)
    return path


def test_png_colour_legend_from_the_config(tmp_path: Path) -> None:
    from paastar_cli.commands.common import load_configured

    write(
        tmp_path / "paastar.toml",
        """
        [legend.png]
        solid = ["#804000"]        # light enough to be empty by luma: the colour decides
        empty = ["#101010"]        # dark, but listed as empty
        one_way = ["#0000ff"]
        hazard = ["#ff8800"]
        spawn = "#ffff00"
        goal = "rightmost"
    """,
    )
    K, W, B, OR, Y, M, D = (
        (0, 0, 0),
        (255, 255, 255),
        (0, 0, 255),
        (255, 136, 0),
        (255, 255, 0),
        (128, 64, 0),
        (16, 16, 16),
    )
    path = _png(
        tmp_path / "l.png",
        [
            [W, W, W, W, W],
            [Y, D, B, OR, W],
            [M, K, M, M, M],
        ],
    )
    level = load_configured(path, settings_for(path))
    assert level.tiles.tolist() == [
        [0, 0, 0, 0, 0],
        [0, 0, 2, 3, 0],
        [1, 1, 1, 1, 1],
    ]
    assert level.spawn == (0, 1)
    assert level.goal == (4, 1)  # placed: nearest the bottom-right corner


def test_png_tiles_take_the_majority_class_ties_to_solid() -> None:
    import numpy as np

    from paastar_cli.levels.image import PngLegend, classify

    legend = PngLegend(tiles={(0, 0, 255): Tile.ONE_WAY, (255, 0, 255): Tile.HAZARD})
    blue, pink, black, white = (
        (0, 0, 255, 255),
        (255, 0, 255, 255),
        (0, 0, 0, 255),
        (255, 255, 255, 255),
    )
    rgba = np.asarray(
        [
            [blue, blue, pink, black, white, white],
            [blue, white, pink, pink, black, white],
        ],
        dtype=np.uint8,
    )
    level = classify(rgba, tile_size=2, legend=legend)
    # 3 blue + 1 white -> one-way; 3 pink + 1 black -> hazard; 3 white + 1 black -> empty
    assert level.tiles.tolist() == [[int(Tile.ONE_WAY), int(Tile.HAZARD), int(Tile.EMPTY)]]

    def tile(rows) -> int:
        return classify(np.asarray(rows, dtype=np.uint8), 2, legend=legend).tiles.tolist()[0][0]

    assert tile([[pink, pink], [black, black]]) == Tile.SOLID  # 2:2, solid first
    assert tile([[pink, pink], [white, white]]) == Tile.HAZARD  # 2:2, hazard before empty
    assert tile([[blue, blue], [white, white]]) == Tile.ONE_WAY
    assert tile([[black, black], [white, white]]) == Tile.SOLID  # the old "at least half" rule
