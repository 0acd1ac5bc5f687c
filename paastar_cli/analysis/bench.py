"""Moved to :mod:`paastar_cli.bench.harness`; this module re-exports it for old imports."""

from __future__ import annotations

from ..bench.harness import *  # noqa: F403
from ..bench.harness import __all__ as __all__
