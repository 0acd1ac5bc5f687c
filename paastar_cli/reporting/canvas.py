"""Canvas primitives for the pictures (:mod:`.route_picture`, :mod:`.check_picture`): plain
Pillow, no plotting library.

:class:`Canvas` is an image with its scale in pixels per cell; :func:`level_canvas` paints a
level scaled up so cells are visible (solid cells dark grey, empty cells near-white, a faint
grid from 6 px per cell, the spawn as a blue square, the goal as a gold star). The rest are
the marks both pictures draw with (polylines, dashes, arcs, arrow heads, crosses), the legend
strip's layout and drawing (word-wrapped paragraphs, then one swatch per mark, each picture
drawing its own swatches), and :func:`write_png_atomic`, which writes a PNG whole or not at
all through :mod:`paastar_cli.atomic`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from PIL import Image, ImageDraw, ImageFont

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
SKY_RGB = (0xE4, 0xEE, 0xF8)  # rows above the map a drawn arc rises into (top = "open"): pale blue
SOLID_RGB = (0x3A, 0x3A, 0x3A)
EMPTY_GRID_RGB = (0xE0, 0xE0, 0xDA)
SOLID_GRID_RGB = (0x4A, 0x4A, 0x4A)
ONE_WAY_RGB = (0x9A, 0x5B, 0x22)  # one-way platform: a brown plank on the cell's top third
HAZARD_RGB = (0xC0, 0x16, 0x2C)  # hazard: crimson spikes ...
HAZARD_BG_RGB = (0xF6, 0xD3, 0xD6)  # ... on a pink cell, so it reads even at 3 px a cell
AXIS_RGB = (0x55, 0x55, 0x55)

JUMP_X_RGB = (0x8B, 0x00, 0x00)  # the rejected move: dark red X
SPAWN_RGB = (0x1F, 0x5F, 0xD0)
GOAL_RGB = (0xF5, 0xB8, 0x00)
GOAL_EDGE_RGB = (0x7A, 0x5A, 0x00)
# A goal whose verdict is unknown: a white star, near-black outline and "?", unlike the gold
# star of a reached goal (and unlike the unknown platform tint it often stands on).
GOAL_UNKNOWN_RGB = (0xFF, 0xFF, 0xFF)
GOAL_UNKNOWN_EDGE_RGB = (0x30, 0x30, 0x30)
HALO_RGB = (0xFF, 0xFF, 0xFF)
LEGEND_BG_RGB = (0xFF, 0xFF, 0xFF)
LADDER_RGB = (0xC8, 0x96, 0x50)  # a ladder cell: its two rails and rungs
SPRING_RGB = (0x2E, 0x9E, 0x4E)
LEGEND_TEXT_RGB = (0x20, 0x20, 0x20)
LEGEND_RULE_RGB = (0xB0, 0xB0, 0xB0)

LEGEND_FONT_SIZE = 14
LEGEND_PAD = 8
SWATCH_CELL = 18  # the legend draws its marks as if one cell were this many pixels
AXIS_FONT_SIZE = 11
AXIS_TICK = 3  # pixels
# A picture is at least this wide, so its legend stays readable beside a narrow level (Kid
# Icarus is 16 cells wide); the level keeps its place at the top-left.
MIN_PICTURE_WIDTH = 440


@dataclass(frozen=True, eq=False)
class Canvas:
    """A picture of a level: ``scale`` pixels per cell, the level's ``columns`` x ``rows``
    cells with their top-left corner at pixel ``origin`` (after the axis margins; ``(0, 0)``
    for a bare level), and a legend strip of ``legend_height`` pixels below (0 for a bare
    level). The image is at least ``origin[0] + columns * scale`` wide (wider when the
    legend needs it, see :data:`MIN_PICTURE_WIDTH`) and exactly ``origin[1] + rows * scale
    + legend_height`` high."""

    image: Image.Image
    scale: int
    columns: int
    rows: int
    legend_height: int = 0
    origin: tuple[int, int] = (0, 0)
    # Pixel boxes (left, top, right, bottom) of the captions written over the level.
    captions: tuple[tuple[float, float, float, float], ...] = ()

    @property
    def level_bottom(self) -> int:
        """The first pixel row below the level (where the legend strip starts)."""
        return self.origin[1] + self.rows * self.scale

    def point(self, x: float, y: float) -> tuple[float, float]:
        """The pixel of a point in cell units (``(0, 0)`` is the level's top-left corner)."""
        return (self.origin[0] + x * self.scale, self.origin[1] + y * self.scale)

    @property
    def level_size(self) -> tuple[int, int]:
        """Width and height in pixels of the level area."""
        return (self.columns * self.scale, self.rows * self.scale)

    def center(self, cell: Cell) -> tuple[int, int]:
        """The pixel at the centre of ``cell`` (paths are drawn through these)."""
        s, (ox, oy) = self.scale, self.origin
        return (ox + cell[0] * s + s // 2, oy + cell[1] * s + s // 2)

    def box(self, cell: Cell) -> tuple[int, int, int, int]:
        """The cell's pixels as ``(left, top, right, bottom)``, right and bottom inclusive."""
        s, (ox, oy) = self.scale, self.origin
        left, top = ox + cell[0] * s, oy + cell[1] * s
        return (left, top, left + s - 1, top + s - 1)


def choose_scale(columns: int, rows: int) -> int:
    """Pixels per cell for a ``columns`` x ``rows`` level.

    >>> choose_scale(18, 9), choose_scale(202, 14), choose_scale(5000, 20)
    (24, 11, 3)
    """
    return max(MIN_SCALE, min(MAX_SCALE, TARGET_SIDE // max(columns, rows, 1)))


def resolve_scale(level: Level, scale: int | None) -> int:
    if scale is None:
        return choose_scale(level.width, level.height)
    if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or scale < 1:
        raise UsageError(
            f"image scale must be a whole number of pixels per cell >= 1, got {scale!r}"
        )
    return int(scale)


# The level ---------------------------------------------------------------------------------


def _spike_mask(scale: int) -> np.ndarray:
    """One cell's hazard spikes (``scale`` x ``scale`` booleans): two upward triangles from
    the cell's floor to near its top (one below 10 px a cell)."""
    n = 2 if scale >= 10 else 1
    rows = np.arange(scale)[:, None] + 0.5
    cols = np.arange(scale)[None, :] + 0.5
    tip = scale * 0.2
    height = (rows - tip) / max(scale - tip, 1e-9)  # 0 at the tips, 1 at the floor
    width = scale / n
    offset = np.abs((cols % width) - width / 2)  # distance from a spike's axis
    return (height >= 0) & (offset <= height * width / 2 + 0.25)


def tile_pixels(level: Level, scale: int) -> np.ndarray:
    """RGB array of the tiles, ``scale`` pixels per cell, with a faint grid: solid cells dark
    grey, one-way platforms a brown plank on the top third of the cell, hazards crimson
    spikes on pink, ladders two tan rails and a rung, springs green, empty cells near-white."""
    tiles = level.tiles
    solid = tiles == Tile.SOLID
    hazard = tiles == Tile.HAZARD
    one_way = tiles == Tile.ONE_WAY
    fill = np.empty((*tiles.shape, 3), dtype=np.uint8)
    fill[...] = EMPTY_RGB
    fill[solid] = SOLID_RGB
    fill[hazard] = HAZARD_BG_RGB
    fill[tiles == Tile.SPRING] = SPRING_RGB
    pixels = np.repeat(np.repeat(fill, scale, axis=0), scale, axis=1)

    def per_pixel(mask: np.ndarray) -> np.ndarray:
        return np.repeat(np.repeat(mask, scale, axis=0), scale, axis=1)

    if one_way.any():
        plank = np.zeros((scale, scale), dtype=bool)
        plank[: max(2, round(scale * 0.34)), :] = True
        pixels[per_pixel(one_way) & np.tile(plank, tiles.shape)] = ONE_WAY_RGB
    if hazard.any():
        pixels[per_pixel(hazard) & np.tile(_spike_mask(scale), tiles.shape)] = HAZARD_RGB
    ladder = tiles == Tile.LADDER
    if ladder.any():
        # Two rails at a quarter and three quarters of the cell, a rung across its middle.
        cell = np.zeros((scale, scale), dtype=bool)
        w = max(1, scale // 8)
        for x in (scale // 4, (3 * scale) // 4 - w):
            cell[:, x : x + w] = True
        cell[scale // 2 : scale // 2 + w, scale // 4 : (3 * scale) // 4] = True
        pixels[per_pixel(ladder) & np.tile(cell, tiles.shape)] = LADDER_RGB
    if scale >= GRID_MIN_SCALE:
        grid = np.where(solid[..., None], SOLID_GRID_RGB, EMPTY_GRID_RGB).astype(np.uint8)
        # Grid lines on each cell's top row and left column of pixels (a plank keeps its top).
        keep = per_pixel(one_way)
        top = np.repeat(grid, scale, axis=1)
        rows_ = pixels[::scale, :]
        rows_[~keep[::scale, :]] = top[~keep[::scale, :]]
        left = np.repeat(grid, scale, axis=0)
        cols_ = pixels[:, ::scale]
        cols_[~keep[:, ::scale]] = left[~keep[:, ::scale]]
    return pixels


@lru_cache(maxsize=16)
def load_font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    """Pillow's built-in font, at ``size`` when this Pillow can scale it (>= 10.1 with
    FreeType), else the fixed bitmap font."""
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, ImportError, OSError, AttributeError):
        return ImageFont.load_default()


def text_size(font, text: str) -> tuple[int, int]:
    left, top, right, bottom = font.getbbox(text)
    return (int(right - left), int(bottom - top))


def star_points(cx: float, cy: float, outer: float, inner: float) -> list[tuple[float, float]]:
    points = []
    for i in range(10):
        r = outer if i % 2 == 0 else inner
        a = np.pi / 2 + i * np.pi / 5  # first point straight up
        points.append((cx + r * np.cos(a), cy - r * np.sin(a)))
    return points


def mark_spawn(draw: ImageDraw.ImageDraw, c: tuple[int, int], s: int) -> None:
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
    font = load_font(max(8, round(s * 0.7))) if s >= 14 else None
    # Anchored text needs a FreeType font; with the fixed bitmap fallback, no letter.
    if isinstance(font, ImageFont.FreeTypeFont):
        draw.text((x, y), "S", fill=HALO_RGB, font=font, anchor="mm")


def mark_goal(draw: ImageDraw.ImageDraw, c: tuple[int, int], s: int, unknown: bool = False) -> None:
    """A gold five-pointed star, never smaller than 12 px across so it shows at any scale.
    ``unknown`` (a goal neither proved reachable nor unreachable): a white star with a thick
    near-black outline and a "?" on it, so it cannot be taken for a reached (gold) one and
    shows on the unknown tint of its platform too."""
    x, y = c
    outer = max(6.0, s * 0.55)
    points = star_points(x, y + outer * 0.07, outer, outer * 0.45)
    if not unknown:
        draw.polygon(points, fill=GOAL_RGB, outline=GOAL_EDGE_RGB, width=max(1, s // 16))
        return
    draw.polygon(points, fill=GOAL_UNKNOWN_RGB, outline=GOAL_UNKNOWN_EDGE_RGB, width=max(2, s // 10))
    font = load_font(max(8, round(outer * 1.1)))
    draw.text((x, y + outer * 0.12), "?", fill=GOAL_UNKNOWN_EDGE_RGB, font=font, anchor="mm")


def mark_endpoints(
    draw: ImageDraw.ImageDraw, canvas: Canvas, start: Cell | None, goal: Cell | None, goal_unknown: bool = False
) -> None:
    s = canvas.scale
    if start is not None:
        mark_spawn(draw, canvas.center(start), s)
    if goal is not None:
        mark_goal(draw, canvas.center(goal), s, unknown=goal_unknown)


def draw_ladders(draw: ImageDraw.ImageDraw, canvas: Canvas, level: Level) -> None:
    """Ladder rails and rungs on top of whatever tints their cells (a climbable platform)."""
    s = canvas.scale
    w = max(1, s // 8)
    ys, xs = np.nonzero(level.tiles == Tile.LADDER)
    for x, y in zip(xs.tolist(), ys.tolist(), strict=False):
        left, top, _, _ = canvas.box((x, y))
        for rx in (left + s // 4, left + (3 * s) // 4 - w):
            draw.rectangle((rx, top, rx + w - 1, top + s - 1), fill=LADDER_RGB)
        draw.rectangle((left + s // 4, top + s // 2, left + (3 * s) // 4 - 1, top + s // 2 + w - 1), fill=LADDER_RGB)


def mark_region(draw: ImageDraw.ImageDraw, canvas: Canvas, region) -> None:
    """A goal region (:class:`paastar_cli.goals.Region`) larger than one cell: each of its
    rectangles outlined in the goal's colour over a light hatch, so a column or an edge reads
    as "anywhere here"."""
    s = canvas.scale
    width = max(2, round(s / 6))
    for part in region.parts:
        r = part.rect
        if part.point:
            continue
        left, top, _, _ = canvas.box((r.x0, r.y0))
        _, _, right, bottom = canvas.box((r.x1, r.y1))
        step = max(4, s // 2)
        for k in range(left - (bottom - top), right + 1, step):  # 45-degree hatch
            x0, y0 = max(k, left), bottom - max(0, left - k)
            x1 = min(k + (bottom - top), right)
            y1 = bottom - (x1 - k)
            if x0 <= x1:
                draw.line([(x0, y0), (x1, y1)], fill=GOAL_RGB, width=1)
        draw.rectangle((left, top, right, bottom), outline=GOAL_EDGE_RGB, width=width)


def level_canvas(level: Level, scale: int | None = None) -> Canvas:
    """The level scaled up, spawn and goal marked; see :func:`choose_scale` for ``scale``."""
    s = resolve_scale(level, scale)
    image = Image.fromarray(tile_pixels(level, s), "RGB")
    canvas = Canvas(image=image, scale=s, columns=level.width, rows=level.height)
    mark_endpoints(ImageDraw.Draw(image), canvas, level.spawn, level.goal)
    return canvas


def draw_level(level: Level, scale: int | None = None) -> Image.Image:
    """The picture of :func:`level_canvas` (``level.width * scale`` x ``level.height *
    scale`` pixels)."""
    return level_canvas(level, scale).image


# Axes and the frame of a picture -----------------------------------------------------------

AXIS_STEPS = (1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10000)


def axis_step(scale: int, label_px: int) -> int:
    """Label every ``step`` cells: the smallest of :data:`AXIS_STEPS` whose labels, each
    ``label_px`` pixels long along the axis, keep 6 px apart.

    >>> axis_step(24, 14), axis_step(11, 14), axis_step(3, 20)
    (1, 2, 10)
    """
    for step in AXIS_STEPS:
        if step * scale >= label_px + 6:
            return step
    return AXIS_STEPS[-1]


def axis_margins(level: Level, scale: int) -> tuple[int, int]:
    """The left and top margins (pixels) the row and column numbers need."""
    font = load_font(AXIS_FONT_SIZE)
    widest = text_size(font, str(max(level.height - 1, 0)))[0]
    tall = text_size(font, "0123456789")[1]
    return (widest + AXIS_TICK + 6, tall + AXIS_TICK + 6)


def draw_axes(image: Image.Image, canvas: Canvas, sky: int = 0) -> None:
    """Column numbers above the level and row numbers to its left, at cell centres, every
    :func:`axis_step` cells (``x,y`` in messages are these numbers). ``sky`` rows drawn
    above the map are numbered -1, -2, ... upward and the column numbers sit above them."""
    font = load_font(AXIS_FONT_SIZE)
    draw = ImageDraw.Draw(image)
    s, (ox, oy) = canvas.scale, canvas.origin
    for k in range(1, sky + 1):
        draw.text((ox - AXIS_TICK - 2, oy - k * s + s / 2), str(-k), fill=AXIS_RGB, font=font, anchor="rm")
    oy -= sky * s
    col_step = axis_step(s, text_size(font, str(max(canvas.columns - 1, 0)))[0])
    row_step = axis_step(s, text_size(font, "0")[1] + 2)
    for x in range(0, canvas.columns, col_step):
        cx = ox + x * s + s / 2
        label = str(x)
        tw = text_size(font, label)[0]
        left = min(max(cx - tw / 2, 0), image.width - tw)
        draw.text((left, oy - AXIS_TICK - 2), label, fill=AXIS_RGB, font=font, anchor="ls")
    oy += sky * s
    for y in range(0, canvas.rows, row_step):
        cy = oy + y * s + s / 2
        draw.text((ox - AXIS_TICK - 2, cy), str(y), fill=AXIS_RGB, font=font, anchor="rm")


def tile_legend_entries(level: Level) -> list[tuple[str, str]]:
    """Legend entries for the tile classes the level has (solid, one-way, hazard, ladder,
    spring): every tile the picture draws in a colour of its own is named."""
    present = set(np.unique(level.tiles).tolist())
    out = []
    if Tile.SOLID in present:
        out.append(("tile_solid", "solid"))
    if Tile.ONE_WAY in present:
        out.append(("tile_one_way", "one-way platform (=)"))
    if Tile.HAZARD in present:
        out.append(("tile_hazard", "hazard (^)"))
    if Tile.LADDER in present:
        out.append(("tile_ladder", "ladder (|)"))
    if Tile.SPRING in present:
        out.append(("tile_spring", "spring"))
    return out


def level_frame(level: Level, scale: int | None, sky: int = 0) -> Canvas:
    """An RGBA picture of the level's tiles under axis numbers, to draw on; finish it with
    :func:`finish_picture`, which adds the legend. ``sky`` rows of open sky (:data:`SKY_RGB`,
    numbered -1, -2, ...) go above the map, for an arc that rises above row 0 under
    ``top = "open"``; the canvas's cells keep their coordinates (row -1 is above row 0)."""
    s = resolve_scale(level, scale)
    ox, oy = axis_margins(level, s)
    oy += sky * s
    # At least MIN_PICTURE_WIDTH wide from the start: captions may use the room right of a
    # narrow level.
    width = max(ox + level.width * s, MIN_PICTURE_WIDTH)
    image = Image.new("RGBA", (width, oy + level.height * s), LEGEND_BG_RGB)
    if sky:
        ImageDraw.Draw(image).rectangle((ox, oy - sky * s, ox + level.width * s - 1, oy - 1), fill=SKY_RGB)
    image.paste(Image.fromarray(tile_pixels(level, s), "RGB"), (ox, oy))
    canvas = Canvas(image, s, level.width, level.height, origin=(ox, oy))
    draw_axes(image, canvas, sky)
    return canvas


def finish_picture(
    canvas: Canvas,
    paragraphs: Sequence[str],
    entries: Sequence[tuple[str, str]],
    swatch: Swatch,
    captions: Sequence[tuple[float, float, float, float]] = (),
) -> Canvas:
    """The drawn ``canvas`` with the legend strip below it (``paragraphs`` word-wrapped, then
    one swatch per ``(kind, label)`` drawn by ``swatch``), at least :data:`MIN_PICTURE_WIDTH`
    wide, as an RGB picture."""
    top = canvas.image.height
    layout = layout_legend(paragraphs, entries, max(canvas.image.width, MIN_PICTURE_WIDTH))
    width = max(canvas.image.width, layout.width)
    image = Image.new("RGBA", (width, top + layout.height), LEGEND_BG_RGB)
    image.paste(canvas.image, (0, 0))
    draw_legend(image, layout, top, swatch)
    return Canvas(
        image.convert("RGB"), canvas.scale, canvas.columns, canvas.rows,
        legend_height=layout.height, origin=canvas.origin, captions=tuple(captions),
    )


# Marks -------------------------------------------------------------------------------------


def polyline(draw: ImageDraw.ImageDraw, points: list[tuple[int, int]], fill, width: int) -> None:
    if not points:
        return
    if len(points) == 1:
        (x, y), r = points[0], max(1, width // 2)
        draw.ellipse((x - r, y - r, x + r, y + r), fill=fill)
        return
    draw.line(points, fill=fill, width=width, joint="curve")
    # Round ends, so the first and last cells read as part of the path.
    cap = width / 2
    for x, y in (points[0], points[-1]):
        draw.ellipse((x - cap, y - cap, x + cap, y + cap), fill=fill)


def dashed_polyline(
    draw: ImageDraw.ImageDraw, points: Sequence[tuple[float, float]], fill, width: int, dash: float, gap: float
) -> None:
    """A polyline drawn as dashes of ``dash`` pixels with ``gap`` between them, the pattern
    carried over from one segment to the next."""
    on, left = True, dash
    for (x0, y0), (x1, y1) in zip(points, points[1:], strict=False):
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
    return [(float(x), float(y)) for x, y in zip(xs, ys, strict=False)]


def draw_arrow_head(
    draw: ImageDraw.ImageDraw, tip: tuple[float, float], back: tuple[float, float], size: float, fill, outline
) -> None:
    dx, dy = tip[0] - back[0], tip[1] - back[1]
    n = float(np.hypot(dx, dy)) or 1.0
    ux, uy = dx / n, dy / n
    bx, by = tip[0] - ux * size, tip[1] - uy * size
    px, py = -uy * size * 0.55, ux * size * 0.55
    draw.polygon([tip, (bx + px, by + py), (bx - px, by - py)], fill=fill, outline=outline)


def draw_x(draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int) -> None:
    x, y = c
    h = max(2.0, s * 0.36)
    w = max(2, round(s / 6))
    for colour, width in ((HALO_RGB, w + 2 * max(1, s // 12)), (JUMP_X_RGB, w)):
        draw.line((x - h, y - h, x + h, y + h), fill=colour, width=width)
        draw.line((x - h, y + h, x + h, y - h), fill=colour, width=width)


def draw_cross(
    draw: ImageDraw.ImageDraw, c: tuple[float, float], s: int, colour, size: float, width: int | None = None
) -> None:
    """An X of half-size ``size`` pixels in ``colour`` over a white halo."""
    x, y = c
    w = width if width is not None else max(2, round(s / 6))
    for col, width in ((HALO_RGB, w + 2 * max(1, s // 24)), (colour, w)):
        draw.line((x - size, y - size, x + size, y + size), fill=col, width=width)
        draw.line((x - size, y + size, x + size, y - size), fill=col, width=width)


# The legend strip --------------------------------------------------------------------------


Swatch = Callable[[Image.Image, str, int, int], None]


def draw_common_swatch(image: Image.Image, kind: str, x: int, y: int) -> bool:
    """Draw a swatch both pictures share (``start``, ``goal``, ``tile_solid``,
    ``tile_one_way``, ``tile_hazard``, ``tile_ladder``, ``tile_spring``) in a ``2 * SWATCH_CELL`` x ``SWATCH_CELL`` box at
    (x, y); False for any other kind (the picture draws its own)."""
    s = SWATCH_CELL
    mid = (x + s, y + s // 2)
    draw = ImageDraw.Draw(image)
    if kind == "start":
        mark_spawn(draw, mid, s)
    elif kind == "goal":
        mark_goal(draw, mid, s)
    elif kind.startswith("tile_"):
        tile = {
            "tile_solid": Tile.SOLID, "tile_one_way": Tile.ONE_WAY, "tile_hazard": Tile.HAZARD,
            "tile_ladder": Tile.LADDER, "tile_spring": Tile.SPRING,
        }[kind]
        sample = Level(tiles=np.full((1, 2), tile, dtype=np.uint8))
        patch = Image.fromarray(tile_pixels(sample, s), "RGB")
        image.paste(patch, (x, y))
        draw.rectangle((x, y, x + 2 * s - 1, y + s - 1), outline=(0x80, 0x80, 0x80))
    else:
        return False
    return True


def _split_word(word: str, font, width: int) -> list[str]:
    """A word wider than ``width`` pixels cut into pieces that fit (after ``/`` when it can:
    file paths break at folders)."""
    pieces: list[str] = []
    while word and text_size(font, word)[0] > width:
        cut = len(word) - 1
        while cut > 1 and text_size(font, word[:cut])[0] > width:
            cut -= 1
        slash = word.rfind("/", 0, cut)
        if slash > 0 and slash + 1 >= cut // 2:
            cut = slash + 1
        pieces.append(word[:cut])
        word = word[cut:]
    return [*pieces, word] if word else pieces


def wrap_text(text: str, font, width: int) -> list[str]:
    """Greedy word wrap to ``width`` pixels; a word longer than a line is cut (at a ``/``
    when it can), so nothing runs past the picture's edge."""
    lines: list[str] = []
    line = ""
    words = [piece for w in text.split() for piece in _split_word(w, font, width)]
    for word in words:
        trial = f"{line} {word}" if line else word
        if line and text_size(font, trial)[0] > width:
            lines.append(line)
            line = word
        else:
            line = trial
    if line:
        lines.append(line)
    return lines


@dataclass(frozen=True)
class LegendLayout:
    width: int
    height: int
    verdict: list[tuple[int, int, str]]  # (x, y, text)
    items: list[tuple[int, int, str, list[str]]]  # (x, y, kind, label lines)


def _legend_metrics() -> tuple[Any, int, int]:
    font = load_font(LEGEND_FONT_SIZE)
    line_h = max(text_size(font, "Ag")[1], 10) + 4
    return font, line_h, max(line_h, SWATCH_CELL) + 4


def layout_legend(
    paragraphs: Sequence[str], entries: Sequence[tuple[str, str]], width: int
) -> LegendLayout:
    """Lay out a legend ``width`` pixels wide: each paragraph word-wrapped on its own lines,
    then the swatches (``(kind, label)``) in rows, a label too long for the row wrapped
    beside its swatch, so the legend always fits inside the picture."""
    font, line_h, row_h = _legend_metrics()
    inner = width - 2 * LEGEND_PAD
    label_x = 2 * SWATCH_CELL + 6
    y = LEGEND_PAD
    verdict = []
    for paragraph in paragraphs:
        for text in wrap_text(paragraph, font, inner):
            verdict.append((LEGEND_PAD, y, text))
            y += line_h
    if verdict:
        y += 2
    items: list[tuple[int, int, str, list[str]]] = []
    x, this_row = LEGEND_PAD, row_h
    for kind, label in entries:
        w = label_x + text_size(font, label)[0]
        lines = [label]
        if w > inner:  # wrap it, on a row of its own
            lines = wrap_text(label, font, inner - label_x)
            w = inner
        if x > LEGEND_PAD and x + w > width - LEGEND_PAD:
            x, y, this_row = LEGEND_PAD, y + this_row, row_h
        items.append((x, y, kind, lines))
        this_row = max(this_row, row_h + (len(lines) - 1) * line_h)
        x += w + 18
    height = y + this_row + LEGEND_PAD - 4
    return LegendLayout(width=width, height=height, verdict=verdict, items=items)


def draw_legend(image: Image.Image, layout: LegendLayout, top: int, swatch: Swatch) -> None:
    """Paint the legend strip from pixel row ``top`` down; ``swatch`` draws each mark."""
    font, line_h, _ = _legend_metrics()
    draw = ImageDraw.Draw(image)
    draw.rectangle((0, top, image.width - 1, image.height - 1), fill=LEGEND_BG_RGB)
    draw.line((0, top, image.width - 1, top), fill=LEGEND_RULE_RGB, width=1)
    for x, y, text in layout.verdict:
        draw.text((x, top + y), text, fill=LEGEND_TEXT_RGB, font=font)
    for x, y, kind, lines in layout.items:
        swatch(image, kind, x, top + y)
        draw = ImageDraw.Draw(image)  # the swatch may have composited onto the image
        for k, label in enumerate(lines):
            th = text_size(font, label)[1]
            ty = top + y + k * line_h + (SWATCH_CELL - th) // 2 - font.getbbox(label)[1]
            draw.text((x + 2 * SWATCH_CELL + 6, ty), label, fill=LEGEND_TEXT_RGB, font=font)


# Writing -----------------------------------------------------------------------------------


def write_png_atomic(image: Image.Image, path: str | os.PathLike) -> None:
    """Write ``image`` as a PNG at ``path``, whole or not at all (:mod:`paastar_cli.atomic`).
    A missing or unwritable directory (or a ``path`` that is a directory) is a
    :class:`~paastar_cli.errors.UsageError`."""
    write_atomic(path, lambda fh: image.save(fh, format="PNG"), what="the image")


__all__ = [
    "AXIS_FONT_SIZE",
    "AXIS_RGB",
    "AXIS_STEPS",
    "AXIS_TICK",
    "Canvas",
    "EMPTY_GRID_RGB",
    "EMPTY_RGB",
    "GOAL_EDGE_RGB",
    "GOAL_RGB",
    "GRID_MIN_SCALE",
    "HALO_RGB",
    "HAZARD_BG_RGB",
    "HAZARD_RGB",
    "JUMP_X_RGB",
    "LEGEND_BG_RGB",
    "LEGEND_FONT_SIZE",
    "LEGEND_PAD",
    "LEGEND_RULE_RGB",
    "LEGEND_TEXT_RGB",
    "LegendLayout",
    "MAX_SCALE",
    "MIN_PICTURE_WIDTH",
    "MIN_SCALE",
    "ONE_WAY_RGB",
    "SOLID_GRID_RGB",
    "SOLID_RGB",
    "SPAWN_RGB",
    "SWATCH_CELL",
    "Swatch",
    "TARGET_SIDE",
    "arc_points",
    "axis_margins",
    "axis_step",
    "choose_scale",
    "dashed_polyline",
    "draw_arrow_head",
    "draw_axes",
    "draw_common_swatch",
    "draw_cross",
    "draw_legend",
    "draw_level",
    "draw_x",
    "finish_picture",
    "layout_legend",
    "level_canvas",
    "level_frame",
    "load_font",
    "mark_endpoints",
    "mark_goal",
    "mark_spawn",
    "polyline",
    "resolve_scale",
    "star_points",
    "text_size",
    "tile_legend_entries",
    "tile_pixels",
    "wrap_text",
    "write_png_atomic",
]
