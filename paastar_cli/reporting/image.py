"""Pictures of levels and routes (``paastar path --image``): plain Pillow, no plotting library.

:func:`draw_level` paints the level scaled up so cells are visible: solid cells dark grey,
empty cells near-white, a faint grid (from 6 px per cell), the spawn as a blue square and
the goal as a gold star. :func:`render_route` adds one route question on top, as in the
paper's Figure 2:

* plain A* (geometry only) as a red polyline through cell centres, its impossible jumps
  as a translucent orange band along the path from take-off to landing, with an X at the
  cell the rejected move led to;
* the PAA* path in green on top, take-offs (grounded -> air) marked with an upward
  triangle, landings (air -> grounded) with a small filled circle;
* a legend strip below the level (the verdict, then one swatch per mark), in Pillow's
  built-in font.

:func:`render_check` (``paastar check --image``) draws a whole-level check instead: each
platform's standing cells tinted by status (reachable, unreachable, soft-lock, unknown),
ledge ticks, and for each unreachable platform the plain-A* route of its explanation
(light red, dashed) with each jump physics forbids as an upward arc from take-off to
landing, an X at the rejected move; an unreachable goal is crossed out in red.

``level_canvas``, ``route_canvas`` and ``check_canvas`` return a :class:`Canvas` (the
image together with its scale in pixels per cell and ``center(cell)``); ``draw_level``,
``render_route`` and ``render_check`` return just the image. :func:`write_png_atomic`
writes a PNG whole or not at all.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from ..analysis.levelcheck import CheckReport, PlatformStatus
from ..analysis.route import RouteReport
from ..atomic import write_atomic
from ..errors import UsageError
from ..levels.model import Cell, Level, Tile

# Pixels per cell when not given: as large as possible up to MAX_SCALE, at least MIN_SCALE,
# keeping the longer side within TARGET_SIDE pixels when MIN_SCALE allows it.
MAX_SCALE = 24
MIN_SCALE = 3
TARGET_SIDE = 2400
GRID_MIN_SCALE = 6  # below this a grid line would be a third of the cell or more

EMPTY_RGB = (0xF4, 0xF4, 0xF0)
SOLID_RGB = (0x3A, 0x3A, 0x3A)
EMPTY_GRID_RGB = (0xE0, 0xE0, 0xDA)
SOLID_GRID_RGB = (0x4A, 0x4A, 0x4A)

ASTAR_RGB = (0xD6, 0x27, 0x28)  # plain A*: red
PAASTAR_RGB = (0x2C, 0xA0, 0x2C)  # PAA*: green
SIMULATED_RGB = (0x1F, 0x4E, 0xB4)  # --verify: the simulated trajectory, blue
JUMP_BAND_RGBA = (0xFF, 0x7F, 0x0E, 150)  # impossible jump: translucent orange
JUMP_X_RGB = (0x8B, 0x00, 0x00)  # the rejected move: dark red X
AIR_MARK_RGB = (0x0B, 0x4D, 0x0B)  # take-off / landing marks: dark green
SPAWN_RGB = (0x1F, 0x5F, 0xD0)
GOAL_RGB = (0xF5, 0xB8, 0x00)
GOAL_EDGE_RGB = (0x7A, 0x5A, 0x00)
HALO_RGB = (0xFF, 0xFF, 0xFF)
LEGEND_BG_RGB = (0xFF, 0xFF, 0xFF)
LEGEND_TEXT_RGB = (0x20, 0x20, 0x20)
LEGEND_RULE_RGB = (0xB0, 0xB0, 0xB0)

LEGEND_FONT_SIZE = 14
LEGEND_PAD = 8
SWATCH_CELL = 18  # the legend draws its marks as if one cell were this many pixels


@dataclass(frozen=True, eq=False)
class Canvas:
    """A picture of a level: ``scale`` pixels per cell, the level's ``columns`` x ``rows``
    cells at the top-left, and a legend strip of ``legend_height`` pixels below (0 for a
    bare level). The image is at least ``columns * scale`` wide (wider only when a legend
    entry would not fit) and exactly ``rows * scale + legend_height`` high."""

    image: Image.Image
    scale: int
    columns: int
    rows: int
    legend_height: int = 0

    @property
    def level_size(self) -> tuple[int, int]:
        """Width and height in pixels of the level area."""
        return (self.columns * self.scale, self.rows * self.scale)

    def center(self, cell: Cell) -> tuple[int, int]:
        """The pixel at the centre of ``cell`` (paths are drawn through these)."""
        s = self.scale
        return (cell[0] * s + s // 2, cell[1] * s + s // 2)

    def box(self, cell: Cell) -> tuple[int, int, int, int]:
        """The cell's pixels as ``(left, top, right, bottom)``, right and bottom inclusive."""
        s = self.scale
        return (cell[0] * s, cell[1] * s, cell[0] * s + s - 1, cell[1] * s + s - 1)


def choose_scale(columns: int, rows: int) -> int:
    """Pixels per cell for a ``columns`` x ``rows`` level.

    >>> choose_scale(18, 9), choose_scale(202, 14), choose_scale(5000, 20)
    (24, 11, 3)
    """
    return max(MIN_SCALE, min(MAX_SCALE, TARGET_SIDE // max(columns, rows, 1)))


def _resolve_scale(level: Level, scale: int | None) -> int:
    if scale is None:
        return choose_scale(level.width, level.height)
    if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or scale < 1:
        raise UsageError(
            f"image scale must be a whole number of pixels per cell >= 1, got {scale!r}"
        )
    return int(scale)


# The level ---------------------------------------------------------------------------------


def _tile_pixels(level: Level, scale: int) -> np.ndarray:
    """RGB array of the tiles, ``scale`` pixels per cell, with a faint grid."""
    solid = level.tiles == Tile.SOLID
    fill = np.where(solid[..., None], SOLID_RGB, EMPTY_RGB).astype(np.uint8)
    pixels = np.repeat(np.repeat(fill, scale, axis=0), scale, axis=1)
    if scale >= GRID_MIN_SCALE:
        grid = np.where(solid[..., None], SOLID_GRID_RGB, EMPTY_GRID_RGB).astype(np.uint8)
        # Grid lines on each cell's top row and left column of pixels.
        pixels[::scale, :] = np.repeat(grid, scale, axis=1)
        pixels[:, ::scale] = np.repeat(grid, scale, axis=0)
    return pixels


@lru_cache(maxsize=16)
def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    """Pillow's built-in font, at ``size`` when this Pillow can scale it (>= 10.1 with
    FreeType), else the fixed bitmap font."""
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, ImportError, OSError, AttributeError):
        return ImageFont.load_default()


def _text_size(font, text: str) -> tuple[int, int]:
    left, top, right, bottom = font.getbbox(text)
    return (int(right - left), int(bottom - top))


def _star(cx: float, cy: float, outer: float, inner: float) -> list[tuple[float, float]]:
    points = []
    for i in range(10):
        r = outer if i % 2 == 0 else inner
        a = np.pi / 2 + i * np.pi / 5  # first point straight up
        points.append((cx + r * np.cos(a), cy - r * np.sin(a)))
    return points


def _mark_spawn(draw: ImageDraw.ImageDraw, c: tuple[int, int], s: int) -> None:
    """A blue square filling most of the cell (never smaller than 9 px, so it shows at any
    scale), with a white "S" when it is big enough."""
    half = max(4, round(s * 0.42))
    x, y = c
    draw.rectangle(
        (x - half, y - half, x + half, y + half),
        fill=SPAWN_RGB,
        outline=HALO_RGB if s >= 8 else None,
        width=max(1, s // 14),
    )
    font = _font(max(8, round(s * 0.7))) if s >= 14 else None
    # Anchored text needs a FreeType font; with the fixed bitmap fallback, no letter.
    if isinstance(font, ImageFont.FreeTypeFont):
        draw.text((x, y), "S", fill=HALO_RGB, font=font, anchor="mm")


def _mark_goal(draw: ImageDraw.ImageDraw, c: tuple[int, int], s: int) -> None:
    """A gold five-pointed star, never smaller than 12 px across so it shows at any scale."""
    x, y = c
    outer = max(6.0, s * 0.55)
    points = _star(x, y + outer * 0.07, outer, outer * 0.45)
    draw.polygon(points, fill=GOAL_RGB, outline=GOAL_EDGE_RGB, width=max(1, s // 16))


def _mark_endpoints(
    draw: ImageDraw.ImageDraw, canvas: Canvas, start: Cell | None, goal: Cell | None
) -> None:
    s = canvas.scale
    if start is not None:
        _mark_spawn(draw, canvas.center(start), s)
    if goal is not None:
        _mark_goal(draw, canvas.center(goal), s)


def level_canvas(level: Level, scale: int | None = None) -> Canvas:
    """The level scaled up, spawn and goal marked; see :func:`choose_scale` for ``scale``."""
    s = _resolve_scale(level, scale)
    image = Image.fromarray(_tile_pixels(level, s), "RGB")
    canvas = Canvas(image=image, scale=s, columns=level.width, rows=level.height)
    _mark_endpoints(ImageDraw.Draw(image), canvas, level.spawn, level.goal)
    return canvas


def draw_level(level: Level, scale: int | None = None) -> Image.Image:
    """The picture of :func:`level_canvas` (``level.width * scale`` x ``level.height *
    scale`` pixels)."""
    return level_canvas(level, scale).image


# Routes ------------------------------------------------------------------------------------

AIR_STATES = ("jumping", "falling")


def air_transitions(steps: Sequence) -> tuple[list[Cell], list[Cell]]:
    """Take-off and landing cells of a PAA* path: a take-off is the ground cell left by a
    step that becomes jumping/falling after a grounded step, a landing a grounded step
    after an air step."""
    take_offs: list[Cell] = []
    landings: list[Cell] = []
    for prev, step in zip(steps, steps[1:]):
        if prev.state == "grounded" and step.state in AIR_STATES:
            take_offs.append(tuple(step.origin))
        elif prev.state in AIR_STATES and step.state == "grounded":
            landings.append((step.x, step.y))
    return take_offs, landings


def _polyline(draw: ImageDraw.ImageDraw, points: list[tuple[int, int]], fill, width: int) -> None:
    if not points:
        return
    if len(points) == 1:
        (x, y), r = points[0], max(1, width // 2)
        draw.ellipse((x - r, y - r, x + r, y + r), fill=fill)
        return
    draw.line(points, fill=fill, width=width, joint="curve")
    # Round ends, so the first and last cells read as part of the path.
    r = width / 2
    for x, y in (points[0], points[-1]):
        draw.ellipse((x - r, y - r, x + r, y + r), fill=fill)


def _draw_x(draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int) -> None:
    x, y = c
    h = max(2.0, s * 0.36)
    w = max(2, round(s / 6))
    for colour, width in ((HALO_RGB, w + 2 * max(1, s // 12)), (JUMP_X_RGB, w)):
        draw.line((x - h, y - h, x + h, y + h), fill=colour, width=width)
        draw.line((x - h, y + h, x + h, y - h), fill=colour, width=width)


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
    segments = []
    pos = 0
    for jump in report.impossible_jumps:
        try:
            i = cells.index(tuple(jump.take_off), pos)
            j = cells.index(tuple(jump.landing), i)
        except ValueError:
            segments.append([tuple(jump.take_off), tuple(jump.landing)])
            continue
        segments.append(cells[i : j + 1])
        pos = j
    return segments


def _legend_entries(report: RouteReport) -> list[tuple[str, str]]:
    def path_label(name: str, result) -> str:
        if result.found:
            return f"{name}: {len(result.steps)} cells, cost {result.cost:.1f}"
        return f"{name}: {result.status}"

    return [
        ("astar", path_label("plain A* (geometry only)", report.astar)),
        ("jump", f"impossible jump ({len(report.impossible_jumps)}), X = rejected move"),
        ("paastar", path_label("PAA*", report.paastar)),
        ("take_off", "take-off"),
        ("landing", "landing"),
        ("start", f"start {report.start[0]},{report.start[1]}"),
        ("goal", f"goal {report.goal[0]},{report.goal[1]}"),
    ]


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
    if kind == "jump":
        _draw_x(draw, mid, s)
    elif kind == "paastar":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
    elif kind == "take_off":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
        _draw_take_off(draw, mid, s)
    elif kind == "landing":
        draw.line((left, cy, right, cy), fill=PAASTAR_RGB, width=paastar_w)
        _draw_landing(draw, mid, s)
    elif kind == "start":
        _mark_spawn(draw, mid, s)
    elif kind == "goal":
        _mark_goal(draw, mid, s)
    elif kind in _CHECK_SWATCHES:
        _draw_check_swatch(draw, kind, x, y)


def _wrap(text: str, font, width: int) -> list[str]:
    """Greedy word wrap to ``width`` pixels (a single over-long word stays on its line)."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        trial = f"{line} {word}" if line else word
        if line and _text_size(font, trial)[0] > width:
            lines.append(line)
            line = word
        else:
            line = trial
    if line:
        lines.append(line)
    return lines


@dataclass(frozen=True)
class _LegendLayout:
    width: int
    height: int
    verdict: list[tuple[int, int, str]]  # (x, y, text)
    items: list[tuple[int, int, str, str]]  # (x, y, kind, label)


def _layout_legend(report: RouteReport, level_width: int) -> _LegendLayout:
    return _layout_legend_entries([report.verdict], _legend_entries(report), level_width)


def _layout_legend_entries(
    paragraphs: Sequence[str], entries: Sequence[tuple[str, str]], level_width: int
) -> _LegendLayout:
    """Lay out a legend: each paragraph word-wrapped on its own lines, then the swatches
    (``(kind, label)``) in rows."""
    font = _font(LEGEND_FONT_SIZE)
    line_h = max(_text_size(font, "Ag")[1], 10) + 4
    row_h = max(line_h, SWATCH_CELL) + 4
    item_w = [2 * SWATCH_CELL + 6 + _text_size(font, label)[0] for _, label in entries]
    width = max(level_width, max(item_w, default=0) + 2 * LEGEND_PAD)
    inner = width - 2 * LEGEND_PAD
    y = LEGEND_PAD
    verdict = []
    for paragraph in paragraphs:
        for text in _wrap(paragraph, font, inner):
            verdict.append((LEGEND_PAD, y, text))
            y += line_h
    if verdict:
        y += 2
    items = []
    x = LEGEND_PAD
    for (kind, label), w in zip(entries, item_w):
        if x > LEGEND_PAD and x + w > width - LEGEND_PAD:
            x, y = LEGEND_PAD, y + row_h
        items.append((x, y, kind, label))
        x += w + 18
    height = y + row_h + LEGEND_PAD - 4
    return _LegendLayout(width=width, height=height, verdict=verdict, items=items)


def _draw_legend(image: Image.Image, layout: _LegendLayout, top: int) -> None:
    font = _font(LEGEND_FONT_SIZE)
    draw = ImageDraw.Draw(image)
    draw.rectangle((0, top, image.width - 1, image.height - 1), fill=LEGEND_BG_RGB)
    draw.line((0, top, image.width - 1, top), fill=LEGEND_RULE_RGB, width=1)
    for x, y, text in layout.verdict:
        draw.text((x, top + y), text, fill=LEGEND_TEXT_RGB, font=font)
    for x, y, kind, label in layout.items:
        _draw_swatch(image, kind, x, top + y)
        draw = ImageDraw.Draw(image)  # the swatch may have composited onto the image
        th = _text_size(font, label)[1]
        ty = top + y + (SWATCH_CELL - th) // 2 - font.getbbox(label)[1]
        draw.text((x + 2 * SWATCH_CELL + 6, ty), label, fill=LEGEND_TEXT_RGB, font=font)


def route_canvas(level: Level, report: RouteReport, scale: int | None = None) -> Canvas:
    """The level with the plain A* path, its impossible jumps and the PAA* path drawn on
    it, and a legend strip below (see the module docstring)."""
    s = _resolve_scale(level, scale)
    tiles = Image.fromarray(_tile_pixels(level, s), "RGB")
    layout = _layout_legend(report, tiles.width)
    image = Image.new("RGBA", (layout.width, tiles.height + layout.height), LEGEND_BG_RGB)
    image.paste(tiles, (0, 0))
    canvas = Canvas(image, s, level.width, level.height, legend_height=layout.height)
    astar_w, paastar_w, band_w = _line_widths(s)

    plain_cells = [(st.x, st.y) for st in report.astar.steps] if report.astar.found else []
    if plain_cells:
        # Impossible jumps: a translucent band under the red line.
        overlay = Image.new("RGBA", image.size, (0, 0, 0, 0))
        odraw = ImageDraw.Draw(overlay)
        for segment in _jump_segments(plain_cells, report):
            _polyline(odraw, [canvas.center(c) for c in segment], JUMP_BAND_RGBA, band_w)
        image.alpha_composite(overlay)
    draw = ImageDraw.Draw(image)
    _polyline(draw, [canvas.center(c) for c in plain_cells], ASTAR_RGB, astar_w)
    steps = report.paastar.steps if report.paastar.found else []
    _polyline(draw, [canvas.center((st.x, st.y)) for st in steps], PAASTAR_RGB, paastar_w)
    # --verify with --image: the simulator's trajectory (the box's centre) over the grid path.
    simulated = (report.verify or {}).get("trajectory") or []
    if simulated:
        w, h = report.agent
        centre = [(int(round((x + w / 2) * s)), int(round((y - h / 2) * s))) for _, x, y in simulated]
        _polyline(draw, centre, SIMULATED_RGB, max(1, paastar_w // 2))
    if plain_cells:
        for jump in report.impossible_jumps:
            _draw_x(draw, canvas.center(jump.at), s)
    if steps:
        take_offs, landings = air_transitions(steps)
        for cell in landings:
            _draw_landing(draw, canvas.center(cell), s)
        for cell in take_offs:
            _draw_take_off(draw, canvas.center(cell), s)

    _mark_endpoints(draw, canvas, report.start, report.goal)
    _draw_legend(image, layout, tiles.height)
    rgb = image.convert("RGB")
    return Canvas(rgb, s, level.width, level.height, legend_height=layout.height)


def render_route(level: Level, report: RouteReport, scale: int | None = None) -> Image.Image:
    """The picture of :func:`route_canvas` (the paper's Figure 2)."""
    return route_canvas(level, report, scale).image


# Level checks ------------------------------------------------------------------------------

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


def _dashed_polyline(
    draw: ImageDraw.ImageDraw, points: list[tuple[float, float]], fill, width: int, dash: float, gap: float
) -> None:
    """A polyline drawn as dashes of ``dash`` pixels with ``gap`` between them, the pattern
    carried over from one segment to the next."""
    on, left = True, dash
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        length = float(np.hypot(x1 - x0, y1 - y0))
        pos = 0.0
        while pos < length:
            step = min(left, length - pos)
            if on:
                a, b = pos / length, (pos + step) / length
                draw.line(
                    (x0 + (x1 - x0) * a, y0 + (y1 - y0) * a, x0 + (x1 - x0) * b, y0 + (y1 - y0) * b),
                    fill=fill,
                    width=width,
                )
            pos += step
            left -= step
            if left <= 1e-9:
                on = not on
                left = dash if on else gap


def arc_points(
    p0: tuple[float, float], p2: tuple[float, float], apex: float, samples: int = 48
) -> list[tuple[float, float]]:
    """A quadratic Bezier from ``p0`` to ``p2`` (pixels, y down) whose highest point is at
    ``y = apex`` (above both ends), sampled as ``samples + 1`` points.

    The control point sits midway across; its height solves ``min_t y(t) = apex``, giving
    ``yc = apex - sqrt((y0 - apex) * (y2 - apex))``.

    >>> pts = arc_points((0, 10), (20, 10), 4)
    >>> pts[0], pts[-1], min(y for _, y in pts)
    ((0.0, 10.0), (20.0, 10.0), 4.0)
    """
    (x0, y0), (x2, y2) = p0, p2
    apex = min(apex, y0, y2)
    xc = (x0 + x2) / 2
    yc = apex - float(np.sqrt((y0 - apex) * (y2 - apex)))
    t = np.linspace(0.0, 1.0, samples + 1)
    u = 1.0 - t
    xs = u * u * x0 + 2 * u * t * xc + t * t * x2
    ys = u * u * y0 + 2 * u * t * yc + t * t * y2
    return [(float(x), float(y)) for x, y in zip(xs, ys)]


def _arc_widths(s: int) -> tuple[int, int]:
    """The arc line's width and that of the white halo under it."""
    w = max(2, round(s * 0.2))
    return w, w + 2 * max(1, round(s / 12))


def _draw_arrow_head(
    draw: ImageDraw.ImageDraw, tip: tuple[float, float], back: tuple[float, float], size: float, fill, outline
) -> None:
    dx, dy = tip[0] - back[0], tip[1] - back[1]
    n = float(np.hypot(dx, dy)) or 1.0
    ux, uy = dx / n, dy / n
    bx, by = tip[0] - ux * size, tip[1] - uy * size
    px, py = -uy * size * 0.55, ux * size * 0.55
    draw.polygon([tip, (bx + px, by + py), (bx - px, by - py)], fill=fill, outline=outline)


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
    _draw_arrow_head(draw, p2, back, head + 2, HALO_RGB, HALO_RGB)
    draw.line(points, fill=ARC_RGB, width=w, joint="curve")
    _draw_arrow_head(draw, p2, back, head, ARC_RGB, ARC_RGB)
    r = max(2.0, w * 0.9)
    draw.ellipse((p0[0] - r, p0[1] - r, p0[0] + r, p0[1] + r), fill=ARC_RGB, outline=HALO_RGB)


def _draw_cross(
    draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int, colour, size: float, width: int | None = None
) -> None:
    """An X of half-size ``size`` pixels in ``colour`` over a white halo."""
    x, y = c
    w = width if width is not None else max(2, round(s / 6))
    for col, width in ((HALO_RGB, w + 2 * max(1, s // 24)), (colour, w)):
        draw.line((x - size, y - size, x + size, y + size), fill=col, width=width)
        draw.line((x - size, y + size, x + size, y - size), fill=col, width=width)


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
        _dashed_polyline(draw, [(x + 2, cy), (x + 2 * s - 2, cy)], ROUTE_FAINT_RGB, 3, 6, 4)
    elif kind == "arc":
        p0, p2 = (x + 4, y + s - 3), (x + 2 * s - 4, y + s - 3)
        points = arc_points(p0, p2, y + 2)
        w, _ = _arc_widths(s)
        draw.line(points, fill=ARC_RGB, width=w, joint="curve")
        _draw_arrow_head(draw, p2, points[-4], 7, ARC_RGB, ARC_RGB)
        _draw_cross(draw, (x + s, y + s // 2 + 1), s, JUMP_X_RGB, s * 0.28)
    elif kind == "goal_x":
        _mark_goal(draw, (x + s, cy), s)
        _draw_cross(draw, (x + s, cy), s, GOAL_CROSS_RGB, s * 0.62, max(2, round(s / 14)))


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
        label = f"goal {report.goal[0]},{report.goal[1]}"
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
    s = _resolve_scale(level, scale)
    tiles = Image.fromarray(_tile_pixels(level, s), "RGB")
    explanations = _explanations(report)
    jumps = _unique_jumps(explanations)
    layout = _layout_legend_entries(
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
    for ps in report.platforms:
        for cell, side in _ledge_sides(ps.platform):
            _draw_ledge_tick(draw, _cell_fill_box(canvas, cell), side, s)

    # Explanations: faint routes under the arcs, X marks on top of everything.
    route_w = max(1, round(s * 0.12))
    for e in explanations:
        points = [canvas.center(tuple(c)) for c in e.route]
        if len(points) >= 2:
            _dashed_polyline(draw, points, ROUTE_FAINT_RGB, route_w, max(3.0, s * 0.45), max(2.0, s * 0.3))
    for j in jumps:
        _draw_jump_arc(draw, canvas, j)
    for j in jumps:
        _draw_x(draw, canvas.center(tuple(j.at)), s)

    _mark_endpoints(draw, canvas, report.spawn, report.goal)
    if report.goal is not None and report.goal_status == "unreachable":
        # Thinner than the jump X and reaching past the star's points, so the star shows.
        _draw_cross(
            draw, canvas.center(tuple(report.goal)), s, GOAL_CROSS_RGB, max(6.0, s * 0.62), max(2, round(s / 14))
        )

    image = image.convert("RGBA")
    _draw_legend(image, layout, tiles.height)
    return Canvas(image.convert("RGB"), s, level.width, level.height, legend_height=layout.height)


def render_check(level: Level, report: CheckReport, scale: int | None = None) -> Image.Image:
    """The picture of :func:`check_canvas` (``paastar check --image``)."""
    return check_canvas(level, report, scale).image


# Writing -----------------------------------------------------------------------------------


def write_png_atomic(image: Image.Image, path: str | os.PathLike) -> None:
    """Write ``image`` as a PNG at ``path``, whole or not at all (:mod:`paastar_cli.atomic`).
    A missing or unwritable directory (or a ``path`` that is a directory) is a
    :class:`~paastar_cli.errors.UsageError`."""
    write_atomic(path, lambda fh: image.save(fh, format="PNG"), what="the image")
