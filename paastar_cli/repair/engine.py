"""The repair search: for one finding, the smallest tile edits that remove it and add none.

Each candidate (:mod:`.candidates`, from the finding's explanation first) goes through three
gates, cheapest first:

1. **screen** — a local PAA* search on the edited level, from the reachable cell nearest
   the failing jump to the finding's target, capped at ``Budget.screen_states`` expanded
   states. A candidate that does not open this route is dropped.
2. **re-check** — the edited level is checked whole with the fast graph engine and the
   same settings. The candidate is *accepted* only when the finding is gone and no new
   finding appears (see :func:`same_finding`). PAA004 notes explain PAA003 findings and are
   not counted on their own.
3. **replay** — the route the screen found is replayed in the frame-stepped simulator;
   ``verified`` says whether it executed.

Edits are tried by size (1, 2, ... ``Budget.max_edits`` tiles); the search stops at the
first size with an accepted candidate (no larger edit can rank above it) once
``Budget.suggestions`` are accepted or that size's candidates run out, or when a budget
runs out. Suggestions are ranked by edit count, then by how many ground cells elsewhere
change reachability, verified first on a tie.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from ..analysis.engines import Engine, make_engine
from ..analysis.findings import Finding
from ..analysis.levelcheck import CheckReport, check_level
from ..analysis.platforms import Platform
from ..errors import PaastarError
from ..levels.model import Cell, Level, Tile
from ..search import astar as core
from ..search.jumpgraph import GroundGraph
from ..search.problem import PathResult, Problem
from .candidates import Candidate, Focus, combine, extend, lower_landing, single_edits, staircase
from .incremental import BaseGraph
from .records import ClassNames, RepairResult, Suggestion, TextNames, TileEdit, apply_edits

# Findings a repair can answer: PAA004 notes ride with their PAA003 finding, and a PAA005
# "unknown" is a search limit, not a defect of the level.
REPAIRABLE = ("PAA001", "PAA002", "PAA003")


def edited_problem(problem: Problem, level: Level) -> Problem:
    """The problem of ``level`` (an edited copy of ``problem.level``) under the same
    settings: physics, agent, factor, edges, chains and, on a map that wraps, the wrap."""
    p = problem
    wrap = getattr(p, "wrap", None)
    if wrap is not None:
        from ..search.wrap import WrappedProblem

        return WrappedProblem(level, p.physics, p.agent, p.factor, p.bottom, p.chains, p.top, wrap)
    return Problem(level, p.physics, p.agent, p.factor, p.bottom, chains=p.chains, top=p.top)


@dataclass(frozen=True)
class Budget:
    """How far one finding's search may go (all counts per finding).

    The defaults keep a one-tile fix of a Super Mario Bros.-size level (202 x 14 at factor
    2) under about 2 s on one core; ``benchmarks/bench_repair.py`` measures it."""

    max_edits: int = 3  # tiles per suggestion
    max_screens: int = 300  # candidates tried with the local search
    max_rechecks: int = 16  # candidates re-checked whole
    screen_states: int = 1_200  # expanded states per local search (opening routes took <= 420 on the examples)
    suggestions: int = 3  # accepted suggestions wanted


def same_finding(a: Finding, b: Finding) -> bool:
    """Whether ``b`` (a finding of the edited level) is ``a`` (one of the original's): the
    same rule and category about the same thing — the goal, or a platform on the same row
    sharing at least one cell (an edit may lengthen or shorten a platform)."""
    if a.rule.id != b.rule.id or a.category != b.category:
        return False
    pa, pb = a.platform, b.platform
    if pa is None or pb is None:
        return pa is None and pb is None
    return pa.y == pb.y and pa.x0 <= pb.x1 and pb.x0 <= pa.x1


def repairable(report: CheckReport, categories: Sequence[str]) -> list[Finding]:
    """The findings of ``report`` worth a repair search under ``categories`` (the
    ``--fail-on`` categories, plus ``unreachable`` with ``--suggest-unreachable``)."""
    return [f for f in report.findings if f.rule.id in REPAIRABLE and f.category in categories]


@dataclass
class _Question:
    """What the edits must make possible: reach one of ``targets`` (file cells) from
    ``sources`` (tried in order; the first the agent fits at in the edited level)."""

    sources: list[Cell]
    targets: list[Cell]
    focus: Focus | None
    platform: Platform | None  # the finding's own platform (kept out of reach_change)


@dataclass
class _Outcome:
    accepted: Suggestion | None
    new: list[Finding]  # findings the edit made (near misses)
    report: CheckReport | None
    # A near miss: the questions of the findings it made (what a second edit must answer).
    questions: list[_Question] = field(default_factory=list)
    engine: Engine | None = None  # the re-check's engine (its ground graph), for _explained
    explained: bool = False  # the report has its explanations


class Repairer:
    """Repair searches for the findings of one checked level.

    ``problem`` and ``report`` are the original check (fast engine); ``all_pairs`` its mode.
    ``names`` names the edits (:class:`~.records.TextNames` for text levels, else class
    names). ``replay`` builds the problem the simulator replays on (the real physics when
    the check ran with ``--margin``); by default the check's own settings.
    """

    def __init__(
        self,
        problem: Problem,
        report: CheckReport,
        *,
        all_pairs: bool = False,
        names=None,
        budget: Budget = Budget(),
        replay: Callable[[Level], Problem] | None = None,
        graph: GroundGraph | None = None,
        incremental: bool = True,
    ) -> None:
        self.problem = problem
        self.level = problem.level
        self.report = report
        self.all_pairs = all_pairs
        self.names = names or ClassNames()
        self.budget = budget
        self.replay = replay
        self._memo: dict[frozenset, _Outcome] = {}
        self.screen_log: list[tuple[bool, int]] = []  # (found, expanded) of every local search
        # Candidates accepted for earlier findings: tried first at their size for the next
        # finding (one edit often fixes several findings: a goal and its platform).
        self._accepted: list[Candidate] = []
        self._route_ends: dict[frozenset, Cell] = {}  # where an accepted edit's route ended
        self.spawn, self.goal = report.spawn, report.goal
        self.protected = {c for c in (self.spawn, self.goal) if c is not None}
        # The agent's body at the spawn and goal must stay clear of new blocks.
        aw, ah = problem.agent
        for c in list(self.protected):
            self.protected |= {(c[0] + i, c[1] - j) for i in range(aw) for j in range(ah)}
        self.reach0 = self._reach_map(report)
        # Re-checks rebuild only the take-offs an edit can affect (.incremental); ``graph``:
        # the original check's ground graph when the caller has it (else built on the first
        # re-check). ``incremental=False`` re-checks every edited level whole.
        watch = [self.goal] if self.goal is not None else []
        self.base = BaseGraph(problem, watch, graph) if incremental else None
        self.incremental_checks = 0

    # Building -----------------------------------------------------------------------------

    def _problem(self, level: Level) -> Problem:
        return edited_problem(self.problem, level)

    def _check(self, problem: Problem, explain: bool = True) -> tuple[CheckReport, Engine]:
        """The whole-level check of an edited level with the fast engine: on the merged
        ground graph when the edit allows it (the same answer as a fresh one, see
        :mod:`.incremental`), else on a fresh graph. ``explain=False`` leaves out the
        explanations (the closest routes and their impossible jumps): the same findings,
        verdicts and subjects, without the PAA004 notes; :meth:`_explained` adds them when
        a near miss needs them."""
        merged = self.base.engine(problem) if self.base is not None else None
        engine: Engine
        if merged is not None:
            self.incremental_checks += 1
            engine = merged
        else:
            engine = make_engine("fast", problem, [self.goal] if self.goal is not None else [])
        report = check_level(problem, self.spawn, self.goal, all_pairs=self.all_pairs, engine=engine, explain=explain)
        return report, engine

    def _explained(self, outcome: _Outcome) -> CheckReport:
        """The re-check of ``outcome`` with its explanations (its graph reused)."""
        if not outcome.explained:
            assert outcome.engine is not None and outcome.report is not None
            problem = outcome.engine.problem  # type: ignore[attr-defined]
            outcome.report = check_level(problem, self.spawn, self.goal, all_pairs=self.all_pairs, engine=outcome.engine)
            outcome.explained = True
        assert outcome.report is not None
        return outcome.report

    @staticmethod
    def _reach_map(report: CheckReport) -> dict[Cell, tuple[bool | None, bool | None]]:
        return {c: (ps.reachable, ps.softlock) for ps in report.platforms for c in ps.platform.cells}

    def _writable(self, tile: Tile) -> bool:
        can = getattr(self.names, "can_write", None)
        return True if can is None else bool(can(tile))

    # Questions ----------------------------------------------------------------------------

    def _explain(self, problem: Problem, start: Cell, goal: Cell) -> tuple[Focus | None, list[Cell]]:
        """The failing jump on plain A*'s route from ``start`` to ``goal``."""
        try:
            plain = problem.plain_astar(start, goal, self.budget.screen_states * 20)
        except PaastarError:
            return None, []
        if not plain.found:
            return Focus(start, goal, goal, enclosed=True), []
        jumps = problem.validate(plain.fine_path)
        if not jumps:
            return None, [(s.x, s.y) for s in plain.steps]
        j = jumps[0]
        return Focus(j.take_off, j.landing, j.at), [(s.x, s.y) for s in plain.steps]

    def _platform_of(self, report: CheckReport, cell: Cell) -> Platform | None:
        for ps in report.platforms:
            p = ps.platform
            if p.y == cell[1] and p.x0 <= cell[0] <= p.x1:
                return p
        return None

    def _question(self, finding: Finding, report: CheckReport, problem: Problem) -> _Question | None:
        rid = finding.rule.id
        if rid == "PAA003" and finding.platform is not None:
            return self._reach_question(finding.platform.cells, finding, finding.platform, problem)
        if rid == "PAA001" and self.goal is not None:
            # The goal's platform carries the explanation when it has one.
            for f in report.findings:
                if f.rule.id == "PAA003" and f.platform is not None and self.goal in f.platform.cells:
                    return self._reach_question([self.goal], f, f.platform, problem)
            focus, _ = self._explain(problem, self.spawn, self.goal) if self.spawn else (None, [])
            if focus is None:
                return None
            sources = [focus.take_off] + ([self.spawn] if self.spawn is not None else [])
            return _Question(sources, [self.goal], focus, self._platform_of(report, self.goal))
        if rid == "PAA002" and finding.platform is not None:
            p = finding.platform
            start = p.ledges[0] if p.ledges else (p.x0, p.y)
            target = self.goal if self.goal is not None else self.spawn
            if target is None:
                return None
            focus, _ = self._explain(problem, start, target)
            if focus is None:
                return None
            # Escaping onto the landing of the failing jump is the local question; the
            # re-check decides whether the goal is then reachable.
            landing = self._platform_of(report, focus.landing)
            targets = [target] + (landing.cells if landing is not None else [focus.landing])
            return _Question([focus.take_off, start], targets, focus, p)
        return None

    def _reach_question(self, targets: list[Cell], finding: Finding, platform: Platform, problem: Problem) -> _Question | None:
        expl = finding.explanation
        if expl is None:
            return None
        if expl.impossible_jumps:
            j = expl.impossible_jumps[0]
            focus = Focus(j.take_off, j.landing, j.at, target=expl.target, start=expl.start)
            return _Question([j.take_off, expl.start], targets, focus, platform)
        return _Question([expl.start], targets, Focus(expl.start, expl.target, expl.target, enclosed=True), platform)

    # Gates --------------------------------------------------------------------------------

    def _window(self, q: _Question, src: Cell) -> tuple[int, int, int, list[Cell]]:
        """The columns ``x0..x1`` and the top row ``y0`` a local search stays within (file
        cells), and the targets inside them: a jump's reach around the focus and the source,
        so a screen that cannot succeed ends in a few thousand states."""
        ph, (aw, ah) = self.problem.physics, self.problem.agent
        f = q.focus
        pts = [src] + ([f.take_off, f.landing, f.at] if f is not None else [])
        mx = math.ceil(ph.jump_distance) + aw + 2
        my = math.ceil(ph.jump_height) + ah + 2
        x0, x1 = min(p[0] for p in pts) - mx, max(p[0] for p in pts) + mx
        inside = [t for t in q.targets if x0 <= t[0] <= x1]
        if not inside:
            near = min(q.targets, key=lambda t: abs(t[0] - pts[-1][0]) + abs(t[1] - pts[-1][1]))
            inside = [near]
            x0, x1 = min(x0, near[0] - mx), max(x1, near[0] + mx)
        y0 = min(p[1] for p in pts + inside) - my
        return x0, x1, y0, inside

    def _screen(self, problem: Problem, q: _Question, states: int | None = None) -> list | None:
        """The local PAA* route from the first usable source to any target, or None
        (``states``: the cap on expanded states, ``Budget.screen_states`` by default)."""
        valid = problem.coarse_body.valid
        hazard = problem.coarse_body.hazard
        src = next((s for s in q.sources if valid[s[1], s[0]] and not hazard[s[1], s[0]]), None)
        if src is None:
            return None
        n = problem.factor
        k = getattr(problem, "top_rows", 0)  # sky rows above the map (top = open)
        x0, x1, y0, targets = self._window(q, src)
        fx0, fx1, fy0 = x0 * n, x1 * n + n - 1, (y0 + k) * n
        goals: set[tuple[int, int]] = set()
        for x, y in targets:
            goals.update((x * n + i, (y + k) * n + n - 1) for i in range(n))
        sample = sorted(goals)
        if len(sample) > 24:  # many targets: the nearest of a sample keeps each step cheap
            sample = sample[:: max(1, len(sample) // 24)] + [sample[-1]]
        hypot = math.hypot
        successors = problem.successors

        def heuristic(s) -> float:
            return min(hypot(s[0] - gx, s[1] - gy) for gx, gy in sample)

        def local(s):
            return [(m, c) for m, c in successors(s) if fx0 <= m[0] <= fx1 and m[1] >= fy0]

        outcome = core.astar(
            problem.start_state(problem.to_fine(src)),
            lambda s: (s[0], s[1]) in goals,
            local,
            heuristic,
            states or self.budget.screen_states,
        )
        self.screen_log.append((outcome.found, outcome.expanded))
        return outcome.path if outcome.found else None

    def _edits(self, cand: Candidate) -> tuple[TileEdit, ...]:
        return tuple(
            TileEdit(x, y, self.names.current(self.level, (x, y)), self.names.new(t), Tile(t))
            for x, y, t in cand.changes
        )

    def _evaluate(
        self, cand: Candidate, finding: Finding, q: _Question, stats: dict,
        also: Sequence[_Question] = (), near: Sequence[_Question] = (),
    ) -> _Outcome | None:
        """Screen, re-check and replay one candidate (re-checks are shared by all the
        findings of the level). None when the screen drops it.

        ``also``: questions the candidate must answer too (a near miss's child must open
        the route its parent's new finding lacked). ``near``: the questions of this search's
        near misses so far; a candidate that opens the route but leaves one of them
        unanswered is taken for the same near miss without a re-check (it is most likely
        to make the same new finding), and extended like one."""
        edits = self._edits(cand)
        edited = apply_edits(self.level, edits)
        try:
            problem = self._problem(edited)
        except PaastarError:
            return None
        key = cand.key
        cached = self._memo.get(key)
        path = None
        if cached is None:
            # Not re-checked yet: the local searches decide whether it is worth it.
            stats["screened"] += 1
            path = self._screen(problem, q)
            if path is None:
                return None
            if any(self._screen(problem, extra) is None for extra in also):
                return None
            for nq in near:
                if nq not in also and self._screen(problem, nq) is None:
                    return _Outcome(None, [], None, [nq])
            if stats["rechecked"] >= self.budget.max_rechecks:
                stats["cut"] = True
                return None
            stats["rechecked"] += 1
            try:
                report, engine = self._check(problem, explain=False)
            except PaastarError:  # an edit that makes the spawn or goal unusable
                self._memo[key] = _Outcome(None, [], None)
                return self._memo[key]
            cached = _Outcome(None, [], report, engine=engine)
            self._memo[key] = cached
        if cached.report is None:
            return cached
        report = cached.report
        if any(same_finding(finding, g) for g in report.findings):
            return _Outcome(None, [], report)
        new = [
            g for g in report.findings
            if g.rule.id != "PAA004" and not any(same_finding(f, g) for f in self.report.findings)
        ]
        if new:
            # A near miss: what a second edit must answer comes from the new findings'
            # explanations, made now (most re-checks never need them).
            report = self._explained(cached)
            new = [
                g for g in report.findings
                if g.rule.id != "PAA004" and not any(same_finding(f, g) for f in self.report.findings)
            ]
            questions = [gq for g in new[:2] if (gq := self._question(g, report, problem)) is not None and gq.focus is not None]
            return _Outcome(None, new, report, questions)
        fixed = [
            f for f in self.report.findings
            if f.rule.id != "PAA004" and not any(same_finding(f, g) for g in report.findings)
        ]
        fixed_platforms = [f.platform for f in fixed if f.platform is not None]
        if q.platform is not None:
            fixed_platforms.append(q.platform)
        fixes = {f.rule.id for f in fixed}
        if any(f.rule.id == "PAA004" and any(f.platform is p for p in fixed_platforms) for f in self.report.findings):
            fixes.add("PAA004")
        ordered = [finding.rule.id] + sorted(fixes - {finding.rule.id})
        if path is None:
            # Accepted by a re-check made for another finding: this finding's own route,
            # with a larger cap (the edit may open it farther from the failing jump).
            path = self._screen(problem, q) or self._screen(problem, q, self.budget.screen_states * 4)
            if path is None and key in self._route_ends:
                # Or on from where the other finding's route ended (a platform it opened).
                onward = _Question([self._route_ends[key]], q.targets, q.focus, q.platform)
                path = self._screen(problem, onward, self.budget.screen_states * 4)
        verified = path is not None and self._verify(edited, problem, path)
        sug = Suggestion(
            edits=edits,
            fixes=tuple(ordered),
            cost=len(edits),
            verified=verified,
            reach_change=self._reach_change(report, fixed_platforms),
            route=self._route(problem, path) if path is not None else (),
            kind=cand.kind,
            rows=self.names.rows(edits) if isinstance(self.names, TextNames) else (),
        )
        if sug.route and key not in self._route_ends:
            self._route_ends[key] = sug.route[-1]
        return _Outcome(sug, [], report)

    def _reach_change(self, report: CheckReport, fixed: list[Platform]) -> int:
        skip = {c for p in fixed for c in p.cells}
        after = self._reach_map(report)
        return sum(1 for c, v in after.items() if c in self.reach0 and c not in skip and self.reach0[c] != v)

    def _verify(self, edited: Level, problem: Problem, path: list) -> bool:
        from ..sim.controller import verify_path

        replay = problem if self.replay is None else self.replay(edited)
        try:
            return bool(verify_path(replay, PathResult("found", fine_path=list(path))).executed)
        except (PaastarError, ValueError, IndexError):
            return False

    @staticmethod
    def _route(problem: Problem, path: list) -> tuple[Cell, ...]:
        out: list[Cell] = []
        for s in path:
            c = problem.to_coarse((s[0], s[1]))
            if not out or out[-1] != c:
                out.append(c)
        return tuple(out)

    # The search ---------------------------------------------------------------------------

    def _singles(self, focus: Focus, level: Level, question_platform: Platform | None, max_edits: int) -> list[Candidate]:
        ph = self.problem.physics
        singles = [
            c for c in single_edits(level, focus, ph.jump_height, self.problem.agent, self.protected)
            if all(self._writable(t) for _, _, t in c.changes)
        ]
        return singles

    def suggest(self, finding: Finding) -> RepairResult:
        """The ranked suggestions for one finding of the original report."""
        t0 = time.perf_counter()
        b = self.budget
        stats = {"screened": 0, "rechecked": 0, "cut": False}
        q = self._question(finding, self.report, self.problem)
        accepted: list[Suggestion] = []
        exhausted = True
        if q is not None and q.focus is not None:
            singles = self._singles(q.focus, self.level, q.platform, b.max_edits)
            lowered: list[Candidate] = []
            if q.platform is not None and finding.rule.id in ("PAA003", "PAA001"):
                lowered = lower_landing(self.level, q.platform.y, q.platform.x0, q.platform.x1, q.focus, self.protected, b.max_edits)
            near: list[tuple[Candidate, list[_Question]]] = []
            near_questions: list[_Question] = []
            also: dict[frozenset, list[_Question]] = {}
            tier: list[Candidate] = list(singles)
            for size in range(1, b.max_edits + 1):
                if size > 1:
                    tier = []
                    for base, questions in near:
                        if base.size != size - 1:
                            continue
                        for gq in questions:
                            assert gq.focus is not None
                            for child in extend(base, self._singles(gq.focus, self.level, gq.platform, b.max_edits), limit=40):
                                also.setdefault(child.key, [*also.get(base.key, [])]).append(gq)
                                tier.append(child)
                    ph = self.problem.physics
                    tier.extend(staircase(self.level, q.focus, ph.jump_height, self.problem.agent, self.protected, size))
                    tier.extend(combine(singles, self.level, size))
                tier.extend(c for c in lowered if c.size == size)
                tier[:0] = [c for c in self._accepted if c.size == size]
                seen: set = set()
                # Each size gets its share of the screens, so many one-tile candidates
                # cannot crowd out the two-tile staircase a tall climb needs.
                cap = min(b.max_screens, stats["screened"] + b.max_screens // b.max_edits)
                if size == b.max_edits:
                    cap = b.max_screens
                for cand in tier:
                    if cand.key in seen:
                        continue
                    seen.add(cand.key)
                    if stats["screened"] >= cap or stats["cut"]:
                        exhausted = False
                        break
                    out = self._evaluate(cand, finding, q, stats, also.get(cand.key, ()), near_questions)
                    if out is None:
                        continue
                    if out.accepted is not None:
                        if not any(s.edits == out.accepted.edits for s in accepted):
                            accepted.append(out.accepted)
                        if all(c.key != cand.key for c in self._accepted):
                            self._accepted.append(cand)
                        if len(accepted) >= b.suggestions:
                            break
                    elif out.questions:
                        near.append((cand, out.questions))
                        near_questions.extend(nq for nq in out.questions if nq not in near_questions)
                if accepted or stats["cut"] or stats["screened"] >= b.max_screens:
                    break
        # Stable sort: on a full tie the search order (the candidates' scores) decides.
        accepted.sort(key=lambda s: (s.cost, s.reach_change, not s.verified))
        return RepairResult(
            rule=finding.rule.id,
            cell=finding.cell,
            suggestions=tuple(accepted[: b.suggestions]),
            screened=stats["screened"],
            rechecked=stats["rechecked"],
            max_edits=b.max_edits,
            exhausted=exhausted,
            elapsed_ms=(time.perf_counter() - t0) * 1e3,
            in_characters=isinstance(self.names, TextNames),
        )

    def suggest_all(self, findings: Iterable[Finding]) -> list[tuple[Finding, RepairResult]]:
        return [(f, self.suggest(f)) for f in findings]


def suggest(problem: Problem, report: CheckReport, finding: Finding, **kwargs) -> RepairResult:
    """One finding's repair search (see :class:`Repairer`)."""
    return Repairer(problem, report, **kwargs).suggest(finding)
