"""Built-in physics profiles and level legends, selectable by name from the configuration
(``[physics] preset = ...``, ``profile = ...``, ``legend = ...``) or the command line
(``--profile NAME``, ``--legend NAME``), and the automatic spawn/goal placement that legends
for formats without markers use.

Profiles
--------

``smb-small-mario`` — small Mario in Super Mario Bros. (NES, NTSC, 60 frames/s), in tiles of
16 px. paastar's model has one jump (a fixed impulse, one gravity, steering up to a top
speed), so the preset fits that model to the game's *full running jump*:

* Speeds and forces are the game's own tables as documented from the disassembly (doppelganger's
  SMB1 disassembly names, summarised on SMBpedia, "Horizontal Movement" and "Vertical
  Movement"): horizontal speed is in 1/16 px per frame, capped at 24 (1.5 px/frame) walking
  and 40 (2.5 px/frame = 9.375 tiles/s) running; while A is held and Mario rises, gravity is
  ``JumpMForceData`` = 0x20, 0x20, 0x1E, 0x28, 0x28 (1/256 px/frame², picked by his speed
  when he takes off), and after he lets go or starts to fall ``FallMForceData`` = 0x70, 0x70,
  0x60, 0x90, 0x90. The take-off speeds, −4 px/frame (−5 from a run: ``PlayerYSpdData``), are
  the widely quoted figures; we could not check them against a primary source here, so treat
  them, and everything derived from them, as approximate.
* ``jump_height = 5.0``: a running jump rises at 5 px/frame against 0x28/256 px/frame²
  (0.156), an apex of 5² / (2 × 0.156) = 80 px = 5 tiles (stepping frame by frame gives about
  82 px). A jump from standing reaches about 4.1 tiles (4 px/frame, 0x20) and from walking
  about 4.4; the model has one height, so it grants 5 tiles even without a run-up.
* ``jump_distance = 8.5``: the rise takes about 32 frames; the fall back to take-off height
  under the stronger 0x90/256 px/frame² (0.5625) with a top falling speed of about 4–5
  px/frame (sources differ) takes about 20–24 more; at 2.5 px/frame those 52–56 frames cover
  130–140 px, 8.2–8.8 tiles.
* ``gravity = 49.4`` cells/s²: gravity only sets the time scale here; 49.4 makes a full jump
  last 0.9 s (54 frames), so the derived run speed, 9.44 tiles/s, is the game's 9.375.
* ``agent = "1x1"`` (small Mario is one tile), ``bottom = "pit"`` (falling into a pit loses a
  life) and ``factor = 2``: Mario's collision box is narrower than his tile, so he can take
  off and land with part of his body past a ledge. A one-cell body on whole cells cannot; with
  each tile split 2 x 2 it can overhang by half a tile. The VGLC corpus shows the difference:
  at factor 1, 3-1's goal is unreachable (see ``tests/corpus/test_vglc.py``).

``mario-ai-small`` — small Mario of the Mario AI Framework (framework 0.8.0, commit
b0f01f22), *stepped like the game*: not a parabola but the framework's own per-tick rules
(:data:`paastar_cli.stepped.MARIO_AI_SMALL`, restated in
../shared/specs/mario-ai-framework-physics.md): 1000/30 = 33.3 ticks/s; gravity 3 px/tick²
with drag 0.85 per tick on the vertical speed (terminal 1.25 tiles/tick); a jump of 13.3
px/tick sustained up to 8 ticks while JUMP is held (4.16 tiles high); 1.2 px/tick² of
acceleration with drag 0.89 on the ground and in the air (top speed 0.682 tiles/tick, 22.7
tiles/s; full air control); an 8 x 12 px box (0.5 x 0.75 tiles); open sky above the map, a
pit below (death 2 tiles under the bottom row). Its verdicts come from the stepped engine
(:class:`paastar_cli.analysis.engines.SteppedEngine`), which proves reachability by playing
input programs and never proves unreachability (see there). The closed-form values below are
the spec's parabola fit; they only place markers and draw pictures.

Legends
-------

For the text formats of the Video Game Level Corpus (VGLC; Summerville et al., 2016), from
each game's ``legend.json``:

* ``vglc-smb`` (Super Mario Bros.): ``X`` ground, ``S`` brick, ``?`` and ``Q`` question
  blocks, ``<`` ``>`` ``[`` ``]`` pipe, ``B`` and ``b`` Bullet Bill cannon are solid; ``-``
  empty, ``o`` coin and ``E`` enemy are empty (enemies move, so they are not terrain). VGLC
  marks no start or end: the spawn is placed ``leftmost`` and the goal is the right edge
  (``edge:right``: the last column at any height, standing or in the air).
* ``vglc-kid-icarus``: ``#`` ground and ``D`` door solid; ``T`` platform and ``M`` moving
  platform one-way (the moving one taken where it is drawn); ``H`` hazard; ``-`` empty. The
  spawn is placed at the ``bottom``. The level ends at a door in its top screen, which VGLC
  does not mark, and the map's top row is inside the ceiling there, so the goal is the top
  screen: ``rect:0,0,-1,11`` (rows 0 to 11, at any height in them). The screens wrap around
  horizontally (``wrap = "horizontal"``, which the legend sets unless the configuration or a
  flag says otherwise).
* ``vglc-megaman``: ``#`` ground, ``B`` breakable, ``M`` and ``D`` moving blocks (taken where
  drawn), ``C`` cannon and ``@`` out-of-map are solid (so the agent cannot leave the map);
  ``H`` spikes are a hazard; ``|`` ladders are ladders (climbed, ``paastar_cli/search/filters/
  ladder.py``); ``-``, ``t`` and the power-ups ``L l W w + * U`` are empty; ``P`` marks the
  spawn. VGLC marks no exit and the levels' exits differ (see :data:`MEGAMAN_EXITS`), so the
  legend has no goal (reachability only); give ``goal`` per level in the configuration.
* ``mario-ai``: the Mario AI Framework's text format (../shared/specs/mario-ai-framework-physics.md,
  framework 0.8.0): ``X # @ ! B b C Q < > [ ] ? S U L D t T *`` solid; ``%`` jump-through
  (one-way); ``|`` background, ``-`` and ``o`` coin empty; the hidden blocks ``1`` ``2``
  empty (they block only upward motion until bumped; not modelled: a jump that would bump
  one is allowed); the enemies ``g G k K r R y Y`` empty (they move). ``M`` is the start,
  else the framework's own rule (``column0-floor``: column 0, above the first solid run from
  the bottom); ``F`` is the exit, reached by passing its column at any height
  (``column:F``), else the last column (``column:-1``). Meant for the ``mario-ai-small``
  profile.

Marker placement
----------------

A legend's ``spawn`` or ``goal`` is a marker character, ``"none"``, or one of these
placements, taken among the level's ground positions (where the agent's body fits with
something solid under it, for the configured agent and bottom edge):

* ``leftmost``: the one nearest the bottom-left corner — fewest columns from the left edge
  plus rows up from the bottom row; a tie goes to the leftmost. (Nearest the corner rather
  than in the first column, so a wall or a ceiling in the first column is not picked.)
* ``rightmost``: the same from the bottom-right corner.
* ``bottom``: the lowest; a tie goes to the leftmost.
* ``top``: the highest; a tie goes to the leftmost.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .errors import LevelError

if TYPE_CHECKING:  # numpy and the level model load only when a marker is placed (start-up)
    import numpy as np

    from .levels.model import Cell, Level

# Where the reference routes of the VGLC Mega Man levels leave them (read off
# ../shared/corpus/vglc/megaman/paths): the exits a configuration can name per level.
MEGAMAN_EXITS = {
    "megaman_1_1": "edge:right", "megaman_1_2": "edge:right", "megaman_1_4": "edge:right",
    "megaman_1_5": "edge:right", "megaman_1_6": "edge:right", "megaman_1_9": "edge:right",
    "megaman_1_8": "edge:bottom",
}

# Marker placements (see the module docstring), and the marker value meaning "no marker".
PLACEMENTS = ("leftmost", "rightmost", "bottom", "top")
NO_MARKER = "none"


@dataclass(frozen=True)
class ProfilePreset:
    """A named set of physics settings (the keys of ``[physics]``)."""

    name: str
    values: Mapping[str, object]
    summary: str
    # A profile stepped like the game: the name of its per-tick rules in
    # :data:`paastar_cli.stepped.RULES`. Its verdicts then come from the stepped engine, and
    # ``values`` only give the closed-form problem that places markers and draws pictures.
    stepped: str | None = None


@dataclass(frozen=True)
class LegendPreset:
    """A named text legend: characters per tile class, the spawn and goal (a marker
    character, a placement from :data:`PLACEMENTS`, :data:`NO_MARKER` or any spawn / goal
    spec of :mod:`paastar_cli.goals`), and the map settings the game implies (``wrap``),
    applied unless the configuration or a flag sets them."""

    name: str
    classes: Mapping[str, tuple[str, ...]]  # tile class ("solid", "ladder", ...) -> chars
    spawn: str | tuple[str, ...]
    goal: str | tuple[str, ...]
    summary: str
    notes: tuple[str, ...] = field(default=())
    settings: Mapping[str, object] = field(default_factory=dict)  # e.g. {"wrap": "horizontal"}


PROFILES: dict[str, ProfilePreset] = {
    p.name: p
    for p in (
        ProfilePreset(
            "smb-small-mario",
            {
                "jump_height": 5.0,
                "jump_distance": 8.5,
                "gravity": 49.4,
                "agent": "1x1",
                "bottom": "pit",
                "factor": 2,
            },
            "small Mario's full running jump in Super Mario Bros., in 16-px tiles (approximate; "
            "sources in paastar_cli/presets.py)",
        ),
        ProfilePreset(
            "mario-ai-small",
            {
                # The parabola the spec fits to the stepped jump (apex 4.16 tiles, range
                # 10.75, g 148 tiles/s²): used only to place markers and draw; every verdict
                # comes from the per-tick rules. The other keys are pinned to what the rules
                # say (open sky, a pit below, one tile a cell), so a [physics] table of the
                # configuration does not leak into a profile it cannot change.
                "jump_height": 4.16,
                "jump_distance": 10.75,
                "gravity": 148.0,
                "jump_height_min": 1.63,
                "air_control": "full",
                "max_fall_speed": 41.7,
                "coyote_time": 0.0,
                "agent": "1x1",
                "factor": 1,
                "bottom": "pit",
                "top": "open",
                "wrap": "none",
                "drop_through": False,
                "air_jumps": 0,
                "wall_jump": False,
            },
            "small Mario of the Mario AI Framework, stepped tick by tick from its own rules "
            "(33.3 ticks/s, 0.5 x 0.75-tile box; paastar_cli/stepped.py)",
            stepped="mario-ai-small",
        ),
    )
}

LEGENDS: dict[str, LegendPreset] = {
    p.name: p
    for p in (
        LegendPreset(
            "vglc-smb",
            {
                "solid": ("X", "S", "?", "Q", "<", ">", "[", "]", "B", "b"),
                "empty": ("-", "o", "E"),
                "one_way": (),
                "hazard": (),
            },
            spawn="leftmost",
            goal="edge:right",
            summary="VGLC Super Mario Bros. text levels",
            notes=("enemies 'E' are empty: they move",),
        ),
        LegendPreset(
            "vglc-kid-icarus",
            {
                "solid": ("#", "D"),
                "empty": ("-",),
                "one_way": ("T", "M"),
                "hazard": ("H",),
            },
            spawn="bottom",
            goal="rect:0,0,-1,11",
            summary="VGLC Kid Icarus text levels",
            notes=(
                "goal: the top screen (VGLC does not mark the exit door)",
                "the screens wrap around horizontally",
            ),
            settings={"wrap": "horizontal"},
        ),
        LegendPreset(
            "vglc-megaman",
            {
                "solid": ("#", "B", "M", "D", "C", "@"),
                "empty": ("-", "t", "L", "l", "W", "w", "+", "*", "U"),
                "one_way": (),
                "hazard": ("H",),
                "ladder": ("|",),
            },
            spawn="P",
            goal=NO_MARKER,
            summary="VGLC Mega Man text levels",
            notes=(
                "ladders '|' are climbed",
                "no goal: VGLC does not mark the exits, which differ per level",
            ),
        ),
        LegendPreset(
            "mario-ai",
            {
                "solid": tuple("X#@!BbCQ<>[]?SULDtT*"),
                "empty": ("-", "|", "o", "1", "2", "g", "G", "k", "K", "r", "R", "y", "Y"),
                "one_way": ("%",),
                "hazard": (),
            },
            spawn=("M", "column0-floor"),
            goal="column:F else column:-1",
            summary="Mario AI Framework text levels (use with the mario-ai-small profile)",
            notes=(
                "M start, else column 0's first floor; F exit column, else the last column",
                "hidden blocks 1 2 and enemies are empty",
            ),
        ),
    )
}


def profile(name: str) -> ProfilePreset:
    """The built-in profile ``name``; ``KeyError`` with the known names otherwise."""
    try:
        return PROFILES[name]
    except KeyError:
        raise KeyError(
            f"unknown built-in profile {name!r} (built-in: {', '.join(PROFILES)})"
        ) from None


def legend(name: str) -> LegendPreset:
    """The built-in legend ``name``; ``KeyError`` with the known names otherwise."""
    try:
        return LEGENDS[name]
    except KeyError:
        raise KeyError(
            f"unknown built-in legend {name!r} (built-in: {', '.join(LEGENDS)})"
        ) from None


def place(ground: np.ndarray, placement: str) -> Cell | None:
    """The ground position a placement picks, ``None`` when there is none.

    >>> import numpy as np
    >>> g = np.array([[1, 0, 0, 0], [0, 0, 0, 0], [0, 1, 1, 1]], dtype=bool)
    >>> place(g, "leftmost"), place(g, "rightmost"), place(g, "bottom"), place(g, "top")
    ((1, 2), (3, 2), (1, 2), (0, 0))
    """
    import numpy as np

    ys, xs = np.nonzero(ground)
    if len(xs) == 0:
        return None
    h, w = ground.shape
    up = (h - 1) - ys
    if placement == "leftmost":
        order = np.lexsort((xs, xs + up))
    elif placement == "rightmost":
        order = np.lexsort((-xs, (w - 1 - xs) + up))
    elif placement == "bottom":
        order = np.lexsort((xs, -ys))
    elif placement == "top":
        order = np.lexsort((xs, ys))
    else:
        raise ValueError(f"placement must be one of {', '.join(PLACEMENTS)}, got {placement!r}")
    i = int(order[0])
    return int(xs[i]), int(ys[i])


def place_markers(level: Level, spawn: str | None, goal: str | None, ground: np.ndarray) -> Level:
    """``level`` with its spawn and/or goal placed (``spawn``/``goal`` a placement or ``None``
    to leave that marker as loaded). ``ground`` is the agent's ground-position grid."""
    from .levels.model import Level

    cells: dict[str, Cell | None] = {"spawn": level.spawn, "goal": level.goal}
    for name, placement in (("spawn", spawn), ("goal", goal)):
        if placement is None:
            continue
        cell = place(ground, placement)
        if cell is None:
            raise LevelError(
                f"{level.source}: legend {name} {placement!r}: the agent has nowhere to stand "
                "in the level"
            )
        cells[name] = cell
    if cells["spawn"] == level.spawn and cells["goal"] == level.goal:
        return level
    return Level(
        tiles=level.tiles,
        source=level.source,
        spawn=cells["spawn"],
        goal=cells["goal"],
        warnings=level.warnings,
    )


__all__ = [
    "LEGENDS",
    "NO_MARKER",
    "PLACEMENTS",
    "PROFILES",
    "LegendPreset",
    "ProfilePreset",
    "legend",
    "place",
    "place_markers",
    "profile",
]
