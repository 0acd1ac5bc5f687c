"""What filters may read: the collision grids, the physics profile, and the caches of the
problem that built the context.

The context is built once per level, agent, physics and factor. The caches belong to the
problem (:class:`SearchCaches`, cleared in one place: :meth:`SearchCaches.clear`); they only
memoise pure functions of those inputs, so sharing them between searches never changes an
answer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..body import BodyGrid
from ..physics import PhysicsProfile


@dataclass(eq=False)
class SearchCaches:
    """Every memo the filters keep for one problem. ``clear()`` empties all of them (the
    benchmark's cold start); nothing else in the search keeps per-problem state."""

    reach: dict = field(default_factory=dict)  # jump-reachability: (dx, dy, v0y) -> verdict
    trajectory: dict = field(default_factory=dict)  # jump-trajectory: take-off, cell -> verdict
    exact: Any = None  # jump-trajectory-exact: the sweep tables (built on first use)
    # ChainSet.bound_for: (chain set, its chains' bound checks without the filters that do
    # not apply here). Bound methods resolved once: attribute look-ups are the hot loop's cost.
    bound_chains: tuple = (None, None)
    # plain A*'s moves: (per cell the bit mask of allowed moves, per mask the moves)
    geometric: Any = None

    def clear(self) -> None:
        """Drop every cached result (a new physics profile or grid invalidates them)."""
        self.reach.clear()
        self.trajectory.clear()
        self.exact = None
        self.bound_chains = (None, None)
        self.geometric = None


@dataclass(eq=False)
class FilterContext:
    """What every filter reads: the body grid, the physics in search cells and the scale
    ``factor``, with fast per-cell look-ups."""

    body: BodyGrid
    physics: PhysicsProfile  # in search cells (already scaled by ``factor``)
    factor: int = 1
    valid: list[list[bool]] = field(init=False, repr=False)
    ground: list[list[bool]] = field(init=False, repr=False)
    # Tile classes beyond solid (see paastar_cli/body.py): the body touches a hazard; a
    # one-way cell is directly under the body; an air path may pass (valid and no hazard).
    hazard: list[list[bool]] = field(init=False, repr=False)
    one_way_below: list[list[bool]] = field(init=False, repr=False)
    clear: list[list[bool]] = field(init=False, repr=False)
    has_hazard: bool = field(init=False)
    has_one_way: bool = field(init=False)
    width: int = field(init=False)
    height: int = field(init=False)
    jump_v0y: float = field(init=False)
    caches: SearchCaches = field(default_factory=SearchCaches, repr=False)
    # A wall jump's kick (filters/wall_jump.py) flies at its own horizontal speed: the
    # profile with that run speed, in search cells; None when the kick's speed is the run
    # speed (the problem sets it from its chains).
    kick_physics: PhysicsProfile | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        # Python lists: scalar look-ups on numpy arrays cost ~10x more in the hot loop.
        self.valid = self.body.valid.tolist()
        self.ground = self.body.ground.tolist()
        self.hazard = self.body.hazard.tolist()
        self.one_way_below = self.body.one_way_below.tolist()
        self.has_hazard = bool(self.body.hazard.any())
        self.has_one_way = bool(self.body.one_way_below.any())
        # A level with no hazard shares the valid lists: no copy, same answers.
        self.clear = self.body.clear.tolist() if self.has_hazard else self.valid
        self.height, self.width = self.body.valid.shape
        self.jump_v0y = -self.physics.jump_speed

    def air_physics(self, kick: int) -> PhysicsProfile:
        """The profile an air time is judged with: the kick's for a wall jump's (``kick`` 1,
        when its speed differs from the run speed), else the profile."""
        return self.kick_physics if kick and self.kick_physics is not None else self.physics

    def is_valid(self, x: int, y: int) -> bool:
        """Whether the agent's body fits at ``(x, y)`` (False outside the grid)."""
        return 0 <= x < self.width and 0 <= y < self.height and self.valid[y][x]

    def is_ground(self, x: int, y: int) -> bool:
        """Whether the agent stands on ground at ``(x, y)`` (False outside the grid)."""
        return 0 <= x < self.width and 0 <= y < self.height and self.ground[y][x]

    def is_clear(self, x: int, y: int) -> bool:
        """Whether ``(x, y)`` is free of solid tiles for the body (False outside the grid)."""
        return 0 <= x < self.width and 0 <= y < self.height and self.clear[y][x]

    def is_hazard(self, x: int, y: int) -> bool:
        """Whether the body at ``(x, y)`` touches a hazard (False outside the grid)."""
        return 0 <= x < self.width and 0 <= y < self.height and self.hazard[y][x]
