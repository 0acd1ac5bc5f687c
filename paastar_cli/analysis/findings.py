"""Findings of ``paastar check``: the verdicts of an engine turned into records with stable
rule codes (:mod:`paastar_cli.analysis.rules`), messages and explanations.

Every reporter prints these records; none of them computes a finding of its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from ..levels.model import Cell
from ..search.problem import ImpossibleJump, Problem
from .messages import message, xy
from .platforms import Platform
from .rules import RULES, Rule


@dataclass(frozen=True)
class Explanation:
    """Why a platform is unreachable: the plain-A* route from the closest reachable cell,
    and the jumps on it that physics forbids."""

    start: Cell
    target: Cell
    route: list[Cell]
    impossible_jumps: list[ImpossibleJump]
    # "jump" or "fall" for each impossible jump: a take-off in mid-air (a spawn placed in
    # the air) starts a fall, not a jump.
    kinds: tuple[str, ...] = ()

    @property
    def enclosed(self) -> bool:
        """No route even ignoring physics."""
        return not self.route

    def kind(self, i: int) -> str:
        """``jump`` or ``fall``: what the ``i``-th impossible jump starts with."""
        return self.kinds[i] if i < len(self.kinds) else "jump"

    def because(self, route: str = "the closest route") -> str:
        """The clause a PAA001 or PAA003 message ends with: the first move on the route that
        physics forbids, with its numbers, or that there is no route at all."""
        if self.impossible_jumps:
            j = self.impossible_jumps[0]
            return message("because-jump", route=route, kind=self.kind(0), take_off=j.take_off, landing=j.landing,
                           reason=j.miss or j.reason)
        if self.enclosed:
            return message("because-enclosed")
        return ""


@dataclass(frozen=True)
class Finding:
    """One finding: its rule, a message for a person, the cell to point an editor at (file
    cells), and what it is about (the platform, the explanation, the impossible jump)."""

    rule: Rule
    message: str
    cell: Cell  # where to point an editor (file cells)
    platform: Platform | None = None
    explanation: Explanation | None = None
    jump: ImpossibleJump | None = None
    replay: Any = None  # PAA006: the :class:`~paastar_cli.sim.verify.Replay` that failed
    about: str = ""  # the --fail-on category this finding counts for (defaults to the rule's)
    # the profile the level was checked under, when a run checks several (``--profile``
    # repeated); stamped by the pipeline (:func:`~paastar_cli.analysis.levelcheck.with_profile`)
    profile: str | None = None

    @property
    def category(self) -> str:
        """The ``--fail-on`` category this finding counts for."""
        return self.about or self.rule.category


@dataclass(frozen=True)
class PlatformStatus:
    """An engine's verdict on one platform. ``None`` means unknown (a search limit was hit)."""

    platform: Platform
    reachable: bool | None  # None: unknown (a search limit was hit)
    softlock: bool | None = False
    assessed: bool = True  # all-pairs mode judges only platforms that have a ledge


def jump_kinds(problem: Problem, jumps: Sequence[ImpossibleJump]) -> tuple[str, ...]:
    """``jump`` when the take-off is a ground position, ``fall`` when it is in mid-air."""
    return tuple("jump" if problem.ctx.is_ground(*problem.to_fine(j.take_off)) else "fall" for j in jumps)


def fall_verdict(problem: Problem, take_off: Cell, landing: Cell):
    """Why a fall (no jump impulse) from ``take_off`` cannot land on ``landing`` (file
    cells): the search's ``jump_verdict`` judges a full jump, which a body placed in mid-air
    does not have. None when such a fall can."""
    from ..search.filters.jump_reachability import reach
    from ..search.filters.jump_trajectory import trajectory

    (gx, gy), (x, y) = problem.to_fine(take_off), problem.to_fine(landing)
    verdict = reach(problem.ctx.physics, x - gx, y - gy, 0.0)
    if verdict is not None:
        verdict.filter = "jump-reachability"
        return verdict
    exact = any(f.id == "jump-trajectory-exact" for chain in problem.chains.chains for f in chain)
    if exact:
        from ..search.filters.jump_trajectory_exact import exact_verdict

        verdict = exact_verdict(problem.ctx, gx, gy, x, y, 0.0)
    else:
        verdict = trajectory(problem.ctx, gx, gy, x, y, 0.0, rising=False)
    if verdict is not None:
        verdict.filter = "jump-trajectory-exact" if exact else "jump-trajectory"
    return verdict


def as_falls(problem: Problem, jumps: Sequence[ImpossibleJump], kinds: Sequence[str]) -> list[ImpossibleJump]:
    """``jumps`` with the miss of each fall (mid-air take-off) judged as a fall."""
    out = []
    for j, kind in zip(jumps, kinds, strict=False):
        if kind == "fall":
            v = fall_verdict(problem, j.take_off, j.landing)
            j = replace(j, miss=None if v is None else v.render(problem.factor, getattr(problem, "top_rows", 0)),
                        miss_filter=None if v is None else v.filter)
        out.append(j)
    return out


def explain_route(problem: Problem, start: Cell, goal: Cell) -> Explanation | None:
    """Plain A* from ``start`` to ``goal`` and the jumps on it that physics forbids; None
    when plain A* finds no route either."""
    plain = problem.plain_astar(start, goal)
    if not plain.found:
        return None
    jumps = problem.validate(plain.fine_path)
    kinds = jump_kinds(problem, jumps)
    return Explanation(start, goal, [(s.x, s.y) for s in plain.steps], as_falls(problem, jumps, kinds), kinds)


def explain_cell(problem: Problem, nearest, sources: Sequence[Cell], fallback: Cell | None, default: Cell) -> Explanation:
    """The route from the source closest to the target (``nearest(source)`` is the target
    cell nearest it), else from ``fallback``; an enclosed explanation when neither has one."""
    best: tuple[float, Cell, Cell] | None = None
    for s in sources:
        t = nearest(s)
        d = math.hypot(s[0] - t[0], s[1] - t[1])
        if best is None or d < best[0]:
            best = (d, s, t)
    tried: list[tuple[Cell, Cell]] = []
    if best is not None:
        tried.append((best[1], best[2]))
    if fallback is not None:
        tried.append((fallback, nearest(fallback)))
    for start, goal in tried:
        found = explain_route(problem, start, goal)
        if found is not None:
            return found
    start, goal = tried[0] if tried else (default, default)
    return Explanation(start, goal, [], [])


def explain(problem: Problem, target: Platform, sources: Sequence[Cell], fallback: Cell | None) -> Explanation:
    """Plain A* from the reachable cell closest to the platform, then indirect validation
    of that route: its impossible jumps are what keeps the platform out of reach."""
    default = target.ledges[0] if target.ledges else (target.x0, target.y)
    return explain_cell(problem, target.nearest, sources, fallback, default)


def goal_findings(
    goal: Cell | None,
    spawn: Cell | None,
    goal_status: str,
    explanation: Explanation | None = None,
    label: str | None = None,
    stepped: str | None = None,
) -> list[Finding]:
    """PAA001 when the goal is proved unreachable (explained like a platform: the first
    forbidden jump on the closest route), PAA005 when that is unknown. ``label`` is the goal
    as written (``column:200``); ``goal`` the cell the finding points at."""
    if goal is None:
        return []
    label = label or f"{goal[0]},{goal[1]}"
    if goal_status == "unreachable":
        assert spawn is not None
        because = explanation.because() if explanation is not None else ""
        return [Finding(RULES["PAA001"], message("goal-unreachable", goal=label, spawn=spawn, because=because), goal,
                        explanation=explanation, jump=explanation.impossible_jumps[0] if explanation and explanation.impossible_jumps else None)]
    if goal_status == "unknown":
        if stepped:
            text = message("goal-unknown-stepped", goal=label, spawn=spawn, profile=stepped)
        else:
            text = message("goal-unknown", goal=label, spawn=spawn)
        return [Finding(RULES["PAA005"], text, goal, about="goal")]
    return []


def platform_findings(
    problem: Problem,
    statuses: Sequence[PlatformStatus],
    mode: str,
    spawn: Cell | None,
    goal: Cell | None,
    explain_unreachable: bool = True,
    stepped: str | None = None,
) -> list[Finding]:
    """PAA002 soft-locks, PAA003 unreachable platforms (each explained by its route's first
    impossible jump), PAA004 for each distinct impossible jump, PAA005 for unknowns (under a
    stepped profile, named ``stepped``: what no input program of its search reaches)."""
    suffix = "-stepped" if stepped else ""
    findings: list[Finding] = []
    seen_jumps: set[tuple] = set()
    reachable_cells = [c for ps in statuses if ps.reachable for c in ps.platform.cells]
    if mode == "spawn" and spawn is not None:
        reachable_cells.append(spawn)
    for ps in statuses:
        p = ps.platform
        anchor = p.ledges[0] if p.ledges else (p.x0, p.y)
        target = "the goal" if goal is not None else "the spawn"
        if ps.softlock:
            findings.append(Finding(RULES["PAA002"], message("softlock", platform=p.label, target=target), anchor, platform=p))
        elif ps.softlock is None and ps.reachable:
            findings.append(Finding(RULES["PAA005"], message("softlock-unknown" + suffix, platform=p.label, target=target, profile=stepped), anchor, platform=p, about="softlock"))
        if ps.reachable is None:
            findings.append(Finding(RULES["PAA005"], message("platform-unknown" + suffix, platform=p.label, profile=stepped), anchor, platform=p, about="unreachable"))
        elif ps.reachable is False:
            origin = "the spawn" if mode == "spawn" else "any other platform"
            expl = None
            if explain_unreachable:
                sources = reachable_cells if reachable_cells else [c for q in statuses if q.platform is not p for c in q.platform.ledges]
                expl = explain(problem, p, sources, spawn if mode == "spawn" else None)
            because = expl.because() if expl is not None else ""
            findings.append(Finding(RULES["PAA003"], message("platform-unreachable", platform=p.label, origin=origin, because=because),
                                    anchor, platform=p, explanation=expl))
            if expl is not None and expl.impossible_jumps:
                # The first forbidden jump is what keeps the platform out of reach; the
                # route's later ones start where the player cannot be, so they are noise.
                j = expl.impossible_jumps[0]
                key = (j.take_off, j.landing, j.miss or j.reason)
                if key not in seen_jumps:  # the same jump explains several platforms: once
                    seen_jumps.add(key)
                    findings.append(Finding(RULES["PAA004"], message(
                        "impossible-jump", kind=expl.kind(0), take_off=j.take_off, landing=j.landing,
                        reason=j.miss or j.reason, filter=j.miss_filter or j.filter,
                    ), j.take_off, platform=p, jump=j))
    return findings


def replay_findings(platforms: Sequence[PlatformStatus], goal: Cell | None, replays: Sequence[Any]) -> list[Finding]:
    """PAA006 for each replay (``--verify``) that the simulator could not fly, at the cell
    where it left the path, naming the verdict it fails to confirm."""
    by_cell = {(ps.platform.x0, ps.platform.y): ps.platform for ps in platforms}
    out = []
    for r in replays:
        if r.executed:
            continue
        b = r.goal
        if b == goal:
            what = f"the goal {xy(b)}"
        elif b in by_cell:
            what = f"platform {by_cell[b].label}"
        else:
            what = f"ledge {xy(b)}"
        if r.divergence is not None:
            d = r.divergence
            why = message("replay-diverged", reason=d.reason, time=d.time)
            cell = d.cell
        else:
            why = message("replay-missing", status=(r.reason or "").removeprefix("search "))
            cell = b
        out.append(Finding(RULES["PAA006"], message("replay-failed", what=what, start=r.start, why=why), cell, replay=r))
    return out
