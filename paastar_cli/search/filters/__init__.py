"""The filter registry (paper, Figure 3): every built-in filter by its id.

Adding a filter means writing a module with a :class:`~.base.Filter` subclass (an ``id``, a
``check`` and the optional hooks it can answer), registering it here and naming it in a
chain of :mod:`paastar_cli.search.chains`; the A* core never changes. Chain construction
lives in ``chains.py``, so no filter module imports the registry (and the registry imports
no chain).
"""

from __future__ import annotations

from typing import Any

from .air_jump import AirJump
from .base import Filter, NoBatch, Reject
from .blocked_diagonal import BlockedDiagonal
from .downward_only import DownwardOnly
from .drop_through import DropThroughStart, OneWayDropThrough
from .falling_movement import FallingMovement
from .grounded_movement import GroundedMovement
from .hazard import Hazard
from .jump_reachability import JumpReachability
from .jump_trajectory import JumpTrajectory
from .jump_trajectory_exact import JumpTrajectoryExact
from .jumping_movement import JumpingMovement
from .ladder import Ladder
from .momentum import MomentumPreservation
from .one_way_platform import OneWayPlatform
from .spring import Spring
from .transition_to_ground import TransitionToGround
from .valid_cell import ValidCell
from .wall_jump import WallJump
from .wrap import Wrap

_FILTERS: dict[str, Filter] = {
    f.id: f
    for f in (
        ValidCell(),
        Hazard(),
        BlockedDiagonal(),
        OneWayPlatform(),
        GroundedMovement(),
        JumpingMovement(),
        FallingMovement(),
        DownwardOnly(),
        MomentumPreservation(),
        JumpReachability(),
        JumpTrajectory(),
        JumpTrajectoryExact(),
        TransitionToGround(),
        # The moves of search/moves.py (ladders, drop-through, wrap-around maps).
        Ladder(),
        OneWayDropThrough(),
        DropThroughStart(),
        Wrap(),
        Spring(),
        # Launches (search/moves.py builds them with their settings): air jumps, wall jumps.
        AirJump(),
        WallJump(),
    )
}


def get(filter_id: str) -> Filter:
    """The registered filter with this id; an unknown id is an error, never a no-op."""
    try:
        return _FILTERS[filter_id]
    except KeyError:
        raise KeyError(f"unknown filter {filter_id!r} (known: {', '.join(sorted(_FILTERS))})") from None


def all_ids() -> list[str]:
    """The ids of every registered filter, in registry order."""
    return list(_FILTERS)


# The chains moved to ``paastar_cli.search.chains``; these names stay importable from here.
_CHAIN_NAMES = (
    "DEFAULT_TRAJECTORY", "EXACT", "EXACT_CHAINS", "MOVES", "PAPER", "PAPER_CHAINS", "PAPER_POST",
    "TRAJECTORY_MODES", "UNIVERSAL", "ChainSet", "chains_for", "exact_chain_ids",
)


def __getattr__(name: str) -> Any:
    if name in _CHAIN_NAMES:
        from .. import chains

        return getattr(chains, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["Filter", "NoBatch", "Reject", "all_ids", "get", *_CHAIN_NAMES]
