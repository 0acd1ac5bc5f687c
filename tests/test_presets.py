"""Built-in profiles and legends, and the automatic spawn/goal placement."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from paastar_cli import presets
from paastar_cli.body import BodyGrid
from paastar_cli.commands.common import load_configured
from paastar_cli.config import CommandLine, ConfigError, resolve
from paastar_cli.config.schema import TILE_CLASSES
from paastar_cli.errors import LevelError
from paastar_cli.goals import parse_spec
from paastar_cli.levels import Level, Tile, parse_text
from paastar_cli.physics import resolve_profile


def level_file(tmp_path: Path, text: str, name: str = "level.txt") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def load(path: Path, **flags):
    settings = resolve(path, None, CommandLine.from_flags(**flags))
    return load_configured(path, settings), settings


def load_goal(path: Path, **flags):
    """The level, its goal region and its settings."""
    from paastar_cli.pipeline import load_places

    settings = resolve(path, None, CommandLine.from_flags(**flags))
    level, goal = load_places(path, settings)
    return level, goal, settings


# The Mario profile ------------------------------------------------------------------------


def test_smb_small_mario_numbers_match_their_documented_derivation() -> None:
    values = presets.profile("smb-small-mario").values
    p = resolve_profile(values["jump_height"], values["jump_distance"], values["gravity"])
    px, fps, tile = 1 / 16, 60, 16  # a tile is 16 px; NTSC runs at 60 frames/s
    # Running jump: 5 px/frame up against 0x28/256 px/frame^2 -> an 80 px = 5 tile apex.
    assert 5**2 / (2 * 0x28 / 256) / tile == pytest.approx(p.jump_height)
    # Air time 0.9 s = 54 frames, so the run speed is the game's 2.5 px/frame within 1 %.
    assert p.air_time * fps == pytest.approx(54, abs=0.1)
    assert p.run_speed == pytest.approx(2.5 * fps * px, rel=0.01)
    assert 8.2 <= p.jump_distance <= 8.8
    assert (values["agent"], values["bottom"], values["factor"]) == ("1x1", "pit", 2)


def test_unknown_presets_name_the_known_ones() -> None:
    with pytest.raises(KeyError, match="built-in: smb-small-mario"):
        presets.profile("luigi")
    with pytest.raises(KeyError, match="built-in: vglc-smb, vglc-kid-icarus, vglc-megaman"):
        presets.legend("zelda")


# Legends ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(presets.LEGENDS))
def test_legend_presets_are_consistent(name: str) -> None:
    p = presets.legend(name)
    chars = [c for cls in p.classes.values() for c in cls]
    assert len(chars) == len(set(chars)), "a character in two classes"
    assert {"solid", "empty", "one_way", "hazard"} <= set(p.classes) <= set(TILE_CLASSES)
    for role, value in (("spawn", p.spawn), ("goal", p.goal)):
        spec = parse_spec(list(value) if isinstance(value, tuple) else value, role)
        assert not set(spec.markers) & set(chars), "a marker that is also a tile"
    assert set(p.settings) <= {"wrap"}


def test_vglc_smb_places_spawn_and_goal_and_reads_bricks_as_solid(tmp_path: Path) -> None:
    path = level_file(
        tmp_path,
        """
        S---------------
        S-----?---------
        S------------<>-
        S----E-------[]-
        XXXXXXX--XXXXXXX
    """,
    )
    level, goal, settings = load_goal(path, legend="vglc-smb", bottom="pit")
    assert level.tiles[0, 0] == Tile.SOLID and level.tiles[3, 5] == Tile.EMPTY
    # Column 0 is a brick wall: its top (0, -1) is not a ground position, and the cells
    # nearest the bottom-left corner are (1, 3), not the wall's side.
    assert level.spawn == (1, 3)
    # The goal is the right edge: the last column, at any height.
    assert goal.label == "edge:right" and set(goal.cells()) == {(15, y) for y in range(5)}
    assert level.goal is None  # a region has no marker cell
    assert settings["legend.spawn"] == "leftmost"


def test_vglc_megaman_spawn_marker_ladders_and_out_of_map(tmp_path: Path) -> None:
    path = level_file(
        tmp_path,
        """
        @@@@@@@@
        ##-|--H#
        #P-|-LH#
        ########
    """,
    )
    level, goal, _ = load_goal(path, legend="vglc-megaman")
    assert level.spawn == (1, 2) and level.goal is None and goal is None
    assert level.tiles[2, 3] == Tile.LADDER
    assert level.tiles[0, 0] == Tile.SOLID and level.tiles[1, 6] == Tile.HAZARD


def test_vglc_kid_icarus_one_way_and_bottom_spawn(tmp_path: Path) -> None:
    path = level_file(
        tmp_path,
        """
        #------D
        #-TTT--D
        #---H--#
        ##-----#
        ########
    """,
    )
    level, goal, settings = load_goal(path, legend="vglc-kid-icarus")
    assert (
        level.tiles[1, 2] == Tile.ONE_WAY
        and level.tiles[2, 4] == Tile.HAZARD
        and level.tiles[0, 7] == Tile.SOLID
    )
    assert level.spawn == (2, 3)
    # The goal is the top screen (rows 0-11, here the whole 5-row level) and the map wraps.
    assert goal.label == "rect:0,0,-1,11" and goal.contains((0, 0)) and goal.contains((7, 4))
    assert settings.moves.wrap == "horizontal"
    assert settings.values["physics.wrap"].source.startswith("legend preset:vglc-kid-icarus")
    # A flag still wins over the legend's map setting.
    _, _, flat = load_goal(path, legend="vglc-kid-icarus", wrap="none")
    assert flat.moves.wrap == "none"


def test_an_unknown_character_error_lists_the_preset_legend(tmp_path: Path) -> None:
    path = level_file(tmp_path, "XX%X\n")
    with pytest.raises(
        LevelError, match=r"level.txt:1:3: unknown character '%' \(legend has X S \? Q"
    ):
        load(path, legend="vglc-smb")


# Placement --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("placement", "cell"),
    [("leftmost", (1, 3)), ("rightmost", (7, 3)), ("bottom", (1, 3)), ("top", (3, 0))],
)
def test_placements(placement: str, cell: tuple[int, int]) -> None:
    level = parse_text(
        textwrap.dedent("""
        ...G....
        ...#....
        #.......
        #.....S.
        ########
    """).strip("\n")
        + "\n"
    )
    ground = BodyGrid.build(level, (1, 1), "floor").ground
    assert presets.place(ground, placement) == cell


def test_placement_uses_the_agent_body(tmp_path: Path) -> None:
    path = level_file(
        tmp_path,
        """
        XXXXXX
        ------
        XX----
        ------
        XXXXXX
    """,
    )
    small, _ = load(path, legend="vglc-smb")
    tall, _ = load(path, legend="vglc-smb", agent="1x3")
    assert small.spawn == (0, 3)
    assert tall.spawn == (2, 3)  # a 3-tall body does not fit under the overhang


def test_no_place_to_stand_is_a_level_error(tmp_path: Path) -> None:
    path = level_file(tmp_path, "XXXX\nXXXX\n")
    with pytest.raises(LevelError, match="spawn 'leftmost': the agent has nowhere to stand"):
        load(path, legend="vglc-smb")


def test_place_markers_keeps_loaded_markers_when_not_asked() -> None:
    level = Level(tiles=np.zeros((2, 3), dtype=np.uint8), spawn=(0, 1))
    ground = np.ones((2, 3), dtype=bool)
    assert presets.place_markers(level, None, None, ground) is level
    placed = presets.place_markers(level, None, "rightmost", ground)
    assert placed.spawn == (0, 1) and placed.goal == (2, 1)


def test_legend_default_name_is_a_valid_preset(tmp_path: Path) -> None:
    (tmp_path / "paastar.toml").write_text("legend = 'default'\n")
    from paastar_cli.config import load_config

    assert load_config(tmp_path / "paastar.toml").legend.preset.value == "default"
    (tmp_path / "paastar.toml").write_text("legend = 'vglc'\n")
    with pytest.raises(ConfigError, match="built-in: default, vglc-smb"):
        load_config(tmp_path / "paastar.toml")
