"""Findings of ``paastar check``: the verdicts of an engine turned into records with stable
rule codes (:mod:`paastar_cli.analysis.rules`), messages and explanations.

Every reporter prints these records; none of them computes a finding of its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ..levels.model import Cell
from ..search.problem import ImpossibleJump, Problem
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

    @property
    def enclosed(self) -> bool:
        """No route even ignoring physics."""
        return not self.route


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
    about: str = ""  # the --fail-on category this finding counts for (defaults to the rule's)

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


def explain(problem: Problem, target: Platform, sources: Sequence[Cell], fallback: Cell | None) -> Explanation:
    """Plain A* from the reachable cell closest to the platform, then indirect validation
    of that route: its impossible jumps are what keeps the platform out of reach."""
    best: tuple[float, Cell, Cell] | None = None
    for s in sources:
        t = target.nearest(s)
        d = math.hypot(s[0] - t[0], s[1] - t[1])
        if best is None or d < best[0]:
            best = (d, s, t)
    tried: list[tuple[Cell, Cell]] = []
    if best is not None:
        tried.append((best[1], best[2]))
    if fallback is not None:
        tried.append((fallback, target.nearest(fallback)))
    for start, goal in tried:
        plain = problem.plain_astar(start, goal)
        if plain.found:
            jumps = problem.validate(plain.fine_path)
            return Explanation(start, goal, [(s.x, s.y) for s in plain.steps], jumps)
    if tried:
        start, goal = tried[0]
    else:
        start = goal = target.ledges[0] if target.ledges else (target.x0, target.y)
    return Explanation(start, goal, [], [])


def goal_findings(goal: Cell | None, spawn: Cell | None, goal_status: str, label: str | None = None) -> list[Finding]:
    """PAA001 when the goal is proved unreachable, PAA005 when that is unknown. ``label`` is
    the goal as written (``column:200``); ``goal`` the cell the finding points at."""
    if goal is None:
        return []
    label = label or f"{goal[0]},{goal[1]}"
    if goal_status == "unreachable":
        assert spawn is not None
        return [Finding(RULES["PAA001"], f"goal {label} cannot be reached from the spawn {spawn[0]},{spawn[1]}", goal)]
    if goal_status == "unknown":
        return [Finding(RULES["PAA005"], f"unknown whether goal {label} can be reached: a search hit --max-states", goal, about="goal")]
    return []


def platform_findings(
    problem: Problem,
    statuses: Sequence[PlatformStatus],
    mode: str,
    spawn: Cell | None,
    goal: Cell | None,
    explain_unreachable: bool = True,
) -> list[Finding]:
    """PAA002 soft-locks, PAA003 unreachable platforms (each explained by its route's first
    impossible jump), PAA004 for each distinct impossible jump, PAA005 for unknowns."""
    findings: list[Finding] = []
    seen_jumps: set[tuple] = set()
    reachable_cells = [c for ps in statuses if ps.reachable for c in ps.platform.cells]
    if mode == "spawn" and spawn is not None:
        reachable_cells.append(spawn)
    for ps in statuses:
        p = ps.platform
        anchor = p.ledges[0] if p.ledges else (p.x0, p.y)
        if ps.softlock:
            what = "the goal"
            findings.append(Finding(RULES["PAA002"], f"soft-lock: platform {p.label} can be reached from the spawn, but {what} cannot be reached from it", anchor, platform=p))
        elif ps.softlock is None and ps.reachable:
            findings.append(Finding(RULES["PAA005"], f"unknown whether the goal can be reached from platform {p.label}: a search hit --max-states", anchor, platform=p, about="softlock"))
        if ps.reachable is None:
            findings.append(Finding(RULES["PAA005"], f"unknown whether platform {p.label} can be reached: a search hit --max-states", anchor, platform=p, about="unreachable"))
        elif ps.reachable is False:
            origin = "the spawn" if mode == "spawn" else "any other ledge"
            expl = None
            if explain_unreachable:
                sources = reachable_cells if reachable_cells else [c for q in statuses if q.platform is not p for c in q.platform.ledges]
                expl = explain(problem, p, sources, spawn if mode == "spawn" else None)
            msg = f"platform {p.label} cannot be reached from {origin}"
            if expl is not None and expl.impossible_jumps:
                j = expl.impossible_jumps[0]
                msg += f": the jump from {j.take_off[0]},{j.take_off[1]} to {j.landing[0]},{j.landing[1]} {j.miss or j.reason}"
            elif expl is not None and expl.enclosed:
                msg += ": no route even ignoring physics"
            findings.append(Finding(RULES["PAA003"], msg, anchor, platform=p, explanation=expl))
            if expl is not None:
                for j in expl.impossible_jumps:
                    key = (j.take_off, j.landing, j.miss or j.reason)
                    if key in seen_jumps:
                        continue  # the same jump explains several platforms: report it once
                    seen_jumps.add(key)
                    findings.append(Finding(RULES["PAA004"], f"impossible jump from {j.take_off[0]},{j.take_off[1]} to {j.landing[0]},{j.landing[1]}: {j.miss or j.reason} ({j.miss_filter or j.filter})", j.take_off, platform=p, jump=j))
    return findings
