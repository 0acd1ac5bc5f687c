"""Goal and spawn specs (paastar_cli/goals.py): parsing, resolution on ASCII levels, and the
fine-grid regions the engines search for."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import level_of
from hypothesis import given
from hypothesis import strategies as st

from paastar_cli.body import BodyGrid
from paastar_cli.goals import (
    GoalError,
    Site,
    first_floor,
    parse_spec,
    point,
    resolve_goal,
    resolve_spawn,
)

LEVEL = """
    ..........
    ....F.....
    ..###.....
    ..........
    ##########
"""


def site_of(text: str, markers: dict | None = None) -> Site:
    level = level_of(text.replace("F", ".").replace("M", "."))
    rows = [r.strip() for r in text.strip("\n").splitlines()]
    found = {ch: (x, y) for y, r in enumerate(rows) for x, ch in enumerate(r) if ch in "FM"}
    found.update(markers or {})
    ground = BodyGrid.build(level, (1, 1), "floor").ground
    return Site(level.width, level.height, found, level.solid, ground, spawn=(0, 3))


@pytest.mark.parametrize(
    "spec, cells",
    [
        ("3,1", {(3, 1)}),
        ("-1,-1", {(9, 4)}),
        ("F", {(4, 1)}),
        ("column:F", {(4, y) for y in range(5)}),
        ("column:-1", {(9, y) for y in range(5)}),
        ("row:0", {(x, 0) for x in range(10)}),
        ("edge:left", {(0, y) for y in range(5)}),
        ("edge:bottom", {(x, 4) for x in range(10)}),
        ("rect:8,3,9,2", {(8, 2), (9, 2), (8, 3), (9, 3)}),
        ("rect:8,3,12,20", {(x, y) for x in (8, 9) for y in (3, 4)}),  # clipped
        ("column:F; edge:top", {(4, y) for y in range(5)} | {(x, 0) for x in range(10)}),
        (["edge:right", "3,1"], {(9, y) for y in range(5)} | {(3, 1)}),
        ("G else column:-1", {(9, y) for y in range(5)}),
        ("spawn", {(0, 3)}),
        ("rightmost", {(9, 3)}),
    ],
)
def test_goal_regions_cover_the_cells_they_name(spec, cells) -> None:
    region = resolve_goal(parse_spec(spec, "goal"), site_of(LEVEL))
    assert region is not None
    assert set(region.cells()) == cells
    assert all(region.contains(c) for c in cells)
    assert not region.contains((5, 3)) or (5, 3) in cells


def test_a_goal_that_applies_nowhere_is_no_goal() -> None:
    site = site_of(LEVEL.replace("F", "."))
    assert resolve_goal(parse_spec("F", "goal"), site) is None
    assert resolve_goal(parse_spec("column:F", "goal"), site) is None
    assert resolve_goal(parse_spec("none", "goal"), site) is None
    # The fallback only comes in when the marker is absent.
    assert resolve_goal(parse_spec("column:F else edge:top", "goal"), site).label == "edge:top"
    assert resolve_goal(parse_spec("column:F else edge:top", "goal"), site_of(LEVEL)).label == "column:F"


def test_point_goals_keep_the_paper_meaning_and_regions_are_any_fine_cell() -> None:
    site = site_of(LEVEL)
    cell = resolve_goal(parse_spec("3,1", "goal"), site)
    col = resolve_goal(parse_spec("column:3", "goal"), site)
    assert cell.cell == (3, 1) and col.cell is None
    fine = cell.fine_mask(2)
    assert fine.sum() == 1 and fine[1 * 2 + 1, 3 * 2]
    fine = col.fine_mask(3)
    assert fine.shape == (15, 30) and fine.sum() == 15 * 3
    assert fine[:, 9:12].all() and not fine[:, :9].any() and not fine[:, 12:].any()


def test_spawn_is_the_marker_else_the_mario_ai_floor() -> None:
    spec = parse_spec(["M", "column0-floor"], "spawn")
    assert resolve_spawn(spec, site_of(LEVEL)) == (0, 3)  # above the bottom solid run
    assert resolve_spawn(spec, site_of(LEVEL, {"M": (6, 3)})) == (6, 3)
    # A column with no solid cell: the framework drops Mario in from above the map.
    assert resolve_spawn(parse_spec("column5-floor", "spawn"), site_of("......\n......\n")) == (5, 0)
    assert resolve_spawn(parse_spec("column1-floor", "spawn"), site_of(".#\n.#\n..\n")) == (1, 0)


def test_first_floor_follows_the_framework_scan() -> None:
    solid = np.array([[0, 1], [0, 1], [0, 0], [1, 1], [1, 0]], dtype=bool)
    # Column 0: solid run rows 4..3, first free above it row 2. Column 1: bottom row free
    # (skipped), solid at 3, free at 2.
    assert first_floor(solid, 0) == 2 and first_floor(solid, 1) == 2
    assert first_floor(np.zeros((3, 1), dtype=bool), 0) == 0


@pytest.mark.parametrize(
    "value, role, message",
    [
        ("column:300", "goal", "column 300 is outside the level"),
        ("rect:20,0,30,2", "goal", "the rectangle is outside the 10 x 5 level"),
        ("edge:up", "goal", "left, right, top, bottom"),
        ("rect:1,2,3", "goal", "rect:X0,Y0,X1,Y1"),
        ("column:FF", "goal", "one marker character"),
        ("far", "goal", "not a cell X,Y"),
        ("edge:top", "spawn", "a spawn is one cell"),
        ("3,4; 5,6", "spawn", "alternatives with 'else'"),
        ("spawn", "spawn", "cannot be itself"),
        ([], "goal", "empty list"),
        ("G else ", "goal", "empty item"),
    ],
)
def test_bad_specs_are_one_line_errors(value, role, message) -> None:
    with pytest.raises(GoalError) as info:
        resolve_goal(parse_spec(value, role, source="paastar.toml"), site_of(LEVEL))
    text = str(info.value)
    assert message in text and "\n" not in text


def test_anchor_points_at_the_region_cell_nearest_the_spawn() -> None:
    region = resolve_goal(parse_spec("edge:right", "goal"), site_of(LEVEL))
    assert region.anchor((0, 3)) == (9, 3)
    assert point((2, 2), 10, 5).anchor((9, 9)) == (2, 2)


@given(
    st.integers(1, 12), st.integers(1, 12), st.integers(1, 4),
    st.lists(st.tuples(st.integers(-12, 11), st.integers(-12, 11)), min_size=1, max_size=3),
)
def test_fine_mask_coarsens_back_to_the_region(w, h, factor, corners) -> None:
    items = [f"rect:{x % w},{y % h},{(x + 2) % w},{(y + 1) % h}" for x, y in corners]
    region = resolve_goal(parse_spec(items, "goal"), Site(w, h))
    fine = region.fine_mask(factor)
    coarse = fine.reshape(h, factor, w, factor).any(axis=(1, 3))
    assert (coarse == region.mask()).all()
    assert fine.sum() == region.mask().sum() * factor * factor
    assert region.mask().sum() >= 1
