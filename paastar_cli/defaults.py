"""Defaults the command line shows in its options, in a module that imports nothing, so that
``paastar check --help`` builds its options without loading the search (start-up time,
issue 13). The search modules take their defaults from here."""

from __future__ import annotations

DEFAULT_MAX_EXPANSIONS = 2_000_000  # states; a search that hits it answers "unknown"
DEFAULT_TRAJECTORY = "exact"  # jump arcs: "exact" (the swept parabola) or "paper"
