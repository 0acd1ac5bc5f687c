"""Text levels: one character per cell, rows top to bottom.

Default legend: ``#`` and ``X`` solid; ``.``, ``-`` and space empty; ``=`` one-way platform
(solid from above only); ``^`` hazard (must never be touched); ``|`` ladder; ``S`` spawn and ``G`` goal
(both empty cells that also mark a position). Ragged rows are padded with empty cells
and a warning; an unknown character is an error naming the file, line and column.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import LevelError, located
from .model import Cell, Level, Tile

# A level larger than this many cells is refused before any array is built: 16 million
# cells is far beyond any hand-made level (SMB 1-1 is 14 x 202) and keeps memory bounded.
MAX_CELLS = 16_000_000


@dataclass(frozen=True)
class TextLegend:
    """Character -> tile class, and the spawn and goal marker characters."""

    tiles: Mapping[str, Tile] = field(
        default_factory=lambda: {
            "#": Tile.SOLID,
            "X": Tile.SOLID,
            ".": Tile.EMPTY,
            "-": Tile.EMPTY,
            " ": Tile.EMPTY,
            "=": Tile.ONE_WAY,
            "^": Tile.HAZARD,
            "|": Tile.LADDER,
        }
    )
    spawn: str = "S"
    goal: str = "G"

    def describe(self) -> str:
        """The legend in one line, grouped by tile class.

        >>> DEFAULT_LEGEND.describe()
        '# X solid, . - space empty, = one-way, ^ hazard, | ladder, S spawn, G goal'
        """
        groups: dict[Tile, list[str]] = {}
        for c, tile in self.tiles.items():
            groups.setdefault(Tile(tile), []).append(repr(c)[1:-1] if c != " " else "space")
        parts = [f"{' '.join(chars)} {_CLASS_NAMES[tile]}" for tile, chars in groups.items()]
        return ", ".join([*parts, f"{self.spawn} spawn", f"{self.goal} goal"])


_CLASS_NAMES = {
    Tile.EMPTY: "empty",
    Tile.SOLID: "solid",
    Tile.ONE_WAY: "one-way",
    Tile.HAZARD: "hazard",
    Tile.LADDER: "ladder",
    Tile.SPRING: "spring",
}


DEFAULT_LEGEND = TextLegend()


def parse_text(text: str, source: str = "<string>", legend: TextLegend = DEFAULT_LEGEND) -> Level:
    """Parse a level from its text. Trailing blank lines are ignored; blank lines inside the
    level are rows of empty cells."""
    lines = text.splitlines()
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines:
        raise LevelError(f"{source}: empty level (no rows)")
    width = max(len(line) for line in lines)
    if width == 0:
        raise LevelError(f"{source}: empty level (no columns)")
    if width * len(lines) > MAX_CELLS:
        raise LevelError(
            f"{source}: level is {width} x {len(lines)} cells; paastar reads at most "
            f"{MAX_CELLS:,} cells"
        )
    tiles = np.zeros((len(lines), width), dtype=np.uint8)
    marks: dict[str, tuple[Cell, int, int]] = {}
    warnings: list[str] = []
    for row, line in enumerate(lines):
        for col, ch in enumerate(line):
            if ch in (legend.spawn, legend.goal):
                name = "spawn" if ch == legend.spawn else "goal"
                if name in marks:
                    _, l0, c0 = marks[name]
                    raise LevelError(
                        f"{located(source, row + 1, col + 1)}: second {name} {ch!r} "
                        f"(the first is at {l0}:{c0})"
                    )
                marks[name] = ((col, row), row + 1, col + 1)
                continue  # a marker is an empty cell
            tile = legend.tiles.get(ch)
            if tile is None:
                raise LevelError(
                    f"{located(source, row + 1, col + 1)}: unknown character {ch!r} "
                    f"(legend has {legend.describe()})"
                )
            tiles[row, col] = tile
        if len(line) < width:
            warnings.append(
                f"{located(source, row + 1, len(line) + 1)}: row is {len(line)} cells wide, "
                f"padded with {width - len(line)} empty cells to {width}"
            )
    return Level(
        tiles=tiles,
        source=source,
        spawn=marks["spawn"][0] if "spawn" in marks else None,
        goal=marks["goal"][0] if "goal" in marks else None,
        warnings=tuple(warnings),
    )


def load_text(path: str | Path, legend: TextLegend = DEFAULT_LEGEND) -> Level:
    """Read a text level (one character per cell, read through ``legend``); bad input raises
    :class:`LevelError` with the file and line."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise LevelError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LevelError(f"{path}: is a directory, not a level file") from None
    except OSError as exc:
        raise LevelError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise LevelError(f"{located(str(path), line, col)}: not UTF-8 text") from None
    return parse_text(text, source=str(path), legend=legend)


def to_text(level: Level, legend: TextLegend = DEFAULT_LEGEND) -> str:
    """Inverse of :func:`parse_text` (first character of each class in the legend)."""
    by_tile: dict[int, str] = {}
    for ch, tile in legend.tiles.items():
        by_tile.setdefault(int(tile), ch)
    rows = [[by_tile[int(t)] for t in row] for row in level.tiles]
    if level.spawn is not None:
        rows[level.spawn[1]][level.spawn[0]] = legend.spawn
    if level.goal is not None:
        rows[level.goal[1]][level.goal[0]] = legend.goal
    return "\n".join("".join(r) for r in rows) + "\n"
