"""The simulator, the controller and ``--verify`` on the moves of issue 11: ladders,
drop-through, wrap-around maps and springs (``paastar_cli/sim/moves.py``).

Per move: the simulator's own rule on a tiny level; every path PAA* finds between the
ground positions of an ASCII level is flown by the controller and by its input script
alone; and a path the physics forbids (a deliberately broken one) is reported with the cell
the replay left it at.
"""

from __future__ import annotations

import pytest
from helpers import level_of
from move_helpers import problem

from paastar_cli.levels.model import Level, Tile
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.moves import Moves, make_problem
from paastar_cli.search.state import FALLING, GROUNDED, State
from paastar_cli.sim.controller import Climb, Replayer, plan, verify_path
from paastar_cli.sim.inputs_script import KEYBOARD, replay_script
from paastar_cli.sim.moves import DOWN, UP, SimMoves, spring_speed
from paastar_cli.sim.simulator import Simulator, simulator_for
from paastar_cli.sim.verify import verify_route
from paastar_cli.sim.world import World


def flies_everything(p, limit: int = 400) -> int:
    """Every path PAA* finds between two ground positions executes, in the controller and
    as a script replayed open loop; returns the number of paths flown."""
    body = p.coarse_body.ground
    cells = [(x, y) for y in range(p.level.height) for x in range(p.level.width) if body[y, x]]
    flown = 0
    for a in cells:
        for b in cells:
            if a == b:
                continue
            r = p.paastar(a, b)
            if not r.found:
                continue
            v = verify_route(p, r, margins=False)
            assert v.executed, (a, b, v.divergence, v.script_replay)
            flown += 1
            if flown >= limit:
                return flown
    return flown


def with_springs(text: str, cells) -> Level:
    level = level_of(text)
    tiles = level.tiles.copy()
    for x, y in cells:
        tiles[y, x] = Tile.SPRING
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal)


# Ladders ----------------------------------------------------------------------------------

CLIMB = """
....G...
####|###
....|...
....|...
....|...
S...|...
########
"""

OPEN_TOP = """
........
........
........
|.......
|...G...
|...#...
|.......
S.......
########
"""

GRAB = """
S......
#......
#.|....
#.|..G.
#.|###.
#.|....
#######
"""

SHAFT = """
...S...
###|###
###|###
###.###
###.###
...G...
#######
"""


def test_the_simulator_climbs_a_ladder_and_stands_on_its_top() -> None:
    level = level_of(CLIMB)
    sim = Simulator(World(level.tiles), PhysicsProfile.from_jump(1.5, 3.0), moves=SimMoves(climb_speed=4.0))
    s = sim.spawn((4, 5))  # at the ladder's foot, on the floor
    assert s.grounded and not s.climbing
    ev = sim.step(s, 0.0, False, UP)
    assert [e.kind for e in ev] == ["grab"] and s.climbing and s.y == 6.0  # the grab step only snaps
    steps = 0
    while s.climbing:
        sim.step(s, 0.0, False, UP)
        steps += 1
    # Five cells at 4 cells/s: 1.25 s of climbing, then it stands on the ladder's top.
    assert s.grounded and s.y == 1.0 and s.x == 4.0
    assert abs(steps * sim.dt - 5 / 4.0) < 2 * sim.dt
    # No gravity on a ladder: holding still there keeps the box in place.
    s = sim.spawn((4, 3))
    assert s.climbing and not s.grounded
    for _ in range(100):
        sim.step(s, 0.0, False, 0.0)
    assert s.y == 4.0 and s.climbing
    # A fresh jump press lets go: the agent falls from rest (no jump from a ladder).
    sim.step(s, 0.0, True)
    assert not s.climbing and s.vy > 0 and s.y > 4.0
    # Down on the ladder's top climbs into it.
    s = sim.spawn((4, 0))
    assert s.grounded
    sim.step(s, 0.0, False, DOWN)
    assert s.climbing


def test_falling_past_a_ladder_without_up_does_not_catch_it() -> None:
    level = level_of(GRAB)
    sim = Simulator(World(level.tiles), PhysicsProfile.from_jump(0.5, 1.0))
    assert sim.spawn((2, 1)).grounded  # on the ladder's top
    s = sim.spawn((2, 3))
    assert not s.grounded and s.climbing  # placed on the ladder: it holds on
    sim.step(s, 0.0, True)  # let go
    for _ in range(2000):
        sim.step(s, 0.0, False)
        if s.grounded:
            break
    assert s.grounded and s.y == 6.0  # fell down the whole ladder to the floor


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
@pytest.mark.parametrize(
    ("level", "H", "D"),
    [(CLIMB, 1.5, 3.0), (OPEN_TOP, 2.5, 5.0), (GRAB, 0.5, 1.0), (SHAFT, 1.5, 3.0)],
    ids=["climb", "open-top", "grab", "shaft"],
)
def test_verify_flies_every_path_on_ladders(level: str, H: float, D: float, trajectory: str) -> None:
    assert flies_everything(problem(level, H=H, D=D, trajectory=trajectory)) > 100


def test_a_path_that_climbs_where_there_is_no_ladder_is_reported() -> None:
    # The path of CLIMB, replayed where the ladder's lower part is gone: the controller
    # jumps to the ladder's column as before, then finds nothing to hold on to.
    p = problem(CLIMB)
    r = p.paastar(p.level.spawn, p.level.goal)
    broken = problem(CLIMB.replace("....|...\nS...|...", "........\nS.......").replace("....|...\n....|...", "........\n........"))
    v = verify_path(broken, r)
    assert not v.executed and v.divergence is not None
    assert v.divergence.cell[0] in (3, 4) and v.divergence.cell[1] >= 3, v.divergence


def test_a_climb_is_planned_as_a_climb() -> None:
    p = problem(CLIMB)
    r = p.paastar(p.level.spawn, p.level.goal)
    sim = simulator_for(p)
    rp = Replayer(sim)
    items = plan(list(r.fine_path), rp.on_ladder)
    assert sum(isinstance(i, Climb) for i in items) >= 3
    # Without the ladder look-up the same path reads as hops (the old plan).
    assert not any(isinstance(i, Climb) for i in plan(list(r.fine_path)))


def test_the_input_script_of_a_climb_holds_up() -> None:
    p = problem(CLIMB)
    r = p.paastar(p.level.spawn, p.level.goal)
    v = verify_route(p, r, margins=False)
    assert v.executed and v.script is not None
    assert sum("up" in t.buttons for t in v.script.ticks) > 100  # 4 cells at 4 cells/s
    # Without the up button the script does not reach the goal.
    from dataclasses import replace

    lame = replace(v.script, ticks=tuple(replace(t, buttons=tuple(b for b in t.buttons if b != "up"), climb=None) for t in v.script.ticks))
    assert not replay_script(p, lame).reached
    assert KEYBOARD.vertical(["up"]) == -1.0


# Drop-through -----------------------------------------------------------------------------

DROP = """
S..#..
===#..
......
...G..
######
"""


def test_down_and_jump_drops_through_a_one_way_top() -> None:
    level = level_of(DROP)
    phys = PhysicsProfile.from_jump(1.5, 3.0)
    on = Simulator(World(level.tiles), phys, moves=SimMoves(drop_through=True))
    s = on.spawn((0, 0))
    assert s.grounded
    ev = on.step(s, 0.0, True, DOWN)
    assert [e.kind for e in ev] == ["drop"]
    for _ in range(1000):
        on.step(s, 0.0, False)
        if s.grounded:
            break
    assert s.y == 4.0  # on the floor, under the platform
    # Without drop_through the same input is a jump that lands back on the platform.
    off = Simulator(World(level.tiles), phys)
    s = off.spawn((0, 0))
    ev = off.step(s, 0.0, True, DOWN)
    assert [e.kind for e in ev][0] == "jump"
    for _ in range(1000):
        off.step(s, 0.0, False)
        if s.grounded:
            break
    assert s.y == 1.0


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
def test_verify_flies_every_path_with_drop_through(trajectory: str) -> None:
    p = problem(DROP, moves=Moves(drop_through=True), trajectory=trajectory)
    assert p.paastar(p.level.spawn, p.level.goal).found
    assert flies_everything(p) > 30


def test_a_drop_without_drop_through_in_the_simulator_is_reported() -> None:
    # The model drops through; a simulator of a game without the move does not.
    p = problem(DROP, moves=Moves(drop_through=True))
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found
    sim = simulator_for(p)
    sim.moves = SimMoves(drop_through=False)
    v = Replayer(sim).replay(list(r.fine_path))
    assert not v.executed and v.divergence is not None
    # The drop became a jump: it comes down on the platform it should have passed.
    assert "landed early at 1,0" in v.divergence.reason, v.divergence


# Wrap -------------------------------------------------------------------------------------

WRAP = """
........
S##...#G
########
"""


@pytest.mark.parametrize("trajectory", ["exact"])
def test_verify_flies_every_path_across_the_wrapping_edge(trajectory: str) -> None:
    p = problem(WRAP, moves=Moves(wrap="horizontal"), trajectory=trajectory)
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found
    v = verify_route(p, r, margins=False)
    assert v.executed
    # It went left, across the edge: every simulated x left of 0 or the trajectory's
    # folded positions jump from column 0 to column 7.
    xs = [x for _t, x, _y in v.replay.trajectory]
    assert min(xs) >= 0 and max(xs) < 8 and any(x > 7 for x in xs)
    assert flies_everything(p) > 20


def test_a_wrapping_path_on_a_map_with_edges_is_reported() -> None:
    p = problem(WRAP, moves=Moves(wrap="horizontal"))
    r = p.paastar(p.level.spawn, p.level.goal)
    # The path is one step left across the edge, from S (0, 1) to G (7, 1): in the level's
    # own columns, on a map with edges, that step is a walk right into the wall.
    states = [st._replace(x=st.x - p.copy_x, gx=st.gx - p.copy_x) for st in r.fine_path]
    assert [(st.x, st.y) for st in states] == [(0, 1), (7, 1)]
    v = Replayer(simulator_for(problem(WRAP))).replay(states)
    assert not v.executed and v.divergence is not None
    assert "blocked at (0, 1)" in v.divergence.reason, v.divergence


# Springs ----------------------------------------------------------------------------------

SPRING = """
.....
.....
....G
....#
....#
S...#
#####
"""


def test_a_spring_throws_the_agent_to_spring_height() -> None:
    level = with_springs(SPRING, [(2, 6)])
    phys = PhysicsProfile.from_jump(1.5, 3.0)
    sim = Simulator(World(level.tiles), phys, moves=SimMoves(spring_height=3.0))
    assert abs(spring_speed(sim) - (2 * phys.gravity * 3.0) ** 0.5) < 1e-12
    s = sim.spawn((1, 5))
    kinds = []
    top = s.y
    for _ in range(400):
        move = max(0.0, min(1.0, (2.0 - s.x) / (phys.run_speed * sim.dt))) if s.grounded else 0.0
        kinds += [e.kind for e in sim.step(s, move, False)]
        top = min(top, s.y)
    assert "bounce" in kinds
    assert abs((6.0 - top) - 3.0) < 0.05  # the apex: 3 cells above the spring's top


@pytest.mark.parametrize("trajectory", ["paper", "exact"])
@pytest.mark.parametrize("springs", [[(1, 6)], [(1, 6), (2, 6)], [(2, 6)]], ids=["one", "two", "middle"])
def test_verify_flies_every_path_with_springs(trajectory: str, springs) -> None:
    level = with_springs(SPRING, springs)
    from move_helpers import CHAINS

    p = make_problem(level, PhysicsProfile.from_jump(1.5, 3.0), chains=CHAINS[trajectory], moves=Moves(spring_height=4.0))
    r = p.paastar(level.spawn, level.goal)
    assert r.found  # only the spring reaches G, 3 cells up
    assert flies_everything(p) >= 5


def test_a_spring_path_flown_with_a_weaker_spring_is_reported() -> None:
    level = with_springs(SPRING, [(1, 6)])
    p = make_problem(level, PhysicsProfile.from_jump(1.5, 3.0), moves=Moves(spring_height=4.0))
    r = p.paastar(level.spawn, level.goal)
    sim = simulator_for(p)
    sim.moves = SimMoves(spring_height=2.0)
    v = Replayer(sim).replay(list(r.fine_path))
    assert not v.executed and v.divergence is not None, v
    assert "landing 4,2" in v.divergence.reason, v.divergence


def test_states_of_a_drop_and_a_bounce_are_planned_as_such() -> None:
    # A drop-through's first air state is its own origin, straight below the take-off.
    drop = [State(0, 0, GROUNDED, 0, 0, 0.0), State(0, 1, FALLING, 0, 1, 0.0), State(0, 3, GROUNDED, 0, 3, 0.0)]
    assert [getattr(i, "kind", None) for i in plan(drop)] == ["drop-through"]
    walk = [State(0, 0, GROUNDED, 0, 0, 0.0), State(0, 1, FALLING, 0, 0, 0.0), State(0, 3, GROUNDED, 0, 3, 0.0)]
    assert [getattr(i, "kind", None) for i in plan(walk)] == ["fall"]


def test_letting_go_diagonally_beside_a_wall_flies() -> None:
    # Found on Mega Man 1_4 (67, 31): the path leaves the ladder down and to the right while
    # the cell beside the rung is a wall. A step off sideways is blocked there; the replay
    # lets go (a fresh jump press) and steers right once clear of the wall, as the model's
    # fall from rest at the rung means.
    level = """
    ..S...
    ##|###
    ##|###
    ##|###
    ##|###
    ..|...
    ......
    ######
    """
    p = problem(level, H=1.5, D=3.0)
    states = [State(2, 4, GROUNDED, 2, 4, 0.0), State(3, 5, FALLING, 2, 4, 0.0), State(3, 6, GROUNDED, 3, 6, 0.0)]
    v = Replayer(simulator_for(p)).replay(states)
    assert v.executed, v.divergence
    assert v.inputs[0][1] is True  # the first input lets go of the ladder


def test_climbing_down_onto_a_floor_within_floating_noise_stands_on_it() -> None:
    # Found by benchmarks/fpfn.py --moves (seed 1025): the last step of a climb down to the
    # ladder's foot ended 1e-15 above the floor; the agent kept climbing there, and the walk
    # off the ledge after it became a let-go that landed back on the same floor.
    level = """
    ..........|....
    ..........|....
    ......#...|....
    ......#...###..
    ......#........
    ......######...
    ############...
    """
    p = problem(level, H=4.0, D=6.0)
    r = p.paastar((10, 0), (11, 4))
    assert r.found
    v = verify_route(p, r, margins=False)
    assert v.executed, v.divergence
    assert flies_everything(p) > 50


VWRAP = """
......
..G...
.###..
......
S.....
##..##
"""


@pytest.mark.parametrize("wrap", ["vertical", "both"])
def test_verify_flies_a_fall_through_the_bottom_into_the_top(wrap: str) -> None:
    p = problem(VWRAP, moves=Moves(wrap=wrap))
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found  # down the hole at the bottom, in at the top, onto G's platform
    v = verify_route(p, r, margins=False)
    assert v.executed, v.divergence
    ys = [y for _t, _x, y in v.replay.trajectory]
    assert max(ys) <= 6.0 + 1e-9 and min(ys) < 1.0  # folded into the map: it came in at the top
    assert flies_everything(p) > 30
    # Without the wrap the hole is a pit's floor edge (the level's bottom is a floor here).
    assert not problem(VWRAP).paastar(p.level.spawn, p.level.goal).found
