"""``paastar check --html DIR``: a self-contained static site of a check run.

``DIR/index.html`` has one row per level (verdict, counts per rule, a thumbnail of its
picture); ``DIR/levels/NNN-<name>.html`` one page per level with its annotated picture, its
findings (rule, cell, message and, for an impossible jump, the jump's numbers), its reachable
ledge pairs (``--all-pairs``) and the ``--verify`` replays. Every link is relative, the pages
fetch nothing from the network and use no JavaScript, so the folder can be zipped, attached
to a CI run or opened from disk. See :func:`write_site` for how it is written (atomically).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .site import LevelPage, SiteError, build_site, write_site


def write(results: Sequence, summary, out: Path, inputs: Sequence[Path] = ()) -> Path:
    """The reporter protocol's ``write(results, summary, out)`` for a site: ``results`` are
    ``check``'s :class:`~paastar_cli.pipeline.FileResult` records (with ``picture`` when the
    run rendered them), ``out`` the folder. Returns the index's path."""
    pages = [
        LevelPage(r.path, r.report, r.picture, r.error, r.warnings, getattr(r, "profile", None))
        for r in results
    ]
    return write_site(pages, out, summary.fail_on, inputs=inputs)


__all__ = ["LevelPage", "SiteError", "build_site", "write", "write_site"]
