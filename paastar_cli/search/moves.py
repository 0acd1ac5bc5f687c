"""The moves beyond the paper's walk, jump and fall, as settings that change the chains
(each move is a filter of its own module in ``search/filters/``):

* ``ladder`` (always in the chains; it applies only on a level with ladder tiles): climb up
  and down, step off sideways, jump off at the top (``filters/ladder.py``);
* ``drop_through`` (off by default): down + jump falls through a one-way platform
  (``filters/drop_through.py``: ``one-way-drop-through`` replaces ``one-way-platform`` in
  the grounded chain, ``drop-through`` starts the fall below the platform's top);
* ``wrap`` (``none`` by default): leaving one side enters the opposite side
  (``filters/wrap.py``, a post-filter, and :class:`~paastar_cli.search.wrap.WrappedProblem`);
* springs (tile class ``spring``; ``spring_height``, cells): arriving on one bounces the agent
  (``filters/spring.py``, a post-filter, added only on a level that has a spring);
* ``air_jumps`` (0 by default; 1 is a double jump) with ``air_jump_height`` (cells, default
  the jump height): jump again in mid-air (``filters/air_jump.py``);
* ``wall_jump`` (off by default) with ``wall_jump_height`` (cells, default the jump height),
  ``wall_jump_speed`` (cells/s, default the run speed) and ``wall_slide_speed`` (cells/s,
  default none: no slide): kick off a wall away from it, slide down one
  (``filters/wall_jump.py``).

The last two start a new air time in the air: their filters form the chain set's
``launch`` chain (the base's jumping chain without its movement and momentum filters, the
launch filters before ``jump-reachability``), and their ``launches`` hooks add the
candidates (``Problem.successors``). The state's ``air_used`` and ``kick`` fields carry
what they need; the A* core is unchanged.

:func:`with_moves` adds them to any chain set (paper or exact), so every trajectory mode
and both engines see the same moves; :func:`make_problem` builds the problem the settings
call for.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..levels.model import BottomEdge, Level, TopEdge
from ..physics import PhysicsProfile
from .chains import ChainSet
from .filters import get
from .filters.air_jump import AirJump
from .filters.spring import DEFAULT_SPRING_HEIGHT, Spring
from .filters.wall_jump import WallJump
from .filters.wrap import WRAPS
from .problem import Problem
from .state import GROUNDED, JUMPING


@dataclass(frozen=True)
class Moves:
    """Which optional moves a character and map have (the profile settings of the same
    names). The defaults are the paper's character on a map with edges."""

    drop_through: bool = False
    wrap: str = "none"
    spring_height: float = DEFAULT_SPRING_HEIGHT  # cells
    springs: bool = False  # the level has springs (make_problem decides)
    climb_speed: float = 4.0  # cells/s up and down a ladder: only the simulator's clock reads it
    air_jumps: int = 0  # jumps in mid-air before the next landing (1: a double jump)
    air_jump_height: float | None = None  # cells; None: the jump height
    wall_jump: bool = False
    wall_jump_height: float | None = None  # cells; None: the jump height
    wall_jump_speed: float | None = None  # cells/s, the kick's horizontal speed; None: the run speed
    wall_slide_speed: float | None = None  # cells/s, the fall along a wall; None: no slide

    def __post_init__(self) -> None:
        if self.wrap not in WRAPS:
            raise ValueError(f"wrap must be one of {', '.join(WRAPS)}, got {self.wrap!r}")
        self.launch_filters()  # checks the launch settings (ValueError with the key's name)

    def launch_filters(self) -> tuple:
        """The launch chain's move filters these settings call for (none by default)."""
        out: list = []
        if self.air_jumps:
            out.append(AirJump(self.air_jumps, self.air_jump_height))
        else:
            AirJump(self.air_jumps, self.air_jump_height)  # validate the settings anyway
        wall = WallJump(self.wall_jump, self.wall_jump_height, self.wall_jump_speed, self.wall_slide_speed)
        if self.wall_jump:
            out.append(wall)
        return tuple(out)

    def describe(self) -> str:
        """The non-default moves, for reports (``""`` when there are none)."""
        parts = []
        if self.drop_through:
            parts.append("drop-through")
        if self.wrap != "none":
            parts.append(f"wrap {self.wrap}")
        if self.air_jumps:
            parts.append("double jump" if self.air_jumps == 1 else f"{self.air_jumps} air jumps")
        if self.wall_jump:
            parts.append("wall jump" + (" and slide" if self.wall_slide_speed is not None else ""))
        return ", ".join(parts)


def with_moves(base: ChainSet, moves: Moves = Moves()) -> ChainSet:
    """``base`` with the moves' filters: ``ladder`` right after ``grounded-movement`` (it
    turns a jump straight up a ladder back into a climb), ``one-way-drop-through`` in place
    of ``one-way-platform`` when ``drop_through`` is on, and ``wrap`` after the
    post-filters when the map wraps."""
    ladder = get("ladder")
    drop = get("one-way-drop-through")
    drop_start = get("drop-through")
    chains = []
    for mode, chain in enumerate(base.chains):
        out = []
        for f in chain:
            if f.id == "one-way-platform" and moves.drop_through and mode == GROUNDED:
                out.append(drop)
                continue
            if f.id in ("ladder", "one-way-drop-through", "drop-through"):
                continue  # already there: with_moves is idempotent
            out.append(f)
            if f.id == "grounded-movement" and mode == GROUNDED:
                out.append(ladder)
                if moves.drop_through:
                    out.append(drop_start)
        chains.append(tuple(out))
    post = tuple(f for f in base.post if f.id not in ("wrap", "spring"))
    if moves.springs:
        post = (*post, Spring(moves.spring_height))
    if moves.wrap != "none":
        post = (*post, get("wrap"))
    launch: tuple = ()
    movers = moves.launch_filters()
    if movers:
        # the jumping chain judges a new air time's first move; its movement and momentum
        # filters belong to an air time under way, not to one that starts here
        out = []
        for f in chains[JUMPING]:
            if f.id in ("jumping-movement", "momentum-preservation"):
                continue
            if f.id == "jump-reachability":
                out.extend(movers)
            out.append(f)
        launch = tuple(out)
    return ChainSet(chains=tuple(chains), post=post, launch=launch)  # type: ignore[arg-type]


def make_problem(
    level: Level,
    physics: PhysicsProfile,
    agent: tuple[int, int] = (1, 1),
    factor: int = 1,
    bottom: str = BottomEdge.FLOOR,
    chains: ChainSet | None = None,
    top: str = TopEdge.SOLID,
    moves: Moves = Moves(),
) -> Problem:
    """The search problem for these settings: a :class:`Problem`, or a
    :class:`~paastar_cli.search.wrap.WrappedProblem` when the map wraps; the chains (the
    paper's by default) get the moves' filters."""
    from dataclasses import replace

    from .chains import PAPER

    if bool(level.spring.any()) != moves.springs:
        moves = replace(moves, springs=bool(level.spring.any()))
    chainset = with_moves(PAPER if chains is None else chains, moves)
    if moves.wrap != "none":
        from .wrap import WrappedProblem

        problem: Problem = WrappedProblem(level, physics, agent, factor, bottom, chainset, top, moves.wrap)
    else:
        problem = Problem(level, physics, agent, factor, bottom, chainset, top)
    problem.climb_speed = moves.climb_speed  # the simulator's clock on ladders (sim/simulator.py)
    return problem


__all__ = ["Moves", "make_problem", "with_moves"]
