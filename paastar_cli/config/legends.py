"""Legends: the merge of text and PNG legends (the default, a built-in preset, ``[legend]``
tables, ``--legend``) with the source of each class and marker, and the check that no marker
is also a tile. :func:`legend_names` lists what ``legend =`` and ``--legend`` accept.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .. import presets
from ..errors import ConfigError
from ..levels.image import PngLegend, format_rgb
from ..levels.model import Tile
from ..levels.text import DEFAULT_LEGEND, TextLegend
from .names import legend_names as legend_names  # re-exported
from .schema import DEFAULT_LEGEND_NAME, MARKERS, TILE_CLASSES, Sourced

if TYPE_CHECKING:
    from .reader import LegendTable


class _Legend:
    """The legend being merged: text classes and markers, PNG classes and markers."""

    def __init__(self) -> None:
        classes: dict[str, list[str]] = {c: [] for c in TILE_CLASSES}
        by_tile = {t: c for c, t in TILE_CLASSES.items()}
        for ch, tile in DEFAULT_LEGEND.tiles.items():
            classes[by_tile[Tile(tile)]].append(ch)
        self.name = Sourced("default", "default")
        self.text: dict[str, Sourced] = {
            c: Sourced(tuple(v), "default") for c, v in classes.items()
        }
        self.text["spawn"] = Sourced(DEFAULT_LEGEND.spawn, "default")
        self.text["goal"] = Sourced(DEFAULT_LEGEND.goal, "default")
        self.png: dict[str, Sourced] = {c: Sourced((), "default") for c in TILE_CLASSES}
        self.png["spawn"] = Sourced(PngLegend().spawn, "default")
        self.png["goal"] = Sourced(PngLegend().goal, "default")
        self.order: dict[tuple[str, str], int] = {}
        self._n = 0
        # The map settings of the last legend preset chosen (``wrap`` for Kid Icarus), with
        # their source; the merge applies them where nothing else set the key.
        self.settings: dict[str, Sourced] = {}

    def preset(self, name: str, source: str, where: tuple[str, str] | None) -> None:
        if name == DEFAULT_LEGEND_NAME:
            self.settings = {}
            fresh = _Legend()
            for c in (*TILE_CLASSES, *MARKERS):
                self._set(
                    self.text, "text", c, Sourced(fresh.text[c].value, f"default via {source}")
                )
            self.name = Sourced(name, source, where)
            return
        p = presets.legend(name)
        src = f"preset:{name} via {source}"
        self.name = Sourced(name, source, where)
        self.settings = {k: Sourced(v, f"legend {src}") for k, v in p.settings.items()}
        for c in TILE_CLASSES:
            self._set(self.text, "text", c, Sourced(tuple(p.classes.get(c, ())), src))
        self._set(self.text, "text", "spawn", Sourced(p.spawn, src))
        self._set(self.text, "text", "goal", Sourced(p.goal, src))

    def table(self, t: LegendTable) -> None:
        if t.preset is not None:
            self.preset(t.preset.value, t.preset.source, t.preset.where)
        for part, values, store in (("text", t.text, self.text), ("png", t.png, self.png)):
            for c, s in values.items():
                if c in TILE_CLASSES:
                    moved = set(s.value)
                    for other in TILE_CLASSES:
                        old = store[other]
                        if other != c and moved & set(old.value):
                            kept = tuple(m for m in old.value if m not in moved)
                            store[other] = Sourced(kept, old.source, old.where)
                self._set(store, part, c, s)

    def _set(self, store: dict[str, Sourced], part: str, key: str, s: Sourced) -> None:
        self._n += 1
        self.order[(part, key)] = self._n
        store[key] = s

    def check(self) -> None:
        """A marker that is also a tile, or spawn and goal alike, is an error; it names the
        setting made later (the one from a file, when the other is a default or a preset)."""
        for part, store, label in (("text", self.text, "legend"), ("png", self.png, "legend.png")):
            colour = part == "png"
            for marker in MARKERS:
                for m in marker_chars(store[marker].value, colour):
                    clashes = [c for c in TILE_CLASSES if m in store[c].value]
                    if marker == "goal" and m in marker_chars(store["spawn"].value, colour):
                        clashes.append("spawn")
                    for c in clashes:
                        mine, theirs = store[marker], store[c]
                        order = self.order.get
                        blame_marker = order((part, marker), 0) >= order((part, c), 0)
                        if theirs.where is None:
                            blame_marker = True
                        elif mine.where is None:
                            blame_marker = False
                        culprit, other = (mine, theirs) if blame_marker else (theirs, mine)
                        what = "the spawn marker" if c == "spawn" else f"a {c.replace('_', '-')} tile"
                        shown = format_rgb(m) if colour else repr(m)
                        msg = (
                            f"{shown} is both the {marker} marker and {what} "
                            f"(the other from {other.source})"
                        )
                        if culprit.where is None:
                            raise ConfigError(f"{label}: {msg}")
                        raise ConfigError(f"{culprit.where[0]}: {culprit.where[1]}: {msg}")


def marker_chars(value: Any, colour: bool = False) -> tuple[Any, ...]:
    """The marker characters (or colours) a legend's spawn or goal setting names: the
    character or colour itself, the markers of a spec (``column:F else column:-1``: ``F``),
    nothing for a placement or ``none``.

    >>> marker_chars("S"), marker_chars(("M", "column0-floor")), marker_chars("leftmost")
    (('S',), ('M',), ())
    """
    if colour:
        return (value,) if isinstance(value, tuple) else ()
    if isinstance(value, str) and len(value) == 1:
        return (value,)
    if value in presets.PLACEMENTS or value == presets.NO_MARKER:
        return ()
    from ..goals import GoalError, parse_spec

    try:
        return parse_spec(list(value) if isinstance(value, tuple) else value, "goal").markers
    except GoalError:
        try:
            return parse_spec(list(value) if isinstance(value, tuple) else value, "spawn").markers
        except GoalError:
            return ()


def _char(marker: Any) -> str:
    """The marker character of a legend's spawn or goal setting ("" for none: "" never
    matches a character)."""
    chars = marker_chars(marker)
    return chars[0] if chars else ""


def _colour(marker: Any) -> tuple[int, int, int] | None:
    return marker if isinstance(marker, tuple) else None


@dataclass(frozen=True)
class MarkerLegend(TextLegend):
    """A text legend whose spawn or goal may be absent (``""``: placed, or none)."""

    def describe(self) -> str:
        text = super().describe()
        for marker, name in ((self.spawn, "spawn"), (self.goal, "goal")):
            if not marker:  # the base class would show an empty marker as " spawn"
                text = text.replace(f",  {name}", "")
        return text
