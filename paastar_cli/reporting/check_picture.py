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
    SWATCH_CELL,
    Canvas,
    dashed_polyline,
    draw_common_swatch,
    draw_cross,
    draw_ladders,
    finish_picture,
    level_frame,
    mark_endpoints,
    mark_goal,
    mark_region,
    tile_legend_entries,
)
from .overlays import (
    ARC_RGB,
    OverlayStats,
    draw_failed_jumps,
    draw_overlay_swatch,
    draw_replay_failures,
    failed_jump_label,
    reserve_cells,
    select_jumps,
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
GOAL_CROSS_RGB = (0xD0, 0x10, 0x10)  # unreachable goal: red X over the star

STATUS_RGB = {
    "reachable": REACHABLE_RGB,
    "unreachable": UNREACHABLE_RGB,
    "softlock": SOFTLOCK_RGB,
    "unknown": UNKNOWN_RGB,
}
EDIT_RGB = (0xE6, 0x9F, 0x00)  # a suggested tile edit (--suggest): Okabe-Ito orange outline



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


def _explanations(report: CheckReport) -> list:
    """The explanations to draw, the goal's (``PAA001``) first, then each unreachable
    platform's (``PAA003``) in finding order."""
    goal = [f.explanation for f in report.findings if f.rule.id == "PAA001" and f.explanation is not None]
    rest = [f.explanation for f in report.findings if f.rule.id == "PAA003" and f.explanation is not None]
    return goal + rest


def check_summary(report: CheckReport) -> str:
    """``goal reachable; 1 unreachable platform; 0 soft-locks`` (and unknowns and failed
    ``--verify`` replays, if any)."""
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
    # A verdict the simulator contradicts (--verify) is named in the header, not only drawn.
    n_replay = sum(1 for f in report.findings if f.rule.id == "PAA006")
    if n_replay:
        parts.append(f"{n_replay} replay{'' if n_replay == 1 else 's'} failed (PAA006)")
    return "; ".join(parts)


_CHECK_SWATCHES = ("reachable", "unreachable", "softlock", "unknown", "ledge", "route", "goal_x", "goal_unknown", "edit")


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
    elif kind == "edit":
        draw.rectangle((x + s // 2, y + 1, x + s // 2 + s - 3, y + s - 2), outline=EDIT_RGB, width=max(2, s // 7))
    elif kind == "goal_unknown":
        mark_goal(draw, (x + s, cy), s, unknown=True)
    elif kind == "goal_x":
        mark_goal(draw, (x + s, cy), s)
        draw_cross(draw, (x + s, cy), s, GOAL_CROSS_RGB, s * 0.62, max(2, round(s / 14)))


def _draw_swatch(image: Image.Image, kind: str, x: int, y: int) -> None:
    """One legend mark of the check picture (its own kinds, the overlays', or the shared)."""
    if kind in _CHECK_SWATCHES:
        _draw_check_swatch(ImageDraw.Draw(image), kind, x, y)
    elif not draw_overlay_swatch(image, kind, x, y):
        draw_common_swatch(image, kind, x, y)


def _check_legend_entries(level: Level, report: CheckReport, stats: OverlayStats, routes: int) -> list[tuple[str, str]]:
    states = {platform_state(ps) for ps in report.platforms}
    entries = tile_legend_entries(level)
    for kind, label in (
        ("reachable", "reachable"),
        ("unreachable", "unreachable"),
        ("softlock", "soft-lock"),
        ("unknown", "unknown: no tried input program reaches it" if report.engine == "stepped" else "unknown (search limit)"),
    ):
        if kind in states:
            entries.append((kind, label))
    entries.append(("ledge", "ledge"))
    if routes:
        entries.append(("route", "plain A* route to an unreachable platform"))
    if stats.jumps_total:
        entries.append(("arc", failed_jump_label(stats)))
    if stats.replays_failed:
        entries.append(("replay", f"--verify replay failed ({stats.replays_failed}), where it left the plan"))
    edits = suggested_edits(report)
    if edits:
        entries.append(("edit", f"suggested edit ({len(edits)} tile(s), the first suggestion per finding)"))
    if report.spawn is not None:
        entries.append(("start", f"spawn {report.spawn[0]},{report.spawn[1]}"))
    if report.goal is not None:
        label = f"goal {report.goal_label}"
        if report.goal_status == "unreachable":
            entries.append(("goal_x", label + " (unreachable)"))
        elif report.goal_status == "unknown":
            # Neither proved reachable nor unreachable (a search limit, or a stepped profile's
            # programs): the legend says so rather than show a plain goal.
            entries.append(("goal_unknown", label + " (unknown)"))
        else:
            entries.append(("goal", label))
    return entries


def suggested_edits(report: CheckReport) -> list:
    """``--suggest``: the tiles the first suggestion of each searched finding edits."""
    cells: dict = {}
    for i in range(len(report.findings)):
        res = report.repair_of(i)
        if res is not None and res.suggestions:
            for e in res.suggestions[0].edits:
                cells.setdefault(e.cell, e)
    return list(cells.values())


def check_canvas(
    level: Level,
    report: CheckReport,
    scale: int | None = None,
    physics=None,
    agent: tuple[int, int] = (1, 1),
) -> Canvas:
    """The level with a :class:`~paastar_cli.analysis.levelcheck.CheckReport` drawn on it:

    * row and column numbers on the axes; tiles by class (solid, one-way, hazard);
    * each assessed platform's cells (the row the agent stands in) tinted by status
      (:data:`REACHABLE_RGB`, :data:`UNREACHABLE_RGB`, :data:`SOFTLOCK_RGB`,
      :data:`UNKNOWN_RGB`), ledges marked with a dark tick at the platform's end;
    * for the goal and each unreachable platform, the plain-A* route of its explanation as a
      light red dashed line, and each jump physics forbids on it as the profile flies it,
      cut where it fails, with the miss beside it (:mod:`.overlays`; ``physics`` is the
      :class:`~paastar_cli.physics.PhysicsProfile` of the check, ``agent`` its box in
      cells; without ``physics`` a schematic arc), at most
      :data:`~.overlays.MAX_ARCS` of them;
    * failed ``--verify`` replays as magenta "!" diamonds;
    * the spawn and goal as in the route picture, the goal crossed out in red when it is
      unreachable;
    * a legend strip: the file name, the verdict summary, then the swatches.
    """
    if (report.width, report.height) != (level.width, level.height):
        raise UsageError(
            f"the check report is for a {report.width}x{report.height} level, "
            f"the level is {level.width}x{level.height}"
        )
    canvas = level_frame(level, scale)
    image, s = canvas.image, canvas.scale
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

    # Explanations: faint routes (of the explanations whose jumps are drawn) under the jumps.
    explanations = _explanations(report)
    jumps, complete, total = select_jumps([e.impossible_jumps for e in explanations])
    shown = explanations[:complete]  # routes only for the explanations drawn in full
    route_w = max(1, round(s * 0.12))
    for e in shown:
        points = [canvas.center((c[0], c[1])) for c in e.route]
        if len(points) >= 2:
            dashed_polyline(draw, points, ROUTE_FAINT_RGB, route_w, max(3.0, s * 0.45), max(2.0, s * 0.3))
    stats = OverlayStats(jumps_total=total)
    reserve_cells(stats, canvas, (report.spawn, report.goal))
    draw_failed_jumps(image, canvas, level, physics, agent, jumps, stats)
    draw_replay_failures(image, canvas, report.verify, stats)

    region = report.goal_region
    if region is not None and region.cell is None:
        mark_region(draw, canvas, region)
    draw = ImageDraw.Draw(image)
    # Suggested edits: each tile outlined (the level underneath still shows what it is now).
    for e in suggested_edits(report):
        draw.rectangle(canvas.box(e.cell), outline=EDIT_RGB, width=max(2, s // 7))
    mark_endpoints(draw, canvas, report.spawn, report.goal, goal_unknown=report.goal_status == "unknown")
    if report.goal is not None and report.goal_status == "unreachable":
        # Thinner than the jump X and reaching past the star's points, so the star shows.
        draw_cross(
            draw, canvas.center((report.goal[0], report.goal[1])), s, GOAL_CROSS_RGB, max(6.0, s * 0.62), max(2, round(s / 14))
        )
    return finish_picture(
        canvas,
        # a run under several profiles: each picture says whose it is
        [(report.source or "<level>") + (f", profile {report.profile}" if getattr(report, "profile", None) else ""),
         check_summary(report)],
        _check_legend_entries(level, report, stats, len([e for e in shown if e.route])),
        _draw_swatch,
        stats.captions,
    )


def render_check(
    level: Level,
    report: CheckReport,
    scale: int | None = None,
    physics=None,
    agent: tuple[int, int] = (1, 1),
) -> Image.Image:
    """The picture of :func:`check_canvas` (``paastar check --image``)."""
    return check_canvas(level, report, scale, physics, agent).image


__all__ = [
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
