"""The fast engine (ground graph) gives exactly the pairwise engine's answers with every move
on: ladders, one-way platforms with drop-through, and maps that wrap, on random levels, in
both trajectory modes, with point and region goals."""

from __future__ import annotations

import random

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.goals import Site, parse_spec, resolve_goal
from paastar_cli.levels.generate import generate
from paastar_cli.levels.model import Level, Tile
from paastar_cli.physics import resolve_profile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import TRAJECTORY_MODES
from paastar_cli.search.moves import Moves, make_problem


def with_moves_tiles(level: Level, seed: int) -> Level:
    """``level`` with a few ladders (down from a floating platform, or standing on the
    ground) and one-way platforms added where there was air, and a few springs."""
    rng = random.Random(seed)
    tiles = level.tiles.copy()
    h, w = tiles.shape
    for _ in range(max(1, w // 10)):
        x, top = rng.randrange(w), rng.randrange(1, h - 2)
        for y in range(top, h):
            if tiles[y, x] == Tile.SOLID:
                break
            tiles[y, x] = Tile.LADDER
    for _ in range(max(1, w // 12)):
        x, y, n = rng.randrange(w), rng.randrange(2, h - 2), rng.randint(2, 4)
        row = tiles[y, x : x + n]
        row[row == Tile.EMPTY] = Tile.ONE_WAY
    for _ in range(max(1, w // 14)):  # springs: a solid cell of the top of the ground
        x = rng.randrange(w)
        ys = np.flatnonzero(tiles[:, x] == Tile.SOLID)
        if len(ys):
            tiles[ys[0], x] = Tile.SPRING
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal)


def _summary(report):
    return (
        report.goal_status,
        [(ps.platform.y, ps.platform.x0, ps.reachable, ps.softlock) for ps in report.platforms],
        sorted((f.rule.id, f.cell) for f in report.findings),
    )


@pytest.mark.parametrize("mode", ["exact", "paper"])
def test_fast_equals_pairwise_with_every_move_on(mode: str) -> None:
    seen = {"checks": 0, "reachable": 0, "platforms": 0, "goals": 0, "climbs": 0}

    @settings(
        max_examples=12, deadline=None, database=None, derandomize=True,
        suppress_health_check=[HealthCheck.too_slow],
    )
    @given(
        seed=st.integers(0, 10_000),
        width=st.integers(12, 22),
        height=st.integers(7, 10),
        wrap=st.sampled_from(["none", "horizontal", "vertical", "both"]),
        drop=st.booleans(),
        goal=st.sampled_from(["G", "edge:right", "column:-2", "row:1; G"]),
    )
    def agree(seed, width, height, wrap, drop, goal) -> None:
        level = with_moves_tiles(generate(width, height, seed), seed)
        moves = Moves(drop_through=drop, wrap=wrap)
        problem = make_problem(
            level, resolve_profile(jump_height=2.5, jump_distance=5.0), chains=TRAJECTORY_MODES[mode],
            moves=moves,
        )
        spawn = level.spawn
        if spawn is None or not problem.coarse_body.valid[spawn[1], spawn[0]]:
            return
        site = Site(level.width, level.height, {"G": level.goal} if level.goal else {})
        region = resolve_goal(parse_spec(goal, "goal"), site)
        if region is not None and region.cell is not None and not problem.coarse_body.valid[region.cell[1], region.cell[0]]:
            region = None
        fast = check_level(problem, spawn, region, engine="fast", explain=False)
        pair = check_level(problem, spawn, region, engine="pairwise", explain=False)
        assert _summary(fast) == _summary(pair), (seed, width, height, wrap, drop, goal)
        a, b = jumpgraph.build_scalar(problem), jumpgraph.build(problem)
        assert a.edge_set() == b.edge_set()
        seen["checks"] += 1
        seen["platforms"] += len(pair.platforms)
        seen["reachable"] += sum(1 for ps in pair.platforms if ps.reachable)
        seen["goals"] += pair.goal_status == "reachable"
        seen["climbs"] += int(np.count_nonzero(problem.coarse_body.hang))

    agree()
    # Agreement where nothing is reachable would prove nothing.
    assert seen["checks"] >= 8 and seen["reachable"] >= 0.25 * seen["platforms"], seen
    assert seen["goals"] >= 2 and seen["climbs"] >= 20, seen


@pytest.mark.parametrize("mode", ["exact", "paper"])
def test_fast_equals_pairwise_with_air_and_wall_jumps(mode: str) -> None:
    """The same agreement with the moves that start air times in mid-air; the moves must
    also matter (reach platforms the same level does not reach without them)."""
    seen = {"checks": 0, "reachable": 0, "platforms": 0, "goals": 0, "gained": 0}

    @settings(
        max_examples=10, deadline=None, database=None, derandomize=True,
        suppress_health_check=[HealthCheck.too_slow],
    )
    @given(
        seed=st.integers(0, 10_000),
        width=st.integers(12, 20),
        height=st.integers(7, 10),
        air=st.integers(0, 2),
        wall=st.booleans(),
        slide=st.sampled_from([None, 2.0]),
        kick=st.sampled_from([None, 12.0]),
    )
    def agree(seed, width, height, air, wall, slide, kick) -> None:
        level = generate(width, height, seed)
        physics = resolve_profile(jump_height=2.0, jump_distance=4.0)
        moves = Moves(air_jumps=air, wall_jump=wall or not air, wall_slide_speed=slide, wall_jump_speed=kick)
        problem = make_problem(level, physics, chains=TRAJECTORY_MODES[mode], moves=moves)
        spawn = level.spawn
        if spawn is None or not problem.coarse_body.valid[spawn[1], spawn[0]]:
            return
        goal = level.goal if level.goal and problem.coarse_body.valid[level.goal[1], level.goal[0]] else None
        fast = check_level(problem, spawn, goal, engine="fast", explain=False)
        pair = check_level(problem, spawn, goal, engine="pairwise", explain=False)
        assert _summary(fast) == _summary(pair), (seed, width, height, air, wall, slide, kick)
        assert jumpgraph.build_scalar(problem).edge_set() == jumpgraph.build(problem).edge_set()
        plain = make_problem(level, physics, chains=TRAJECTORY_MODES[mode])
        base = check_level(plain, spawn, goal, engine="fast", explain=False)
        seen["checks"] += 1
        seen["platforms"] += len(pair.platforms)
        seen["reachable"] += sum(1 for ps in pair.platforms if ps.reachable)
        seen["goals"] += pair.goal_status == "reachable"
        seen["gained"] += sum(ps.reachable for ps in pair.platforms) - sum(ps.reachable for ps in base.platforms)

    agree()
    assert seen["checks"] >= 6 and seen["reachable"] >= 0.25 * seen["platforms"], seen
    assert seen["goals"] >= 2 and seen["gained"] >= 10, seen
