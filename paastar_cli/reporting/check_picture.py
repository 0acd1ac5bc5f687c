"""The check picture (``paastar check --image``): a whole-level check drawn over
:func:`~.canvas.level_canvas`'s level: each platform's standing cells tinted by status
(reachable, unreachable, soft-lock, unknown), ledge ticks, and for each unreachable platform
the plain-A* route of its explanation (light red, dashed) with each jump physics forbids as an
upward arc from take-off to landing, an X at the rejected move; an unreachable goal is
crossed out in red. A legend strip below names the file, the verdict and every mark.
"""

from __future__ import annotations

from PIL import Image, ImageDraw

from ..analysis.levelcheck import CheckReport, PlatformStatus
from ..errors import UsageError
from ..levels.model import Cell, Level
from .canvas import (
    GRID_MIN_SCALE,
    HALO_RGB,
    JUMP_X_RGB,
    LEGEND_BG_RGB,
    SWATCH_CELL,
    Canvas,
    arc_points,
    dashed_polyline,
    draw_arrow_head,
    draw_cross,
    draw_endpoint_swatch,
    draw_ladders,
    draw_legend,
    draw_x,
    layout_legend,
    mark_endpoints,
    mark_goal,
    mark_region,
    resolve_scale,
    tile_pixels,
)

# Platform tints (the row of cells the agent stands in), picked from the Okabe-Ito palette
# so that they stay apart for the common colour-vision deficiencies: bluish green, vermilion
# and blue-violet differ in lightness as well as hue.
REACHABLE_RGB = (0x9C, 0xD8, 0xB8)  # reachable: pale bluish green
UNREACHABLE_RGB = (0xE0, 0x68, 0x30)  # unreachable: vermilion
SOFTLOCK_RGB = (0x95, 0x78, 0xE0)  # soft-lock: blue-violet
UNKNOWN_RGB = (0xC8, 0xB8, 0x60)  # unknown (a search limit was hit): grey-yellow
LEDGE_RGB = (0x12, 0x12, 0x12)  # ledge tick
ROUTE_FAINT_RGB = (0xE8, 0x8C, 0x8C)  # an explanation's plain-A* route: light red, dashed
ARC_RGB = (0x00, 0x5C, 0xB0)  # a failed jump: strong blue arc
GOAL_CROSS_RGB = (0xD0, 0x10, 0x10)  # unreachable goal: red X over the star

STATUS_RGB = {
    "reachable": REACHABLE_RGB,
    "unreachable": UNREACHABLE_RGB,
    "softlock": SOFTLOCK_RGB,
    "unknown": UNKNOWN_RGB,
}

ARC_APEX_CELLS = 1.5  # the arc's top is this many cells above its higher end


def platform_state(status: PlatformStatus) -> str | None:
    """The tint a :class:`~paastar_cli.analysis.levelcheck.PlatformStatus` gets:
    ``reachable``, ``unreachable``, ``softlock``, ``unknown`` or None (not assessed)."""
    if not status.assessed:
        return None
    if status.reachable is None:
        return "unknown"
    if status.reachable is False:
        return "unreachable"
    if status.softlock:
        return "softlock"
    if status.softlock is None:
        return "unknown"
    return "reachable"


def _cell_fill_box(canvas: Canvas, cell: Cell) -> tuple[int, int, int, int]:
    """The cell's pixels less its grid lines (its top row and left column)."""
    left, top, right, bottom = canvas.box(cell)
    if canvas.scale >= GRID_MIN_SCALE:
        left, top = left + 1, top + 1
    return (left, top, right, bottom)


def _draw_ledge_tick(draw: ImageDraw.ImageDraw, box: tuple[int, int, int, int], side: str, s: int) -> None:
    """A short upright bar at the ``side`` ("left"/"right") edge of a cell, from its floor
    up to a little under half its height."""
    left, top, right, bottom = box
    w = max(2, round(s / 7))
    h = max(2, round(s * 0.45))
    x0 = left if side == "left" else right - w + 1
    draw.rectangle((x0, bottom - h + 1, x0 + w - 1, bottom), fill=LEDGE_RGB)


def _ledge_sides(platform) -> list[tuple[Cell, str]]:
    sides = []
    for cell in platform.ledges:
        cell = tuple(cell)
        if platform.x0 == platform.x1:
            # A one-cell platform lists its cell once even with air on both sides.
            sides += [(cell, "left"), (cell, "right")]
        elif cell[0] == platform.x0:
            sides.append((cell, "left"))
        else:
            sides.append((cell, "right"))
    return sides


def _arc_widths(s: int) -> tuple[int, int]:
    """The arc line's width and that of the white halo under it."""
    w = max(2, round(s * 0.2))
    return w, w + 2 * max(1, round(s / 12))


def _draw_jump_arc(draw: ImageDraw.ImageDraw, canvas: Canvas, jump) -> None:
    """A failed jump: an arc from the take-off centre to the landing centre bulging upward,
    a dot at the take-off, an arrow head at the landing (the X at ``jump.at`` is drawn
    after all arcs)."""
    s = canvas.scale
    p0, p2 = canvas.center(tuple(jump.take_off)), canvas.center(tuple(jump.landing))
    higher = min(p0[1], p2[1])
    # About ARC_APEX_CELLS above the higher end, but inside the picture (and always above
    # both ends, so the arc bulges even for a jump to the top row).
    apex = max(higher - ARC_APEX_CELLS * s, min(0.2 * s, higher - 1.0))
    points = arc_points(p0, p2, apex)
    w, halo = _arc_widths(s)
    head = max(5.0, s * 0.5)
    back = points[-4] if len(points) >= 4 else points[0]
    draw.line(points, fill=HALO_RGB, width=halo, joint="curve")
    draw_arrow_head(draw, p2, back, head + 2, HALO_RGB, HALO_RGB)
    draw.line(points, fill=ARC_RGB, width=w, joint="curve")
    draw_arrow_head(draw, p2, back, head, ARC_RGB, ARC_RGB)
    r = max(2.0, w * 0.9)
    draw.ellipse((p0[0] - r, p0[1] - r, p0[0] + r, p0[1] + r), fill=ARC_RGB, outline=HALO_RGB)


def _explanations(report: CheckReport) -> list:
    return [
        f.explanation
        for f in report.findings
        if f.rule.id == "PAA003" and f.explanation is not None
    ]


def _unique_jumps(explanations) -> list:
    seen: set = set()
    jumps = []
    for e in explanations:
        for j in e.impossible_jumps:
            key = (tuple(j.take_off), tuple(j.landing), tuple(j.at))
            if key not in seen:
                seen.add(key)
                jumps.append(j)
    return jumps


def check_summary(report: CheckReport) -> str:
    """``goal reachable; 1 unreachable platform; 0 soft-locks`` (and unknowns, if any)."""
    goal = {
        "reachable": "goal reachable",
        "unreachable": "goal unreachable",
        "unknown": "goal unknown",
        "no-goal": "no goal",
    }.get(report.goal_status, f"goal {report.goal_status}")
    states = [platform_state(ps) for ps in report.platforms]
    n_unreachable = states.count("unreachable")
    n_softlock = states.count("softlock")
    n_unknown = states.count("unknown")
    parts = [
        goal,
        f"{n_unreachable} unreachable platform{'' if n_unreachable == 1 else 's'}",
        f"{n_softlock} soft-lock{'' if n_softlock == 1 else 's'}",
    ]
    if n_unknown:
        parts.append(f"{n_unknown} unknown")
    return "; ".join(parts)


_CHECK_SWATCHES = ("reachable", "unreachable", "softlock", "unknown", "ledge", "route", "arc", "goal_x")


def _draw_check_swatch(draw: ImageDraw.ImageDraw, kind: str, x: int, y: int) -> None:
    s = SWATCH_CELL
    cy = y + s // 2
    if kind in STATUS_RGB or kind == "ledge":
        # Two cells of platform, the ledge mark on the right one.
        fill = STATUS_RGB.get(kind, REACHABLE_RGB)
        box = (x + 1, y + 1, x + 2 * s - 2, y + s - 2)
        draw.rectangle(box, fill=fill, outline=(0x80, 0x80, 0x80))
        if kind == "ledge":
            _draw_ledge_tick(draw, (x + s, y + 1, x + 2 * s - 2, y + s - 2), "right", s)
    elif kind == "route":
        dashed_polyline(draw, [(x + 2, cy), (x + 2 * s - 2, cy)], ROUTE_FAINT_RGB, 3, 6, 4)
    elif kind == "arc":
        p0, p2 = (x + 4, y + s - 3), (x + 2 * s - 4, y + s - 3)
        points = arc_points(p0, p2, y + 2)
        w, _ = _arc_widths(s)
        draw.line(points, fill=ARC_RGB, width=w, joint="curve")
        draw_arrow_head(draw, p2, points[-4], 7, ARC_RGB, ARC_RGB)
        draw_cross(draw, (x + s, y + s // 2 + 1), s, JUMP_X_RGB, s * 0.28)
    elif kind == "goal_x":
        mark_goal(draw, (x + s, cy), s)
        draw_cross(draw, (x + s, cy), s, GOAL_CROSS_RGB, s * 0.62, max(2, round(s / 14)))


def _draw_swatch(image: Image.Image, kind: str, x: int, y: int) -> None:
    """One legend mark of the check picture (its own kinds, or the spawn and goal)."""
    if kind in _CHECK_SWATCHES:
        _draw_check_swatch(ImageDraw.Draw(image), kind, x, y)
    else:
        draw_endpoint_swatch(image, kind, x, y)


def _check_legend_entries(report: CheckReport, n_jumps: int) -> list[tuple[str, str]]:
    entries = [
        ("reachable", "reachable"),
        ("unreachable", "unreachable"),
        ("softlock", "soft-lock"),
        ("unknown", "unknown"),
        ("ledge", "ledge"),
        ("route", "plain A* route to an unreachable platform"),
        ("arc", f"failed jump ({n_jumps}), X = rejected move"),
    ]
    if report.spawn is not None:
        entries.append(("start", f"spawn {report.spawn[0]},{report.spawn[1]}"))
    if report.goal is not None:
        label = f"goal {report.goal_label}"
        if report.goal_status == "unreachable":
            entries.append(("goal_x", label + " (unreachable)"))
        else:
            entries.append(("goal", label))
    return entries


def check_canvas(level: Level, report: CheckReport, scale: int | None = None) -> Canvas:
    """The level with a :class:`~paastar_cli.analysis.levelcheck.CheckReport` drawn on it:

    * each assessed platform's cells (the row the agent stands in) tinted by status
      (:data:`REACHABLE_RGB`, :data:`UNREACHABLE_RGB`, :data:`SOFTLOCK_RGB`,
      :data:`UNKNOWN_RGB`), ledges marked with a dark tick at the platform's end;
    * for each unreachable platform, the plain-A* route of its explanation as a light red
      dashed line, and each jump physics forbids on it as an upward arc
      (:data:`ARC_RGB`) from take-off to landing with an X at the rejected move;
    * the spawn and goal as in the route picture, the goal crossed out in red when it is
      unreachable;
    * a legend strip: the file name, the verdict summary, then the swatches.
    """
    if (report.width, report.height) != (level.width, level.height):
        raise UsageError(
            f"the check report is for a {report.width}x{report.height} level, "
            f"the level is {level.width}x{level.height}"
        )
    s = resolve_scale(level, scale)
    tiles = Image.fromarray(tile_pixels(level, s), "RGB")
    explanations = _explanations(report)
    jumps = _unique_jumps(explanations)
    layout = layout_legend(
        [report.source or "<level>", check_summary(report)],
        _check_legend_entries(report, len(jumps)),
        tiles.width,
    )
    image = Image.new("RGB", (layout.width, tiles.height + layout.height), LEGEND_BG_RGB)
    image.paste(tiles, (0, 0))
    canvas = Canvas(image, s, level.width, level.height, legend_height=layout.height)
    draw = ImageDraw.Draw(image)

    # Platform tints, then ledge ticks on top.
    for ps in report.platforms:
        state = platform_state(ps)
        if state is None:
            continue
        for cell in ps.platform.cells:
            draw.rectangle(_cell_fill_box(canvas, cell), fill=STATUS_RGB[state])
    draw_ladders(draw, canvas, level)
    for ps in report.platforms:
        for cell, side in _ledge_sides(ps.platform):
            _draw_ledge_tick(draw, _cell_fill_box(canvas, cell), side, s)

    # Explanations: faint routes under the arcs, X marks on top of everything.
    route_w = max(1, round(s * 0.12))
    for e in explanations:
        points = [canvas.center(tuple(c)) for c in e.route]
        if len(points) >= 2:
            dashed_polyline(draw, points, ROUTE_FAINT_RGB, route_w, max(3.0, s * 0.45), max(2.0, s * 0.3))
    for j in jumps:
        _draw_jump_arc(draw, canvas, j)
    for j in jumps:
        draw_x(draw, canvas.center(tuple(j.at)), s)

    region = report.goal_region
    if region is not None and region.cell is None:
        mark_region(draw, canvas, region)
    mark_endpoints(draw, canvas, report.spawn, report.goal)
    if report.goal is not None and report.goal_status == "unreachable":
        # Thinner than the jump X and reaching past the star's points, so the star shows.
        draw_cross(
            draw, canvas.center(tuple(report.goal)), s, GOAL_CROSS_RGB, max(6.0, s * 0.62), max(2, round(s / 14))
        )

    image = image.convert("RGBA")
    draw_legend(image, layout, tiles.height, _draw_swatch)
    return Canvas(image.convert("RGB"), s, level.width, level.height, legend_height=layout.height)


def render_check(level: Level, report: CheckReport, scale: int | None = None) -> Image.Image:
    """The picture of :func:`check_canvas` (``paastar check --image``)."""
    return check_canvas(level, report, scale).image


__all__ = [
    "ARC_APEX_CELLS",
    "ARC_RGB",
    "GOAL_CROSS_RGB",
    "LEDGE_RGB",
    "REACHABLE_RGB",
    "ROUTE_FAINT_RGB",
    "SOFTLOCK_RGB",
    "STATUS_RGB",
    "UNKNOWN_RGB",
    "UNREACHABLE_RGB",
    "check_canvas",
    "check_summary",
    "platform_state",
    "render_check",
]
