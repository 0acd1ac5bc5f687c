"""The ground truth on hand-made levels where the answer is known from kinematics: H = 3.5
climbs a 3-cell step and not a 4-cell one; D = 6.5 clears a pit of 5 cells from aligned
take-off to aligned landing (strict) and of 7 when the box may overhang both edges
(lenient); a roof over the run-up blocks the step; and the exact filter agrees."""

from __future__ import annotations

import pytest
from helpers import level_of, problem_for
from test_kinematics import ROOFED_STEP, pit_level, step_level

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.sim.groundtruth import GroundTruth, _pieces

P = PhysicsProfile.from_jump(3.5, 6.5)


def truth(text, bottom="floor", reading="strict", **kw):
    level = level_of(text)
    gt = GroundTruth(level, kw.pop("physics", P), bottom=bottom, **kw)
    return gt.reaches(level.spawn, level.goal, reading)


@pytest.mark.parametrize(
    ("k", "climbable"), [(1, True), (2, True), (3, True), (4, False), (5, False)]
)
@pytest.mark.parametrize("reading", ["strict", "lenient"])
def test_step_height_against_jump_height(k, climbable, reading):
    assert truth(step_level(k), reading=reading) is climbable


@pytest.mark.parametrize(
    ("p", "strict", "lenient"),
    [(4, True, True), (5, True, True), (6, False, True), (7, False, True), (8, False, False)],
)
def test_pit_width_against_jump_distance(p, strict, lenient):
    # strict: aligned take-off to aligned landing, p + 1 <= 6.5 cells of travel;
    # lenient: overhanging both edges, just over p - 1 cells.
    assert truth(pit_level(p), bottom="pit", reading="strict") is strict
    assert truth(pit_level(p), bottom="pit", reading="lenient") is lenient


def test_a_roof_over_the_run_up_blocks_the_step():
    assert truth(ROOFED_STEP) is False
    assert truth(ROOFED_STEP.replace(".#######.G", ".........G")) is True


@pytest.mark.parametrize(
    ("text", "bottom"),
    [
        (step_level(3), "floor"),
        (step_level(4), "floor"),
        (pit_level(5), "pit"),
        (pit_level(6), "pit"),
        (ROOFED_STEP, "floor"),
    ],
)
def test_the_exact_filter_agrees_with_the_strict_truth(text, bottom):
    problem = problem_for(text, bottom=bottom, chains=EXACT_CHAINSET)
    level = problem.level
    assert problem.paastar(level.spawn, level.goal).found is truth(text, bottom=bottom)


def test_pieces_split_where_the_columns_change():
    # [0.5, 2]: the open span (0.5, 1), the point 1, the span (1, 2), the point 2
    got = _pieces(0.5, 2.0, 1, lambda x: "a" if x < 1.2 else "b")
    assert got == [((0.5, 1.0), "a"), ((1.0 + 1e-7, 2.0), "b")]
    assert _pieces(3.0, 3.0, 1, lambda x: "p") == [((3.0, 3.0), "p")]
