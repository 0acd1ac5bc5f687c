"""Level and route pictures: size and scale, tile colours, the two paths on a real route
report, and writing the PNG whole or not at all."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from paastar_cli.analysis.route import analyse_route
from paastar_cli.errors import UsageError
from paastar_cli.levels import parse_text
from paastar_cli.physics import PhysicsProfile
from paastar_cli.reporting.canvas import MIN_PICTURE_WIDTH
from paastar_cli.reporting.image import (
    ASTAR_RGB,
    EMPTY_RGB,
    GOAL_RGB,
    JUMP_X_RGB,
    MAX_SCALE,
    MIN_SCALE,
    PAASTAR_RGB,
    SOLID_RGB,
    SPAWN_RGB,
    air_transitions,
    choose_scale,
    draw_level,
    level_canvas,
    render_route,
    route_canvas,
    write_png_atomic,
)
from paastar_cli.reporting.overlays import flown_points
from paastar_cli.search.problem import Problem

SMALL = """\
#........#
#..S.....#
#....##..#
#.G..XX..#
##########
"""

# A wall of 3 cells: PAA* jumps it; plain A* cuts corners through the air (impossible jumps).
JUMPABLE = """\
..................
..................
..................
..................
.........#........
.........#........
.S.......#......G.
######...#########
######...#########
"""

# A wall of 5 cells: too tall for a 3.5-cell jump, so only plain A* has a path.
TOO_TALL = """\
......................
......................
..........#...........
..........#...........
..........#.....#.....
..........#.....#.....
.S........#.....#...G.
######....#######..###
######....#######..###
"""

PHYSICS = PhysicsProfile.from_jump(3.5, 6.5)


def report_for(text: str):
    level = parse_text(text)
    return level, analyse_route(Problem(level, PHYSICS), level.spawn, level.goal)


def pixel(canvas, cell) -> tuple[int, int, int]:
    return canvas.image.getpixel(canvas.center(cell))


def level_box(canvas) -> tuple[int, int, int, int]:
    (ox, oy), (w, h) = canvas.origin, canvas.level_size
    return (ox, oy, ox + w - 1, oy + h - 1)


def arc_cells(level, report) -> set:
    """The cells the flown impossible jumps pass through."""
    out = set()
    for j in report.impossible_jumps:
        if not j.miss:  # possible as a jump: just an X on the rejected move
            out.add(tuple(j.at))
            continue
        for x, y in flown_points(level, report.physics, report.agent, j):
            out.add((int(x), int(y)))
    return out


def paa_and_plain(report) -> set:
    return {(s.x, s.y) for s in report.paastar.steps} | {(s.x, s.y) for s in report.astar.steps}


def under_caption(canvas, cell) -> bool:
    x, y = canvas.center(cell)
    return any(b[0] <= x <= b[2] and b[1] <= y <= b[3] for b in canvas.captions)


def count_colour(image: Image.Image, rgb, box=None) -> int:
    arr = np.asarray(image.convert("RGB"))
    if box is not None:
        x0, y0, x1, y1 = box
        arr = arr[y0 : y1 + 1, x0 : x1 + 1]
    return int(np.all(arr == np.array(rgb, dtype=np.uint8), axis=-1).sum())


# Scale --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("columns", "rows", "expected"),
    [
        (10, 5, MAX_SCALE),  # small levels get the largest cells
        (100, 14, MAX_SCALE),  # 100 * 24 = 2400 still fits
        (101, 14, 23),
        (202, 14, 11),  # SMB 1-1
        (14, 202, 11),  # the longer side counts, whichever it is
        (800, 10, MIN_SCALE),
        (5000, 10, MIN_SCALE),  # never below the minimum, even past 2400 px
    ],
)
def test_choose_scale(columns, rows, expected):
    scale = choose_scale(columns, rows)
    assert scale == expected
    assert MIN_SCALE <= scale <= MAX_SCALE
    if max(columns, rows) * MIN_SCALE <= 2400:
        assert max(columns, rows) * scale <= 2400


def test_level_image_size_is_level_size_times_scale():
    level = parse_text(SMALL)
    canvas = level_canvas(level)
    assert canvas.scale == choose_scale(level.width, level.height) == 24
    assert canvas.image.size == (level.width * canvas.scale, level.height * canvas.scale)
    assert canvas.legend_height == 0
    assert draw_level(level).size == canvas.image.size

    wide = parse_text(("." * 300 + "\n") * 3 + "#" * 300 + "\n")
    wide_canvas = level_canvas(wide)
    assert wide_canvas.scale == 8
    assert wide_canvas.image.size == (2400, 32)


@pytest.mark.parametrize("scale", [3, 5, 6, 7, 24, 40])
def test_explicit_scale_and_tile_colours(scale):
    level = parse_text(SMALL)
    canvas = level_canvas(level, scale=scale)
    assert canvas.scale == scale
    assert draw_level(level, scale=scale).size == (10 * scale, 5 * scale)
    assert canvas.image.mode == "RGB"
    assert pixel(canvas, (0, 0)) == SOLID_RGB
    assert pixel(canvas, (5, 2)) == SOLID_RGB  # '#' inside the level
    assert pixel(canvas, (6, 3)) == SOLID_RGB  # 'X' is solid too
    assert pixel(canvas, (7, 1)) == EMPTY_RGB
    assert pixel(canvas, (8, 3)) == EMPTY_RGB


def test_grid_is_faint_and_only_at_visible_scales():
    level = parse_text(SMALL)
    big = level_canvas(level, scale=24)
    x0, y0, _, _ = big.box((7, 1))
    line = big.image.getpixel((x0, y0 + 10))  # the cell's left column: a grid line
    assert line != EMPTY_RGB
    assert all(abs(a - b) <= 40 for a, b in zip(line, EMPTY_RGB, strict=False))  # faint
    small = level_canvas(level, scale=3)
    x0, y0, x1, y1 = small.box((7, 1))
    assert count_colour(small.image, EMPTY_RGB, (x0, y0, x1, y1)) == 9  # no grid at 3 px


def test_spawn_and_goal_are_marked():
    level = parse_text(SMALL)
    canvas = level_canvas(level)
    cell_px = canvas.scale**2
    assert count_colour(canvas.image, SPAWN_RGB, canvas.box(level.spawn)) > cell_px // 3
    assert count_colour(canvas.image, GOAL_RGB, canvas.box(level.goal)) > cell_px // 8
    assert count_colour(canvas.image, SPAWN_RGB, canvas.box(level.goal)) == 0
    # Still visible when cells are tiny.
    tiny = level_canvas(level, scale=3)
    assert count_colour(tiny.image, SPAWN_RGB) >= 9
    assert count_colour(tiny.image, GOAL_RGB) >= 9


def test_level_without_markers():
    level = parse_text("....\n####\n")
    image = draw_level(level)
    assert count_colour(image, SPAWN_RGB) == 0
    assert count_colour(image, GOAL_RGB) == 0


@pytest.mark.parametrize("bad", [0, -2, 2.5, True, "8"])
def test_bad_scale_is_a_usage_error(bad):
    with pytest.raises(UsageError) as info:
        draw_level(parse_text(SMALL), scale=bad)
    assert "\n" not in str(info.value)


# Routes -------------------------------------------------------------------------------------


def test_the_fixture_route_has_both_paths_and_impossible_jumps():
    _, report = report_for(JUMPABLE)
    assert report.paastar.found and report.astar.found
    assert report.impossible_jumps
    plain = {(s.x, s.y) for s in report.astar.steps}
    paa = {(s.x, s.y) for s in report.paastar.steps}
    assert plain - paa and paa - plain


def test_route_image_size_is_level_plus_legend():
    level, report = report_for(JUMPABLE)
    canvas = route_canvas(level, report)
    assert canvas.scale == choose_scale(level.width, level.height)
    assert canvas.legend_height > 0
    ox, oy = canvas.origin
    assert canvas.image.size == (
        max(ox + level.width * canvas.scale, MIN_PICTURE_WIDTH),
        oy + level.height * canvas.scale + canvas.legend_height,
    )
    assert canvas.image.mode == "RGB"
    assert render_route(level, report).size == canvas.image.size
    # The bottom row of cells is intact: the legend is below the level, not over it.
    assert pixel(canvas, (0, level.height - 1)) == SOLID_RGB
    assert pixel(canvas, (level.width - 1, level.height - 1)) == SOLID_RGB


def test_route_draws_paastar_green_and_plain_only_cells_red():
    level, report = report_for(JUMPABLE)
    canvas = route_canvas(level, report)
    take_offs, landings = air_transitions(report.paastar.steps)
    marked = set(take_offs) | set(landings) | {report.start, report.goal}
    marked |= arc_cells(level, report)  # the impossible jumps as flown pass over these
    marked |= {c for c in paa_and_plain(report) if under_caption(canvas, c)}
    paa = [(s.x, s.y) for s in report.paastar.steps]
    plain = [(s.x, s.y) for s in report.astar.steps]

    green_cells = [c for c in paa if c not in marked]
    assert green_cells
    for cell in green_cells:
        assert pixel(canvas, cell) == PAASTAR_RGB, cell

    red_cells = [c for c in plain if c not in paa and c not in marked]
    assert red_cells
    for cell in red_cells:
        assert pixel(canvas, cell) == ASTAR_RGB, cell

    # An empty cell that neither path comes near keeps the empty colour; solid stays solid.
    assert pixel(canvas, (1, 0)) == EMPTY_RGB
    assert pixel(canvas, (0, 8)) == SOLID_RGB


def test_route_marks_impossible_jumps_and_air_transitions():
    level, report = report_for(JUMPABLE)
    canvas = route_canvas(level, report)
    for jump in report.impossible_jumps:
        # The X is where the flown jump is cut, not on the landing it aimed for (on the
        # rejected move when the jump as such is possible and only the route's shape is not).
        xe, ye = flown_points(level, report.physics, report.agent, jump)[-1] if jump.miss else jump.at
        assert count_colour(canvas.image, JUMP_X_RGB, canvas.box((int(xe), int(ye)))) > 0, jump
    take_offs, landings = air_transitions(report.paastar.steps)
    assert take_offs == [(5, 6), (9, 3)]
    assert landings == [(9, 3), (13, 6)]
    # The take-off / landing marks cover the centres of those cells, not the green line.
    for cell in take_offs + landings:
        assert pixel(canvas, cell) not in (PAASTAR_RGB, ASTAR_RGB, EMPTY_RGB), cell
    assert count_colour(canvas.image, SPAWN_RGB, canvas.box(report.start)) > 0
    assert count_colour(canvas.image, GOAL_RGB, canvas.box(report.goal)) > 0


def test_impossible_jump_band_is_drawn_along_the_plain_path():
    level, report = report_for(JUMPABLE)
    canvas = route_canvas(level, report)
    # Off-centre in a plain-only cell inside a jump, beside the red line: the orange band
    # (translucent over the empty colour), neither red nor empty.
    x, y = canvas.center((5, 5))
    beside = canvas.image.getpixel((x, y - canvas.scale * 3 // 10))
    assert beside not in (ASTAR_RGB, EMPTY_RGB)
    r, g, b = beside
    assert r > g > b  # orange-ish


def test_route_without_a_paastar_path_has_no_green_on_the_level():
    level, report = report_for(TOO_TALL)
    assert not report.paastar.found and report.astar.found
    canvas = route_canvas(level, report)
    assert count_colour(canvas.image, PAASTAR_RGB, level_box(canvas)) == 0
    assert count_colour(canvas.image, ASTAR_RGB, level_box(canvas)) > 0
    # The legend still shows the PAA* swatch.
    legend_box = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    assert count_colour(canvas.image, PAASTAR_RGB, legend_box) > 0


def test_route_without_any_path_draws_just_the_level():
    level = parse_text("S.#.G\n#####\n")  # a wall up to the top row: no way round
    report = analyse_route(Problem(level, PHYSICS), level.spawn, level.goal)
    assert not report.astar.found and not report.paastar.found
    canvas = route_canvas(level, report)
    assert count_colour(canvas.image, ASTAR_RGB, level_box(canvas)) == 0
    assert count_colour(canvas.image, PAASTAR_RGB, level_box(canvas)) == 0
    assert count_colour(canvas.image, SPAWN_RGB, canvas.box(report.start)) > 0
    assert count_colour(canvas.image, GOAL_RGB, canvas.box(report.goal)) > 0
    assert pixel(canvas, (2, 0)) == SOLID_RGB


def test_narrow_level_widens_for_the_legend_but_keeps_its_cells():
    level = parse_text("G\n.\n.\nS\n#\n")
    report = analyse_route(Problem(level, PHYSICS), level.spawn, level.goal)
    canvas = route_canvas(level, report)
    assert canvas.image.width == MIN_PICTURE_WIDTH > level.width * canvas.scale  # room for the legend
    assert canvas.image.height == canvas.origin[1] + level.height * canvas.scale + canvas.legend_height
    assert pixel(canvas, (0, 4)) == SOLID_RGB


def test_route_picture_is_deterministic():
    level, report = report_for(JUMPABLE)
    a = np.asarray(render_route(level, report))
    b = np.asarray(render_route(level, report))
    assert np.array_equal(a, b)


def test_route_with_explicit_small_scale():
    level, report = report_for(JUMPABLE)
    canvas = route_canvas(level, report, scale=5)
    assert canvas.scale == 5
    assert canvas.image.height == canvas.origin[1] + level.height * 5 + canvas.legend_height
    assert pixel(canvas, (7, 4)) == PAASTAR_RGB


# Writing ------------------------------------------------------------------------------------


def test_write_png_atomic_writes_a_loadable_png(tmp_path):
    level, report = report_for(JUMPABLE)
    image = render_route(level, report)
    out = tmp_path / "route.png"
    write_png_atomic(image, out)
    assert os.listdir(tmp_path) == ["route.png"]  # no temporary file left behind
    assert out.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    with Image.open(out) as loaded:
        assert loaded.format == "PNG"
        assert np.array_equal(np.asarray(loaded.convert("RGB")), np.asarray(image))
    mask = os.umask(0)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask  # not the temp file's 0600


def test_write_png_atomic_accepts_a_str_path_and_replaces(tmp_path):
    out = tmp_path / "pic.png"
    out.write_bytes(b"old")
    write_png_atomic(draw_level(parse_text(SMALL)), str(out))
    assert sorted(os.listdir(tmp_path)) == ["pic.png"]
    with Image.open(out) as loaded:
        assert loaded.size == (240, 120)


def test_write_png_atomic_missing_directory(tmp_path):
    out = tmp_path / "missing" / "route.png"
    with pytest.raises(UsageError) as info:
        write_png_atomic(draw_level(parse_text(SMALL)), out)
    message = str(info.value)
    assert "\n" not in message and "does not exist" in message
    assert os.listdir(tmp_path) == []  # nothing created, not even the directory


def test_write_png_atomic_onto_a_directory(tmp_path):
    (tmp_path / "d.png").mkdir()
    with pytest.raises(UsageError):
        write_png_atomic(draw_level(parse_text(SMALL)), tmp_path / "d.png")
    assert os.listdir(tmp_path) == ["d.png"]
    assert os.listdir(tmp_path / "d.png") == []


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root can write anywhere"
)
def test_write_png_atomic_unwritable_directory(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        with pytest.raises(UsageError) as info:
            write_png_atomic(draw_level(parse_text(SMALL)), locked / "route.png")
        assert "not writable" in str(info.value)
        assert os.listdir(locked) == []
    finally:
        locked.chmod(0o755)


def test_write_png_atomic_reports_unwritable_directory_as_usage_error(tmp_path, monkeypatch):
    # The same check as above, for when the tests run as root (os.access is then always true).
    monkeypatch.setattr("paastar_cli.atomic.os.access", lambda *a, **k: False)
    with pytest.raises(UsageError) as info:
        write_png_atomic(draw_level(parse_text(SMALL)), tmp_path / "route.png")
    assert "not writable" in str(info.value) and "\n" not in str(info.value)
    assert os.listdir(tmp_path) == []


def test_write_png_atomic_failure_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    out = tmp_path / "route.png"
    out.write_bytes(b"previous picture")
    image = draw_level(parse_text(SMALL))

    def broken_save(fp, *args, **kwargs):
        fp.write(b"\x89PNG partial")
        raise OSError("disk full")

    monkeypatch.setattr(image, "save", broken_save)
    with pytest.raises(OSError, match="disk full"):
        write_png_atomic(image, out)
    assert os.listdir(tmp_path) == ["route.png"]
    assert out.read_bytes() == b"previous picture"


def test_ladders_and_springs_are_in_the_legend():
    # Every tile drawn in a colour of its own is named in the legend: a ladder's tan rails and
    # a spring's green were drawn on the level but missing from the legend strip.
    from dataclasses import replace

    from paastar_cli.levels.model import Tile
    from paastar_cli.reporting.canvas import LADDER_RGB, SPRING_RGB

    level = parse_text(
        "..........\n"
        "...####|..\n"
        ".......|..\n"
        ".S.....|.G\n"
        "##########\n"
    )
    tiles = level.tiles.copy()
    tiles[3, 4] = Tile.SPRING
    level = replace(level, tiles=tiles)
    report = analyse_route(Problem(level, PHYSICS), level.spawn, level.goal)
    canvas = route_canvas(level, report)
    legend_box = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    assert count_colour(canvas.image, LADDER_RGB, legend_box) > 0
    assert count_colour(canvas.image, SPRING_RGB, legend_box) > 0
    # A level without them keeps its legend as it was.
    plain_level, plain_report = report_for(SMALL)
    plain = route_canvas(plain_level, plain_report)
    plain_box = (0, plain.level_bottom, plain.image.width - 1, plain.image.height - 1)
    assert count_colour(plain.image, LADDER_RGB, plain_box) == 0
    assert count_colour(plain.image, SPRING_RGB, plain_box) == 0


WRAP_LEVEL = (
    "..........#.........\n"
    "..........#.........\n"
    "..........#.........\n"
    "..........#.........\n"
    "......S...#.......G.\n"
    "####################\n"
)


def test_wrap_runs_cut_only_where_the_path_crosses_the_map_edge():
    from paastar_cli.reporting.route_picture import wrap_runs

    runs = wrap_runs([(2, 4), (1, 4), (0, 4), (19, 4), (18, 4)], (20, 6))
    assert runs == [[(2, 4), (1, 4), (0, 4)], [(19, 4), (18, 4)]]
    assert wrap_runs([(0.0, 0.0), (1.6, 1.2), (3.0, 2.5)], (20, 6)) == [[(0.0, 0.0), (1.6, 1.2), (3.0, 2.5)]]


def test_route_across_a_wrapping_edge_is_not_drawn_across_the_level(cli, tmp_path):
    # The PAA* route goes left from S over the wrap to G (the wall blocks the direct way):
    # no green line may cross the empty floor between them (review finding: it did).
    from paastar_cli.reporting.canvas import level_frame

    src = tmp_path / "wrap.txt"
    src.write_text(WRAP_LEVEL)
    out = tmp_path / "wrap.png"
    r = cli("path", src, "--wrap", "horizontal", "--image", out)
    assert r.exit_code == 0, r.output
    image = Image.open(out).convert("RGB")
    frame = level_frame(parse_text(WRAP_LEVEL), None)
    for x in (7, 8, 12, 13):
        assert image.getpixel(frame.center((x, 4))) != PAASTAR_RGB, x
    assert image.getpixel(frame.center((2, 4))) == PAASTAR_RGB  # the route itself is drawn
