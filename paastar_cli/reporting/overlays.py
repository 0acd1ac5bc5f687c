"""What both pictures draw over the level besides their paths: failed jumps as the profile
flies them, and failed ``--verify`` replays.

* A **failed jump** is drawn as its :func:`~.flight.flight`: a blue curve from a dot at the
  take-off, cut where the jump fails (at its apex when the landing is higher than the jump
  goes, else where the box comes to rest), a dark red X at the cut, a blue ring on the cell it
  was aiming for, and the miss in a few words beside the cut ("needs 5 high, reaches 4").
  At most :data:`MAX_ARCS` per picture (the legend says how many more there are); a caption
  that would cover another is left out and counted in the legend.
* A **failed replay** is a magenta diamond with a "!" at the cell where the simulated run
  left the plan, its reason beside it.

Without a physics profile (a caller that has none), a failed jump falls back to a schematic
arc from take-off to landing, as before.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from PIL import Image, ImageDraw

from ..levels.model import Cell, Level
from .canvas import (
    HALO_RGB,
    JUMP_X_RGB,
    SWATCH_CELL,
    Canvas,
    arc_points,
    draw_arrow_head,
    draw_cross,
    load_font,
    text_size,
)
from .flight import flight, miss_caption

ARC_RGB = (0x00, 0x5C, 0xB0)  # a failed jump: strong blue curve
CAPTION_RGB = (0x00, 0x35, 0x70)
REPLAY_RGB = (0xC8, 0x00, 0x96)  # a failed replay: magenta
CAPTION_FONT_SIZE = 12
MAX_ARCS = 30  # failed jumps drawn per picture; the rest are counted in the legend
ARC_APEX_CELLS = 1.5  # the schematic arc's top is this many cells above its higher end


@dataclass
class OverlayStats:
    """What the overlays drew, for the legend."""

    jumps_total: int = 0
    jumps_drawn: int = 0
    captions_left_out: int = 0
    replays_failed: int = 0
    boxes: list[tuple[float, float, float, float]] = field(default_factory=list)  # kept clear
    captions: list[tuple[float, float, float, float]] = field(default_factory=list)  # written

    @property
    def jumps_more(self) -> int:
        return self.jumps_total - self.jumps_drawn


def arc_widths(s: int) -> tuple[int, int]:
    """The arc line's width and that of the white halo under it."""
    w = max(2, round(s * 0.2))
    return w, w + 2 * max(1, round(s / 12))


def jump_key(j) -> tuple:
    return (tuple(j.take_off), tuple(j.landing))


def select_jumps(groups: Sequence[Sequence], limit: int = MAX_ARCS) -> tuple[list, int, int]:
    """Which failed jumps to draw: ``groups`` holds one list of jumps per explanation, most
    important first. Whole explanations are taken in order while their jumps (duplicates,
    same take-off and landing, counted once) fit in ``limit``, so each drawn story is
    complete; then single jumps fill what is left. Returns the jumps to draw, how many
    leading groups are complete, and how many distinct jumps there are in all."""
    seen: set = set()
    chosen: list = []
    complete = 0
    for g in groups:
        new = [j for j in dict.fromkeys(jump_key(j) for j in g) if j not in seen]
        if len(seen) + len(new) > limit:
            break
        complete += 1
        for j in g:
            if jump_key(j) not in seen:
                seen.add(jump_key(j))
                chosen.append(j)
    everything: dict = {}
    for g in groups:
        for j in g:
            everything.setdefault(jump_key(j), j)
    for key, j in everything.items():
        if len(chosen) >= limit:
            break
        if key not in seen:
            seen.add(key)
            chosen.append(j)
    return chosen, complete, len(everything)


def flown_points(level: Level, physics, agent, jump) -> list[tuple[float, float]]:
    """The box centre's path (cells) of the jump's flight up to its cut: the apex when the
    landing is higher than the jump goes, else where the box comes to rest."""
    f = flight(level, physics, agent, tuple(jump.take_off), tuple(jump.landing))
    _, h = agent
    target_y = jump.landing[1] + 1 - h / 2  # the box centre standing on the landing
    points = f.points
    if target_y < f.apex[1] - 1e-6:
        points = points[: points.index(f.apex) + 1]
    return points


def _flown(canvas: Canvas, level: Level, physics, agent, jump) -> list[tuple[float, float]]:
    px = [canvas.point(x, y) for x, y in flown_points(level, physics, agent, jump)]
    return px if len(px) >= 2 else [px[0], (px[0][0], px[0][1] - 1)]


def _schematic(canvas: Canvas, jump) -> list[tuple[float, float]]:
    s = canvas.scale
    p0, p2 = canvas.center(tuple(jump.take_off)), canvas.center(tuple(jump.landing))
    higher = min(p0[1], p2[1])
    apex = max(higher - ARC_APEX_CELLS * s, min(canvas.origin[1] + 0.2 * s, higher - 1.0))
    return arc_points(p0, p2, apex)


def place_caption(
    draw: ImageDraw.ImageDraw,
    canvas: Canvas,
    stats: OverlayStats,
    at: tuple[float, float],
    text: str,
    colour,
) -> bool:
    """Write ``text`` in a white box beside pixel ``at`` (right, left, above or below,
    whichever first fits inside the picture's level area and covers no earlier caption)."""
    if not text:
        return True
    font = load_font(CAPTION_FONT_SIZE)
    tw, th = text_size(font, text)
    bw, bh = tw + 6, th + 6
    x, y = at
    gap = max(6.0, canvas.scale * 0.4)
    right_edge = canvas.image.width - 1
    bottom_edge = canvas.level_bottom - 1
    for left, top in (
        (x + gap, y - bh / 2),
        (x - gap - bw, y - bh / 2),
        (x - bw / 2, y - gap - bh),
        (x - bw / 2, y + gap),
    ):
        box = (left, top, left + bw, top + bh)
        if left < canvas.origin[0] or top < canvas.origin[1] or box[2] > right_edge or box[3] > bottom_edge:
            continue
        if any(not (box[2] < b[0] or b[2] < box[0] or box[3] < b[1] or b[3] < box[1]) for b in stats.boxes):
            continue
        stats.boxes.append(box)
        stats.captions.append(box)
        draw.rectangle(box, fill=HALO_RGB, outline=colour)
        draw.text((left + 3, top + 3 - font.getbbox(text)[1]), text, fill=colour, font=font)
        return True
    return False


def reserve(stats: OverlayStats, at: tuple[float, float], r: float) -> None:
    """Keep captions off the square of half-size ``r`` around pixel ``at`` (a mark)."""
    x, y = at
    stats.boxes.append((x - r, y - r, x + r, y + r))


def reserve_cells(stats: OverlayStats, canvas: Canvas, cells) -> None:
    """Keep captions off these cells (the spawn and goal marks)."""
    for c in cells:
        if c is not None:
            reserve(stats, canvas.center(tuple(c)), max(6.0, canvas.scale * 0.6))


def draw_failed_jumps(
    image: Image.Image, canvas: Canvas, level: Level, physics, agent, jumps: Sequence, stats: OverlayStats
) -> None:
    """Draw ``jumps`` (already selected) as flown; captions last, on top of every curve."""
    draw = ImageDraw.Draw(image)
    s = canvas.scale
    w, halo = arc_widths(s)
    # A jump with no ``miss`` is possible as such (only the route's shape was rejected): it
    # gets no flight, just the X at the rejected move and the reason.
    shaped = [j for j in jumps if physics and not j.miss]
    curves = [(j, _flown(canvas, level, physics, agent, j) if physics else _schematic(canvas, j)) for j in jumps if j not in shaped]
    ring = max(3.0, s * 0.32)
    for j, pts in curves:
        draw.line(pts, fill=HALO_RGB, width=halo, joint="curve")
        draw.line(pts, fill=ARC_RGB, width=w, joint="curve")
        x0, y0 = pts[0]
        r = max(2.0, w * 0.9)
        draw.ellipse((x0 - r, y0 - r, x0 + r, y0 + r), fill=ARC_RGB, outline=HALO_RGB)
        if physics:
            tx, ty = canvas.center(tuple(j.landing))
            draw.ellipse((tx - ring, ty - ring, tx + ring, ty + ring), outline=HALO_RGB, width=max(2, w) + 2)
            draw.ellipse((tx - ring, ty - ring, tx + ring, ty + ring), outline=ARC_RGB, width=max(1, w - 1))
        else:
            back = pts[-4] if len(pts) >= 4 else pts[0]
            draw_arrow_head(draw, pts[-1], back, max(5.0, s * 0.5), ARC_RGB, ARC_RGB)
    x_size = max(3.0, s * 0.3)
    ends = [(j, pts[-1] if physics else canvas.center(tuple(j.at))) for j, pts in curves]
    ends += [(j, canvas.center(tuple(j.at))) for j in shaped]
    for _, end in ends:
        draw_cross(draw, end, s, JUMP_X_RGB, x_size)
        reserve(stats, end, x_size + 1)
    for j, end in ends:
        if not place_caption(draw, canvas, stats, end, miss_caption(j.miss or j.reason), CAPTION_RGB):
            stats.captions_left_out += 1
    stats.jumps_drawn = len(jumps)


def _diamond(draw: ImageDraw.ImageDraw, c: tuple[float, float], r: float) -> None:
    x, y = c
    pts = [(x, y - r), (x + r, y), (x, y + r), (x - r, y)]
    draw.polygon(pts, fill=REPLAY_RGB, outline=HALO_RGB, width=max(1, round(r / 6)))
    font = load_font(max(8, round(r * 1.3)))
    try:
        draw.text((x, y), "!", fill=HALO_RGB, font=font, anchor="mm")
    except ValueError:  # the bitmap fallback font cannot anchor
        pass


def replay_failures(verify) -> list[tuple[Cell, str]]:
    """Where and why the ``--verify`` replays failed: ``(cell, reason)`` per failure, from a
    check's ``verify["failed"]`` or a path's ``verify`` (``executed`` false); ``verify`` is
    the JSON-ready dict or a record with ``to_json()``
    (:class:`~paastar_cli.sim.verify.CheckVerification`, ``PathVerification``)."""
    if verify is not None and hasattr(verify, "to_json"):
        verify = verify.to_json()
    if not verify:
        return []
    items = verify.get("failed")
    if items is None:
        items = [] if verify.get("executed", True) else [verify]
    out = []
    for item in items:
        div = item.get("divergence") or {}
        cell = div.get("cell") or item.get("to")
        if cell is None:
            continue
        out.append(((int(round(cell[0])), int(round(cell[1]))), str(div.get("reason") or item.get("reason") or "")))
    return out


def draw_replay_failures(image: Image.Image, canvas: Canvas, verify, stats: OverlayStats) -> None:
    """A magenta "!" diamond at each failed replay's divergence, with its reason beside it."""
    failures = replay_failures(verify)
    draw = ImageDraw.Draw(image)
    r = max(5.0, canvas.scale * 0.45)
    for cell, reason in failures:
        c = canvas.center(cell)
        _diamond(draw, c, r)
        short = reason.split(":")[0].split(";")[0].strip()
        place_caption(draw, canvas, stats, c, short[:40], REPLAY_RGB)
    stats.replays_failed = len(failures)


def draw_overlay_swatch(image: Image.Image, kind: str, x: int, y: int) -> bool:
    """The legend swatches of the overlays (``arc``, ``replay``); False for other kinds."""
    s = SWATCH_CELL
    draw = ImageDraw.Draw(image)
    if kind == "arc":
        p0, p2 = (x + 4, y + s - 3), (x + 2 * s - 6, y + s // 2)
        points = arc_points(p0, (x + 2 * s - 4, y + s - 3), y + 2)[:36]
        w, _ = arc_widths(s)
        draw.line(points, fill=ARC_RGB, width=w, joint="curve")
        draw.ellipse((p0[0] - 2, p0[1] - 2, p0[0] + 2, p0[1] + 2), fill=ARC_RGB)
        draw_cross(draw, points[-1], s, JUMP_X_RGB, s * 0.25)
        del p2
    elif kind == "replay":
        _diamond(draw, (x + s, y + s // 2), s * 0.45)
    else:
        return False
    return True


def failed_jump_label(stats: OverlayStats) -> str:
    """The legend's words for the failed jumps drawn."""
    label = "failed jump as flown, X = where it fails, ring = its target"
    if stats.jumps_more > 0:
        label += f" ({stats.jumps_drawn} drawn, +{stats.jumps_more} more: see the findings)"
    else:
        label += f" ({stats.jumps_drawn})"
    if stats.captions_left_out:
        label += f"; {stats.captions_left_out} caption(s) left out where crowded"
    return label


__all__ = [
    "ARC_APEX_CELLS",
    "ARC_RGB",
    "CAPTION_FONT_SIZE",
    "CAPTION_RGB",
    "MAX_ARCS",
    "OverlayStats",
    "REPLAY_RGB",
    "arc_widths",
    "draw_failed_jumps",
    "draw_overlay_swatch",
    "draw_replay_failures",
    "failed_jump_label",
    "flown_points",
    "jump_key",
    "place_caption",
    "replay_failures",
    "reserve",
    "reserve_cells",
    "select_jumps",
]
