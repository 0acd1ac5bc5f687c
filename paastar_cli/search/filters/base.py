"""What a filter is (paper, Section 3, Figure 3).

A filter is a small object with an ``id`` and ``check(state, candidate, ctx)``. It returns
the candidate (accept), a new state (transform) or a :class:`Reject` (discard, with a reason
that carries the numbers). Filters are pure: the chain that runs them stamps the rejecting
filter's id onto the :class:`Reject` (as yamllint's linter stamps ``problem.rule``).
"""

from __future__ import annotations

from typing import Any, ClassVar

from ..context import FilterContext
from ..state import State


class Reject:
    """A rejection. ``template`` is a ``str.format`` string over ``values``; lengths (floats,
    in search cells) and cells (``(x, y)`` tuples) are converted to the file's cells only when
    rendered, so rejecting stays cheap in the search's hot loop."""

    __slots__ = ("template", "values", "filter")

    def __init__(self, template: str, **values: Any) -> None:
        self.template = template
        self.values = values
        self.filter = ""

    def render(self, factor: int = 1, top_rows: int = 0) -> str:
        """The message in the file's cells: ``factor`` fine cells per file cell and
        ``top_rows`` sky rows above the map (``top = open``) taken back out."""
        return self.template.format(**scale_values(self.values, factor, top_rows))

    @property
    def message(self) -> str:
        """The rejection's reason in search cells (factor 1)."""
        return self.render(1)

    def __repr__(self) -> str:
        return f"Reject({self.filter or '?'}: {self.message})"


def scale_values(values: dict[str, Any], factor: int, top_rows: int = 0) -> dict[str, Any]:
    """Search-cell numbers -> file-cell numbers (``--factor``; cells also lose the sky rows
    that ``top = open`` adds above the map)."""
    if factor == 1 and not top_rows:
        return dict(values)
    out: dict[str, Any] = {}
    for key, value in values.items():
        if isinstance(value, float):
            out[key] = value / factor
        elif isinstance(value, tuple) and len(value) == 2:
            out[key] = (value[0] // factor, value[1] // factor - top_rows)
        else:
            out[key] = value
    return out


class NoBatch(Exception):
    """A filter of the chain has no batch form (the jump graph then uses its scalar builder)."""


class Filter:
    """The whole contract of a filter, with the defaults of every optional hook.

    A filter overrides :meth:`check` and, where it can say more, the hooks below. Every hook
    only lets an engine skip work: it must never change an answer or a rejection.
    """

    #: The stable id chains name the filter by (``jump-reachability``).
    id: ClassVar[str] = ""
    #: True when :meth:`check` reads no grid, only the state and the candidate relative to
    #: take-off: the jump graph then runs it once per relative state for every take-off cell.
    grid_free: ClassVar[bool] = False

    def check(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        """Accept (``cand``), transform (a new state) or reject (a :class:`Reject`)."""
        raise NotImplementedError

    @staticmethod
    def allows_move(dx: int, dy: int, side: int) -> bool:
        """False when the filter rejects the move ``(dx, dy)`` on it and on ``side =
        sign(x - x_g)`` alone, whatever the level (``ChainSet.moves`` then never builds it)."""
        return True

    @staticmethod
    def applies(ctx: FilterContext) -> bool:
        """False when the filter accepts every candidate unchanged in ``ctx`` (``hazard`` on
        a level without hazards): the chain then leaves it out there."""
        return True

    def launches(self, ctx: FilterContext) -> tuple[tuple[int, int, float, float, int, int], ...]:
        """The moves this filter adds from an airborne state that start a new air time where
        the agent is (an air jump, a wall kick, a wall slide's release), each ``(dx, dy,
        cost, v0y, spent, kick)``: the candidate is ``State(x + dx, y + dy, JUMPING if dy < 0
        else FALLING, x, y, v0y, air_used + spent, kick)``, judged by the chain set's
        ``launch`` chain (see ``search/chains.py``). The default adds none."""
        return ()

    def launch_physics(self, ctx: FilterContext) -> Any:
        """The profile (search cells) the air times this filter launches with ``kick = 1``
        fly with, when it is not the context's (a wall jump's kick speed); None by default."""
        return None

    def batch(self, state: State, cand: State, grid: Any, origins: Any) -> list:
        """The decision of :meth:`check` for every take-off cell in ``origins`` at once
        (``cand`` relative to take-off; see :mod:`paastar_cli.search.jumpgraph`): a list of
        ``(state, origins that get it)``. The default says there is no batch form."""
        raise NoBatch(self.id)

    @property
    def has_batch(self) -> bool:
        """Whether this filter overrides :meth:`batch` (the jump graph's vectorised path)."""
        return type(self).batch is not Filter.batch


def sign(v: int) -> int:
    """-1, 0 or 1: the sign of ``v``."""
    return (v > 0) - (v < 0)
