"""Which of a PAA* path's moves start a new air time in mid-air (air jumps, wall kicks, wall
slides: ``search/filters/air_jump.py``, ``wall_jump.py``), for the verifier.

A path's states say it where the new air time goes on (its take-off is the cell the move
left, its ``air_used`` or ``kick`` changed, or its ``v0y`` is a slide's); a launch that
lands at once leaves only a grounded state, so each airborne move is also replayed
through the problem's ordinary chains: a move they do not give was a launch.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..search.filters import Reject
from ..search.state import GROUNDED, State

AIR_JUMP = "air-jump"
WALL_JUMP = "wall-jump"
WALL_SLIDE = "wall-slide"


def launch_kind(problem, a: State, b: State) -> str | None:
    """The launch that took the airborne state ``a`` to ``b``, or None for an ordinary move."""
    if a.mode == GROUNDED or not problem.launches:
        return None
    if b.mode != GROUNDED and (b.gx, b.gy) == (a.x, a.y) and (b.gx, b.gy) != (a.gx, a.gy):
        if b.air_used > a.air_used:
            return AIR_JUMP
        if b.kick:
            return WALL_JUMP
        if b.v0y > 0:
            return WALL_SLIDE
    plain = problem.step(a, b.x - a.x, b.y - a.y)
    if not isinstance(plain, Reject) and plain == b:
        return None
    for entry in problem.launches:
        if (entry[0], entry[1]) != (b.x - a.x, b.y - a.y):
            continue
        out = problem.launch(a, entry)
        if not isinstance(out, Reject) and out == b:
            return AIR_JUMP if entry[4] else WALL_JUMP if entry[5] else WALL_SLIDE
    return None


def launches_of(problem, states: Sequence) -> list[tuple[int, str]]:
    """``(index of the move's first state, kind)`` for every launch on a path of states."""
    if not problem.launches:
        return []
    out = []
    for i, (a, b) in enumerate(zip(states, states[1:], strict=False)):
        if not isinstance(a, State) or not isinstance(b, State):
            continue
        kind = launch_kind(problem, a, b)
        if kind is not None:
            out.append((i, kind))
    return out


def air_move(problem, states: Sequence) -> str | None:
    """The first kind of launch a path uses, or None."""
    found = launches_of(problem, states)
    return found[0][1] if found else None
