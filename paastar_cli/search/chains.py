"""The filter chains, as data (paper, Figures 3 and 4): which filters run, in which order,
for each movement state, per ``--trajectory`` mode.

A chain names filters by id; :class:`ChainSet` resolves them through the registry
(:mod:`paastar_cli.search.filters`) once. Nothing here is imported by a filter module.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from .context import FilterContext
from .filters import Filter, Reject, get
from .state import FALLING, GROUNDED, JUMPING, State

UNIVERSAL = ("valid-cell", "hazard", "blocked-diagonal")

# The paper's chains, per movement state of the *current* state (Section 3). One addition:
# the paper's grounded chain has no reachability check, so the first cell of a jump was never
# tested (with H < 1 a diagonal jump onto a 1-cell step was accepted). Grounded and walk-off
# candidates always pass jump-reachability, so nothing else changes.
# Tile classes beyond solid add two filters, which accept every move on a level of solid
# and empty cells only: ``hazard`` (universal) and ``one-way-platform``, in all three chains
# because a move down can start on the ground (a step or drop off a platform), at a jump's
# apex or in a fall.
PAPER_CHAINS: Mapping[int, Sequence[str]] = {
    GROUNDED: (*UNIVERSAL, "one-way-platform", "grounded-movement", "jump-reachability"),
    JUMPING: (
        *UNIVERSAL,
        "one-way-platform",
        "jumping-movement",
        "momentum-preservation",
        "jump-reachability",
        "jump-trajectory",
    ),
    FALLING: (
        *UNIVERSAL,
        "one-way-platform",
        "falling-movement",
        "downward-only",
        "momentum-preservation",
        "jump-reachability",
        "jump-trajectory",
    ),
}
PAPER_POST: Sequence[str] = ("transition-to-ground",)


SQRT2 = 2.0**0.5
MOVES = tuple(
    (dx, dy, SQRT2 if dx and dy else 1.0)
    for dx, dy in ((1, 0), (-1, 0), (0, -1), (0, 1), (1, -1), (-1, -1), (1, 1), (-1, 1))
)


@dataclass(frozen=True)
class ChainSet:
    """Resolved chains: filter objects per movement state, plus the post-filters.

    ``moves[mode][side + 1]`` lists the 8 moves ``(dx, dy, cost)`` minus those that a filter
    of that mode's chain rejects on the move and on ``side = sign(x - x_g)`` alone (a filter
    says so with ``allows_move(dx, dy, side)``: downward-only, momentum-preservation). It
    only saves building candidates that are bound to fail; :meth:`step` still runs every
    filter, so replays report the same rejections.

    Likewise a filter with ``applies(ctx)`` may say that it accepts every candidate,
    unchanged, in that context (``hazard`` on a level without hazards); :meth:`step` then
    leaves it out for that context, which changes no answer and no rejection.

    ``launch`` is the chain of the moves that start a new air time in the air (air jumps,
    wall kicks, a wall slide's release: ``search/moves.py`` builds it when one of them is
    on; empty, the paper's): its filters' ``launches`` hooks name the candidates, and
    :meth:`launch_step` runs it, then the post-filters.
    """

    chains: tuple[tuple[Filter, ...], tuple[Filter, ...], tuple[Filter, ...]]
    post: tuple[Filter, ...]
    moves: tuple[tuple[tuple[tuple[int, int, float], ...], ...], ...] = ()
    launch: tuple[Filter, ...] = ()

    def __post_init__(self) -> None:
        if not self.moves:
            moves = tuple(
                tuple(
                    tuple(
                        m
                        for m in MOVES
                        if all(f.allows_move(m[0], m[1], side) for f in chain)
                    )
                    for side in (-1, 0, 1)
                )
                for chain in self.chains
            )
            object.__setattr__(self, "moves", moves)

    @classmethod
    def from_ids(
        cls,
        chains: Mapping[int, Sequence[str]] = PAPER_CHAINS,
        post: Sequence[str] = PAPER_POST,
    ) -> ChainSet:
        """Resolve chains given as filter ids (per movement state) and post-filter ids through the
        registry; an unknown id is a KeyError."""
        resolved = tuple(tuple(get(i) for i in chains[m]) for m in (GROUNDED, JUMPING, FALLING))
        return cls(chains=resolved, post=tuple(get(i) for i in post))  # type: ignore[arg-type]

    def bound_for(self, ctx: FilterContext) -> tuple:
        """The bound ``(check, id)`` chains per movement state, without the filters that do
        not apply in ``ctx``. Kept on the context (one chain set at a time), so no state is
        shared between contexts."""
        cached = ctx.caches.bound_chains
        if cached[0] is self:
            return cached[1]
        bound = tuple(
            tuple(
                (f.check, f.id)
                for f in (*chain, *self.post)
                if f.applies(ctx)
            )
            for chain in (*self.chains, self.launch)
        )
        ctx.caches.bound_chains = (self, bound)
        return bound

    def step(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        """Run the chain of ``state``'s movement state, then the post-filters. A rejection
        stops the chain and comes back stamped with the rejecting filter's id."""
        cached = ctx.caches.bound_chains
        bound = cached[1] if cached[0] is self else self.bound_for(ctx)
        for check, filter_id in bound[state.mode]:
            out = check(state, cand, ctx)
            if out.__class__ is Reject:
                out.filter = filter_id
                return out
            cand = out
        return cand

    def launch_step(self, state: State, cand: State, ctx: FilterContext) -> State | Reject:
        """Run the ``launch`` chain, then the post-filters, on a candidate that starts a new
        air time where the airborne ``state`` is (see :meth:`Filter.launches`)."""
        cached = ctx.caches.bound_chains
        bound = cached[1] if cached[0] is self else self.bound_for(ctx)
        for check, filter_id in bound[3]:
            out = check(state, cand, ctx)
            if out.__class__ is Reject:
                out.filter = filter_id
                return out
            cand = out
        return cand


PAPER = ChainSet.from_ids()

# ``--trajectory exact``: the paper's chains with the arc swept along the true parabola
# (jump_trajectory_exact.py) instead of the paper's grid lines; it also closes the grounded
# chain, so the move that starts an air time is swept too.
def exact_chain_ids() -> dict[int, tuple[str, ...]]:
    """The chains of ``--trajectory exact``, as ids: the paper's, with ``jump-trajectory``
    replaced by ``jump-trajectory-exact``, which also closes the grounded chain. In the
    paper's grounded chain the first cell of an air time is never swept, so a diagonal
    step up onto a ledge under a low ceiling (the box fits there only at one instant of the
    rise) is accepted; here the move that starts the air time is checked too (walks pass)."""
    out = {
        m: tuple("jump-trajectory-exact" if i == "jump-trajectory" else i for i in PAPER_CHAINS[m])
        for m in (GROUNDED, JUMPING, FALLING)
    }
    if "jump-trajectory-exact" not in out[GROUNDED]:
        out[GROUNDED] = (*out[GROUNDED], "jump-trajectory-exact")
    return out


EXACT_CHAINS: Mapping[int, Sequence[str]] = exact_chain_ids()
EXACT = ChainSet.from_ids(EXACT_CHAINS)

TRAJECTORY_MODES = {"paper": PAPER, "exact": EXACT}

# The command line's default, chosen from the measurements in docs/verification.md: against
# an exhaustive search of the simulator's own game, "exact" reported no false positive on 500
# generated levels and the examples, "paper" reported 20% of truly unreachable pairs as
# reachable. The library's Problem keeps the paper's chains (and `paastar bench` uses them),
# so the paper's experiment is reproduced as published.
from ..defaults import DEFAULT_TRAJECTORY  # noqa: E402,F401 ("exact"; re-exported)


def chains_for(trajectory: str) -> ChainSet:
    """The chain set of a ``--trajectory`` mode; an unknown mode is an error."""
    try:
        return TRAJECTORY_MODES[trajectory]
    except KeyError:
        raise KeyError(
            f"unknown trajectory mode {trajectory!r} (known: {', '.join(TRAJECTORY_MODES)})"
        ) from None


__all__ = [
    "DEFAULT_TRAJECTORY", "EXACT", "EXACT_CHAINS", "MOVES", "PAPER", "PAPER_CHAINS", "PAPER_POST",
    "TRAJECTORY_MODES", "UNIVERSAL", "ChainSet", "chains_for", "exact_chain_ids",
]
