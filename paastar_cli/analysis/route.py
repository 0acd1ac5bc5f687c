"""One route question (``paastar path``): the PAA* path, the plain A* path and the plain
path's impossible jumps, as one record for the reporters."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..levels.model import Cell
from ..search.problem import DEFAULT_MAX_EXPANSIONS, ImpossibleJump, PathResult, Problem


@dataclass(frozen=True)
class RouteReport:
    """One ``path`` question's answer: the PAA* result, the plain A* result and the plain
    path's impossible jumps, the problem's settings, and the replay under ``--verify``."""

    source: str
    start: Cell
    goal: Cell
    paastar: PathResult
    astar: PathResult
    impossible_jumps: list[ImpossibleJump] = field(default_factory=list)
    precompute_ms: float = 0.0
    factor: int = 1
    agent: tuple[int, int] = (1, 1)
    physics: dict = field(default_factory=dict)
    verify: object | None = None  # --verify: a :class:`~paastar_cli.sim.verify.PathVerification`

    @property
    def verdict(self) -> str:
        """One line for a person."""
        s, g = self.start, self.goal
        if self.paastar.found:
            return (
                f"traversable: a path from {s[0]},{s[1]} to {g[0]},{g[1]} exists "
                f"({len(self.paastar.steps)} cells, cost {self.paastar.cost:.1f})"
            )
        if self.paastar.status == "unknown":
            return (
                f"unknown: the search stopped after {self.paastar.expanded:,} states without "
                f"deciding whether {g[0]},{g[1]} can be reached from {s[0]},{s[1]}"
            )
        if self.astar.found:
            return (
                f"not traversable: {g[0]},{g[1]} cannot be reached from {s[0]},{s[1]} under "
                f"the physics, although plain A* finds a route with "
                f"{len(self.impossible_jumps)} impossible jump(s)"
            )
        return (
            f"not traversable: {g[0]},{g[1]} cannot be reached from {s[0]},{s[1]}, not even "
            f"ignoring physics"
        )


def analyse_route(
    problem: Problem,
    start: Cell,
    goal: Cell,
    max_expansions: int | None = DEFAULT_MAX_EXPANSIONS,
) -> RouteReport:
    """PAA* and plain A* from ``start`` to ``goal``, and plain A*'s impossible jumps."""
    paa = problem.paastar(start, goal, max_expansions)
    plain = problem.plain_astar(start, goal, max_expansions)
    jumps = problem.validate(plain.fine_path) if plain.found else []
    ph = problem.physics
    return RouteReport(
        source=problem.level.source,
        start=start,
        goal=goal,
        paastar=paa,
        astar=plain,
        impossible_jumps=jumps,
        precompute_ms=problem.precompute_ms,
        factor=problem.factor,
        agent=problem.agent,
        physics={
            "jump_height": ph.jump_height,
            "jump_distance": ph.jump_distance,
            "gravity": ph.gravity,
            "run_speed": ph.run_speed,
            "jump_speed": ph.jump_speed,
        },
    )
