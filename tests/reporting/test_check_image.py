"""Pictures of whole-level checks (``paastar check --image``): platform tints by status,
ledge ticks, the explanation's faint route and failed jumps as flown (cut where they fail,
the miss beside them, capped), tile classes, axes, replay failures, the goal crossed out
when unreachable, and the legend strip, on the shipped example levels."""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.errors import UsageError
from paastar_cli.levels import load_level, parse_text
from paastar_cli.physics import resolve_profile
from paastar_cli.reporting.canvas import (
    AXIS_RGB,
    HAZARD_RGB,
    MIN_PICTURE_WIDTH,
    ONE_WAY_RGB,
    load_font,
    text_size,
    wrap_text,
)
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
from paastar_cli.reporting.overlays import (
    CAPTION_RGB,
    MAX_ARCS,
    REPLAY_RGB,
    OverlayStats,
    failed_jump_label,
    flown_points,
    select_jumps,
)
from paastar_cli.search.problem import ImpossibleJump, Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCALE = 20


@cache
def checked(name: str, all_pairs: bool = False):
    level = load_level(EXAMPLES / f"{name}.txt")
    problem = Problem(level, PROFILE, (1, 1), 1)
    spawn, goal = (None, None) if all_pairs else (level.spawn, level.goal)
    return level, check_level(problem, spawn, goal)


PROFILE = resolve_profile()


def flown(level, report, scale=None):
    """The check picture with the failed jumps as the profile flies them."""
    return check_canvas(level, report, scale, physics=PROFILE, agent=(1, 1))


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
    ox, oy = canvas.origin
    return (ox, oy, ox + w - 1, oy + h - 1)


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
            assert max(abs(p - q) for p, q in zip(a, b, strict=False)) >= 60, (a, b)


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
def test_failed_jump_is_drawn_as_flown_and_cut_where_it_fails(name):
    level, report = checked(name)
    jumps = unreachable_jumps(report)
    assert jumps
    canvas = flown(level, report, SCALE)
    for jump in jumps:
        points = flown_points(level, PROFILE, (1, 1), jump)
        (x0, y0), (xe, ye) = points[0], points[-1]
        # It starts on the take-off and never rises more than the profile's jump height.
        assert (x0, y0) == (jump.take_off[0] + 0.5, jump.take_off[1] + 0.5)
        assert min(y for _, y in points) >= y0 - PROFILE.jump_height - 1e-6
        # Cut where it fails, not on its target: the X is at the cut, the target is a ring.
        assert (int(xe), int(ye)) != tuple(jump.landing), jump
        end_cell = (int(xe), int(ye))
        assert colour_mask(canvas.image, JUMP_X_RGB, canvas.box(end_cell)).sum() > SCALE // 2, jump
        assert centre_colour(canvas, jump.landing) != ARC_RGB  # a ring: its centre shows through
        assert colour_mask(canvas.image, ARC_RGB, canvas.box(jump.landing)).any()
    # The first jump's miss is written beside its cut (the caption box is CAPTION_RGB).
    xe, ye = canvas.point(*flown_points(level, PROFILE, (1, 1), jumps[0])[-1])
    (box,) = [b for b in canvas.captions if b[0] - 30 <= xe <= b[2] + 30 and b[1] - 30 <= ye <= b[3] + 30][:1]
    assert colour_mask(canvas.image, CAPTION_RGB, tuple(int(v) for v in box)).any()


def test_a_jump_too_high_is_cut_at_its_apex():
    # too_high: from 12,7 the 5-high ledge at 13,2 is beyond a 4-high jump; the box rises
    # along the wall 4 cells and the picture stops it there, at 12,3.
    level, report = checked("too_high")
    (jump,) = [j for j in unreachable_jumps(report) if tuple(j.take_off) == (12, 7)][:1]
    points = flown_points(level, PROFILE, (1, 1), jump)
    xe, ye = points[-1]
    assert (int(xe), int(ye)) == (12, 3)
    assert ye == pytest.approx(7.5 - PROFILE.jump_height, abs=0.05)


def test_without_a_profile_the_arc_is_schematic_and_the_x_on_the_rejected_move():
    level, report = checked("unreachable_platform")
    (jump,) = unreachable_jumps(report)
    canvas = check_canvas(level, report, SCALE)
    assert colour_mask(canvas.image, ARC_RGB, level_box(canvas)).any()
    assert colour_mask(canvas.image, JUMP_X_RGB, canvas.box(jump.at)).sum() > SCALE


def test_explanation_route_is_drawn_faintly():
    level, report = checked("unreachable_platform")
    (finding,) = [f for f in report.findings if f.rule.id == "PAA003"]
    canvas = flown(level, report, SCALE)
    faint = colour_mask(canvas.image, ROUTE_FAINT_RGB, level_box(canvas))
    assert faint.any()
    # The faint route passes through the cells of the explanation (dashed, so check a
    # neighbourhood of a few route cells rather than every one).
    near_route = sum(
        colour_mask(canvas.image, ROUTE_FAINT_RGB, canvas.box(c)).any() for c in finding.explanation.route
    )
    assert near_route >= len(finding.explanation.route) // 2


def _jump(i: int) -> ImpossibleJump:
    return ImpossibleJump((i, 5), (i + 1, 0), "jump-reachability", "needs 5.0 cells of height, a jump reaches 4.0", (i + 1, 0))


def test_arcs_are_capped_whole_explanations_first():
    groups = [[_jump(i), _jump(i + 1)] for i in range(0, 60, 2)] + [[_jump(0)]]
    chosen, complete, total = select_jumps(groups)
    assert total == 60 and len(chosen) == MAX_ARCS
    assert complete == MAX_ARCS // 2  # each explanation of two jumps drawn whole
    assert [j.take_off for j in chosen] == [(i, 5) for i in range(MAX_ARCS)]
    stats = OverlayStats(jumps_total=total, jumps_drawn=len(chosen))
    assert f"+{60 - MAX_ARCS} more" in failed_jump_label(stats)
    few, complete, total = select_jumps([[_jump(0)], [_jump(0), _jump(1)]])
    assert (len(few), complete, total) == (2, 2, 2)  # a duplicate counts once
    assert "more" not in failed_jump_label(OverlayStats(jumps_total=2, jumps_drawn=2))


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
    ox, oy = canvas.origin
    assert ox > 0 and oy > 0  # room for the row and column numbers
    assert canvas.image.height == oy + level.height * s + canvas.legend_height
    assert canvas.image.width >= max(ox + level.width * s, MIN_PICTURE_WIDTH)
    assert render_check(level, report, scale).size == canvas.image.size
    # The legend is below the level: the bottom row of cells is still solid.
    assert centre_colour(canvas, (0, level.height - 1)) == SOLID_RGB
    legend = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    # A swatch for every status the level has is in the legend, and none for the others.
    present = {platform_state(ps) for ps in report.platforms}
    for state, rgb in STATUS_RGB.items():
        assert colour_mask(canvas.image, rgb, legend).any() == (state in present), state


def test_legend_names_the_file():
    # Two renders differing only in the file name give different legends, same level area.
    level, report = checked("clean")
    renamed = dataclasses.replace(report, source="some/other/name_that_is_longer.txt")
    a = np.asarray(render_check(level, report, SCALE))
    b = np.asarray(render_check(level, renamed, SCALE))
    h = check_canvas(level, report, SCALE).level_bottom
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


# Tiles, axes, legend, replays ---------------------------------------------------------------

TILES = """\
..........
...====...
..........
.S......G.
###^^^####
"""


def test_one_way_and_hazard_tiles_are_drawn_and_in_the_legend():
    level = parse_text(TILES)
    report = check_level(Problem(level, PROFILE, (1, 1), 1), level.spawn, level.goal)
    canvas = flown(level, report, SCALE)
    assert colour_mask(canvas.image, ONE_WAY_RGB, canvas.box((4, 1))).sum() > SCALE  # a plank
    assert not colour_mask(canvas.image, ONE_WAY_RGB, canvas.box((4, 2))).any()
    assert colour_mask(canvas.image, HAZARD_RGB, canvas.box((4, 4))).sum() > SCALE  # spikes
    assert not colour_mask(canvas.image, HAZARD_RGB, canvas.box((1, 4))).any()  # solid is solid
    legend = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    for rgb in (ONE_WAY_RGB, HAZARD_RGB, SOLID_RGB):
        assert colour_mask(canvas.image, rgb, legend).any(), rgb
    # A level without them has no such swatch.
    level, report = checked("clean")
    canvas = flown(level, report, SCALE)
    legend = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    assert not colour_mask(canvas.image, ONE_WAY_RGB, legend).any()


def test_axes_carry_the_cell_numbers():
    level, report = checked("clean")
    canvas = flown(level, report, SCALE)
    ox, oy = canvas.origin
    arr = np.asarray(canvas.image).astype(int)

    def ink(box) -> int:  # the numbers' (anti-aliased) dark pixels in a box
        x0, y0, x1, y1 = box
        return int((arr[y0 : y1 + 1, x0 : x1 + 1] < 160).all(axis=-1).sum())

    assert ink((0, 0, ox - 1, oy - 1)) == 0  # the corner stays blank
    # Over each column's centre (every column is numbered at 20 px a cell) and beside each
    # row, some ink; nothing else is drawn in the margins.
    for x in range(level.width):
        cx = canvas.center((x, 0))[0]
        assert ink((cx - SCALE // 2 + 1, 0, cx + SCALE // 2 - 1, oy - 1)) > 0, x
    for y in range(level.height):
        cy = canvas.center((0, y))[1]
        assert ink((0, cy - SCALE // 2 + 1, ox - 1, cy + SCALE // 2 - 1)) > 0, y
    assert AXIS_RGB[0] < 160


def test_long_file_names_wrap_inside_the_picture():
    font = load_font(14)
    name = "levels/vglc/kid_icarus/levels/kidicarus_5_with_a_rather_long_file_name.txt"
    lines = wrap_text(name, font, 200)
    assert len(lines) > 1 and "".join(lines) == name
    assert all(text_size(font, line)[0] <= 200 for line in lines)
    level = parse_text("G\n.\n.\n.\nS\n#\n")  # one column: the narrowest picture
    report = check_level(Problem(level, PROFILE, (1, 1), 1), level.spawn, level.goal)
    report = dataclasses.replace(report, source=name)
    canvas = flown(level, report)
    assert canvas.image.width == MIN_PICTURE_WIDTH
    # Nothing is drawn past the right edge of the legend text area: the last columns of the
    # legend strip are blank (the legend wrapped inside the picture).
    arr = np.asarray(canvas.image)[canvas.level_bottom + 1 :, -6:]
    assert (arr == 255).all()


def test_failed_replay_is_marked_and_in_the_legend():
    level, report = checked("unreachable_platform")
    verify = {
        "paths": 2, "executed": 1, "aligned": 1, "skipped": 0,
        "failed": [{"from": [1, 8], "to": [14, 5], "divergence": {"cell": [10, 7], "time": 0.8, "reason": "bonked on 11,6"}}],
    }
    canvas = flown(level, dataclasses.replace(report, verify=verify), SCALE)
    assert colour_mask(canvas.image, REPLAY_RGB, canvas.box((10, 7))).sum() > SCALE
    legend = (0, canvas.level_bottom, canvas.image.width - 1, canvas.image.height - 1)
    assert colour_mask(canvas.image, REPLAY_RGB, legend).any()
    plain = flown(level, report, SCALE)
    assert not colour_mask(plain.image, REPLAY_RGB).any()


def test_the_header_names_failed_replays() -> None:
    """Issue 12: a --verify replay failure (PAA006) is in the picture's header line, not only
    drawn. Under --trajectory paper the Tiled example's arcs clip 15,8, so a replay fails;
    under the default mode it flies and the header says nothing of replays."""
    from paastar_cli import pipeline

    tiled = Path(__file__).resolve().parents[2] / "examples" / "tiled" / "level.tmx"
    failed = pipeline.check_file(tiled, pipeline.CheckOptions(no_config=True, verify=True, trajectory="paper"))
    assert failed.report is not None
    n = sum(1 for f in failed.report.findings if f.rule.id == "PAA006")
    assert n >= 1
    assert check_summary(failed.report).endswith(f"{n} replay{'' if n == 1 else 's'} failed (PAA006)")
    flown = pipeline.check_file(tiled, pipeline.CheckOptions(no_config=True, verify=True))
    assert flown.report is not None and "replay" not in check_summary(flown.report)


def test_an_unknown_goal_says_so_in_the_legend(monkeypatch):
    # A goal neither proved reachable nor unreachable (a search limit; a stepped profile's
    # input programs) was labelled like a reached one.
    from paastar_cli.reporting import check_picture

    level, report = checked("clean")
    seen: list = []
    original = check_picture._check_legend_entries

    def spy(*args):
        out = original(*args)
        seen.append(out)
        return out

    monkeypatch.setattr(check_picture, "_check_legend_entries", spy)
    check_canvas(level, report, SCALE)
    unknown = dataclasses.replace(report, goal_status="unknown", goal_reachable=None)
    check_canvas(level, unknown, SCALE)
    known, undecided = dict(seen[0])["goal"], dict(seen[1])["goal_unknown"]
    assert "goal_unknown" not in dict(seen[0]) and "goal" not in dict(seen[1])
    assert not known.endswith("(unknown)")
    assert undecided == known + " (unknown)"


def test_an_unknown_goal_star_is_drawn_unlike_a_reached_one():
    # Review finding: only the legend text differed; the star itself was the reached gold one.
    from paastar_cli.reporting.canvas import GOAL_RGB, GOAL_UNKNOWN_EDGE_RGB, GOAL_UNKNOWN_RGB

    level, report = checked("clean")
    unknown = dataclasses.replace(report, goal_status="unknown", goal_reachable=None)
    reached, undecided = check_canvas(level, report, SCALE), check_canvas(level, unknown, SCALE)
    box = reached.box(report.goal)
    assert colour_mask(reached.image, GOAL_RGB, box).sum() > 20
    assert colour_mask(undecided.image, GOAL_RGB, box).sum() == 0  # no gold left
    assert colour_mask(undecided.image, GOAL_UNKNOWN_RGB, box).sum() > 10
    assert colour_mask(undecided.image, GOAL_UNKNOWN_EDGE_RGB, box).sum() > 10
