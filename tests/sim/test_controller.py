"""Controller synthesis and replay: every shipped example's PAA* path (spawn to goal, where
one is found) flies in the simulator; a path through a gap no box can thread diagonally
does not, and the replay says where and why."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import problem_for

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels import load_level
from paastar_cli.physics import resolve_profile
from paastar_cli.search.filters import PAPER
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.problem import Problem
from paastar_cli.sim.controller import Air, Walk, plan, verify_path
from paastar_cli.sim.verify import verify_check, verify_path_json

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))
MODES = {"paper": PAPER, "exact": EXACT_CHAINSET}

GAP = """
.....
...G.
##.##
.....
S....
#....
"""


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
@pytest.mark.parametrize("mode", ["paper", "exact"])
@pytest.mark.parametrize("factor", [1, 2])
def test_every_example_path_executes(path, mode, factor):
    level = load_level(path)
    problem = Problem(level, resolve_profile(), factor=factor, chains=MODES[mode])
    result = problem.paastar(level.spawn, level.goal)
    if not result.found:
        pytest.skip(f"{mode}: no path from the spawn to the goal")
    v = verify_path(problem, result)
    assert v.executed, v.divergence
    assert v.divergence is None
    end = v.trajectory[-1]
    assert (end[1], end[2]) == pytest.approx((level.goal[0], level.goal[1] + 1))
    if mode == "exact":
        assert v.aligned  # every landing with the box over ground positions


def test_exact_paths_behind_every_example_verdict_execute():
    for path in EXAMPLES:
        level = load_level(path)
        problem = Problem(level, resolve_profile(), chains=MODES["exact"])
        for report in (
            check_level(problem, level.spawn, level.goal),
            check_level(problem, None, None, all_pairs=True),
        ):
            out = verify_check(problem, report)
            assert out["paths"] and out["executed"] == out["aligned"] == out["paths"], (
                path.name,
                out["failed"],
            )


def test_a_path_no_box_can_fly_diverges_with_a_reason():
    problem = problem_for(GAP, bottom="pit")
    level = problem.level
    result = problem.paastar(level.spawn, level.goal)
    assert result.found  # paper mode threads the gap diagonally
    v = verify_path(problem, result)
    assert not v.executed
    d = v.divergence
    assert d is not None and d.time > 0
    assert "bonked on" in d.reason and ("fell" in d.reason or "landed" in d.reason)
    assert 0 <= d.cell[0] < level.width
    assert v.jumps[-1].executed is False
    exact = problem_for(GAP, bottom="pit", chains=MODES["exact"])
    assert not exact.paastar(level.spawn, level.goal).found


def test_plan_cuts_walks_and_air_times():
    level = load_level(EXAMPLES[[p.name for p in EXAMPLES].index("detour.txt")])
    problem = Problem(level, resolve_profile())
    result = problem.paastar(level.spawn, level.goal)
    items = plan(result.fine_path)
    airs = [i for i in items if isinstance(i, Air)]
    assert airs and all(a.kind == "jump" for a in airs)
    assert (
        sum(isinstance(i, Walk) for i in items) + sum(1 + len(a.waypoints) for a in airs)
        == len(result.fine_path) - 1
    )
    for a in airs:  # take-off and landing are grounded states of the path
        assert result.fine_path[a.index].cell == a.take_off


def test_verify_json():
    level = load_level(EXAMPLES[0])
    problem = Problem(level, resolve_profile(), chains=MODES["exact"])
    out = verify_path_json(problem, problem.paastar(level.spawn, level.goal), trajectory=True)
    json.dumps(out)
    assert out["executed"] is True and "divergence" not in out
    assert out["jumps"] and all(
        "margin" in j and j["margin"]["height"]["used"] <= j["margin"]["height"]["limit"]
        for j in out["jumps"]
    )
    assert len(out["trajectory"]) > 10
    bad = problem_for(GAP, bottom="pit")
    out = verify_path_json(bad, bad.paastar(bad.level.spawn, bad.level.goal))
    assert out["executed"] is False and set(out["divergence"]) == {"cell", "time", "reason"}
