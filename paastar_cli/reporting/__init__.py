"""Reporters: one module per output format, chosen by name from an explicit registry.

Every reporter implements one protocol, :class:`Reporter`: ``write(results, summary,
out)``, where ``results`` are the pipeline's records for one command run
(:class:`~paastar_cli.pipeline.FileResult` for ``check``, one
:class:`~paastar_cli.pipeline.RouteResult` for ``path``, one
:class:`~paastar_cli.pipeline.DiffResult` for ``diff``) and ``summary`` is the run's
:class:`~paastar_cli.pipeline.Summary` (the command, the file order, ``--fail-on`` and the
exit code, decided once). A reporter turns records into text on a stream and decides
nothing; none of them is imported by the core. Unknown format names are errors that list
the known ones. A new format is a module with ``write`` and one line in :data:`_FORMATS` (imported on
first use).
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import Any, Protocol, TextIO


class Reporter(Protocol):
    """One output format."""

    def write(self, results: Sequence[Any], summary: Any, out: TextIO) -> None:
        """Write the ``results`` of one command run to ``out``."""
        ...


# Format name -> its module. Modules are imported when a format is asked for, so listing the
# names (``--help``) costs nothing at start-up (issue 13).
_FORMATS: dict[str, str] = {
    "table": "table_format",
    "json": "json_format",
    "github": "github_format",
    "sarif": "sarif_format",
}


def names() -> list[str]:
    """The format names, in the order help lists them."""
    return list(_FORMATS)


def get(name: str) -> Reporter:
    """The reporter called ``name``; a KeyError naming the known ones otherwise."""
    try:
        module = _FORMATS[name]
    except KeyError:
        raise KeyError(f"unknown format {name!r} (known: {', '.join(_FORMATS)})") from None
    return importlib.import_module(f".{module}", __name__)  # type: ignore[return-value]
