"""One route question (``paastar path``): the PAA* path, the plain A* path and the plain
path's impossible jumps, as one record for the reporters."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..levels.model import Cell
from ..search.problem import DEFAULT_MAX_EXPANSIONS, ImpossibleJump, PathResult, Problem
from .findings import Explanation, Finding, as_falls, jump_kinds
from .messages import message, xy
from .rules import RULES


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
    verify: Any = None  # --verify: a :class:`~paastar_cli.sim.verify.PathVerification`
    kinds: tuple[str, ...] = ()  # "jump" | "fall" for each impossible jump (mid-air take-off: fall)
    # A profile stepped like the game: the route is the stepped search's (its rules' name),
    # "unknown" when no program of its family gets there (it proves no unreachability).
    stepped: str | None = None
    stepped_reason: str = ""

    @property
    def replay_failed(self) -> bool:
        """``--verify``: the model found a path the simulator could not fly."""
        return self.paastar.found and self.verify is not None and not self.verify.executed

    @property
    def explanation(self) -> Explanation | None:
        """Plain A*'s route and its forbidden jumps (None when plain A* found none)."""
        if not self.astar.found:
            return None
        route = [(st.x, st.y) for st in self.astar.steps]
        return Explanation(self.start, self.goal, route, list(self.impossible_jumps), self.kinds)

    @property
    def findings(self) -> list[Finding]:
        """The route's answer as findings, for the formats that print findings: PAA001
        (explained by plain A*'s first forbidden jump), PAA005 (unknown) or PAA006 (the
        replay failed); none when the path is traversable."""
        g = self.goal
        if self.paastar.found:
            if not self.replay_failed:
                return []
            d = self.verify.divergence
            if d is not None:
                why = message("replay-diverged", reason=d.reason, time=d.time)
            else:
                why = message("replay-missing", status=self.verify.reason or "no replay")
            text = message("replay-failed", what=f"the goal {xy(g)}", start=self.start, why=why)
            return [Finding(RULES["PAA006"], text, d.cell if d is not None else g)]
        if self.paastar.status == "unknown":
            return [Finding(RULES["PAA005"], self.verdict, g, about="goal")]
        expl = self.explanation
        if expl is None:
            expl = Explanation(self.start, self.goal, [], [])
        text = message("goal-unreachable", goal=g, spawn=self.start, because=expl.because("plain A*'s route")).replace(
            "from the spawn ", "from ", 1
        )
        return [Finding(RULES["PAA001"], text, g, explanation=expl,
                        jump=expl.impossible_jumps[0] if expl.impossible_jumps else None)]

    @property
    def verdict(self) -> str:
        """One line for a person."""
        s, g = self.start, self.goal
        if self.replay_failed:
            d = self.verify.divergence
            where = f": {d.reason} (it left the path at {xy(d.cell)})" if d is not None else ""
            return (
                f"not verified: a path from {s[0]},{s[1]} to {g[0]},{g[1]} exists under the model "
                f"({len(self.paastar.steps)} cells), but the simulator could not fly it{where}"
            )
        if self.paastar.found and self.stepped:
            return (
                f"traversable: {self.stepped}'s input program gets from {s[0]},{s[1]} to "
                f"{g[0]},{g[1]} ({len(self.paastar.steps)} cells, {self.paastar.cost:.2f} s of game time)"
            )
        if self.paastar.found:
            return (
                f"traversable: a path from {s[0]},{s[1]} to {g[0]},{g[1]} exists "
                f"({len(self.paastar.steps)} cells, cost {self.paastar.cost:.1f})"
            )
        if self.stepped:
            return (
                f"unknown: no input program the stepped search tries ({self.stepped}) gets from "
                f"{s[0]},{s[1]} to {g[0]},{g[1]} ({self.stepped_reason}); not proved unreachable"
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
    kinds = jump_kinds(problem, jumps)
    jumps = as_falls(problem, jumps, kinds)
    ph = problem.physics
    return RouteReport(
        source=problem.level.source,
        start=start,
        goal=goal,
        paastar=paa,
        astar=plain,
        impossible_jumps=jumps,
        kinds=kinds,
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
