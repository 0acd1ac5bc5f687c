"""``wrap``: leaving one side of the map enters the opposite side (Kid Icarus)."""

from __future__ import annotations

import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.search.moves import Moves

# The goal is walled off from the spawn inside the map; only round the edge.
AROUND = """
..........
S..#..#..G
##########
"""

# A jump across the right edge onto a platform that starts at the left edge.
ACROSS = """
..........
.........S
#.......##
..........
"""

UPWARD = """
...G.....
.######..
.........
..S......
#########
"""


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_walking_off_one_side_enters_the_other(trajectory: str) -> None:
    assert not reaches(problem(AROUND, H=0.5, D=1.0, trajectory=trajectory))
    p = problem(AROUND, H=0.5, D=1.0, moves=Moves(wrap="horizontal"), trajectory=trajectory)
    assert reaches(p)
    steps = p.paastar(p.level.spawn, p.level.goal).steps
    assert [(s.x, s.y) for s in steps] == [(0, 1), (9, 1)]  # one step left, round the edge
    assert not reaches(problem(AROUND, H=0.5, D=1.0, moves=Moves(wrap="vertical")))


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_a_jump_crosses_the_edge(trajectory: str) -> None:
    p = problem(ACROSS, H=1.5, D=4.0, moves=Moves(wrap="horizontal"), trajectory=trajectory)
    assert reaches(p, (9, 1), (0, 1))
    assert not reaches(problem(ACROSS, H=1.5, D=4.0, trajectory=trajectory), (9, 1), (0, 1))


def test_falling_out_of_the_bottom_enters_at_the_top() -> None:
    # Vertical wrap: a drop through the floor's hole at columns 8-9 comes in at the top and
    # lands on the shelf of row 3, three rows above the floor: out of a 1.5-cell jump's reach.
    level = """
    ..........
    ..........
    ........G.
    ......####
    ..........
    S.........
    ########..
    """
    assert not reaches(problem(level, H=1.5, D=3.0))
    assert reaches(problem(level, H=1.5, D=3.0, moves=Moves(wrap="vertical")))
    assert reaches(problem(level, H=1.5, D=3.0, moves=Moves(wrap="both")))


@pytest.mark.parametrize("wrap", ["horizontal", "vertical", "both"])
def test_fast_engine_and_batch_builder_agree_on_wrapped_maps(wrap: str) -> None:
    assert graph_agrees(problem(UPWARD, H=1.5, D=3.0, moves=Moves(wrap=wrap))) > 10
