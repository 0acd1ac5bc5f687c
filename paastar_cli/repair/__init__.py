"""Repair suggestions (issue 16): the smallest tile edits that remove a finding and make
no new one, re-checked with the fast engine and replayed in the simulator.

Depends only on the level model, the search problem, the whole-level check and the
simulator; the commands and reporters consume its records (:class:`Suggestion`,
:class:`TileEdit`, :class:`RepairResult`).
"""

from .engine import REPAIRABLE, Budget, Repairer, edited_problem, repairable, same_finding, suggest
from .records import (
    ClassNames,
    RepairResult,
    Suggestion,
    TextNames,
    TileEdit,
    WritableNames,
    apply_edits,
)

__all__ = [
    "REPAIRABLE",
    "Budget",
    "ClassNames",
    "RepairResult",
    "Repairer",
    "Suggestion",
    "TextNames",
    "TileEdit",
    "WritableNames",
    "apply_edits",
    "edited_problem",
    "repairable",
    "same_finding",
    "suggest",
]
