"""Candidate edits, generated from the explanation of a finding first and then widened.

A *focus* is the place a finding points at: the failing jump (take-off, landing, the cell
the rejected move led to) of the closest-looking route, or, when no route exists even
ignoring physics, the reachable cell closest to the target and the target itself. Single
edits are scored by how directly they answer the focus (lower is tried first):

* ``step`` — an empty cell made solid (or one-way) so the agent can stand on it between
  take-off and landing: a step of the missing height near the take-off, a floating block,
  or a tile that extends the landing's edge toward the take-off (narrows a gap). Steps whose
  two jumps both stay within the jump height come first.
* ``remove`` — a solid block (or a hazard) near the rejected move made empty: a ceiling the
  jump bonks on, a wall it clips.
* ``one-way`` — a solid block turned one-way: the jump passes up through it and lands on it.
* ``lower`` — the landing platform's supporting run moved down (or toward the take-off)
  by whole rows: two edits per tile moved, so only short runs fit a budget.

Widening (:func:`combine`) builds edits of two and three tiles: stacks (a step two tiles
high), pairs of the best single edits, and the children of *near misses* — an edit that
opened the route but made a new finding gets one more edit aimed at that new finding.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from ..levels.model import Cell, Level, Tile


@dataclass(frozen=True)
class Focus:
    """Where to look: ``take_off`` and ``landing`` of the failing jump (file cells),
    ``at`` the cell its rejected move led to; ``enclosed`` when there is no route at all."""

    take_off: Cell
    landing: Cell
    at: Cell
    enclosed: bool = False
    # The finding's target and the reachable cell nearest it: walls on the straight line
    # between them are the first blocks to remove (a wall between a floor and the platform
    # behind it is answered by opening it, not by climbing over it).
    target: Cell | None = None
    start: Cell | None = None


# An edit before it is named: (x, y, new tile class).
Change = tuple[int, int, Tile]


@dataclass(frozen=True)
class Candidate:
    changes: tuple[Change, ...]  # sorted, one per cell
    kind: str
    score: float

    @property
    def size(self) -> int:
        return len(self.changes)

    @property
    def key(self) -> frozenset[Change]:
        return frozenset(self.changes)


def make(changes: Iterable[Change], kind: str, score: float) -> Candidate | None:
    """A candidate with one change per cell, or None when two changes hit one cell."""
    ch = tuple(sorted(set(changes)))
    if len({(x, y) for x, y, _ in ch}) != len(ch):
        return None
    return Candidate(ch, kind, score)


def _dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def single_edits(
    level: Level,
    focus: Focus,
    jump_height: float,
    agent: tuple[int, int],
    protected: set[Cell],
    margin: int = 3,
) -> list[Candidate]:
    """Every one-tile edit in a box around the focus, best first."""
    tiles = level.tiles
    h, w = tiles.shape
    aw, ah = agent
    (tx, ty), (lx, ly), at = focus.take_off, focus.landing, focus.at
    x0 = max(0, min(tx, lx) - margin - aw)
    x1 = min(w - 1, max(tx, lx) + margin + aw)
    y0 = max(0, min(ty, ly) - ah - 1)
    y1 = min(h - 1, max(ty, ly) + 1)
    if focus.enclosed:  # no route at all: open walls between the two, anywhere around
        y0 = max(0, min(ty, ly) - ah - margin)
        y1 = min(h - 1, max(ty, ly) + margin)
    out: list[Candidate] = []
    mid = ((tx + lx) / 2, (ty + ly) / 2)
    for y in range(y0, y1 + 1):
        for x in range(x0, x1 + 1):
            if (x, y) in protected:
                continue
            t = int(tiles[y, x])
            if t == Tile.EMPTY:
                # The agent would stand with its feet at row y - 1 on top of this block.
                stand = y - 1
                rise_in, rise_out = ty - stand, stand - ly
                fits = rise_in <= jump_height and rise_out <= jump_height
                # A rise of the whole jump height is at the edge of what the arc clears
                # (the body, the discretisation): a step both of whose jumps keep a cell
                # to spare comes first.
                spare = rise_in <= jump_height - 1 and rise_out <= jump_height - 1
                # A step must leave room for the body above it.
                if stand - ah + 1 < 0:
                    continue
                score = min(_dist((x, y), (tx, ty + 1)), _dist((x, y), (lx, ly + 1))) + (0.0 if spare else 2.0 if fits else 6.0)
                if focus.enclosed:
                    score += 4.0  # with no route at all, opening one comes first
                out.append(Candidate(((x, y, Tile.SOLID),), "step", score))
                # The same step as a one-way tile: tried after the solid steps near it (it
                # only helps where a solid step would block the way up).
                out.append(Candidate(((x, y, Tile.ONE_WAY),), "step", score + 1.5))
            elif t == Tile.SOLID:
                if y == h - 1 and not focus.enclosed:
                    continue  # the bottom row is the floor of everything; opening it is a pit
                score = 2.0 + min(_dist((x, y), at), _dist((x, y), mid))
                out.append(Candidate(((x, y, Tile.EMPTY),), "remove", score))
                out.append(Candidate(((x, y, Tile.ONE_WAY),), "one-way", score + 0.5))
            elif t == Tile.HAZARD:
                out.append(Candidate(((x, y, Tile.EMPTY),), "remove", 1.0 + _dist((x, y), at)))
            elif t == Tile.ONE_WAY:
                out.append(Candidate(((x, y, Tile.SOLID),), "step", 3.0 + _dist((x, y), at)))
    if focus.target is not None and focus.start is not None:
        out.extend(_walls_between(level, focus.start, focus.target, agent, protected))
    out.sort(key=lambda c: (c.score, c.changes))
    # One edit per cell and tile class: the line-of-sight removals may repeat a removal.
    unique: dict = {}
    for c in out:
        unique.setdefault(c.changes, c)
    return list(unique.values())


def _walls_between(level: Level, a: Cell, b: Cell, agent: tuple[int, int], protected: set[Cell]) -> list[Candidate]:
    """Removals of the solid cells the agent's body meets on the straight line from ``a``
    to ``b`` (scored just after the best steps)."""
    tiles = level.tiles
    h, w = tiles.shape
    aw, ah = agent
    n = max(abs(b[0] - a[0]), abs(b[1] - a[1]), 1)
    out: list[Candidate] = []
    seen: set[Cell] = set()
    for i in range(n + 1):
        x = round(a[0] + (b[0] - a[0]) * i / n)
        y = round(a[1] + (b[1] - a[1]) * i / n)
        for dx in range(aw):
            for dy in range(ah):
                c = (x + dx, y - dy)
                if c in seen or c in protected or not (0 <= c[0] < w and 0 <= c[1] < h):
                    continue
                seen.add(c)
                if tiles[c[1], c[0]] == Tile.SOLID:
                    out.append(Candidate(((c[0], c[1], Tile.EMPTY),), "remove", 1.2 + 0.05 * len(out)))
    return out


def lower_landing(level: Level, platform_y: int, x0: int, x1: int, focus: Focus, protected: set[Cell], max_edits: int) -> list[Candidate]:
    """Move the run of tiles that holds up the landing platform (row ``platform_y + 1``,
    columns ``x0..x1``) down by 1..3 rows or one column toward the take-off, when the move
    costs at most ``max_edits`` tiles and lands on empty cells."""
    tiles = level.tiles
    h, w = tiles.shape
    sy = platform_y + 1
    if sy >= h:
        return []
    run = [(x, int(tiles[sy, x])) for x in range(x0, x1 + 1) if tiles[sy, x] in (Tile.SOLID, Tile.ONE_WAY)]
    if not run:
        return []
    out: list[Candidate] = []
    moves = [(0, k) for k in (1, 2, 3)]
    toward = -1 if focus.take_off[0] < x0 else 1 if focus.take_off[0] > x1 else 0
    if toward:
        moves.insert(0, (toward, 0))
    for dx, dy in moves:
        old = {(x, sy) for x, _ in run}
        new = {(x + dx, sy + dy): t for x, t in run}
        if any(not (0 <= nx < w and 0 <= ny < h) for nx, ny in new):
            continue
        if any((nx, ny) not in old and tiles[ny, nx] != Tile.EMPTY for nx, ny in new):
            continue
        changes = [(x, y, Tile.EMPTY) for x, y in old - set(new)]
        changes += [(x, y, Tile(t)) for (x, y), t in new.items() if (x, y) not in old]
        if not changes or len(changes) > max_edits or any((x, y) in protected for x, y, _ in changes):
            continue
        c = make(changes, "lower" if dy else "move", 1.0 + dy)
        if c is not None:
            out.append(c)
    return out


def combine(singles: list[Candidate], level: Level, size: int, top: int = 10) -> list[Candidate]:
    """Edits of ``size`` tiles from the best single edits: stacks of steps (one tile above
    another: a taller step) first, then pairs of the ``top`` best singles."""
    tiles = level.tiles
    out: list[Candidate] = []
    seen: set[frozenset[Change]] = set()

    def add(c: Candidate | None) -> None:
        if c is not None and c.size == size and c.key not in seen:
            seen.add(c.key)
            out.append(c)

    steps = [c for c in singles if c.kind == "step" and c.changes[0][2] == Tile.SOLID]
    for c in steps[: top * 2]:
        x, y, t = c.changes[0]
        stack = [(x, y - k, t) for k in range(size)]
        if all(0 <= yy and tiles[yy, x] == Tile.EMPTY for _, yy, _ in stack):
            add(make(stack, "step", c.score + 0.5 * size))
    if size == 2:
        best = singles[:top]
        for i, a in enumerate(best):
            for b in best[i + 1 :]:
                add(make(a.changes + b.changes, f"{a.kind}+{b.kind}", a.score + b.score))
    out.sort(key=lambda c: (c.score, c.changes))
    return out


def extend(base: Candidate, singles: Iterable[Candidate], limit: int = 12) -> list[Candidate]:
    """``base`` plus one more edit from ``singles`` (a near miss and the edits aimed at
    the finding it made)."""
    out = []
    for s in singles:
        c = make(base.changes + s.changes, f"{base.kind}+{s.kind}", base.score + s.score)
        if c is not None and c.size == base.size + 1:
            out.append(c)
        if len(out) >= limit:
            break
    return out


def staircase(level: Level, focus: Focus, jump_height: float, agent: tuple[int, int], protected: set[Cell], size: int) -> list[Candidate]:
    """``size`` floating blocks that split a climb too high for one jump into ``size + 1``
    equal rises, laid out diagonally from the take-off (toward or away from the landing) or
    zig-zagging beside it. Only climbs: a drop or a gap is answered by single edits."""
    tiles = level.tiles
    h, w = tiles.shape
    (tx, ty), (lx, ly) = focus.take_off, focus.landing
    climb = ty - ly
    if climb <= 0 or climb / (size + 1) >= jump_height:
        return []
    side = 1 if lx >= tx else -1
    out: list[Candidate] = []
    stands = [round(ty - climb * i / (size + 1)) for i in range(1, size + 1)]
    layouts = {
        "toward": [tx + side * i for i in range(1, size + 1)],
        "away": [tx - side * i for i in range(1, size + 1)],
        "zig-zag": [tx + (-side if i % 2 else side) for i in range(1, size + 1)],
        "zig-zag wide": [tx + 2 * (-side if i % 2 else side) for i in range(1, size + 1)],
    }
    for n, (_name, xs) in enumerate(layouts.items()):
        cells = [(x, s + 1) for x, s in zip(xs, stands, strict=False)]
        if any(not (0 <= x < w and 0 <= y < h) or tiles[y, x] != Tile.EMPTY or (x, y) in protected for x, y in cells):
            continue
        c = make([(x, y, Tile.SOLID) for x, y in cells], "staircase", 0.5 + n)
        if c is not None and c.size == size:
            out.append(c)
    return out
