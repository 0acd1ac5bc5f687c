"""Whole-level validation (``paastar check``): reachability of every platform and the goal,
soft-locks, and for each unreachable platform the jump that physics forbids.

:func:`check_level` decides which questions to ask and in which mode; an engine of
:mod:`paastar_cli.analysis.engines` answers them (``fast``: the ground graph, never
"unknown"; ``pairwise``: one PAA* search per question, the paper's protocol; tests hold
them to the same answers) and :mod:`paastar_cli.analysis.findings` turns the answers into
findings.

The goal is a cell or a region (:mod:`paastar_cli.goals`: ``column:X``, ``edge:right``, ...;
reached when the agent is anywhere in it, standing or in the air). A soft-lock is a place
the spawn reaches from which the goal can no longer be reached; they are only reported when
the goal is reachable from the spawn (when it is not, the level fails on PAA001 already and
every place would trivially be a soft-lock). A level without a goal gets reachability only:
no soft-locks, since "lost" needs something to lose (give ``goal = "spawn"`` for the old
rule "a place from which the spawn cannot be reached again").
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from ..goals import Region, point
from ..levels.model import Cell
from ..search.problem import DEFAULT_MAX_EXPANSIONS, Problem
from .engines import ENGINES, Engine, Progress, make_engine
from .findings import (
    Explanation,
    Finding,
    PlatformStatus,
    explain_cell,
    goal_findings,
    platform_findings,
)
from .platforms import find_platforms
from .reachability import LedgeReachability


@dataclass(frozen=True)
class CheckReport:
    """The verdicts and findings of one level's check (file cells throughout)."""

    source: str
    width: int
    height: int
    spawn: Cell | None
    goal: Cell | None
    mode: str  # "spawn" | "all-pairs"
    engine: str
    platforms: list[PlatformStatus]
    goal_reachable: bool | None  # None: no goal, or unknown (see goal_status)
    goal_status: str  # reachable | unreachable | unknown | no-goal
    findings: list[Finding] = field(default_factory=list)
    # All-pairs mode: which ledges reach which, as groups of mutually reachable ledges and
    # the DAG between them (linear in the answer's structure, issue 13); the ordered pairs
    # are derived from it on request (:attr:`reachable_pairs`, ``reachability.pairs()``).
    reachability: LedgeReachability | None = None
    stats: dict = field(default_factory=dict)
    failing: bool = False  # set by :func:`with_fail_on`
    verify: object | None = None  # --verify: a :class:`~paastar_cli.sim.verify.CheckVerification`
    # The goal as a region (None without a goal); ``goal`` is then its cell, or for a larger
    # region the cell of it nearest the spawn (where a report points an editor).
    goal_region: Region | None = None

    @property
    def goal_label(self) -> str:
        """The goal for messages: its cell ``12,3`` when it is one (a marker, a placement, a
        cell), else the region as written: ``column:200``, ``edge:top; 3,4``."""
        if self.goal_region is not None and self.goal_region.cell is None:
            return self.goal_region.label
        return "" if self.goal is None else f"{self.goal[0]},{self.goal[1]}"
    # --suggest: one :class:`~paastar_cli.repair.RepairResult` (or None: not searched) per
    # finding, in the order of ``findings``; empty without --suggest.
    repairs: tuple = ()
    # --suggest when no finding was searched: why (one line: no finding fails the run, or the
    # failing ones are of rules repair does not handle); "" otherwise or without --suggest.
    repair_note: str = ""
    # The profile this check ran under when the run checks several (--profile repeated,
    # profile = [...]); None in a run under one profile (its output is then unchanged).
    profile: str | None = None

    @property
    def reachable_pairs(self) -> list[tuple[Cell, Cell]] | None:
        """All-pairs mode: every reachable ordered ledge pair ``(a, b)``, ``a != b``, as a
        list (quadratic in the ledges: for large levels iterate ``reachability.pairs()``);
        None in spawn mode."""
        return None if self.reachability is None else list(self.reachability.pairs())

    @property
    def ledges(self) -> list[Cell]:
        """Every ledge of every platform, in platform order."""
        return [c for ps in self.platforms for c in ps.platform.ledges]

    def count(self, rule_id: str) -> int:
        """How many findings of rule ``rule_id``."""
        return sum(1 for f in self.findings if f.rule.id == rule_id)

    def repair_of(self, index: int):
        """The repair search of ``findings[index]``, or None (not asked, or not searched)."""
        return self.repairs[index] if index < len(self.repairs) else None

    @property
    def unknown(self) -> bool:
        """Whether some verdict is unknown (a search limit was hit)."""
        return any(f.rule.id == "PAA005" for f in self.findings)


def _goal_status(g: bool | None) -> str:
    return "unknown" if g is None else "reachable" if g else "unreachable"


def check_level(
    problem: Problem,
    spawn: Cell | None,
    goal: Cell | Region | None,
    all_pairs: bool = False,
    engine: str | Engine = "fast",
    max_expansions: int | None = DEFAULT_MAX_EXPANSIONS,
    progress: Progress | None = None,
    explain: bool = True,
) -> CheckReport:
    """Check one level: spawn mode (what the spawn reaches, soft-locks, the goal) or, with
    ``all_pairs`` or without a spawn, every ordered pair of ledges. ``engine`` is a name of
    :data:`ENGINES` or an engine built by :func:`~paastar_cli.analysis.engines.make_engine`
    (the pipeline keeps it to replay the paths behind the verdicts)."""
    if isinstance(engine, str) and engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    t0 = time.perf_counter()
    level = problem.level
    region: Region | None
    if goal is None or isinstance(goal, Region):
        region = goal
    else:
        region = point(goal, level.width, level.height)
    goal = None if region is None else region.anchor(spawn)
    if spawn is not None:
        problem.check_cell(spawn, "spawn")
    if region is not None and region.cell is not None:
        problem.check_cell(region.cell, "goal")
    target = region.cell if region is not None and region.cell is not None else region
    platforms = find_platforms(problem.coarse_body)
    mode = "all-pairs" if (all_pairs or spawn is None) else "spawn"
    eng = make_engine(engine, problem, [target] if target is not None else [], max_expansions) if isinstance(engine, str) else engine
    statuses: list[PlatformStatus] = []
    soft: dict = {}
    goal_status = "no-goal"
    goal_reachable: bool | None = None
    relation: LedgeReachability | None = None

    if mode == "spawn":
        assert spawn is not None
        reached = eng.reached_from(spawn)
        total = len(platforms) + 1
        verdicts = []
        for i, p in enumerate(platforms):
            verdicts.append((p, reached((p.x0, p.y))))
            if progress:
                progress(i + 1, total)
        if target is not None:
            goal_reachable = reached(target)
            goal_status = _goal_status(goal_reachable)
        # Soft-locks: reachable places from which the goal is lost (none without a goal:
        # a goal-less level gets reachability only, issue 11).
        if goal_status == "reachable":
            soft = eng.softlocks(spawn, target, [p for p, r in verdicts if r])
        statuses = [PlatformStatus(p, r, soft.get(p, False)) for p, r in verdicts]
        if progress:
            progress(total, total)
    else:
        ledges = [c for p in platforms for c in p.ledges]
        relation = eng.ledge_reachability(ledges, progress)
        # A platform counts as reached when another platform reaches it: its own ledges
        # reaching each other says nothing (a platform of one is not assessed).
        by_others = eng.reached_by_others(platforms, relation) if len(platforms) > 1 else {}
        if spawn is not None and target is not None:
            goal_reachable = eng.reaches(spawn, target)
            goal_status = _goal_status(goal_reachable)
        if spawn is not None and goal_status == "reachable":
            # The spawn's question is the same in both modes: ask it here too.
            reached = eng.reached_from(spawn)
            soft = eng.softlocks(spawn, target, [p for p in platforms if reached((p.x0, p.y))])
        for p in platforms:
            if len(platforms) < 2:
                statuses.append(PlatformStatus(p, True, assessed=False))
            else:
                statuses.append(PlatformStatus(p, by_others[p], soft.get(p, False)))

    engine_ms = (time.perf_counter() - t0) * 1e3
    goal_why = None
    if goal_status == "unreachable" and explain:
        assert goal is not None and spawn is not None
        # The goal's explanation, as a platform's: the closest cell the spawn reaches.
        reached_cells = [c for ps in statuses if ps.reachable for c in ps.platform.cells] if mode == "spawn" else []
        goal_why = explain_cell(problem, lambda s: goal, [*reached_cells, spawn], spawn, goal)
    label = region.label if region is not None and region.cell is None else None
    # A stepped engine's unknowns are what its input programs do not reach (engines.py).
    stepped = getattr(getattr(eng, "graph", None), "rules", None)
    stepped_name = stepped.name if eng.name == "stepped" and stepped is not None else None
    findings = goal_findings(goal, spawn, goal_status, goal_why, label, stepped=stepped_name)
    findings += platform_findings(problem, statuses, mode, spawn, goal, explain, stepped=stepped_name)
    stats = {
        "engine_ms": engine_ms,
        "precompute_ms": problem.precompute_ms,
        "ground_positions": int(problem.body.ground.sum()),
        **eng.stats(),
    }
    return CheckReport(
        source=level.source,
        width=level.width,
        height=level.height,
        spawn=spawn,
        goal=goal,
        mode=mode,
        engine=eng.name,
        platforms=statuses,
        goal_reachable=goal_reachable,
        goal_status=goal_status,
        findings=findings,
        reachability=relation,
        stats=stats,
        goal_region=region,
    )


def fails(report: CheckReport, fail_on: Sequence[str]) -> bool:
    """Whether ``report`` fails the run under ``--fail-on``. A verdict left unknown by a
    search limit fails its category too: an unknown is never a pass."""
    return "none" not in fail_on and any(f.category in fail_on for f in report.findings)


def with_fail_on(report: CheckReport, fail_on: Sequence[str]) -> CheckReport:
    """``report`` with :attr:`CheckReport.failing` decided under ``fail_on``."""
    return replace(report, failing=fails(report, fail_on))


def with_profile(report: CheckReport, profile: str) -> CheckReport:
    """``report`` and each of its findings stamped with the profile it was checked under (the
    engine stamps, the findings stay plain: DESIGN.md, example 2)."""
    return replace(
        report, profile=profile, findings=[replace(f, profile=profile) for f in report.findings]
    )


__all__ = [
    "ENGINES", "CheckReport", "Explanation", "Finding", "PlatformStatus", "check_level", "fails", "with_fail_on",
    "with_profile",
]
