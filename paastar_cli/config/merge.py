"""The merge: defaults, the configuration file, its matching overrides and the command line
into one :class:`Settings` per level, each value with its source (provenance).

Precedence, lowest first: defaults; ``[physics]`` (after its preset); the selected profile;
each matching override's own keys, in file order; the command line. A value for one of the
pairs ``jump_height``/``jump_speed`` and ``jump_distance``/``run_speed`` replaces the other
from a lower layer. ``--legend NAME`` replaces the whole text legend.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from .. import presets
from ..body import parse_agent
from ..errors import UsageError
from ..levels.editor import EditorOptions
from ..levels.image import PngLegend
from ..levels.text import TextLegend
from ..physics import PhysicsProfile, resolve_profile
from .legends import MarkerLegend, _char, _colour, _Legend
from .reader import ConfigFile, Override
from .schema import (
    AUTO_LAYER,
    DEFAULT_PROFILE,
    EDITOR_DEFAULTS,
    EDITOR_FORMATS,
    EDITOR_KEYS,
    FLAGS,
    MARKERS,
    PAIRS,
    PHYSICS_DEFAULTS,
    PHYSICS_KEYS,
    TILE_CLASSES,
    Sourced,
    check_physics_value,
)


@dataclass(frozen=True)
class CommandLine:
    """What the command line gave: only flags that were given (``None`` = not given)."""

    physics: Mapping[str, Any] = field(default_factory=dict)  # canonical key -> value
    profile: str | None = None
    legend: str | None = None
    fail_on: tuple[str, ...] | None = None
    spawn: Any = None  # a spawn spec (--spawn), None: not given
    goal: Any = None  # a goal spec (--goal; repeated: a tuple, any of them)
    # --profile repeated (check only): every level is checked under each of these; the
    # check of one of them runs with ``profile`` set to it (see :func:`profile_names`)
    profiles: tuple[str, ...] | None = None

    @classmethod
    def from_flags(
        cls,
        *,
        profile: str | None = None,
        legend: str | None = None,
        fail_on: tuple[str, ...] | None = None,
        spawn: Any = None,
        goal: Any = None,
        profiles: tuple[str, ...] | None = None,
        **physics: Any,
    ) -> CommandLine:
        """The command line's flags as sourced values (only those the user gave)."""
        unknown = set(physics) - set(PHYSICS_KEYS)
        if unknown:
            raise TypeError(f"not physics keys: {', '.join(sorted(unknown))}")
        return cls(
            {k: v for k, v in physics.items() if v is not None}, profile, legend, fail_on, spawn, goal,
            profiles,
        )


_MECHANIC_KEYS = ("top", "jump_height_min", "air_control", "max_fall_speed", "coyote_time", "run_acceleration")


def _air_jumps_on(settings: Settings) -> bool:
    return int(settings.physics_value("air_jumps") or 0) >= 1


def _wall_jump_on(settings: Settings) -> bool:
    return bool(settings.physics_value("wall_jump"))


_AIR = "air jumps (--air-jumps N, or air_jumps = N, N >= 1)"
_WALL = "wall jumps (--wall-jump, or wall_jump = true)"
# A physics key that tunes an optional mechanic -> (whether the mechanic is on, what enables
# it): set while the mechanic is off, it is accepted and warned about (Settings.inert_settings).
DEPENDENT_KEYS = {
    "air_jump_height": (_air_jumps_on, _AIR),
    "wall_jump_height": (_wall_jump_on, _WALL),
    "wall_jump_speed": (_wall_jump_on, _WALL),
    "wall_slide_speed": (_wall_jump_on, _WALL),
}


class _Physics:
    def __init__(self) -> None:
        self.values = {k: Sourced(v, "default") for k, v in PHYSICS_DEFAULTS.items()}
        # The stepped rules of the last preset applied (None: a closed-form profile).
        self.stepped = Sourced(None, "default")

    def apply(self, values: Mapping[str, Sourced]) -> None:
        for key, s in values.items():
            for a, b in PAIRS:
                other = b if key == a else a if key == b else None
                if other is not None and self.values[other].value is not None:
                    self.values[other] = Sourced(None, f"replaced by {key} from {s.source}")
            self.values[key] = s

    def preset(self, name: str, selected_by: Sourced) -> None:
        source = f"preset:{name} via {selected_by.source}"
        preset = presets.profile(name)
        self.apply({k: Sourced(v, source) for k, v in preset.values.items()})
        self.stepped = Sourced(preset.stepped, source)


@dataclass(frozen=True)
class Settings:
    """Everything a command needs for one level, each value with its source. Keys:
    ``profile``, ``physics.<key>``, ``legend``, ``legend.<class|marker>``,
    ``legend.png.<class|marker>``, ``fail-on``, ``<ldtk|godot|ogmo>.<layer|values|spawn|goal>``."""

    level: str
    config: str | None  # the configuration file, as displayed
    values: Mapping[str, Sourced]

    def __getitem__(self, key: str) -> Any:
        return self.values[key].value

    def physics_value(self, key: str) -> Any:
        """The value of physics key ``key`` (its source is in :attr:`values`)."""
        return self.values[f"physics.{key}"].value

    @property
    def physics(self) -> PhysicsProfile:
        """The physics profile the ``physics.*`` values give (``settings["profile"]`` is the
        name of the profile they came from)."""
        v = self.physics_value
        return resolve_profile(
            v("jump_height"), v("jump_distance"), v("gravity"), v("run_speed"), v("jump_speed"),
            jump_height_min=v("jump_height_min"),
            air_control=v("air_control"),
            max_fall_speed=v("max_fall_speed"),
            coyote_time=v("coyote_time"),
            run_acceleration=v("run_acceleration"),
        )

    @property
    def stepped(self):
        """The per-tick rules (:class:`paastar_cli.stepped.TickRules`) of a profile stepped
        like the game, else None (a closed-form profile)."""
        s = self.values.get("stepped")
        if s is None or s.value is None:
            return None
        from ..stepped import rules

        return rules(s.value)

    @property
    def top(self) -> str:
        """How the map's top edge reads: ``solid`` or ``open``."""
        return str(self.physics_value("top"))

    @property
    def agent(self) -> tuple[int, int]:
        """The agent's ``(width, height)`` in cells."""
        return parse_agent(self.physics_value("agent"))

    @property
    def factor(self) -> int:
        """The search's scale: search cells per tile."""
        return int(self.physics_value("factor"))

    @property
    def bottom(self) -> str:
        """How the map's bottom edge reads (a :class:`~paastar_cli.levels.BottomEdge`)."""
        return str(self.physics_value("bottom"))

    @property
    def tile_size(self) -> int:
        """Pixels per tile of a PNG level."""
        return int(self.physics_value("tile_size"))

    @property
    def fail_on(self) -> tuple[str, ...]:
        """The finding categories that make the exit code fail."""
        return tuple(self["fail-on"])

    def text_legend(self) -> TextLegend:
        """The text legend: the classes' characters and the legend's spawn and goal marker
        characters (a ``spawn``/``goal`` setting refers to markers, it never makes one)."""
        tiles = {ch: TILE_CLASSES[c] for c in TILE_CLASSES for ch in self[f"legend.{c}"]}
        return MarkerLegend(
            tiles=tiles, spawn=_char(self["legend.spawn"]), goal=_char(self["legend.goal"])
        )

    def spec(self, role: str, png: bool = False):
        """The goal or spawn spec (:class:`paastar_cli.goals.Spec`) for this level: the
        ``spawn``/``goal`` setting when given (flag, override, configuration), else the
        legend's. In a PNG (and any format whose loader finds its own markers) the loaded
        markers are called ``S`` and ``G``."""
        from ..goals import parse_spec

        given = self.values.get(role)
        if given is not None and given.value is not None:
            value = given.value
        elif png:
            value = self[f"legend.png.{role}"]
            if isinstance(value, tuple):  # a colour: the marker the PNG loader found
                value = "S" if role == "spawn" else "G"
        else:
            value = self[f"legend.{role}"]
        return parse_spec(list(value) if isinstance(value, tuple) else value, role)

    @property
    def moves(self):
        """The optional moves (:class:`paastar_cli.search.moves.Moves`)."""
        from ..search.moves import Moves

        return Moves(
            drop_through=bool(self.physics_value("drop_through")),
            wrap=str(self.physics_value("wrap")),
            spring_height=float(self.physics_value("spring_height")),
            climb_speed=float(self.physics_value("climb_speed")),
            air_jumps=int(self.physics_value("air_jumps")),
            air_jump_height=self.physics_value("air_jump_height"),
            wall_jump=bool(self.physics_value("wall_jump")),
            wall_jump_height=self.physics_value("wall_jump_height"),
            wall_jump_speed=self.physics_value("wall_jump_speed"),
            wall_slide_speed=self.physics_value("wall_slide_speed"),
        )

    def inert_settings(self) -> tuple[str, ...]:
        """One warning line per physics value the user set (a flag or the configuration, not a
        default or a preset) that does nothing because the mechanic it tunes is off: see
        :data:`DEPENDENT_KEYS`. A value for a level-dependent mechanic (``spring_height``
        without springs, ``climb_speed`` without ladders) is not warned about: the same
        settings serve levels with and without those tiles."""
        out = []
        for key, (enabled, needs) in DEPENDENT_KEYS.items():
            s = self.values.get(f"physics.{key}")
            if s is None or s.value is None or s.source == "default" or s.source.startswith("preset:"):
                continue
            if enabled(self):
                continue
            out.append(f"{key} = {s.value!r} ({s.source}) does nothing: it needs {needs}")
        return tuple(out)

    def png_legend(self) -> PngLegend:
        """The legend PNG levels are read with (colours -> tile classes and markers)."""
        tiles = {rgb: TILE_CLASSES[c] for c in TILE_CLASSES for rgb in self[f"legend.png.{c}"]}
        return PngLegend(
            tiles=tiles,
            spawn=_colour(self["legend.png.spawn"]),
            goal=_colour(self["legend.png.goal"]),
        )

    def editor_options(self) -> dict[str, EditorOptions]:
        """The ``[ldtk]``, ``[godot]`` and ``[ogmo]`` settings as the loaders' options."""
        out = {}
        for fmt in EDITOR_FORMATS:
            layer = self[f"{fmt}.layer"]
            out[fmt] = EditorOptions(
                layer=None if layer == AUTO_LAYER else layer,
                values=self[f"{fmt}.values"],
                spawn=self[f"{fmt}.spawn"],
                goal=self[f"{fmt}.goal"],
            )
        return out

    def placements(self, png: bool) -> tuple[str | None, str | None]:
        """The spawn and goal placements (``leftmost``, ...) the legend asks for, else ``None``."""
        prefix = "legend.png." if png else "legend."
        return tuple(  # type: ignore[return-value]
            v if v in presets.PLACEMENTS else None
            for v in (self[prefix + "spawn"], self[prefix + "goal"])
        )


def _matching(level: str | Path, config: ConfigFile | None) -> list[Override]:
    """The overrides of ``config`` whose globs match ``level``, in file order."""
    from ..levels import split_level_name

    if config is None:
        return []
    level_path = split_level_name(level)[0]  # world.ldtk#Level_0: overrides match world.ldtk
    try:
        relative: str | None = (
            Path(os.path.abspath(level_path)).relative_to(config.folder).as_posix()
        )
    except ValueError:
        relative = None
    return [o for o in config.overrides if o.matches(relative, level_path.name)]


def _chosen_profile(config: ConfigFile | None, overrides: list[Override], cli: CommandLine) -> Sourced:
    """The profile setting that wins: ``--profile`` (one, or repeated: a tuple), else the last
    matching override's ``profile``, else the top-level ``profile`` (a name or a tuple of
    names), else ``default`` (the ``[physics]`` table)."""
    chosen = Sourced(DEFAULT_PROFILE, "default")
    if config is not None and config.profile is not None:
        chosen = config.profile
    for o in overrides:
        if o.profile is not None:
            chosen = o.profile
    if cli.profiles is not None:
        chosen = Sourced(cli.profiles, "command line (--profile)")
    if cli.profile is not None:
        chosen = Sourced(cli.profile, "command line (--profile)")
    return chosen


def profile_names(
    level: str | Path, config: ConfigFile | None, cli: CommandLine | None = None
) -> tuple[str, ...] | None:
    """The profiles ``check`` runs ``level`` under when there are several (``--profile``
    repeated, or ``profile = [...]`` / ``profiles = [...]`` in the configuration or an
    override), in the order given; ``None`` for the usual run under one profile. Each name
    is then resolved by :func:`resolve` with ``CommandLine.profile`` set to it."""
    chosen = _chosen_profile(config, _matching(level, config), cli or CommandLine())
    if isinstance(chosen.value, tuple) and len(chosen.value) > 1:
        return tuple(chosen.value)
    return None


def resolve(
    level: str | Path, config: ConfigFile | None, cli: CommandLine | None = None
) -> Settings:
    """Merge defaults, ``config`` and the command line into the settings for ``level``."""
    cli = cli or CommandLine()
    overrides = _matching(level, config)

    # Which profile.
    chosen = _chosen_profile(config, overrides, cli)
    if isinstance(chosen.value, tuple):
        if len(chosen.value) != 1:
            raise UsageError(
                f"{level}: {chosen.source} lists {len(chosen.value)} profiles "
                f"({', '.join(chosen.value)}); only check runs several: give --profile NAME"
            )
        chosen = replace(chosen, value=chosen.value[0])
    profiles = config.profiles if config is not None else {}
    name = chosen.value
    if name != DEFAULT_PROFILE and name not in profiles and name not in presets.PROFILES:
        known = [DEFAULT_PROFILE, *profiles, *(p for p in presets.PROFILES if p not in profiles)]
        where = (
            f" in {config.display} or built in"
            if config is not None
            else " built in (no configuration file found)"
        )
        raise UsageError(f"--profile: no profile {name!r}{where} (known: {', '.join(known)})")

    physics = _Physics()
    if config is not None:
        if config.physics.preset is not None:
            physics.preset(config.physics.preset.value, config.physics.preset)
        physics.apply(config.physics.values)
    if name != DEFAULT_PROFILE:
        if name in profiles:
            table = profiles[name]
            if table.preset is not None:
                physics.preset(table.preset.value, table.preset)
            physics.apply(table.values)
        else:
            physics.preset(name, chosen)
    for o in overrides:
        physics.apply(o.physics)
    physics.apply(
        {
            # the mechanics' flags in the configuration's spelling ("none" = unset)
            k: Sourced(check_physics_value(k, v) if k in _MECHANIC_KEYS else v, f"command line ({FLAGS[k]})")
            for k, v in cli.physics.items()
        }
    )

    legend = _Legend()
    if config is not None and config.legend is not None:
        legend.table(config.legend)
    for o in overrides:
        if o.legend is not None:
            legend.table(o.legend)
    if cli.legend is not None:
        legend.preset(cli.legend, "command line (--legend)", None)
    legend.check()
    # The legend's map settings (Kid Icarus wraps) where no file or flag set them.
    for key, s in legend.settings.items():
        if physics.values[key].source == "default":
            physics.values[key] = s

    from ..analysis.rules import DEFAULT_FAIL_ON

    fail_on = Sourced(DEFAULT_FAIL_ON, "default")
    if config is not None and config.fail_on is not None:
        fail_on = config.fail_on
    for o in overrides:
        if o.fail_on is not None:
            fail_on = o.fail_on
    if cli.fail_on is not None:
        fail_on = Sourced(cli.fail_on, "command line (--fail-on)")

    # Spawn and goal specs over the legend's: the configuration, its overrides, the flags.
    specs: dict[str, Sourced] = {}
    for role in MARKERS:
        chosen_spec = Sourced(None, "default")  # None: the legend's spawn or goal
        if config is not None and getattr(config, role) is not None:
            chosen_spec = getattr(config, role)
        for o in overrides:
            if getattr(o, role) is not None:
                chosen_spec = getattr(o, role)
        flag = getattr(cli, role)
        if flag is not None:
            chosen_spec = Sourced(flag, f"command line (--{role})")
        specs[role] = chosen_spec

    values: dict[str, Sourced] = {"profile": chosen, "stepped": physics.stepped}
    values.update({f"physics.{k}": physics.values[k] for k in PHYSICS_KEYS})
    values["legend"] = legend.name
    values.update({f"legend.{k}": legend.text[k] for k in (*TILE_CLASSES, *MARKERS)})
    values.update({f"legend.png.{k}": legend.png[k] for k in (*TILE_CLASSES, *MARKERS)})
    values["fail-on"] = fail_on
    values.update(specs)
    for fmt in EDITOR_FORMATS:  # [ldtk], [godot], [ogmo]: file, then overrides
        editor = {k: Sourced(v, "default") for k, v in EDITOR_DEFAULTS.items()}
        for layer in ([config.editors] if config is not None else []) + [o.editors for o in overrides]:
            editor.update(layer.get(fmt, {}))
        values.update({f"{fmt}.{k}": editor[k] for k in EDITOR_KEYS})
    return Settings(
        level=str(level), config=config.display if config is not None else None, values=values
    )
