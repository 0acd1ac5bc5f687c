"""paastar: a physics-aware level validator for 2D platformer games.

The pipeline, one subpackage a stage: ``levels`` (load a file into a Level) ->
``body`` (agent-body collision grid) -> ``search`` (PAA* and its filters) ->
``analysis`` (findings as records) -> ``reporting`` (table, json, image).

The Python API (:mod:`paastar_cli.api`, docs/api.md) is importable from here::

    from paastar_cli import load, level_from_text, level_from_array, Profile, check, path

It is imported on first use, so the command line does not pay for it at start-up.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "CheckResult",
    "PathResult",
    "Profile",
    "__version__",
    "check",
    "level_from_array",
    "level_from_text",
    "load",
    "path",
]
_API = frozenset(__all__) - {"__version__"}

if TYPE_CHECKING:
    from .api import (
        CheckResult as CheckResult,
    )
    from .api import (
        PathResult as PathResult,
    )
    from .api import (
        Profile as Profile,
    )
    from .api import (
        check as check,
    )
    from .api import (
        level_from_array as level_from_array,
    )
    from .api import (
        level_from_text as level_from_text,
    )
    from .api import (
        load as load,
    )
    from .api import (
        path as path,
    )


def __getattr__(name: str) -> Any:
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'paastar_cli' has no attribute {name!r}")
