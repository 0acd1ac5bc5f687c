"""PNG levels: the image is cut into ``tile_size`` x ``tile_size`` tiles, one cell a tile
(one pixel per cell by default).

The rule, applied to the image converted to RGBA (any PNG mode: palette, grayscale, 1-bit,
16-bit, with or without transparency):

* A pixel is *solid* when it is opaque (alpha >= 128) and dark (ITU-R BT.601 luma
  ``0.299 R + 0.587 G + 0.114 B < 128``); light or transparent pixels are empty. 16-bit
  grayscale is scaled to 8 bits first.
* Opaque pure green ``(0, 255, 0)`` pixels mark the spawn and opaque pure red
  ``(255, 0, 0)`` the goal. Marker pixels are never solid.
* A tile is solid when at least half of its ``tile_size ** 2`` pixels are solid.
* The tile holding any spawn (goal) pixel is the spawn (goal) cell. Marker pixels in more
  than one tile, a marker tile that is otherwise solid, or spawn and goal in one tile are
  errors.

A colour legend (:class:`PngLegend`, ``[legend.png]`` in the configuration) names exact
colours per tile class — solid, empty, one-way, hazard — and the marker colours. An opaque
pixel of a listed colour takes its class; every other pixel follows the rule above (so the
default legend, which lists none, is that rule). A tile then takes the class most of its
pixels have; a tie goes to solid, then hazard, then one-way, then empty — which, with only
solid and empty pixels, is the "at least half" rule. A legend may have no spawn or goal
colour (``None``): the level then has no such marker.

Width and height must be multiples of ``tile_size``. Images above :data:`MAX_PIXELS`
pixels, or with more than :data:`~paastar_cli.levels.text.MAX_CELLS` cells, are refused
from the PNG header, before any pixel data is decoded. Every problem with the file raises
:class:`~paastar_cli.errors.LevelError` with a one-line message starting with the path.
"""

from __future__ import annotations

import re
import struct
import warnings
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from PIL import Image

from ..errors import LevelError, UsageError
from .model import Cell, Level, Tile
from .text import MAX_CELLS

# Refused before decoding: 16 million RGBA pixels is 64 MB, and well under Pillow's own
# decompression-bomb threshold, so its warning/error never fires for images we accept.
MAX_PIXELS = 16_000_000

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_IEND_CHUNK = b"\x00\x00\x00\x00IEND\xaeB`\x82"

SPAWN_RGB = (0, 255, 0)
GOAL_RGB = (255, 0, 0)

RGB = tuple[int, int, int]


@dataclass(frozen=True)
class PngLegend:
    """Exact colours per tile class, and the marker colours (``None``: no such marker).
    Colours not listed follow the luma rule of the module docstring."""

    tiles: Mapping[RGB, Tile] = field(default_factory=dict)
    spawn: RGB | None = SPAWN_RGB
    goal: RGB | None = GOAL_RGB

    def __post_init__(self) -> None:
        if self.spawn is not None and self.spawn == self.goal:
            raise ValueError(
                f"spawn and goal colours must differ, both are {format_rgb(self.spawn)}"
            )
        for rgb in (self.spawn, self.goal):
            if rgb is not None and rgb in self.tiles:
                raise ValueError(f"marker colour {format_rgb(rgb)} is also a tile colour")


DEFAULT_PNG_LEGEND = PngLegend()

_HEX_RE = re.compile(r"^#?([0-9a-fA-F]{6}|[0-9a-fA-F]{3})$")


def parse_rgb(text: str) -> RGB:
    """``"#rrggbb"`` or ``"#rgb"`` (the ``#`` optional, any case) -> ``(r, g, b)``.

    >>> parse_rgb("#00ff00"), parse_rgb("F00")
    ((0, 255, 0), (255, 0, 0))
    """
    m = _HEX_RE.match(text.strip()) if isinstance(text, str) else None
    if not m:
        raise ValueError(f"a colour must look like '#rrggbb', got {text!r}")
    digits = m.group(1)
    if len(digits) == 3:
        digits = "".join(c * 2 for c in digits)
    return int(digits[0:2], 16), int(digits[2:4], 16), int(digits[4:6], 16)


def format_rgb(rgb: RGB) -> str:
    """``(r, g, b)`` -> ``"#rrggbb"``.

    >>> format_rgb((0, 255, 0))
    '#00ff00'
    """
    return "#{:02x}{:02x}{:02x}".format(*rgb)

# Signatures of other image formats, to say "not a PNG image" rather than "not UTF-8 text".
_OTHER_FORMATS = (
    (b"GIF87a", "GIF"),
    (b"GIF89a", "GIF"),
    (b"\xff\xd8\xff", "JPEG"),
    (b"II*\x00", "TIFF"),
    (b"MM\x00*", "TIFF"),
    (b"\x00\x00\x01\x00", "ICO"),
    (b"qoif", "QOI"),
)


def sniff_image_format(head: bytes) -> str | None:
    """Name of the image format whose signature starts ``head`` (``None`` if none known).

    >>> sniff_image_format(b"\\x89PNG\\r\\n\\x1a\\n....")
    'PNG'
    >>> sniff_image_format(b"GIF89a..")
    'GIF'
    >>> sniff_image_format(b"#..S..G#") is None
    True
    """
    if head.startswith(PNG_SIGNATURE):
        return "PNG"
    if head[:4] == b"RIFF" and head[8:12] == b"WEBP":
        return "WebP"
    for sig, name in _OTHER_FORMATS:
        if head.startswith(sig):
            return name
    return None


def _not_png(source: str, head: bytes) -> LevelError:
    fmt = sniff_image_format(head)
    detail = f" (it is a {fmt} file)" if fmt else ""
    return LevelError(f"{source}: not a PNG image{detail}")


def _read_head(path: Path, n: int) -> bytes:
    try:
        with path.open("rb") as f:
            return f.read(n)
    except FileNotFoundError:
        raise LevelError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LevelError(f"{path}: is a directory, not a level file") from None
    except OSError as exc:
        raise LevelError(f"{path}: cannot read ({exc.strerror or exc})") from None


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


def _check_tile_size(tile_size: int) -> None:
    if isinstance(tile_size, bool) or not isinstance(tile_size, int) or tile_size < 1:
        raise UsageError(f"tile size must be a positive integer (got {tile_size!r})")


def _check_size(source: str, width: int, height: int, tile_size: int) -> None:
    """Size checks that need only the header: empty, too big, not a multiple of the tile."""
    if width == 0 or height == 0:
        raise LevelError(f"{source}: empty image ({width} x {height} pixels)")
    pixels = width * height
    if pixels > MAX_PIXELS:
        raise LevelError(
            f"{source}: image is {width} x {height} pixels ({pixels:,}); paastar reads at "
            f"most {MAX_PIXELS:,} pixels"
        )
    if width % tile_size or height % tile_size:
        raise LevelError(
            f"{source}: image is {width} x {height} pixels, not a multiple of the tile "
            f"size {tile_size}"
        )
    cols, rows = width // tile_size, height // tile_size
    if cols * rows > MAX_CELLS:
        raise LevelError(
            f"{source}: image is {width} x {height} pixels = {cols} x {rows} cells at tile "
            f"size {tile_size}; paastar reads at most {MAX_CELLS:,} cells"
        )


def _header_size(source: str, head: bytes) -> tuple[int, int]:
    """Width and height from the IHDR chunk, which the PNG spec puts first."""
    if len(head) < 33:
        raise LevelError(f"{source}: truncated PNG (file ends inside the header)")
    length, ctype = struct.unpack(">I4s", head[8:16])
    if ctype != b"IHDR" or length != 13:
        raise LevelError(f"{source}: corrupt PNG (first chunk is not a valid IHDR)")
    (crc,) = struct.unpack(">I", head[29:33])
    if zlib.crc32(head[12:29]) != crc:
        raise LevelError(f"{source}: corrupt PNG (bad IHDR checksum)")
    width, height = struct.unpack(">II", head[16:24])
    return width, height


def _rgba(img: Image.Image) -> np.ndarray:
    """The decoded image as an ``(h, w, 4)`` uint8 array."""
    if img.mode in ("I", "I;16", "I;16B", "I;16L"):
        # Pillow's convert() clips 16-bit values to 0..255 instead of scaling them.
        gray16 = np.asarray(img).astype(np.int64)
        gray = (np.clip(gray16, 0, 65535) >> 8).astype(np.uint8)
        alpha = np.full(gray.shape, 255, dtype=np.uint8)
        trns = img.info.get("transparency")
        if isinstance(trns, int):
            alpha[gray16 == trns] = 0
        return np.stack([gray, gray, gray, alpha], axis=-1)
    return np.asarray(img.convert("RGBA"), dtype=np.uint8)


def _decode(path: Path, tile_size: int) -> np.ndarray:
    source = str(path)
    head = _read_head(path, 33)
    if not head.startswith(PNG_SIGNATURE):
        raise _not_png(source, head)
    _check_size(source, *_header_size(source, head), tile_size)
    from PIL import Image  # Pillow only when a PNG is decoded (start-up, issue 13)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path, formats=["PNG"]) as img:
                if img.format != "PNG":
                    raise LevelError(f"{source}: not a PNG image")
                _check_size(source, *img.size, tile_size)  # Pillow agrees with the header
                img.load()
                rgba = _rgba(img)
    except LevelError:
        raise
    except FileNotFoundError:
        raise LevelError(f"{path}: no such file") from None
    except Image.UnidentifiedImageError:
        raise LevelError(f"{source}: truncated or corrupt PNG (Pillow cannot identify it)") from None
    except Image.DecompressionBombError:
        raise LevelError(f"{source}: image too large to decode safely") from None
    except MemoryError:
        raise LevelError(f"{source}: out of memory decoding the image") from None
    except Exception as exc:  # noqa: BLE001 - Pillow signals bad data with many types
        # OSError ("image file is truncated"), SyntaxError ("broken PNG file"),
        # ValueError, EOFError, zlib.error, struct.error...
        raise LevelError(f"{source}: truncated or corrupt PNG ({_one_line(exc)})") from None
    if not _has_iend(path):
        # Pillow accepts a file cut after the last pixel row; a missing IEND still means the
        # file was not written completely.
        raise LevelError(f"{source}: truncated PNG (no IEND chunk at the end)")
    return rgba


def _has_iend(path: Path) -> bool:
    try:
        with path.open("rb") as f:
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - len(_IEND_CHUNK)))
            if f.read() == _IEND_CHUNK:
                return True
            f.seek(0)
            return _IEND_CHUNK in f.read()  # tolerate trailing bytes after IEND
    except OSError as exc:
        raise LevelError(f"{path}: cannot read ({exc.strerror or exc})") from None


def _tiles_of(mask: np.ndarray, tile_size: int) -> np.ndarray:
    """``(H, W)`` pixel mask -> ``(H/t, W/t)`` count of set pixels in each tile."""
    h, w = mask.shape
    t = tile_size
    return mask.reshape(h // t, t, w // t, t).sum(axis=(1, 3), dtype=np.int64)


def _marker_cell(
    source: str, name: str, rgb: tuple[int, int, int], hits: np.ndarray, tile_size: int
) -> Cell | None:
    ys, xs = np.nonzero(hits)
    if len(xs) == 0:
        return None
    if len(xs) > 1:
        cells = [f"({x}, {y})" for x, y in zip(xs[:3].tolist(), ys[:3].tolist(), strict=True)]
        more = f" and {len(xs) - 3} more" if len(xs) > 3 else ""
        unit = "pixels" if tile_size == 1 else f"{tile_size}x{tile_size} tiles"
        raise LevelError(
            f"{source}: two {name}s: {name} marker pixels {rgb} in {len(xs)} {unit}, at "
            f"{', '.join(cells)}{more}"
        )
    return int(xs[0]), int(ys[0])


# Tile classes in tie-break order: on equal pixel counts the first wins.
_TILE_PRIORITY = (Tile.SOLID, Tile.HAZARD, Tile.ONE_WAY, Tile.EMPTY)


def _pixel_classes(
    rgba: np.ndarray, legend: PngLegend
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-pixel tile class, and the spawn and goal marker pixel masks."""
    rgb = rgba[..., :3].astype(np.int32)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    opaque = rgba[..., 3] >= 128
    # Integer luma (x1000) so pixels at the threshold are not at the mercy of rounding.
    dark = 299 * r + 587 * g + 114 * b < 128_000
    classes = np.where(opaque & dark, np.uint8(Tile.SOLID), np.uint8(Tile.EMPTY))
    packed = (r << 16) | (g << 8) | b

    def exact(colour: RGB | None) -> np.ndarray:
        if colour is None:
            return np.zeros(opaque.shape, dtype=bool)
        return opaque & (packed == ((colour[0] << 16) | (colour[1] << 8) | colour[2]))

    for colour, tile in legend.tiles.items():
        classes[exact(colour)] = np.uint8(tile)
    spawn_px, goal_px = exact(legend.spawn), exact(legend.goal)
    classes[spawn_px | goal_px] = np.uint8(Tile.EMPTY)  # marker pixels are never solid
    return classes, spawn_px, goal_px


def _tile_classes(classes: np.ndarray, tile_size: int) -> np.ndarray:
    """Per-pixel classes -> per-tile class (the majority; ties by :data:`_TILE_PRIORITY`)."""
    if tile_size == 1:
        return classes
    counts = np.stack([_tiles_of(classes == np.uint8(t), tile_size) for t in _TILE_PRIORITY])
    best = np.argmax(counts, axis=0)  # argmax takes the first of equal counts
    return np.asarray([int(t) for t in _TILE_PRIORITY], dtype=np.uint8)[best]


def classify(
    rgba: np.ndarray,
    tile_size: int = 1,
    source: str = "<image>",
    legend: PngLegend = DEFAULT_PNG_LEGEND,
) -> Level:
    """Apply the module's rule to an ``(h, w, 4)`` uint8 RGBA array."""
    _check_tile_size(tile_size)
    h, w = rgba.shape[:2]
    _check_size(source, w, h, tile_size)
    classes, spawn_px, goal_px = _pixel_classes(rgba, legend)
    tiles = _tile_classes(classes, tile_size)
    spawn = goal = None
    if legend.spawn is not None:
        hits = _tiles_of(spawn_px, tile_size) > 0
        spawn = _marker_cell(source, "spawn", legend.spawn, hits, tile_size)
    if legend.goal is not None:
        hits = _tiles_of(goal_px, tile_size) > 0
        goal = _marker_cell(source, "goal", legend.goal, hits, tile_size)
    for name, cell in (("spawn", spawn), ("goal", goal)):
        if cell is None:
            continue
        tile = Tile(int(tiles[cell[1], cell[0]]))
        if tile == Tile.SOLID:
            why = "most of its pixels are solid" if legend.tiles else "at least half its pixels are dark"
            raise LevelError(
                f"{source}: {name} inside a solid: tile ({cell[0]}, {cell[1]}) has its "
                f"{name} marker but {why}"
            )
        if tile != Tile.EMPTY:
            what = tile.name.lower().replace("_", "-")
            raise LevelError(
                f"{source}: {name} inside a {what} tile: tile ({cell[0]}, {cell[1]}) has its "
                f"{name} marker but most of its pixels are {what}"
            )
    if spawn is not None and spawn == goal:
        raise LevelError(f"{source}: spawn and goal markers in the same tile {spawn}")
    return Level(tiles=tiles, source=source, spawn=spawn, goal=goal)


def load_png(
    path: str | Path, tile_size: int = 1, legend: PngLegend = DEFAULT_PNG_LEGEND
) -> Level:
    """Load a PNG level (see the module docstring for the rule)."""
    _check_tile_size(tile_size)
    path = Path(path)
    return classify(_decode(path, tile_size), tile_size, source=str(path), legend=legend)


def to_rgba(
    level: Level, tile_size: int = 1, legend: PngLegend = DEFAULT_PNG_LEGEND
) -> np.ndarray:
    """Inverse of :func:`classify`: each tile drawn in the first colour its class has in
    ``legend`` (solid black and empty white when it lists none), marker tiles filled with
    their colour. A one-way or hazard tile needs a colour in the legend."""
    _check_tile_size(tile_size)
    if level.spawn is not None and level.spawn == level.goal:
        raise ValueError("spawn and goal in the same cell cannot be drawn")
    colours: dict[int, RGB] = {int(Tile.SOLID): (0, 0, 0), int(Tile.EMPTY): (255, 255, 255)}
    firsts: dict[int, RGB] = {}
    for colour, tile in legend.tiles.items():
        firsts.setdefault(int(tile), colour)
    colours.update(firsts)
    img = np.full((level.height, level.width, 4), 255, dtype=np.uint8)
    for tile in np.unique(level.tiles).tolist():
        if tile not in colours:
            name = Tile(tile).name.lower().replace("_", "-")
            raise ValueError(f"the legend has no colour for {name} tiles")
        img[level.tiles == tile, :3] = colours[tile]
    markers = ((level.spawn, legend.spawn, "spawn"), (level.goal, legend.goal, "goal"))
    for cell, rgb, name in markers:
        if cell is not None:
            if rgb is None:
                raise ValueError(f"the legend has no {name} colour")
            img[cell[1], cell[0], :3] = rgb
    if tile_size > 1:
        img = np.repeat(np.repeat(img, tile_size, axis=0), tile_size, axis=1)
    return img


def save_png(
    level: Level, path: str | Path, tile_size: int = 1, legend: PngLegend = DEFAULT_PNG_LEGEND
) -> None:
    """Write ``level`` as a PNG that :func:`load_png` reads back to the same level (with the
    same ``legend``)."""
    path = Path(path)
    rgb = to_rgba(level, tile_size, legend)[..., :3]
    from PIL import Image

    try:
        Image.fromarray(np.ascontiguousarray(rgb)).save(path, format="PNG")
    except OSError as exc:
        raise LevelError(f"{path}: cannot write ({exc.strerror or _one_line(exc)})") from None
