"""Goals and spawns: where a level starts and what counts as finishing it.

A real game rarely ends at one cell: Mario wins by passing the flag's column at any height
(the Mario AI Framework's rule), VGLC's Super Mario Bros. levels end at the right edge, Kid
Icarus climbs out of the top. So a *goal* is a **region**, a union of cell rectangles, and
a *spawn* is one cell. Both are written as small specs:

Goal and spawn items
--------------------

==========================  ================================================================
``X,Y``                     one cell (both)
``C`` (one character)       the cell of marker ``C`` in the level (both), e.g. ``G``, ``M``
``column:X`` / ``row:Y``    every cell of a column / row, at any height (goal); ``X`` or ``Y``
                            may be a marker character: ``column:F`` is the column of ``F``
``edge:SIDE``               the outermost column or row on ``left``, ``right``, ``top``,
                            ``bottom`` (goal)
``rect:X0,Y0,X1,Y1``        the cells of a rectangle, corners included, clipped to the level
                            (goal)
``leftmost`` ``rightmost``  a placement among the agent's ground positions (both; see
``bottom`` ``top``          :mod:`paastar_cli.presets`)
``columnN-floor``           the Mario AI Framework's start rule in column ``N``: from the
                            bottom up, past the first run of solid cells, the first free
                            cell; the top row (falling in) when the column has no solid cell
``spawn``                   the spawn cell itself (goal only): the pre-0.x rule "a place is a
                            soft-lock when the agent can never come back to where it started"
``none``                    nothing (both)
==========================  ================================================================

Negative numbers count from the far side, as Python's indices do: ``column:-1`` is the last
column, ``-1,-1`` the bottom-right cell.

Combining items
---------------

* ``A else B``: ``A`` if it applies to the level, else ``B`` (a marker applies when the
  level has it; everything else always applies). ``spawn = ["M", "column0-floor"]`` means
  the same: a spawn is one cell, so a list of spawns can only be alternatives.
* ``A; B`` or a list ``[A, B]`` (goal): the union, reaching either finishes the level. Each
  member may have its own ``else``: ``goal = ["column:F else column:-1"]`` is the Mario AI
  Framework's exit.

Reaching a region
-----------------

A region is reached when the agent's position (the bottom-left cell of its body) is in it,
standing or in mid-air. A single cell keeps the paper's meaning: with ``--factor N`` it is
reached at the fine cell where an agent standing in it has its feet (its bottom-left fine
cell, :mod:`paastar_cli.search.problem`); a region is reached at any of its fine cells, so a
jump that crosses ``column:X`` high up counts.

This module only parses specs and resolves them against a level's shape, markers and ground;
the engines read :meth:`Region.fine_mask`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .errors import PaastarError
from .levels.model import Cell

ROLES = ("goal", "spawn")
EDGES = ("left", "right", "top", "bottom")
PLACEMENTS = ("leftmost", "rightmost", "bottom", "top")
NONE = "none"
SPAWN = "spawn"

_INT = r"-?\d+"
_CELL_RE = re.compile(rf"^\s*({_INT})\s*,\s*({_INT})\s*$")
_FLOOR_RE = re.compile(rf"^column({_INT})-floor$")
_RECT_RE = re.compile(rf"^\s*({_INT})\s*,\s*({_INT})\s*,\s*({_INT})\s*,\s*({_INT})\s*$")


class GoalError(PaastarError):
    """A goal or spawn spec that does not parse, or does not fit the level."""


class Rect(NamedTuple):
    """Cells ``x0..x1`` x ``y0..y1``, both corners included, in file cells."""

    x0: int
    y0: int
    x1: int
    y1: int

    def contains(self, cell: Cell) -> bool:
        """Whether ``cell`` lies inside the rectangle (corners included)."""
        return self.x0 <= cell[0] <= self.x1 and self.y0 <= cell[1] <= self.y1

    def distance(self, x: float, y: float) -> float:
        """Euclidean distance from ``(x, y)`` to the nearest cell of the rectangle.

        >>> Rect(2, 0, 2, 9).distance(5, 3), Rect(0, 0, 3, 3).distance(1, 1)
        (3.0, 0.0)
        """
        dx = max(self.x0 - x, 0.0, x - self.x1)
        dy = max(self.y0 - y, 0.0, y - self.y1)
        return math.hypot(dx, dy)

    @property
    def size(self) -> int:
        """How many cells the rectangle holds."""
        return (self.x1 - self.x0 + 1) * (self.y1 - self.y0 + 1)


@dataclass(frozen=True)
class Part:
    """One resolved item of a goal: a rectangle, and whether it is a single *point* cell
    (a cell, marker or placement: reached at its standing position only)."""

    rect: Rect
    point: bool
    label: str


@dataclass(frozen=True)
class Region:
    """A resolved goal: the union of its parts, in file cells of a ``width`` x ``height``
    level.

    >>> r = Region.of(Part(Rect(9, 0, 9, 4), False, "column:9"), width=10, height=5)
    >>> r.label, r.contains((9, 3)), r.contains((8, 3)), r.cell
    ('column:9', True, False, None)
    >>> Region.of(Part(Rect(3, 4, 3, 4), True, "3,4"), width=10, height=5).cell
    (3, 4)
    """

    parts: tuple[Part, ...]
    width: int
    height: int

    @classmethod
    def of(cls, *parts: Part, width: int, height: int) -> Region:
        """The region made of ``parts`` on a level of ``width`` x ``height`` cells."""
        return cls(tuple(parts), width, height)

    @property
    def label(self) -> str:
        """The region as a user would write it (``column:200; edge:top``)."""
        return "; ".join(p.label for p in self.parts)

    @property
    def cell(self) -> Cell | None:
        """The cell, when the region is one point cell (the paper's goal), else ``None``."""
        if len(self.parts) == 1 and self.parts[0].point:
            r = self.parts[0].rect
            return (r.x0, r.y0)
        return None

    @property
    def is_point(self) -> bool:
        """Whether the region is a single cell."""
        return self.cell is not None

    def contains(self, cell: Cell) -> bool:
        """Whether ``cell`` lies in any part of the region."""
        return any(p.rect.contains(cell) for p in self.parts)

    def mask(self) -> np.ndarray:
        """Boolean ``[y, x]`` grid of the file cells in the region."""
        out = np.zeros((self.height, self.width), dtype=bool)
        for p in self.parts:
            r = p.rect
            out[r.y0 : r.y1 + 1, r.x0 : r.x1 + 1] = True
        return out

    def cells(self) -> list[Cell]:
        """Every cell of the region, ``(x, y)``, row by row."""
        ys, xs = np.nonzero(self.mask())
        return [(int(x), int(y)) for y, x in zip(ys.tolist(), xs.tolist(), strict=False)]

    def fine_mask(self, factor: int = 1) -> np.ndarray:
        """The region on the search grid of ``--factor`` ``factor``: a point part is its
        bottom-left fine cell (where an agent standing in it has its feet), a region part is
        every fine cell inside it.

        >>> Region.of(Part(Rect(1, 0, 1, 0), True, "1,0"), width=2, height=1).fine_mask(2).astype(int)
        array([[0, 0, 0, 0],
               [0, 0, 1, 0]])
        >>> Region.of(Part(Rect(1, 0, 1, 0), False, "column:1"), width=2, height=1).fine_mask(2).astype(int)
        array([[0, 0, 1, 1],
               [0, 0, 1, 1]])
        """
        n = factor
        out = np.zeros((self.height * n, self.width * n), dtype=bool)
        for p in self.parts:
            r = p.rect
            if p.point:
                out[r.y0 * n + n - 1, r.x0 * n] = True
            else:
                out[r.y0 * n : (r.y1 + 1) * n, r.x0 * n : (r.x1 + 1) * n] = True
        return out

    def distance(self, x: float, y: float) -> float:
        """Distance from a file cell to the nearest cell of the region (a heuristic's bound)."""
        return min(p.rect.distance(x, y) for p in self.parts)

    def fine_rects(self, factor: int = 1) -> tuple[Rect, ...]:
        """The region on the search grid as rectangles of fine cells (see :meth:`fine_mask`).

        >>> Region.of(Part(Rect(1, 0, 1, 0), False, "column:1"), width=2, height=1).fine_rects(2)
        (Rect(x0=2, y0=0, x1=3, y1=1),)
        """
        n = factor
        out = []
        for p in self.parts:
            r = p.rect
            if p.point:
                out.append(Rect(r.x0 * n, r.y0 * n + n - 1, r.x0 * n, r.y0 * n + n - 1))
            else:
                out.append(Rect(r.x0 * n, r.y0 * n, (r.x1 + 1) * n - 1, (r.y1 + 1) * n - 1))
        return tuple(out)

    def goal_test(self, factor: int = 1):
        """``(is_goal, heuristic)`` over search nodes (fine ``(x, y, ...)`` tuples) for A*:
        membership in :meth:`fine_rects`, and the Euclidean distance to the nearest of them,
        which no path of unit and diagonal steps undercuts (admissible).

        >>> is_goal, h = Region.of(Part(Rect(4, 0, 4, 2), False, "column:4"), width=5, height=3).goal_test()
        >>> is_goal((4, 1)), is_goal((3, 1)), h((1, 1))
        (True, False, 3.0)
        """
        rects = self.fine_rects(factor)
        if len(rects) == 1 and rects[0].size == 1:
            tx, ty = rects[0].x0, rects[0].y0
            hypot = math.hypot

            def is_point(node) -> bool:
                return node[0] == tx and node[1] == ty

            def h_point(node) -> float:
                return hypot(node[0] - tx, node[1] - ty)

            return is_point, h_point

        def is_goal(node) -> bool:
            x, y = node[0], node[1]
            return any(r.x0 <= x <= r.x1 and r.y0 <= y <= r.y1 for r in rects)

        def heuristic(node) -> float:
            return min(r.distance(node[0], node[1]) for r in rects)

        return is_goal, heuristic

    def anchor(self, near: Cell | None = None) -> Cell:
        """The cell a report points an editor at: the point cell, else the region's cell
        nearest ``near`` (its first cell without one).

        >>> Region.of(Part(Rect(9, 0, 9, 4), False, "column:9"), width=10, height=5).anchor((0, 3))
        (9, 3)
        """
        if self.cell is not None:
            return self.cell
        cells = self.cells()
        if near is None or not cells:
            return cells[0] if cells else (0, 0)
        return min(cells, key=lambda c: (math.hypot(c[0] - near[0], c[1] - near[1]), c[1], c[0]))

    def describe(self) -> str:
        """``goal 12,3``, ``goal column:200`` or ``goal region column:200; edge:top``."""
        return f"goal {self.label}"


# Specs ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Item:
    """One item of a spec, parsed but not yet placed on a level."""

    kind: str  # cell | marker | column | row | edge | rect | placement | floor | spawn | none
    args: tuple[int | str, ...]  # numbers (cells, columns, rows) and marker or side names
    text: str

    @property
    def marker(self) -> str | None:
        """The marker character the item refers to, if any."""
        if self.kind == "marker":
            return str(self.args[0])
        if self.kind in ("column", "row") and isinstance(self.args[0], str):
            return self.args[0]
        return None


@dataclass(frozen=True)
class Choice:
    """``A else B else ...``: the first alternative that applies to the level."""

    alternatives: tuple[Item, ...]

    @property
    def text(self) -> str:
        """The choice spelled as a spec: its alternatives joined by ``else``."""
        return " else ".join(i.text for i in self.alternatives)


@dataclass(frozen=True)
class Spec:
    """A parsed goal or spawn spec: the union of its choices (a spawn has one)."""

    role: str
    choices: tuple[Choice, ...]
    source: str = field(default="", compare=False)

    @property
    def text(self) -> str:
        """The whole spec spelled back, choices joined by ``;``."""
        return "; ".join(c.text for c in self.choices)

    @property
    def markers(self) -> tuple[str, ...]:
        """The marker characters the spec refers to, in order, each once.

        >>> parse_spec(["column:F else column:-1"], "goal").markers
        ('F',)
        >>> parse_spec(["M", "column0-floor"], "spawn").markers
        ('M',)
        """
        out: list[str] = []
        for c in self.choices:
            for i in c.alternatives:
                m = i.marker
                if m is not None and m not in out:
                    out.append(m)
        return tuple(out)

    @property
    def placements(self) -> bool:
        """Whether resolving may need the agent's ground positions (a placement)."""
        return any(i.kind == "placement" for c in self.choices for i in c.alternatives)

    @property
    def is_none(self) -> bool:
        """Whether the spec names nothing (every alternative is ``none``)."""
        return all(i.kind == "none" for c in self.choices for i in c.alternatives)


def _int_or_marker(text: str, item: str, role: str) -> int | str:
    text = text.strip()
    if re.fullmatch(_INT, text):
        return int(text)
    if len(text) == 1:
        return text
    raise GoalError(f"{role} {item!r}: expected a whole number or one marker character after ':'")


def parse_item(text: str, role: str = "goal") -> Item:
    """One item (see the module docstring).

    >>> parse_item("column:-1")
    Item(kind='column', args=(-1,), text='column:-1')
    >>> parse_item("12, 3").kind, parse_item("F").kind, parse_item("edge:top").args
    ('cell', 'marker', ('top',))
    >>> parse_item("column0-floor", "spawn")
    Item(kind='floor', args=(0,), text='column0-floor')
    >>> parse_item("edge:up")
    Traceback (most recent call last):
    ...
    paastar_cli.goals.GoalError: goal 'edge:up': the side must be one of left, right, top, bottom
    """
    raw = text
    text = text.strip()
    if not text:
        raise GoalError(f"{role}: an empty item (write 'none' for no {role})")
    if len(text) == 1:
        return Item("marker", (text,), text)
    if text == NONE:
        return Item("none", (), text)
    if text == SPAWN:
        if role != "goal":
            raise GoalError("spawn 'spawn': a spawn cannot be itself; give a cell, marker or placement")
        return Item("spawn", (), text)
    if text in PLACEMENTS:
        return Item("placement", (text,), text)
    m = _FLOOR_RE.match(text)
    if m:
        return Item("floor", (int(m.group(1)),), text)
    m = _CELL_RE.match(text)
    if m:
        return Item("cell", (int(m.group(1)), int(m.group(2))), f"{int(m.group(1))},{int(m.group(2))}")
    kind, sep, rest = text.partition(":")
    kind = kind.strip()
    if not sep:
        raise GoalError(
            f"{role} {raw!r}: not a cell X,Y, a marker character, a placement "
            f"({', '.join(PLACEMENTS)}, columnN-floor)"
            + (", column:X, row:Y, edge:SIDE or rect:X0,Y0,X1,Y1" if role == "goal" else "")
        )
    if role != "goal" and kind in ("column", "row", "edge", "rect"):
        raise GoalError(f"spawn {raw!r}: a spawn is one cell, not a region ({kind}:...)")
    if kind in ("column", "row"):
        return Item(kind, (_int_or_marker(rest, raw, role),), f"{kind}:{rest.strip()}")
    if kind == "edge":
        side = rest.strip()
        if side not in EDGES:
            raise GoalError(f"{role} {raw!r}: the side must be one of {', '.join(EDGES)}")
        return Item("edge", (side,), f"edge:{side}")
    if kind == "rect":
        m = _RECT_RE.match(rest)
        if not m:
            raise GoalError(f"{role} {raw!r}: a rectangle is rect:X0,Y0,X1,Y1 (corners, whole cells)")
        vals = tuple(int(g) for g in m.groups())
        return Item("rect", vals, "rect:" + ",".join(str(v) for v in vals))
    raise GoalError(
        f"{role} {raw!r}: unknown region kind {kind!r} (column, row, edge, rect)"
        if role == "goal"
        else f"spawn {raw!r}: not a cell X,Y, a marker character or a placement"
    )


def _choice(text: str, role: str) -> Choice:
    alts = re.split(r"(?:^|\s+)else(?:\s+|$)", text.strip())
    return Choice(tuple(parse_item(a, role) for a in alts))


def parse_spec(value: str | Sequence[str], role: str, source: str = "") -> Spec:
    """A goal or spawn spec from a string or a list of strings (the config's and the flag's
    forms).

    >>> parse_spec("column:F else column:-1; edge:top", "goal").text
    'column:F else column:-1; edge:top'
    >>> [c.text for c in parse_spec(["M", "column0-floor"], "spawn").choices]
    ['M else column0-floor']
    >>> parse_spec("3,4; 5,6", "spawn")
    Traceback (most recent call last):
    ...
    paastar_cli.goals.GoalError: spawn '3,4; 5,6': a spawn is one cell; give alternatives with 'else', not ';'
    """
    if role not in ROLES:
        raise ValueError(f"role must be one of {', '.join(ROLES)}, got {role!r}")
    where = f"{source}: " if source else ""
    try:
        if isinstance(value, str):
            members = [m for m in value.split(";")] if ";" in value else [value]
            if role == "spawn" and len(members) > 1:
                raise GoalError(
                    f"spawn {value!r}: a spawn is one cell; give alternatives with 'else', not ';'"
                )
            choices = tuple(_choice(m, role) for m in members)
        else:
            items = list(value)
            if not items:
                raise GoalError(f"{role}: an empty list (write 'none' for no {role})")
            if not all(isinstance(v, str) for v in items):
                raise GoalError(f"{role}: every item must be a string, got {items!r}")
            if role == "spawn":
                choices = (Choice(tuple(i for v in items for i in _choice(v, role).alternatives)),)
            else:
                choices = tuple(c for v in items for c in parse_spec(v, role).choices)
    except GoalError as exc:
        raise GoalError(f"{where}{exc}") from None
    return Spec(role, choices, source)


# Resolution -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Site:
    """What a spec is resolved against: the level's size and solid cells, the markers its
    loader found (character -> cell), the agent's ground positions (for placements; ``None``
    when the caller has not built them) and the spawn (for the goal ``spawn``)."""

    width: int
    height: int
    markers: Mapping[str, Cell] = field(default_factory=dict)
    solid: np.ndarray | None = None
    ground: np.ndarray | None = None
    spawn: Cell | None = None


def _index(v: int, n: int, what: str, item: Item, role: str) -> int:
    i = v + n if v < 0 else v
    if not 0 <= i < n:
        raise GoalError(f"{role} {item.text!r}: {what} {v} is outside the level ({n} {what}s, 0..{n - 1})")
    return i


def first_floor(solid: np.ndarray, x: int) -> int:
    """The Mario AI Framework's start row in column ``x`` (``MarioLevel.findFirstFloor``):
    from the bottom up, past the first solid run, the first free row; 0 when the column has
    no solid cell (the framework starts Mario above the map, falling in).

    >>> s = np.array([[0], [0], [1], [0], [1], [1]], dtype=bool)
    >>> first_floor(s, 0)
    3
    >>> first_floor(np.zeros((4, 1), dtype=bool), 0)
    0
    """
    seen_solid = False
    for y in range(solid.shape[0] - 1, -1, -1):
        if solid[y, x]:
            seen_solid = True
        elif seen_solid:
            return y
    return 0


def _resolve_item(item: Item, site: Site, role: str) -> Part | None:
    """The item's part on this level, or ``None`` when it does not apply (an absent marker,
    ``none``, no ground to place on)."""
    w, h = site.width, site.height
    kind, args = item.kind, item.args
    if kind == "none":
        return None
    if kind in ("marker", "spawn"):
        cell = site.spawn if kind == "spawn" else site.markers.get(str(args[0]))
        if cell is None:
            return None
        return Part(Rect(cell[0], cell[1], cell[0], cell[1]), True, item.text)
    if kind == "cell":
        x = _index(int(args[0]), w, "column", item, role)
        y = _index(int(args[1]), h, "row", item, role)
        return Part(Rect(x, y, x, y), True, item.text)
    if kind == "placement":
        from .presets import place

        if site.ground is None:
            raise ValueError("resolving a placement needs Site.ground")
        cell = place(site.ground, str(args[0]))
        if cell is None:
            raise GoalError(f"{role} {item.text!r}: the agent has nowhere to stand in the level")
        return Part(Rect(cell[0], cell[1], cell[0], cell[1]), True, item.text)
    if kind == "floor":
        if site.solid is None:
            raise ValueError("resolving columnN-floor needs Site.solid")
        x = _index(int(args[0]), w, "column", item, role)
        y = first_floor(site.solid, x)
        return Part(Rect(x, y, x, y), True, item.text)
    if kind in ("column", "row"):
        v = args[0]
        if isinstance(v, str):
            cell = site.markers.get(v)
            if cell is None:
                return None
            v = cell[0] if kind == "column" else cell[1]
        if kind == "column":
            x = _index(int(v), w, "column", item, role)
            return Part(Rect(x, 0, x, h - 1), False, item.text)
        y = _index(int(v), h, "row", item, role)
        return Part(Rect(0, y, w - 1, y), False, item.text)
    if kind == "edge":
        side = args[0]
        rect = {
            "left": Rect(0, 0, 0, h - 1),
            "right": Rect(w - 1, 0, w - 1, h - 1),
            "top": Rect(0, 0, w - 1, 0),
            "bottom": Rect(0, h - 1, w - 1, h - 1),
        }[str(side)]
        return Part(rect, False, item.text)
    if kind == "rect":
        # Clipped to the level (a legend's "the top 12 rows" fits a shorter level too); a
        # rectangle wholly outside it is an error.
        x0, y0, x1, y1 = (int(a) for a in args)
        x0, x1 = (v + w if v < 0 else v for v in (x0, x1))
        y0, y1 = (v + h if v < 0 else v for v in (y0, y1))
        x0, x1 = min(x0, x1), max(x0, x1)
        y0, y1 = min(y0, y1), max(y0, y1)
        if x1 < 0 or y1 < 0 or x0 >= w or y0 >= h:
            raise GoalError(f"{role} {item.text!r}: the rectangle is outside the {w} x {h} level")
        rect = Rect(max(x0, 0), max(y0, 0), min(x1, w - 1), min(y1, h - 1))
        return Part(rect, False, item.text)
    raise AssertionError(kind)


def resolve_goal(spec: Spec, site: Site) -> Region | None:
    """The goal region of ``spec`` on a level, ``None`` when no choice applies (no goal).

    >>> site = Site(10, 5, markers={"F": (7, 2)})
    >>> resolve_goal(parse_spec("column:F else column:-1", "goal"), site).label
    'column:F'
    >>> resolve_goal(parse_spec("column:F else column:-1", "goal"), Site(10, 5)).parts[0].rect
    Rect(x0=9, y0=0, x1=9, y1=4)
    >>> resolve_goal(parse_spec("G", "goal"), Site(10, 5)) is None
    True
    """
    parts: list[Part] = []
    for choice in spec.choices:
        for item in choice.alternatives:
            part = _resolve_item(item, site, spec.role)
            if part is not None:
                if part not in parts:
                    parts.append(part)
                break
    if not parts:
        return None
    return Region(tuple(parts), site.width, site.height)


def resolve_spawn(spec: Spec, site: Site) -> Cell | None:
    """The spawn cell of ``spec`` on a level (the first alternative that applies), or
    ``None``.

    >>> solid = np.array([[0, 0], [0, 0], [1, 1]], dtype=bool)
    >>> resolve_spawn(parse_spec(["M", "column0-floor"], "spawn"), Site(2, 3, solid=solid))
    (0, 1)
    >>> resolve_spawn(parse_spec(["M", "column0-floor"], "spawn"), Site(2, 3, {"M": (1, 0)}, solid))
    (1, 0)
    """
    region = resolve_goal(Spec("spawn", spec.choices[:1], spec.source), site)
    return None if region is None else region.cell


def point(cell: Cell, width: int, height: int, label: str | None = None) -> Region:
    """The region of one cell (a ``--goal X,Y`` or a loaded goal marker)."""
    text = label if label is not None else f"{cell[0]},{cell[1]}"
    return Region((Part(Rect(cell[0], cell[1], cell[0], cell[1]), True, text),), width, height)


__all__ = [
    "EDGES",
    "PLACEMENTS",
    "Choice",
    "GoalError",
    "Item",
    "Part",
    "Rect",
    "Region",
    "Site",
    "Spec",
    "first_floor",
    "parse_item",
    "parse_spec",
    "point",
    "resolve_goal",
    "resolve_spawn",
]
