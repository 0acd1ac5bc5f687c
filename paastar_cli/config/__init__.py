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
