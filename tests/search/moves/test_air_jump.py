"""Air jumps (``air_jumps``, ``air_jump_height``): jumping again in mid-air, rising or
falling, with the count reset on landing; PAA* and the fast engine agree."""

from __future__ import annotations

import pytest
from move_helpers import graph_agrees, problem, reaches

from paastar_cli.search.filters import Reject
from paastar_cli.search.moves import Moves
from paastar_cli.search.state import FALLING, JUMPING, State

# The ledge G is 2 cells above the floor; a 1.5-cell jump reaches 1.5, a double jump 3.
LEDGE = """
......
......
....G.
....#.
.S..#.
######
"""

# Two ledges, each 2 cells above the last: the second needs a double jump from the first,
# which only works if landing on the first gave the air jump back.
STAIRS = """
.........
.........
.......G.
.......#.
.......#.
....#..#.
.S..#..#.
#########
"""

# 5 cells up: two air jumps of 2 on top of the 2-cell jump (6), not one (4).
HIGH = """
......
......
....G.
....#.
....#.
....#.
....#.
.S..#.
######
"""


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_a_ledge_reachable_only_with_a_double_jump(trajectory: str) -> None:
    assert not reaches(problem(LEDGE, H=1.5, D=3.0, trajectory=trajectory))
    assert reaches(problem(LEDGE, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(air_jumps=1)))


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_landing_gives_the_air_jumps_back(trajectory: str) -> None:
    # Each leg needs its own double jump (0 air jumps reach neither), and the route lands
    # on the first ledge in between: one air jump in all would not do.
    none = problem(STAIRS, H=1.5, D=3.0, trajectory=trajectory)
    assert not reaches(none, (1, 6), (4, 4)) and not reaches(none, (4, 4), (7, 2))
    p = problem(STAIRS, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(air_jumps=1))
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found
    assert any(s.state == "grounded" and (s.x, s.y) == (4, 4) for s in r.steps)
    assert all(s.air_used <= 1 for s in r.fine_path)


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_the_count_is_a_budget(trajectory: str) -> None:
    assert not reaches(problem(HIGH, H=2.0, D=3.0, trajectory=trajectory, moves=Moves(air_jumps=1)))
    assert reaches(problem(HIGH, H=2.0, D=3.0, trajectory=trajectory, moves=Moves(air_jumps=2)))


def test_the_air_jump_height_is_its_own() -> None:
    # The air jump starts from a whole cell of the rise (1 cell up): 0.9 more is not a cell,
    # 1.2 more lands on the ledge 2 cells up.
    assert not reaches(problem(LEDGE, H=1.5, D=3.0, moves=Moves(air_jumps=1, air_jump_height=0.9)))
    assert reaches(problem(LEDGE, H=1.5, D=3.0, moves=Moves(air_jumps=1, air_jump_height=1.2)))


def test_an_air_jump_from_a_fall_and_its_refusal_when_spent() -> None:
    p = problem(LEDGE, H=1.5, D=3.0, moves=Moves(air_jumps=1))
    falling = State(2, 2, FALLING, 1, 4, p.ctx.jump_v0y)
    jump = next(e for e in p.launches if e[0] == 0)
    out = p.launch(falling, jump)
    assert out == State(2, 1, JUMPING, 2, 2, out.v0y, 1, 0)
    assert out.v0y == pytest.approx(p.ctx.jump_v0y)  # default height: the jump's
    spent = p.launch(out, jump)
    assert isinstance(spent, Reject) and spent.filter == "air-jump"
    assert "no air jump left" in spent.message
    # and none from the ground: launches are air moves
    assert all(s.air_used == 0 for s, _ in p.successors(p.start_state((1, 4))))


def test_the_default_adds_no_move() -> None:
    p = problem(LEDGE, H=1.5, D=3.0)
    assert p.launches == () and p.chains.launch == ()


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_fast_engine_agrees_with_air_jumps(trajectory: str) -> None:
    assert graph_agrees(problem(STAIRS, H=1.5, D=3.0, trajectory=trajectory, moves=Moves(air_jumps=1))) >= 20


def test_bad_settings_are_errors() -> None:
    with pytest.raises(ValueError, match="0 to 8"):
        Moves(air_jumps=9)
    with pytest.raises(ValueError, match="air_jump_height"):
        Moves(air_jumps=1, air_jump_height=-1.0)


@pytest.mark.parametrize("moves", [Moves(air_jumps=2), Moves(wall_jump=True, wall_slide_speed=2.0, air_jumps=1)])
def test_the_segmented_graph_equals_one_search_per_take_off(moves: Moves) -> None:
    """build_scalar searches an air time that starts in mid-air once (jumpgraph.Segments);
    the edges are those of a breadth-first search over every air state of every take-off."""
    from paastar_cli.search import jumpgraph

    for text in (STAIRS, HIGH):
        p = problem(text, H=2.0, D=3.0, moves=moves)
        w = p.ctx.width
        edges = set()
        for o in jumpgraph.take_offs(p).tolist():
            y, x = divmod(o, w)
            landings, _, _ = jumpgraph.air_time(p, State(x, y, 0, x, y, 0.0))
            edges |= {(o, d) for d in landings}
        graph = jumpgraph.build_scalar(p)
        assert graph.edge_set() == edges and len(edges) >= 20
