"""The records of a repair: tile edits, suggestions and the outcome of one finding's search.

All are frozen dataclasses, so reporters can hold them and tests can compare them. ``from_``
and ``to`` are what a person sees: the level's own characters for a text level (the
character in the file, and the legend's first character for the new tile class), the tile
class names (``solid``, ``empty``, ``one-way``, ``hazard``) otherwise. ``tile`` is the new
tile class itself, so applying an edit never depends on how it is named.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..levels.model import Cell, Level, Tile

CLASS_NAMES = {Tile.EMPTY: "empty", Tile.SOLID: "solid", Tile.ONE_WAY: "one-way", Tile.HAZARD: "hazard"}


@dataclass(frozen=True, order=True)
class TileEdit:
    """Set the tile at file cell ``(x, y)`` (y down) from ``from_`` to ``to``."""

    x: int
    y: int
    from_: str
    to: str
    tile: Tile  # the new tile class

    @property
    def cell(self) -> Cell:
        return (self.x, self.y)

    def describe(self) -> str:
        """``3,7 '.' -> '#'``"""
        return f"{self.x},{self.y} {self.from_!r} -> {self.to!r}"

    def to_json(self) -> dict:
        return {"x": self.x, "y": self.y, "from": self.from_, "to": self.to}


@dataclass(frozen=True)
class Suggestion:
    """A set of tile edits that, applied together, removes a finding and adds none.

    * ``fixes``: the rule ids of the findings that disappear (the one asked about first);
    * ``cost``: the number of tiles edited (suggestions are ranked by it first);
    * ``reach_change``: ground cells outside the fixed findings whose reachability (or
      soft-lock verdict) changes, the second ranking key: less is a more local fix;
    * ``verified``: the route the edits open was replayed in the frame-stepped simulator
      and executed; ``route`` is that route in file cells (start to target).
    """

    edits: tuple[TileEdit, ...]
    fixes: tuple[str, ...]
    cost: int
    verified: bool
    reach_change: int = 0
    route: tuple[Cell, ...] = ()
    kind: str = ""  # how the candidate was made: step, remove, one-way, lower, ...
    # Text levels: each edited row as it reads with the edits applied, (row, text), so a
    # reporter can show the suggested change as lines of the file.
    rows: tuple[tuple[int, str], ...] = ()
    # Levels with no text to replace (PNG): the whole file with the edits applied, and the
    # length of the file it replaces, so SARIF can carry the fix as a byte replacement of
    # the whole artifact (reporting/sarif_format.py). None when not made (other formats,
    # or a file over the size the pipeline embeds).
    file_change: tuple[int, bytes] | None = field(default=None, repr=False)

    def describe(self) -> str:
        return ", ".join(e.describe() for e in self.edits)

    def to_json(self) -> dict:
        return {
            "edits": [e.to_json() for e in self.edits],
            "fixes": list(self.fixes),
            "cost": self.cost,
            "verified": self.verified,
            "reach_change": self.reach_change,
            "kind": self.kind,
            "route": [list(c) for c in self.route],
        }


@dataclass(frozen=True)
class RepairResult:
    """The search for one finding: up to ``Budget.suggestions`` ranked suggestions, or none
    and ``message`` saying how far the search went ("no edit of <= 3 tiles found ...")."""

    rule: str
    cell: Cell
    suggestions: tuple[Suggestion, ...]
    screened: int  # candidates tried with the local search
    rechecked: int  # candidates re-checked whole with the fast engine
    max_edits: int
    exhausted: bool  # every candidate up to max_edits was tried (no budget cut the search)
    elapsed_ms: float = 0.0
    in_characters: bool = False  # edits are named in the text level's own characters

    @property
    def message(self) -> str:
        if self.suggestions:
            return f"{len(self.suggestions)} suggestion(s)"
        within = "" if self.exhausted else f" within the search budget ({self.screened} candidates tried)"
        return f"no edit of <= {self.max_edits} tiles found{within}"


def apply_edits(level: Level, edits: Iterable[TileEdit]) -> Level:
    """A copy of ``level`` with ``edits`` applied (markers and source kept)."""
    tiles = np.array(level.tiles, copy=True)
    for e in edits:
        tiles[e.y, e.x] = int(e.tile)
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal, warnings=level.warnings)


class ClassNames:
    """Edits named by tile class (PNG, Tiled and generated levels)."""

    def current(self, level: Level, cell: Cell) -> str:
        return CLASS_NAMES[Tile(int(level.tiles[cell[1], cell[0]]))]

    def new(self, tile: Tile) -> str:
        return CLASS_NAMES[Tile(tile)]


class WritableNames(ClassNames):
    """Class names, for a level whose writer (``paastar fix``) writes only some classes:
    ``can_write`` keeps the repair search to those."""

    def __init__(self, can_write) -> None:
        self._can_write = can_write

    def can_write(self, tile: Tile) -> bool:
        return bool(self._can_write(tile))


class TextNames:
    """Edits named in a text level's own characters: ``from_`` is the character in the
    file, ``to`` the legend's first character for the new class (what ``to_text`` writes).
    A cell past the end of a short (padded) row has no character: ``from_`` is ``""``."""

    def __init__(self, text: str, tiles: Mapping[str, Tile]) -> None:
        self.lines = text.splitlines()
        self.chars: dict[int, str] = {}
        for ch, tile in tiles.items():
            self.chars.setdefault(int(tile), ch)

    def current(self, level: Level, cell: Cell) -> str:
        x, y = cell
        line = self.lines[y] if y < len(self.lines) else ""
        return line[x] if x < len(line) else ""

    def new(self, tile: Tile) -> str:
        try:
            return self.chars[int(tile)]
        except KeyError:
            raise KeyError(f"the legend has no character for {CLASS_NAMES[Tile(tile)]} tiles") from None

    def can_write(self, tile: Tile) -> bool:
        return int(tile) in self.chars

    def rows(self, edits: Iterable[TileEdit]) -> tuple[tuple[int, str], ...]:
        """The edited rows with the edits applied (a short row padded with the legend's
        empty character up to an edited column)."""
        pad = self.chars.get(int(Tile.EMPTY), ".")
        by_row: dict[int, list[str]] = {}
        for e in edits:
            line = by_row.setdefault(e.y, list(self.lines[e.y] if e.y < len(self.lines) else ""))
            if len(line) <= e.x:
                line.extend(pad * (e.x + 1 - len(line)))
            line[e.x] = e.to
        return tuple((y, "".join(chars)) for y, chars in sorted(by_row.items()))
