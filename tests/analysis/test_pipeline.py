"""The core pipeline (paastar_cli/pipeline.py): one grid per level, verify replays the
engine's own paths, frozen records, the exit code decided once."""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path

import pytest

from paastar_cli import body, pipeline
from paastar_cli.analysis.engines import GraphEngine, PairwiseEngine
from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.config import CommandLine
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.search.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _count_builds(monkeypatch) -> list[int]:
    calls: list[int] = []
    real = body.BodyGrid.build.__func__  # type: ignore[attr-defined]

    def counting(cls, *args, **kwargs):
        calls.append(1)
        return real(cls, *args, **kwargs)

    monkeypatch.setattr(body.BodyGrid, "build", classmethod(counting))
    return calls


def test_check_file_builds_one_collision_grid_even_when_the_legend_places_markers(tmp_path, monkeypatch) -> None:
    # vglc-smb places the spawn leftmost and the goal rightmost on the agent's ground grid:
    # that grid is the problem's, not a second one.
    level = tmp_path / "smb.txt"
    level.write_text(textwrap.dedent("""\
        ----------
        ----------
        -----XX---
        ----------
        XXXXXXXXXX
    """))
    calls = _count_builds(monkeypatch)
    options = pipeline.CheckOptions(cli=CommandLine.from_flags(legend="vglc-smb"), no_config=True)
    result = pipeline.check_file(level, options)
    assert result.error is None, result.error
    assert result.report.spawn == (0, 3) and result.report.goal == (9, 3)
    assert result.report.goal_status == "reachable"
    assert len(calls) == 1


def test_verify_replays_the_pairwise_engines_paths_without_searching_again(monkeypatch) -> None:
    searches: list[tuple] = []
    real = Problem.paastar

    def counting(self, a, b, *args, **kwargs):
        searches.append((a, b))
        return real(self, a, b, *args, **kwargs)

    monkeypatch.setattr(Problem, "paastar", counting)
    options = pipeline.CheckOptions(no_config=True, engine="pairwise", verify=True)
    result = pipeline.check_file(EXAMPLES / "unreachable_platform.txt", options)
    report = result.report
    assert report.verify is not None and report.verify.paths >= 3
    assert report.verify.executed == report.verify.paths
    # Every question was searched once, by the check; the replays reused those paths.
    assert len(searches) == len(set(searches)) == report.stats["searches"]


def test_graph_engine_searches_only_for_the_replays() -> None:
    options = pipeline.CheckOptions(no_config=True, verify=True)
    report = pipeline.check_file(EXAMPLES / "clean.txt", options).report
    assert report.stats["searches"] == 0
    assert report.verify.paths == 5 and report.verify.executed == 5


@pytest.mark.parametrize("name", ["unreachable_platform.txt", "softlock_pit.txt", "too_high.txt", "detour.txt"])
def test_both_engines_answer_every_protocol_question_alike(name) -> None:
    """The engine protocol's answers, engine against engine, one level at a time."""
    settings = pipeline.resolver(None, True).resolve(EXAMPLES / name, None)
    loaded = pipeline.prepare(EXAMPLES / name, settings)
    problem, level = loaded.problem, loaded.level
    fast = check_level(problem, level.spawn, level.goal, engine=GraphEngine(problem, [level.goal]))
    slow = check_level(problem, level.spawn, level.goal, engine=PairwiseEngine(problem))
    assert [(p.reachable, p.softlock) for p in fast.platforms] == [(p.reachable, p.softlock) for p in slow.platforms]
    assert fast.goal_status == slow.goal_status
    assert [f.message for f in fast.findings] == [f.message for f in slow.findings]
    fp = check_level(problem, None, None, engine=GraphEngine(problem, []))
    sp = check_level(problem, None, None, engine=PairwiseEngine(problem))
    assert sorted(fp.reachable_pairs) == sorted(sp.reachable_pairs) and fp.reachable_pairs


def test_results_are_frozen_records() -> None:
    result = pipeline.check_file(EXAMPLES / "clean.txt", pipeline.CheckOptions(no_config=True, verify=True))
    for record in (result, result.report, result.report.platforms[0], result.report.verify,
                   result.report.verify.replays[0]):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(record, dataclasses.fields(record)[0].name, None)


def test_one_bad_file_is_its_result_and_the_exit_code_is_decided_once(tmp_path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text("S.Q\n###\n")
    options = pipeline.CheckOptions(no_config=True)
    good = pipeline.check_file(EXAMPLES / "too_high.txt", options)
    broken = pipeline.check_file(bad, options)
    assert broken.report is None and "bad.txt:1:3" in broken.error
    assert good.failing and pipeline.exit_code([good]) == EXIT_FAIL
    assert pipeline.exit_code([good, broken]) == EXIT_ERROR
    assert pipeline.exit_code([pipeline.check_file(EXAMPLES / "clean.txt", options)]) == EXIT_OK
