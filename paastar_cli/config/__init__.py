"""Configuration: discovery, validation, and the merge of every source into one
:class:`Settings` per level, each value recording where it came from.

The package, one job per module (the user-facing schema is documented in :mod:`.schema`):

* :mod:`.schema` — the keys, their defaults and value checks, how values are spelled back;
* :mod:`.globs` — the ``files`` globs of ``[[overrides]]``;
* :mod:`.reader` — reading and validating one file into a :class:`ConfigFile`;
* :mod:`.discovery` — the nearest file for a level (:func:`find_config`, :class:`Resolver`);
* :mod:`.legends` — merging legends and checking markers against tiles;
* :mod:`.merge` — defaults + file + overrides + command line -> :class:`Settings`.

Display (``paastar config``) lives beside its command in :mod:`paastar_cli.commands.config`.
Every name below stays importable from ``paastar_cli.config``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# Where each public name lives. The package imports its modules on first use (PEP 562), so
# ``from paastar_cli.config import legend_names`` (the command line's help text) does not
# load the level readers and numpy: start-up time, issue 13.
_WHERE: dict[str, str] = {
    "CONFIG_FILE": ".schema",
    "CommandLine": ".merge",
    "ConfigError": "..errors",
    "ConfigFile": ".reader",
    "DEFAULT_LEGEND_NAME": ".names",
    "DEFAULT_PROFILE": ".names",
    "EDITOR_FORMATS": ".schema",
    "EDITOR_KEYS": ".schema",
    "FLAGS": ".schema",
    "LegendTable": ".reader",
    "MARKERS": ".schema",
    "MarkerLegend": ".legends",
    "OVERRIDE_KEYS": ".schema",
    "Override": ".reader",
    "PAIRS": ".schema",
    "PHYSICS_DEFAULTS": ".schema",
    "PHYSICS_KEYS": ".schema",
    "PYPROJECT": ".schema",
    "PhysicsTable": ".reader",
    "Resolver": ".discovery",
    "Settings": ".merge",
    "Sourced": ".schema",
    "TILE_CLASSES": ".schema",
    "TOP_KEYS": ".schema",
    "check_physics_value": ".schema",
    "find_config": ".discovery",
    "glob_regex": ".globs",
    "legend_names": ".names",
    "load_config": ".reader",
    "parse_fail_on": ".schema",
    "plain": ".schema",
    "resolve": ".merge",
    "show": ".schema",
}


def __getattr__(name: str) -> Any:
    try:
        module = _WHERE[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])


if TYPE_CHECKING:
    from ..errors import ConfigError
    from .discovery import Resolver, find_config
    from .globs import glob_regex
    from .legends import MarkerLegend, legend_names
    from .merge import CommandLine, Settings, resolve
    from .reader import (
        ConfigFile,
        LegendTable,
        Override,
        PhysicsTable,
        load_config,
    )
    from .schema import (
        CONFIG_FILE,
        DEFAULT_LEGEND_NAME,
        DEFAULT_PROFILE,
        EDITOR_FORMATS,
        EDITOR_KEYS,
        FLAGS,
        MARKERS,
        OVERRIDE_KEYS,
        PAIRS,
        PHYSICS_DEFAULTS,
        PHYSICS_KEYS,
        PYPROJECT,
        TILE_CLASSES,
        TOP_KEYS,
        Sourced,
        check_physics_value,
        parse_fail_on,
        plain,
        show,
    )

__all__ = [
    "CONFIG_FILE",
    "DEFAULT_LEGEND_NAME",
    "DEFAULT_PROFILE",
    "EDITOR_FORMATS",
    "EDITOR_KEYS",
    "FLAGS",
    "MARKERS",
    "OVERRIDE_KEYS",
    "PAIRS",
    "PHYSICS_DEFAULTS",
    "PHYSICS_KEYS",
    "PYPROJECT",
    "TILE_CLASSES",
    "TOP_KEYS",
    "CommandLine",
    "ConfigError",
    "ConfigFile",
    "LegendTable",
    "MarkerLegend",
    "Override",
    "PhysicsTable",
    "Resolver",
    "Settings",
    "Sourced",
    "check_physics_value",
    "find_config",
    "glob_regex",
    "legend_names",
    "load_config",
    "parse_fail_on",
    "plain",
    "resolve",
    "show",
]
