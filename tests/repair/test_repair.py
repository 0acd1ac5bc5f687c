"""Repair suggestions (issue 16): each suggestion, applied by the test itself, removes its
finding and makes no new one; the records name edits in the level's own characters."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paastar_cli.analysis.findings import Finding
from paastar_cli.analysis.levelcheck import CheckReport, check_level
from paastar_cli.config import CommandLine
from paastar_cli.levels import Level, parse_text
from paastar_cli.levels.generate import generate
from paastar_cli.levels.text import DEFAULT_LEGEND
from paastar_cli.physics import PhysicsProfile
from paastar_cli.pipeline import load_configured, problem_for, resolver
from paastar_cli.repair import Budget, Repairer, TextNames, repairable
from paastar_cli.search.filters import chains_for
from paastar_cli.search.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ALL = ("goal", "softlock", "unreachable")


def _overlaps(a, b) -> bool:
    return a.y == b.y and a.x0 <= b.x1 and b.x0 <= a.x1


def _is(a: Finding, b: Finding) -> bool:
    if a.rule.id != b.rule.id or a.category != b.category:
        return False
    if a.platform is None or b.platform is None:
        return a.platform is b.platform is None
    return _overlaps(a.platform, b.platform)


def applied(level: Level, suggestion) -> Level:
    """The test's own application of the edits (not the engine's)."""
    tiles = level.tiles.copy()
    for e in suggestion.edits:
        assert tiles[e.y, e.x] != int(e.tile), f"edit {e} changes nothing"
        tiles[e.y, e.x] = int(e.tile)
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal)


def assert_fixes(problem: Problem, report: CheckReport, finding: Finding, suggestion) -> None:
    """Re-check the edited level from scratch: ``finding`` is gone (for a platform: every
    platform overlapping it is reachable / not soft-locked), and every finding of the
    edited level was already there."""
    p = problem
    edited = applied(p.level, suggestion)
    again = check_level(
        Problem(edited, p.physics, p.agent, p.factor, p.bottom, chains=p.chains),
        report.spawn, report.goal, engine="fast",
    )
    where = f"{finding.message}\nsuggestion {suggestion.describe()}"
    if finding.rule.id == "PAA001":
        assert again.goal_status == "reachable", where
    else:
        for ps in again.platforms:
            if _overlaps(ps.platform, finding.platform):
                if finding.rule.id == "PAA003":
                    assert ps.reachable, where
                else:
                    assert not ps.softlock, where
    new = [g.message for g in again.findings if g.rule.id != "PAA004" and not any(_is(f, g) for f in report.findings)]
    assert not new, f"{where}\nnew findings: {new}"
    assert suggestion.fixes[0] == finding.rule.id and suggestion.cost == len(suggestion.edits)


def _setup(path: Path):
    settings_ = resolver(None, False).resolve(path, CommandLine.from_flags())
    level = load_configured(path, settings_)
    problem = problem_for(level, settings_, "exact")
    report = check_level(problem, level.spawn, level.goal)
    names = TextNames(path.read_text(), settings_.text_legend().tiles) if path.suffix == ".txt" else None
    return level, problem, report, Repairer(problem, report, names=names)


SMALL = sorted(EXAMPLES.glob("*.txt")) + sorted(EXAMPLES.glob("*.png"))


@pytest.mark.parametrize("path", SMALL, ids=lambda p: p.name)
def test_first_suggestion_on_every_example_fixes_its_finding(path: Path) -> None:
    _level, problem, report, repairer = _setup(path)
    findings = repairable(report, ALL)
    if not findings:
        assert not [f for f in report.findings if f.rule.id != "PAA004"], "a finding with no repair target"
        return
    for f in findings:
        result = repairer.suggest(f)
        assert result.suggestions, f"{path.name}: {f.message}: {result.message}"
        first = result.suggestions[0]
        assert first.verified, first
        assert_fixes(problem, report, f, first)


def test_the_examples_with_findings_are_covered() -> None:
    """The parametrised test above is not vacuous: three small examples have findings."""
    with_findings = [p.name for p in SMALL if repairable(_setup(p)[2], ALL)]
    assert {"too_high.txt", "unreachable_platform.txt", "softlock_pit.txt"} <= set(with_findings)


def test_paper_smb_example_tall_climb_gets_a_two_block_staircase() -> None:
    """11 cells of climb with a 4.5-cell jump: no single tile helps, two floating blocks do."""
    path = EXAMPLES / "paper" / "smb_1_3_like.txt"
    _level, problem, report, repairer = _setup(path)
    f = next(f for f in repairable(report, ALL) if f.platform is not None and f.platform.label == "142..145,6")
    result = repairer.suggest(f)
    assert result.suggestions, result.message
    first = result.suggestions[0]
    assert first.cost == 2 and all(e.from_ == "." and e.to == "#" for e in first.edits)
    assert_fixes(problem, report, f, first)


def _small(text: str):
    level = parse_text(textwrap.dedent(text).strip("\n") + "\n")
    problem = Problem(level, PhysicsProfile.from_jump(3.5, 6.5), chains=chains_for("exact"))
    report = check_level(problem, level.spawn, level.goal)
    return level, problem, report


def test_a_ledge_one_cell_too_high_gets_a_one_tile_step_in_the_files_characters() -> None:
    text = """
        ..........
        ..........
        .......XXX
        .......X..
        .......X..
        .......X..
        .S.....XG.
        XXXXXXXXXX
    """
    level, problem, report = _small(text)
    [goal] = [f for f in report.findings if f.rule.id == "PAA001"]
    result = Repairer(problem, report, names=TextNames(textwrap.dedent(text).strip("\n"), DEFAULT_LEGEND.tiles)).suggest(goal)
    assert result.suggestions, result.message
    first = result.suggestions[0]
    assert first.cost == 1 and first.verified
    assert_fixes(problem, report, goal, first)
    # Named in the file's characters: an empty '.' becomes the legend's first solid, '#'.
    for e in first.edits:
        assert (e.from_, e.to) in ((".", "#"), (".", "="), ("X", "."), ("X", "="))
    # Writing the characters into the text gives the same level as applying the tiles.
    lines = textwrap.dedent(text).strip("\n").splitlines()
    for e in first.edits:
        lines[e.y] = lines[e.y][: e.x] + e.to + lines[e.y][e.x + 1 :]
    assert np.array_equal(parse_text("\n".join(lines) + "\n").tiles, applied(level, first).tiles)


def test_no_fix_within_the_budget_says_so() -> None:
    """The goal is sealed in a box two tiles thick: no edit of one tile opens it."""
    text = """
        ..........
        .....####.
        .....####.
        .....##G#.
        .S...####.
        ##########
    """
    _level, problem, report = _small(text)
    [goal] = [f for f in report.findings if f.rule.id == "PAA001"]
    result = Repairer(problem, report, budget=Budget(max_edits=1)).suggest(goal)
    assert not result.suggestions
    assert result.message.startswith("no edit of <= 1 tiles found")


def test_an_enclosed_goal_gets_a_wall_opened() -> None:
    text = """
        ..........
        ......###.
        .S....#G#.
        ##########
    """
    _level, problem, report = _small(text)
    [goal] = [f for f in report.findings if f.rule.id == "PAA001"]
    result = Repairer(problem, report).suggest(goal)
    assert result.suggestions, result.message
    first = result.suggestions[0]
    assert first.cost == 1 and first.edits[0].tile == 0  # a wall removed
    assert_fixes(problem, report, goal, first)


QUICK = Budget(max_edits=2, max_screens=60, max_rechecks=6)


def test_verified_suggestions_on_random_failing_levels_fix_their_finding() -> None:
    """Property: on generated levels with a finding, every suggestion marked verified,
    applied by the test, removes its finding and makes no new one; and a fair share of
    such levels get a suggestion at all (so the property is not vacuous)."""
    tried: list[bool] = []

    @settings(max_examples=25, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(st.integers(0, 10_000), st.sampled_from([(3.5, 6.5), (2.5, 5.0)]))
    def prop(seed: int, jump) -> None:
        level = generate(28, 9, seed)
        if level.spawn is None or level.goal is None:
            return
        problem = Problem(level, PhysicsProfile.from_jump(*jump), bottom="pit", chains=chains_for("exact"))
        report = check_level(problem, level.spawn, level.goal)
        findings = repairable(report, ALL)
        if not findings:
            return
        repairer = Repairer(problem, report, budget=QUICK)
        got = False
        for f in findings[:2]:
            for s in repairer.suggest(f).suggestions:
                if s.verified:
                    assert_fixes(problem, report, f, s)
                    got = True
        tried.append(got)

    prop()
    assert len(tried) >= 8, f"only {len(tried)} generated levels had a finding"
    assert sum(tried) / len(tried) >= 0.3, f"{sum(tried)} of {len(tried)} levels got a verified suggestion"
