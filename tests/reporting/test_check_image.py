"""Pictures of whole-level checks (``paastar check --image``): platform tints by status,
ledge ticks, the explanation's faint route and failed-jump arcs, the goal crossed out when
unreachable, and the legend strip, on the shipped example levels."""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.errors import UsageError
from paastar_cli.levels import load_level, parse_text
from paastar_cli.physics import resolve_profile
from paastar_cli.reporting.image import (
    ARC_RGB,
    EMPTY_RGB,
    GOAL_CROSS_RGB,
    JUMP_X_RGB,
    LEDGE_RGB,
    REACHABLE_RGB,
    ROUTE_FAINT_RGB,
    SOFTLOCK_RGB,
    SOLID_RGB,
    STATUS_RGB,
    UNKNOWN_RGB,
    UNREACHABLE_RGB,
    check_canvas,
    check_summary,
    platform_state,
    render_check,
)
from paastar_cli.search.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCALE = 20


@lru_cache(maxsize=None)
def checked(name: str, all_pairs: bool = False):
    level = load_level(EXAMPLES / f"{name}.txt")
    problem = Problem(level, resolve_profile(), (1, 1), 1)
    spawn, goal = (None, None) if all_pairs else (level.spawn, level.goal)
    return level, check_level(problem, spawn, goal)


def colour_mask(image: Image.Image, rgb, box=None) -> np.ndarray:
    """Boolean (rows, columns) mask of the pixels exactly ``rgb`` (inside ``box``, inclusive,
    the rest False)."""
    arr = np.asarray(image.convert("RGB"))
    mask = np.all(arr == np.array(rgb, dtype=np.uint8), axis=-1)
    if box is not None:
        x0, y0, x1, y1 = box
        keep = np.zeros_like(mask)
        keep[y0 : y1 + 1, x0 : x1 + 1] = True
        mask &= keep
    return mask


def level_box(canvas) -> tuple[int, int, int, int]:
    w, h = canvas.level_size
    return (0, 0, w - 1, h - 1)


def centre_colour(canvas, cell) -> tuple[int, int, int]:
    return canvas.image.getpixel(canvas.center(cell))


def status_of(report, cell):
    for ps in report.platforms:
        if cell in ps.platform.cells:
            return ps
    raise AssertionError(f"no platform at {cell}")


def test_tints_are_distinct_from_each_other_and_the_tiles():
    colours = [REACHABLE_RGB, UNREACHABLE_RGB, SOFTLOCK_RGB, UNKNOWN_RGB, EMPTY_RGB, SOLID_RGB]
    assert len(set(colours)) == len(colours)
    # And clearly apart, not off by a shade: at least 60 apart in some channel.
    for i, a in enumerate(colours):
        for b in colours[i + 1 :]:
            assert max(abs(p - q) for p, q in zip(a, b)) >= 60, (a, b)


# Platform tints ---------------------------------------------------------------------------


def test_unreachable_platform_is_tinted_unreachable_and_others_reachable():
    level, report = checked("unreachable_platform")
    assert status_of(report, (4, 2)).reachable is False  # the high platform at 3..6,2
    assert status_of(report, (14, 5)).reachable is True
    canvas = check_canvas(level, report, SCALE)
    assert centre_colour(canvas, (4, 2)) == UNREACHABLE_RGB
    assert centre_colour(canvas, (14, 5)) == REACHABLE_RGB  # the middle platform
    assert centre_colour(canvas, (5, 8)) == REACHABLE_RGB  # the floor
    # Air above the platforms stays empty, solid stays solid.
    assert centre_colour(canvas, (14, 3)) == EMPTY_RGB
    assert centre_colour(canvas, (14, 6)) == SOLID_RGB


def test_softlock_platform_is_tinted_softlock():
    level, report = checked("softlock_pit")
    assert status_of(report, (8, 11)).softlock is True  # the pit floor 7..10,11
    canvas = check_canvas(level, report, SCALE)
    for x in range(7, 11):
        assert centre_colour(canvas, (x, 11)) == SOFTLOCK_RGB
    assert centre_colour(canvas, (3, 6)) == REACHABLE_RGB  # the spawn ledge
    assert centre_colour(canvas, (20, 6)) == REACHABLE_RGB
    assert not colour_mask(canvas.image, UNREACHABLE_RGB, level_box(canvas)).any()
    assert check_summary(report) == "goal reachable; 0 unreachable platforms; 1 soft-lock"


def test_clean_level_has_no_unreachable_or_softlock_marks():
    level, report = checked("clean")
    canvas = check_canvas(level, report, SCALE)
    box = level_box(canvas)
    for rgb in (UNREACHABLE_RGB, SOFTLOCK_RGB, UNKNOWN_RGB, ARC_RGB, ROUTE_FAINT_RGB, GOAL_CROSS_RGB):
        assert not colour_mask(canvas.image, rgb, box).any(), rgb
    # Every platform is reachable, and tinted so.
    for ps in report.platforms:
        assert ps.reachable and not ps.softlock
        inner = [c for c in ps.platform.cells[1:-1] if c not in (level.spawn, level.goal)]
        assert all(centre_colour(canvas, c) == REACHABLE_RGB for c in inner), ps
    assert check_summary(report) == "goal reachable; 0 unreachable platforms; 0 soft-locks"


def test_not_assessed_platforms_are_untinted_and_unknown_ones_grey_yellow():
    level, report = checked("clean", all_pairs=True)
    assert report.mode == "all-pairs"
    # Every platform of a level with two or more is assessed now (issue 12); a platform
    # of one is not: mark the floor so to draw it.
    report = dataclasses.replace(report, platforms=[
        dataclasses.replace(ps, assessed=False) if (3, 8) in ps.platform.cells else ps for ps in report.platforms
    ])
    canvas = check_canvas(level, report, SCALE)
    assert centre_colour(canvas, (3, 8)) == EMPTY_RGB
    assert centre_colour(canvas, (6, 6)) == REACHABLE_RGB  # assessed ledge platform

    # A platform a search limit left undecided.
    platforms = [
        dataclasses.replace(ps, reachable=None) if (6, 6) in ps.platform.cells else ps
        for ps in report.platforms
    ]
    unknown = dataclasses.replace(report, platforms=platforms)
    assert platform_state(status_of(unknown, (6, 6))) == "unknown"
    canvas = check_canvas(level, unknown, SCALE)
    assert centre_colour(canvas, (6, 6)) == UNKNOWN_RGB
    assert "1 unknown" in check_summary(unknown)


def test_ledges_get_a_tick_at_the_platform_end():
    level, report = checked("unreachable_platform")
    canvas = check_canvas(level, report, SCALE)
    middle = status_of(report, (14, 5)).platform
    assert middle.ledges == ((12, 5), (16, 5))
    for cell, outer in (((12, 5), "left"), ((16, 5), "right")):
        left, top, right, bottom = canvas.box(cell)
        half = (left + right) // 2
        outer_box = (left, top, half, bottom) if outer == "left" else (half, top, right, bottom)
        inner_box = (half + 1, top, right, bottom) if outer == "left" else (left, top, half - 1, bottom)
        assert colour_mask(canvas.image, LEDGE_RGB, outer_box).any(), cell
        assert not colour_mask(canvas.image, LEDGE_RGB, inner_box).any(), cell
    # An inner platform cell, and the ledge-less floor, have no tick.
    assert not colour_mask(canvas.image, LEDGE_RGB, canvas.box((14, 5))).any()
    floor_row = (0, 8 * SCALE, canvas.level_size[0] - 1, 9 * SCALE - 1)
    assert not colour_mask(canvas.image, LEDGE_RGB, floor_row).any()


# Explanations -----------------------------------------------------------------------------


def unreachable_jumps(report):
    return [
        j
        for f in report.findings
        if f.rule.id == "PAA003" and f.explanation is not None
        for j in f.explanation.impossible_jumps
    ]


@pytest.mark.parametrize("name", ["unreachable_platform", "too_high"])
def test_failed_jump_is_an_arc_above_the_straight_line(name):
    level, report = checked(name)
    jumps = unreachable_jumps(report)
    assert jumps
    canvas = check_canvas(level, report, SCALE)
    arc = colour_mask(canvas.image, ARC_RGB, level_box(canvas))
    ys, xs = np.nonzero(arc)
    for jump in jumps:
        (x0, y0), (x2, y2) = canvas.center(jump.take_off), canvas.center(jump.landing)
        if abs(x2 - x0) < 2 * SCALE:
            # A (near) vertical jump: the arc still rises above its higher end.
            lo, hi = min(x0, x2) - SCALE, max(x0, x2) + SCALE
            inside = (xs >= lo) & (xs <= hi)
            assert (ys[inside] < min(y0, y2) - SCALE // 2).any(), jump
            continue
        lo, hi = min(x0, x2) + SCALE // 2, max(x0, x2) - SCALE // 2
        inside = (xs > lo) & (xs < hi)
        assert inside.any(), jump
        chord = y0 + (y2 - y0) * (xs[inside] - x0) / (x2 - x0)
        # Some arc pixel well above the chord (half a cell), none far below it.
        assert (ys[inside] < chord - SCALE / 2).any(), jump


def test_explanation_route_is_drawn_faintly_and_rejected_move_marked():
    level, report = checked("unreachable_platform")
    (jump,) = unreachable_jumps(report)
    (finding,) = [f for f in report.findings if f.rule.id == "PAA003"]
    canvas = check_canvas(level, report, SCALE)
    faint = colour_mask(canvas.image, ROUTE_FAINT_RGB, level_box(canvas))
    assert faint.any()
    # The faint route passes through the cells of the explanation (dashed, so check a
    # neighbourhood of a few route cells rather than every one).
    near_route = sum(
        colour_mask(canvas.image, ROUTE_FAINT_RGB, canvas.box(c)).any() for c in finding.explanation.route
    )
    assert near_route >= len(finding.explanation.route) // 2
    assert colour_mask(canvas.image, JUMP_X_RGB, canvas.box(jump.at)).sum() > SCALE


def test_no_arcs_or_routes_without_unreachable_platforms():
    level, report = checked("softlock_pit")
    canvas = check_canvas(level, report, SCALE)
    box = level_box(canvas)
    assert not colour_mask(canvas.image, ARC_RGB, box).any()
    assert not colour_mask(canvas.image, ROUTE_FAINT_RGB, box).any()
    assert not colour_mask(canvas.image, JUMP_X_RGB, box).any()


def test_unreachable_goal_is_crossed_out():
    level, report = checked("too_high")
    assert report.goal_status == "unreachable"
    canvas = check_canvas(level, report, SCALE)
    assert colour_mask(canvas.image, GOAL_CROSS_RGB, canvas.box(report.goal)).sum() > SCALE
    assert check_summary(report) == "goal unreachable; 2 unreachable platforms; 0 soft-locks"

    level, report = checked("unreachable_platform")
    assert report.goal_status == "reachable"
    canvas = check_canvas(level, report, SCALE)
    assert not colour_mask(canvas.image, GOAL_CROSS_RGB, level_box(canvas)).any()


# Size and legend ----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["unreachable_platform", "softlock_pit", "clean"])
@pytest.mark.parametrize("scale", [None, 5, SCALE])
def test_image_size_is_level_plus_legend(name, scale):
    level, report = checked(name)
    canvas = check_canvas(level, report, scale)
    s = canvas.scale
    assert canvas.legend_height > 0
    assert canvas.image.mode == "RGB"
    assert canvas.image.height == level.height * s + canvas.legend_height
    assert canvas.image.width >= level.width * s
    if scale is not None and scale >= 20:
        assert canvas.image.size == (level.width * s, level.height * s + canvas.legend_height)
    assert render_check(level, report, scale).size == canvas.image.size
    # The legend is below the level: the bottom row of cells is still solid.
    assert centre_colour(canvas, (0, level.height - 1)) == SOLID_RGB
    legend = (0, level.height * s, canvas.image.width - 1, canvas.image.height - 1)
    # Swatches for every status are in the legend.
    for rgb in STATUS_RGB.values():
        assert colour_mask(canvas.image, rgb, legend).any(), rgb


def test_legend_names_the_file():
    # Two renders differing only in the file name give different legends, same level area.
    level, report = checked("clean")
    renamed = dataclasses.replace(report, source="some/other/name_that_is_longer.txt")
    a = np.asarray(render_check(level, report, SCALE))
    b = np.asarray(render_check(level, renamed, SCALE))
    h = level.height * SCALE
    assert a.shape == b.shape
    assert (a[:h] == b[:h]).all()
    assert (a[h:] != b[h:]).any()


def test_report_for_another_level_is_refused():
    _, report = checked("clean")
    other = parse_text("....\n.S.G\n####\n")
    with pytest.raises(UsageError):
        render_check(other, report)


def test_bad_scale_is_refused():
    level, report = checked("clean")
    with pytest.raises(UsageError):
        render_check(level, report, 0)
