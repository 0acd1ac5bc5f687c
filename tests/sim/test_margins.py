"""Jump margins ("uses 3.08 of 3.50 cells of height") and ``--margin`` (slack required)."""

from __future__ import annotations

import pytest
from helpers import problem_for
from test_kinematics import pit_level, step_level

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.problem import Problem
from paastar_cli.sim.margins import jump_margins, with_margin

P = PhysicsProfile.from_jump(3.5, 6.5)


def margins(text, bottom="floor", physics=P):
    p = Problem(
        problem_for(text, bottom=bottom).level, physics, bottom=bottom, chains=EXACT_CHAINSET
    )
    r = p.paastar(p.level.spawn, p.level.goal)
    return r, (jump_margins(p, r) if r.found else [])


def test_a_three_cell_step_uses_a_little_more_than_three_cells_of_height():
    _, (m,) = margins(step_level(3))
    assert m.kind == "jump" and m.feasible
    # 3 cells up, plus the time above the step's top to move the box over its corner
    assert 3.0 < m.height_used < 3.2 and m.height_limit == pytest.approx(3.5)
    assert 0 < m.height_slack < 0.5
    assert "of 3.50 cells of height" in m.describe()


def test_a_five_cell_pit_uses_six_cells_of_distance():
    _, (m,) = margins(pit_level(5), bottom="pit")
    assert m.distance_used == pytest.approx(6.0, abs=0.02)  # aligned take-off to aligned landing
    assert m.distance_slack == pytest.approx(0.5, abs=0.02)


def test_margin_requires_slack():
    tight = with_margin(P, 0.5)
    assert tight.jump_height == pytest.approx(3.0) and tight.jump_distance == pytest.approx(6.0)
    assert margins(step_level(3), physics=tight)[0].found is False  # needs 3.08 > 3.0
    assert margins(step_level(2), physics=tight)[0].found is True
    assert margins(pit_level(5), bottom="pit", physics=with_margin(P, 0.4))[0].found is True
    assert margins(pit_level(5), bottom="pit", physics=with_margin(P, 0.6))[0].found is False
    assert with_margin(P, 0) is P
    with pytest.raises(ValueError):
        with_margin(P, 4.0)
    with pytest.raises(ValueError):
        with_margin(P, -1.0)


def test_a_jump_the_exact_sweep_cannot_land_is_reported_infeasible():
    gap = "\n.....\n...G.\n##.##\n.....\nS....\n#....\n"
    p = problem_for(gap, bottom="pit")  # paper mode finds a path through the gap
    r = p.paastar(p.level.spawn, p.level.goal)
    ms = jump_margins(p, r)
    assert ms and ms[-1].feasible is False and ms[-1].height_used is None
    assert "not feasible" in ms[-1].describe()
