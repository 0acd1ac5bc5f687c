"""The route picture (``paastar path --image``), as in the paper's Figure 2: one route
question drawn over :func:`~.canvas.level_canvas`'s level:

* plain A* (geometry only) as a red polyline through cell centres, its impossible jumps
  as a translucent orange band along the path from take-off to landing, and each of them
  as the profile really flies it, cut where it fails, the miss beside it
  (:mod:`.overlays`);
* the PAA* path in green on top, take-offs (grounded -> air) marked with an upward
  triangle, landings (air -> grounded) with a small filled circle;
* with ``--verify``, the simulated trajectory (the box's centre) in blue, and a failed
  replay as a magenta "!" where it left the plan;
* row and column numbers on the axes, tiles by class (solid, one-way, hazard);
* a legend strip below the level (the verdict, then one swatch per mark).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from PIL import Image, ImageDraw

from ..analysis.route import RouteReport
from ..levels.model import Cell, Level
from .canvas import (
    HALO_RGB,
    SKY_RGB,
    SWATCH_CELL,
    Canvas,
    draw_common_swatch,
    finish_picture,
    level_frame,
    mark_endpoints,
    polyline,
    tile_legend_entries,
)
from .overlays import (
    OverlayStats,
    draw_failed_jumps,
    draw_overlay_swatch,
    draw_replay_failures,
    failed_jump_label,
    flown_points,
    reserve_cells,
    select_jumps,
)

ASTAR_RGB = (0xD6, 0x27, 0x28)  # plain A*: red
PAASTAR_RGB = (0x2C, 0xA0, 0x2C)  # PAA*: green
SIMULATED_RGB = (0x10, 0x10, 0x10)  # --verify: the simulated trajectory, near-black (blue is the failed jumps)
JUMP_BAND_RGBA = (0xFF, 0x7F, 0x0E, 150)  # impossible jump: translucent orange
AIR_MARK_RGB = (0x0B, 0x4D, 0x0B)  # take-off / landing marks: dark green

AIR_STATES = ("jumping", "falling")


def air_transitions(steps: Sequence) -> tuple[list[Cell], list[Cell]]:
    """Take-off and landing cells of a PAA* path: a take-off is the ground cell left by a
    step that becomes jumping/falling after a grounded step, a landing a grounded step
    after an air step."""
    take_offs: list[Cell] = []
    landings: list[Cell] = []
    for prev, step in zip(steps, steps[1:], strict=False):
        if prev.state == "grounded" and step.state in AIR_STATES:
            take_offs.append(tuple(step.origin))
        elif prev.state in AIR_STATES and step.state == "grounded":
            landings.append((step.x, step.y))
    return take_offs, landings


def _draw_take_off(draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int) -> None:
    x, y = c
    r = max(2.0, s * 0.34)
    points = [(x, y - r), (x + r * 0.87, y + r * 0.5), (x - r * 0.87, y + r * 0.5)]
    draw.polygon(points, fill=AIR_MARK_RGB, outline=HALO_RGB, width=max(1, s // 16))


def _draw_landing(draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int) -> None:
    x, y = c
    r = max(1.5, s * 0.22)
    draw.ellipse(
        (x - r, y - r, x + r, y + r), fill=AIR_MARK_RGB, outline=HALO_RGB, width=max(1, s // 16)
    )


def _line_widths(s: int) -> tuple[int, int, int]:
    """Widths of the plain A* line, the PAA* line (a little narrower, so where the two
    coincide the red shows as a rim around the green) and the impossible-jump band."""
    astar = max(2, round(s * 0.26))
    paastar = max(2, round(s * 0.2))
    band = max(astar + 4, round(s * 0.75))
    return astar, paastar, band


def _jump_segments(cells: list[Cell], report: RouteReport) -> list[list[Cell]]:
    """For each impossible jump, the stretch of the plain path from its take-off to its
    landing (just those two cells if the path does not visit them in that order)."""
    segments: list[list[Cell]] = []
    pos = 0
    for jump in report.impossible_jumps:
        take_off, landing = (jump.take_off[0], jump.take_off[1]), (jump.landing[0], jump.landing[1])
        try:
            i = cells.index(take_off, pos)
            j = cells.index(landing, i)
        except ValueError:
            segments.append([take_off, landing])
            continue
        segments.append(cells[i : j + 1])
        pos = j
    return segments


def _legend_entries(
    level: Level, report: RouteReport, stats: OverlayStats, simulated: bool, sky: int = 0
) -> list[tuple[str, str]]:
    def path_label(name: str, result) -> str:
        if result.found:
            return f"{name}: {len(result.steps)} cells, cost {result.cost:.1f}"
        return f"{name}: {result.status}"

    entries = tile_legend_entries(level)
    if sky:
        entries.append(("sky", f"open sky above the map (rows -1..-{sky}), where an arc rises"))
    entries.append(("astar", path_label("plain A* (geometry only)", report.astar)))
    if report.impossible_jumps:
        entries.append(("jump", f"impossible jump on plain A*'s route ({len(report.impossible_jumps)})"))
    if stats.jumps_total:
        entries.append(("arc", failed_jump_label(stats)))
    if getattr(report, "stepped", None):  # a stepped profile's route: its flights, in seconds
        p = report.paastar
        label = f"{report.stepped} route: {len(p.steps)} cells, {p.cost:.2f} s" if p.found else f"{report.stepped} route: {p.status}"
        entries.append(("paastar", label))
    else:
        entries.append(("paastar", path_label("PAA*", report.paastar)))
    if report.paastar.found:
        entries += [("take_off", "take-off"), ("landing", "landing")]
    if simulated:
        entries.append(("simulated", "simulated trajectory (--verify)"))
    if stats.replays_failed:
        entries.append(("replay", "--verify replay failed, where it left the plan"))
    entries += [
        ("start", f"start {report.start[0]},{report.start[1]}"),
        ("goal", f"goal {report.goal[0]},{report.goal[1]}"),
    ]
    return entries


def _draw_swatch(image: Image.Image, kind: str, x: int, y: int) -> None:
    """One legend mark in a ``2 * SWATCH_CELL`` x ``SWATCH_CELL`` box at (x, y)."""
    s = SWATCH_CELL
    cy = y + s // 2
    left, right, mid = x + 3, x + 2 * s - 3, (x + s, cy)
    astar_w, paastar_w, band_w = _line_widths(s)
    if kind == "jump":
        overlay = Image.new("RGBA", image.size, (0, 0, 0, 0))
        ImageDraw.Draw(overlay).line((left, cy, right, cy), fill=JUMP_BAND_RGBA, width=band_w)
        image.alpha_composite(overlay)
    draw = ImageDraw.Draw(image)
    if kind in ("astar", "jump"):
        draw.line((left, cy, right, cy), fill=ASTAR_RGB, width=astar_w)
    elif kind == "paastar":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
    elif kind == "sky":
        draw.rectangle((x + 1, y + 1, x + 2 * s - 2, y + s - 2), fill=SKY_RGB, outline=(0x80, 0x80, 0x80))
    elif kind == "simulated":
        draw.line((left, cy, right, cy), fill=SIMULATED_RGB, width=max(1, paastar_w // 2))
    elif kind == "take_off":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
        _draw_take_off(draw, mid, s)
    elif kind == "landing":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
        _draw_landing(draw, mid, s)
    elif not draw_overlay_swatch(image, kind, x, y):
        draw_common_swatch(image, kind, x, y)


def wrap_runs(points: Sequence[tuple[float, float]], size: tuple[int, int]) -> list[list]:
    """``points`` (in cells) cut where the path leaves one side of a wrapping map and enters
    the opposite one (a step longer than half the map), so that no line is drawn across the
    level between them; each run is drawn on its own."""
    width, height = size
    runs: list[list] = []
    for p in points:
        if runs and (abs(p[0] - runs[-1][-1][0]) > width / 2 or abs(p[1] - runs[-1][-1][1]) > height / 2):
            runs.append([p])
        elif runs:
            runs[-1].append(p)
        else:
            runs.append([p])
    return runs


def sky_rows(level: Level, report: RouteReport, jumps, simulated) -> int:
    """Rows of sky the picture needs above the map so every drawn arc is seen whole: the
    simulated trajectory (``--verify``) and the impossible jumps as flown can rise above row
    0 when the top is open. 0 when nothing leaves the top (a solid top keeps the arcs in)."""
    w, h = report.agent
    tops = [y - h / 2 for _, _x, y in simulated]
    physics = report.physics or None
    if physics:
        for j in jumps:
            if j.miss:
                tops.extend(y for _x, y in flown_points(level, physics, report.agent, j))
    if not tops or min(tops) >= 0.0:
        return 0
    return math.ceil(-min(tops) + 0.25)  # a quarter cell of headroom over the apex


def route_canvas(level: Level, report: RouteReport, scale: int | None = None) -> Canvas:
    """The level with the plain A* path, its impossible jumps and the PAA* path drawn on
    it, and a legend strip below (see the module docstring)."""
    # Each impossible jump drawn as the profile flies it (selected here: their arcs, with the
    # simulated trajectory, decide how much sky the picture needs above the map).
    plain_found = report.astar.found
    jumps, _, total = select_jumps([report.impossible_jumps] if plain_found and report.astar.steps else [])
    simulated = (report.verify or {}).get("trajectory") or []
    sky = sky_rows(level, report, jumps, simulated)
    canvas = level_frame(level, scale, sky)
    image, s = canvas.image, canvas.scale
    astar_w, paastar_w, band_w = _line_widths(s)

    plain_cells = [(st.x, st.y) for st in report.astar.steps] if report.astar.found else []
    if plain_cells:
        # Impossible jumps: a translucent band under the red line.
        overlay = Image.new("RGBA", image.size, (0, 0, 0, 0))
        odraw = ImageDraw.Draw(overlay)
        for segment in _jump_segments(plain_cells, report):
            polyline(odraw, [canvas.center(c) for c in segment], JUMP_BAND_RGBA, band_w)
        image.alpha_composite(overlay)
    draw = ImageDraw.Draw(image)
    size = (level.width, level.height)
    for run in wrap_runs(plain_cells, size):
        polyline(draw, [canvas.center(c) for c in run], ASTAR_RGB, astar_w)
    steps = report.paastar.steps if report.paastar.found else []
    for run in wrap_runs([(st.x, st.y) for st in steps], size):
        polyline(draw, [canvas.center(c) for c in run], PAASTAR_RGB, paastar_w)
    # --verify with --image: the simulator's trajectory (the box's centre) over the grid path.
    if simulated:
        w, h = report.agent
        for run in wrap_runs([(x + w / 2, y - h / 2) for _, x, y in simulated], size):
            centre = [canvas.point(x, y) for x, y in run]
            polyline(draw, [(round(x), round(y)) for x, y in centre], SIMULATED_RGB, max(1, paastar_w // 2))
    if steps:
        take_offs, landings = air_transitions(steps)
        for cell in landings:
            _draw_landing(draw, canvas.center(cell), s)
        for cell in take_offs:
            _draw_take_off(draw, canvas.center(cell), s)
    # Each impossible jump as the profile flies it, cut where it fails, the miss beside it.
    stats = OverlayStats(jumps_total=total)
    reserve_cells(stats, canvas, (report.start, report.goal))
    draw_failed_jumps(image, canvas, level, report.physics or None, report.agent, jumps, stats)
    draw_replay_failures(image, canvas, report.verify, stats)

    mark_endpoints(ImageDraw.Draw(image), canvas, report.start, report.goal)
    return finish_picture(
        canvas, [report.verdict], _legend_entries(level, report, stats, bool(simulated), sky), _draw_swatch,
        stats.captions,
    )


def render_route(level: Level, report: RouteReport, scale: int | None = None) -> Image.Image:
    """The picture of :func:`route_canvas` (the paper's Figure 2)."""
    return route_canvas(level, report, scale).image


__all__ = [
    "AIR_MARK_RGB",
    "AIR_STATES",
    "ASTAR_RGB",
    "JUMP_BAND_RGBA",
    "PAASTAR_RGB",
    "SIMULATED_RGB",
    "air_transitions",
    "render_route",
    "route_canvas",
]
