"""Tile classes beyond solid: one-way platforms (``=``, solid from above only) and hazards
(``^``, never to be touched). The body grids, the legend, whole searches on small levels,
and the engines' agreement (batch and scalar ground graphs, fast and pairwise checks) on
random levels sprinkled with both."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from helpers import Reject, assert_reaches, level_of, problem_for, search

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.analysis.platforms import find_platforms
from paastar_cli.body import BodyGrid
from paastar_cli.levels import DEFAULT_LEGEND, parse_text, to_text
from paastar_cli.levels.generate import generate
from paastar_cli.levels.model import Level, Tile
from paastar_cli.physics import PhysicsProfile, resolve_profile
from paastar_cli.search import jumpgraph
from paastar_cli.search.filters import PAPER_CHAINS, ChainSet
from paastar_cli.search.filters.jump_trajectory import trajectory
from paastar_cli.search.problem import Problem, path_cells

# ---------------------------------------------------------------------------- legend


def test_legend_reads_one_way_and_hazard_and_writes_them_back():
    level = parse_text("#=^.\n")
    assert level.tiles.tolist() == [[Tile.SOLID, Tile.ONE_WAY, Tile.HAZARD, Tile.EMPTY]]
    assert to_text(level) == "#=^.\n"
    assert DEFAULT_LEGEND.describe() == "# X solid, . - space empty, = one-way, ^ hazard, | ladder, S spawn, G goal"


def test_neither_class_is_solid():
    level = parse_text("#=^\n")
    assert level.solid.tolist() == [[True, False, False]]
    assert level.one_way.tolist() == [[False, True, False]]
    assert level.hazard.tolist() == [[False, False, True]]


# ---------------------------------------------------------------------------- body grids


def test_body_grids_for_one_way_and_hazard_cells():
    level = level_of("""
    ......
    .==.^.
    ......
    ######
    """)
    body = BodyGrid.build(level)
    # One-way cells do not block the body; hazards do not either.
    assert body.valid[1].tolist() == [True] * 6
    assert body.one_way_below[0].tolist() == [False, True, True, False, False, False]
    assert not body.one_way_below[1:].any()
    assert np.argwhere(body.hazard).tolist() == [[1, 4]]
    assert (body.clear == body.valid & ~body.hazard).all()
    # Ground: on the platform, on the floor; not the hazard cell, nor on top of it.
    assert body.ground[0].tolist() == [False, True, True, False, False, False]
    assert body.ground[2].tolist() == [True] * 6
    assert not body.ground[1].any()
    assert body.first_hazard(4, 1) == (4, 1) and body.first_hazard(3, 1) is None


def test_body_grids_for_a_2x2_agent():
    level = level_of("""
    ......
    ...^..
    ......
    ...=..
    ######
    """)
    body = BodyGrid.build(level, (2, 2))
    # The 2x2 body at (x, y) covers columns x, x+1 and rows y-1, y.
    assert [x for x in range(5) if body.hazard[2, x]] == [2, 3]
    assert [x for x in range(5) if body.hazard[1, x]] == [2, 3]
    assert not body.hazard[3].any() and not body.hazard[0].any()
    assert [x for x in range(5) if body.one_way_below[2, x]] == [2, 3]
    assert body.ground[2].tolist() == [False, False, False, False, False, False]  # hazard
    assert body.ground[3].tolist()[:5] == [True] * 5  # the floor
    assert body.first_hazard(2, 2) == (3, 1)


def test_a_solid_only_level_has_the_papers_grids():
    level = generate(30, 10, seed=4)
    body = BodyGrid.build(level, (1, 2))
    assert not body.hazard.any() and not body.one_way_below.any()
    assert (body.clear == body.valid).all()
    # ground = valid & solid (or the floor edge) under a column, as before.
    support = np.zeros_like(level.solid)
    support[:-1] = level.solid[1:]
    support[-1] = True
    assert (body.ground == body.valid & support).all()


def test_platforms_stop_at_hazards_and_run_along_one_way_rows():
    body = BodyGrid.build(level_of("""
    .......
    .===...
    .......
    ...^...
    #######
    """))
    labels = [(p.label, p.ledges) for p in find_platforms(body)]
    assert labels == [("1..3,0", ((1, 0), (3, 0))), ("0..2,3", ((2, 3),)), ("4..6,3", ((4, 3),))]


# ---------------------------------------------------------------------------- one-way

# A one-way platform over the whole width, walls at its ends: from below, the agent jumps up
# through it and lands on top. With a solid platform the top is out of reach.
THROUGH = """
#...G..#
#======#
#......#
#..S...#
########
"""


def test_jump_up_through_a_one_way_platform_and_land_on_it():
    result = assert_reaches(THROUGH, None, None, True)
    cells = [(s.x, s.y) for s in result.steps]
    assert any(y == 1 for _, y in cells)  # passed through the platform's row
    assert result.steps[-1].state == "grounded"
    assert_reaches(THROUGH.replace("=", "#"), None, None, False)


# Standing on a one-way platform, the goal directly below it.
BELOW = """
.S.....
=====..
..G....
#######
"""


def test_a_one_way_platform_cannot_be_fallen_through():
    result = assert_reaches(BELOW, None, None, True)
    xs = [s.x for s in result.steps]
    assert max(xs) >= 5  # walked off its right end (x = 4) and came back under it
    # Without the filter the agent drops straight through.
    no_filter = ChainSet.from_ids(
        {m: tuple(i for i in c if i != "one-way-platform") for m, c in PAPER_CHAINS.items()}
    )
    problem = problem_for(BELOW, chains=no_filter)
    direct = problem.paastar(problem.level.spawn, problem.level.goal)
    assert direct.found and max(s.x for s in direct.steps) <= 4


def test_a_one_way_floor_between_walls_is_a_floor():
    text = """
    #S....#
    #=====#
    #..G..#
    #######
    """
    assert_reaches(text, None, None, False)
    assert_reaches(text.replace("=", "."), None, None, True)


def test_plain_astars_drop_through_is_an_impossible_move():
    problem, _ = search(BELOW)
    plain = problem.plain_astar(problem.level.spawn, problem.level.goal)
    assert plain.found
    jumps = problem.validate(plain.fine_path)
    assert [(j.filter, j.take_off, j.at) for j in jumps] == [("one-way-platform", (1, 0), (2, 1))]
    assert jumps[0].reason.endswith("through the one-way platform at (1, 1), which is solid from above")


def test_walking_over_a_one_way_bridge():
    # A bridge of one-way cells over a pit. The physics is too weak to jump the pit, so only
    # the bridge gets the agent across, walking all the way.
    text = """
    S........G
    ##======##
    #........#
    #........#
    """
    result = assert_reaches(text, None, None, True, H=0.5, D=1.0, bottom="pit")
    assert {s.state for s in result.steps} == {"grounded"}
    assert [s.y for s in result.steps] == [0] * 10
    assert_reaches(text.replace("=", "."), None, None, False, H=0.5, D=1.0, bottom="pit")


# ---------------------------------------------------------------------------- hazards

# Spikes on top of a 1-cell block. Without them the agent hops onto the block and off; with
# them it must clear the spikes in one jump, which a 1.5-cell jump cannot.
SPIKED_BLOCK = """
.......
.......
...^...
S..#..G
#######
"""


def test_a_route_over_spikes_too_low_is_rejected_and_a_higher_jump_clears_it():
    assert_reaches(SPIKED_BLOCK.replace("^", "."), None, None, True, H=1.5)
    assert_reaches(SPIKED_BLOCK, None, None, False, H=1.5)
    result = assert_reaches(SPIKED_BLOCK, None, None, True, H=2.5)
    assert min(s.y for s in result.steps) <= 1  # over the spikes at (3, 2)
    # Plain A*'s route touches the spikes: replaying it names a hazard rejection.
    problem, _ = search(SPIKED_BLOCK, H=1.5)
    plain = problem.plain_astar(problem.level.spawn, problem.level.goal)
    jumps = problem.validate(plain.fine_path)
    assert [(j.filter, j.at) for j in jumps] == [("hazard", (3, 2))]
    # ... and no jump from its take-off lands there either: the arc touches the spikes.
    assert jumps[0].miss_filter == "jump-trajectory"
    assert jumps[0].miss.endswith("touches the hazard at (3, 2)")


def test_the_hop_onto_the_spikes_is_rejected_by_hazard():
    problem = problem_for(SPIKED_BLOCK, H=1.5)
    _, jumps = problem.replay([(0, 3), (1, 3), (2, 3), (3, 2), (4, 3), (5, 3), (6, 3)])
    assert [(j.filter, j.reason) for j in jumps] == [
        ("hazard", "the agent's body touches the hazard at (3, 2)")
    ]


# A spike pit: the only way across is a jump of 6 columns, from (1, 4) to (7, 4).
PIT = """
.........
.........
.........
.........
S.......G
##^^^^^##
#########
"""


def test_a_spike_pit_kills_the_short_jump():
    assert_reaches(PIT, None, None, True, D=6.5)
    assert_reaches(PIT, None, None, False, D=5.5)
    # Without spikes the short jump falls into the pit, walks across and climbs out.
    assert_reaches(PIT.replace("^", "."), None, None, True, D=5.5)


def test_a_hazard_strip_on_the_floor_splits_the_level():
    wide = """
    .............
    .............
    .............
    S...^^^^^^^.G
    #############
    """
    assert_reaches(wide, None, None, False)  # 7 spikes: a jump clears 5.5
    assert_reaches(wide.replace("^^^^^^^", "^^^^..."), None, None, True)
    assert_reaches(wide.replace("^", "#"), None, None, True)  # a wall one cell high: walk on it
    problem = Problem(level_of(wide), PhysicsProfile.from_jump(3.5, 6.5))
    report = check_level(problem, problem.level.spawn, problem.level.goal)
    assert report.goal_status == "unreachable"
    # Two floor platforms, not one running under the spikes.
    assert [(p.platform.x0, p.platform.x1) for p in report.platforms if p.platform.y == 3] == [
        (0, 3), (11, 12),
    ]


def test_a_hazard_on_the_rise_line_is_not_a_ceiling_to_bonk_on():
    # A jump straight up from (1, 5) under a block at (1, 2): the rise stops below it and the
    # agent falls back to (1, 3). Under spikes the same rise touches them.
    text = """
    .......
    .......
    .#.....
    .......
    .......
    .......
    #######
    """
    ctx = problem_for(text).ctx
    assert trajectory(ctx, 1, 5, 1, 3, ctx.jump_v0y, rising=False) is None
    ctx = problem_for(text.replace("#.....", "^.....")).ctx
    out = trajectory(ctx, 1, 5, 1, 3, ctx.jump_v0y, rising=False)
    assert isinstance(out, Reject)
    assert out.message == "the rise from (1, 5) to the apex (1, 2) touches the hazard at (1, 2)"


def test_a_rising_line_through_a_hazard_is_rejected():
    # From (1, 4) the line to (3, 1) passes (2, 2)/(2, 3); spikes there end the jump.
    text = """
    .....
    .....
    .....
    .....
    #####
    """
    ctx = problem_for(text).ctx
    assert trajectory(ctx, 1, 3, 3, 0, ctx.jump_v0y, rising=True) is None
    spiked = problem_for(text.replace(".....\n    .....\n    #####", "..^..\n    .....\n    #####"))
    ctx = spiked.ctx
    out = trajectory(ctx, 1, 3, 3, 0, ctx.jump_v0y, rising=True)
    assert isinstance(out, Reject) and out.message == (
        "the rise from (1, 3) to (3, 0) touches the hazard at (2, 2)"
    )


# ---------------------------------------------------------------------------- factor 2

CASES = [
    (THROUGH, {}, True),
    (BELOW, {}, True),
    (SPIKED_BLOCK, {"H": 1.5}, False),
    (SPIKED_BLOCK, {"H": 2.5}, True),
    (PIT, {"D": 6.5}, True),
    # 4.5, not 5.5: at factor 2 the body may overhang both edges by half a cell, so the jump
    # is 5 cells (README, "--factor").
    (PIT, {"D": 4.5}, False),
]


@pytest.mark.parametrize(("text", "physics", "expected"), CASES)
def test_verdicts_hold_at_factor_2(text, physics, expected):
    assert_reaches(text, None, None, expected, factor=2, **physics)


@pytest.mark.parametrize(("text", "physics", "expected"), CASES)
@pytest.mark.parametrize("factor", [1, 2])
def test_engines_agree_on_the_small_levels(text, physics, expected, factor):
    problem = problem_for(text, factor=factor, **physics)
    a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
    assert b.builder == "batch" and a.edge_set() == b.edge_set()
    level = problem.level
    fast = check_level(problem, level.spawn, level.goal, engine="fast")
    pair = check_level(problem, level.spawn, level.goal, engine="pairwise")
    assert fast.goal_status == pair.goal_status == ("reachable" if expected else "unreachable")


# ---------------------------------------------------------------------------- random levels


def sprinkled(width: int, height: int, seed: int) -> Level:
    """A generated level with one-way runs and hazards sprinkled in (seeded): some floating
    solid platforms become one-way, some empty runs become one-way, some cells on the
    ground and some in the air become hazards."""
    base = generate(width, height, seed=seed)
    rng = np.random.default_rng(seed)
    tiles = base.tiles.copy()
    solid = tiles == Tile.SOLID
    # Solid cells with empty above and below: floating platforms -> one-way, half the time.
    floating = np.zeros_like(solid)
    floating[1:-1] = solid[1:-1] & ~solid[:-2] & ~solid[2:]
    tiles[floating & (rng.random(tiles.shape) < 0.5)] = Tile.ONE_WAY
    for _ in range(max(1, width // 8)):
        y, x, n = rng.integers(1, height - 2), rng.integers(0, width), rng.integers(2, 6)
        row = tiles[y, x : x + n]
        row[row == Tile.EMPTY] = Tile.ONE_WAY
    empty = tiles == Tile.EMPTY
    on_floor = np.zeros_like(empty)
    on_floor[:-1] = empty[:-1] & (tiles[1:] == Tile.SOLID)
    tiles[on_floor & (rng.random(tiles.shape) < 0.15)] = Tile.HAZARD
    tiles[(tiles == Tile.EMPTY) & (rng.random(tiles.shape) < 0.02)] = Tile.HAZARD
    keep = [c for c in (base.spawn, base.goal) if c is not None]
    for x, y in keep:
        tiles[y, x] = Tile.EMPTY
    return Level(tiles=tiles, source=f"<sprinkled {width}x{height} seed {seed}>", spawn=base.spawn, goal=base.goal)


def _summary(report):
    return (
        report.goal_status,
        [(ps.platform.y, ps.platform.x0, ps.reachable, ps.softlock) for ps in report.platforms],
        sorted(report.reachable_pairs) if report.reachable_pairs is not None else None,
        sorted((f.rule.id, f.cell) for f in report.findings),
    )


RANDOM = [
    # (width, height, seed, H, D, agent, bottom)
    (20, 8, 1, 3.5, 6.5, (1, 1), "floor"),
    (24, 10, 2, 4.0, 9.0, (1, 1), "pit"),
    (18, 9, 3, 2.0, 3.0, (1, 2), "floor"),
    (22, 8, 4, 3.5, 6.5, (2, 1), "pit"),
    (26, 11, 5, 4.0, 6.5, (1, 1), "floor"),
    (16, 8, 6, 2.0, 9.0, (2, 1), "floor"),
    (20, 12, 7, 3.5, 3.0, (1, 2), "pit"),
    (28, 9, 8, 4.0, 9.0, (1, 1), "floor"),
]


def test_the_sprinkled_levels_have_both_classes():
    for width, height, seed, *_ in RANDOM:
        level = sprinkled(width, height, seed)
        assert level.one_way.any() and level.hazard.any(), level.source


@pytest.mark.parametrize("case", RANDOM, ids=lambda c: f"{c[0]}x{c[1]}-seed{c[2]}")
def test_batch_equals_scalar_and_fast_equals_pairwise_on_sprinkled_levels(case):
    width, height, seed, h, d, agent, bottom = case
    level = sprinkled(width, height, seed)
    problem = Problem(level, resolve_profile(jump_height=h, jump_distance=d), agent=agent, bottom=bottom)
    a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
    assert b.builder == "batch"
    assert a.edge_set() == b.edge_set()
    fast = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    pair = check_level(problem, None, None, all_pairs=True, engine="pairwise", explain=False)
    assert sorted(fast.reachable_pairs) == sorted(pair.reachable_pairs)

    def fits(cell):
        return cell is not None and bool(problem.coarse_body.valid[cell[1], cell[0]])

    if fits(level.spawn):
        goal = level.goal if fits(level.goal) else None
        f = check_level(problem, level.spawn, goal, engine="fast", explain=False)
        p = check_level(problem, level.spawn, goal, engine="pairwise", explain=False)
        assert _summary(f) == _summary(p)


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_batch_equals_scalar_at_factor_2_on_sprinkled_levels(seed):
    level = sprinkled(16, 8, seed)
    problem = Problem(level, resolve_profile(), factor=2)
    a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
    assert a.edge_set() == b.edge_set()
    assert len(a.edge_set()) > len(a.nodes)


@pytest.mark.parametrize("seed", [21, 22, 23, 24])
def test_paths_on_sprinkled_levels_never_touch_a_hazard_nor_drop_through(seed):
    level = sprinkled(24, 10, seed)
    problem = Problem(level, resolve_profile())
    ground = np.argwhere(problem.body.ground)
    rng = np.random.default_rng(seed)
    for _ in range(6):
        (y0, x0), (y1, x1) = ground[rng.choice(len(ground), 2, replace=False)]
        result = problem.paastar((int(x0), int(y0)), (int(x1), int(y1)))
        if not result.found:
            continue
        cells = path_cells(result)
        assert not any(problem.body.hazard[y, x] for x, y in cells)
        for (xa, ya), (xb, yb) in itertools.pairwise(cells):
            if yb == ya + 1:
                assert not problem.body.one_way_below[ya, xa] and not problem.body.one_way_below[ya, xb]
        assert problem.validate(cells) == []


# ---------------------------------------------------------------------------- no change


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_solid_only_levels_search_exactly_as_without_the_new_filters(seed):
    level = generate(30, 10, seed=seed)
    new_ids = ("hazard", "one-way-platform")
    without = ChainSet.from_ids(
        {m: tuple(i for i in c if i not in new_ids) for m, c in PAPER_CHAINS.items()}
    )
    new, old = Problem(level, resolve_profile()), Problem(level, resolve_profile(), chains=without)
    assert jumpgraph.build_batch(new).edge_set() == jumpgraph.build_batch(old).edge_set()
    ground = np.argwhere(new.body.ground)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        (y0, x0), (y1, x1) = ground[rng.choice(len(ground), 2, replace=False)]
        a = new.paastar((int(x0), int(y0)), (int(x1), int(y1)))
        b = old.paastar((int(x0), int(y0)), (int(x1), int(y1)))
        assert (a.status, a.fine_path, a.cost) == (b.status, b.fine_path, b.cost)
        assert a.expanded == b.expanded


def test_subdividing_keeps_a_one_way_tile_only_at_its_top_surface():
    from paastar_cli.levels import parse_text
    from paastar_cli.levels.model import Tile

    fine = parse_text("..\n=#\n").subdivided(2)
    assert fine.tiles[2, 0] == Tile.ONE_WAY and fine.tiles[2, 1] == Tile.ONE_WAY
    assert fine.tiles[3, 0] == Tile.EMPTY and fine.tiles[3, 1] == Tile.EMPTY
    assert (fine.tiles[2:, 2:] == Tile.SOLID).all()
