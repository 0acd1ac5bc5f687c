"""``drop_through``: down + jump falls through a one-way platform (``=``)."""

from __future__ import annotations

import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.search.moves import Moves

LEVEL = """
S.....
===...
......
...G..
######
"""

ON = Moves(drop_through=True)


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_drop_through_reaches_the_floor_under_the_platform(trajectory: str) -> None:
    # Walking off the platform's end at (2, 0) also reaches the floor; block that end so
    # only the drop gets down.
    boxed = LEVEL.replace("S.....\n===...", "S..#..\n===#..")
    assert not reaches(problem(boxed, trajectory=trajectory))
    assert reaches(problem(boxed, moves=ON, trajectory=trajectory))


def test_in_the_air_the_platform_still_holds() -> None:
    p = problem(LEVEL, moves=ON)
    fall = p.start_state(p.to_fine((1, 0)))
    # Standing on the platform: the straight drop is allowed, a diagonal step down is not.
    assert p.step(fall, 0, 1).__class__.__name__ == "State"
    out = p.step(fall, 1, 1)
    assert out.__class__.__name__ == "Reject" and out.filter == "one-way-drop-through"
    # A jump that comes down onto the platform lands on it.
    level = """
    ......
    ......
    ===...
    S.....
    ######
    """
    # From the floor the agent jumps up through the platform and lands on top of it.
    q = problem(level, H=3.5, D=3.0, moves=ON)
    assert reaches(q, (0, 3), (1, 1))


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_fast_engine_and_batch_builder_agree_with_drop_through(trajectory: str) -> None:
    assert graph_agrees(problem(LEVEL, H=2.5, D=4.0, moves=ON, trajectory=trajectory)) > 10
