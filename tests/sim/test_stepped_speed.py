"""The fast tick of the stepped rules (:class:`paastar_cli.stepped.TickSim`, moves without a
call per corner point) against the framework-shaped one (:class:`ReferenceTickSim`): the
same state after every tick under random inputs on levels with solid, one-way and hazard
tiles, and the same ground graph (edges, goal hits) on the examples."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest

from paastar_cli.levels import load_level
from paastar_cli.levels.model import Level, Tile
from paastar_cli.stepped import (
    MARIO_AI_SMALL,
    ReferenceTickSim,
    TickSim,
    TickState,
    TickWorld,
    ground_graph,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def random_level(seed: int) -> Level:
    rng = np.random.default_rng(seed)
    h, w = 12, 40
    t = np.zeros((h, w), dtype=np.uint8)
    t[h - 2 :, :] = Tile.SOLID
    for _ in range(14):
        x, y, n = int(rng.integers(0, w - 4)), int(rng.integers(2, h - 2)), int(rng.integers(1, 5))
        t[y, x : x + n] = rng.choice([Tile.SOLID, Tile.ONE_WAY, Tile.HAZARD], p=[0.6, 0.3, 0.1])
    t[h - 2 :, int(rng.integers(5, w - 5)) : int(rng.integers(5, w - 5))] = Tile.EMPTY  # a pit
    return Level(tiles=t)


def state(s: TickState) -> tuple:
    return (s.x, s.y, s.xa, s.ya, s.jump_time, s.on_ground, s.alive)


@pytest.mark.parametrize("seed", range(6))
def test_every_tick_is_the_reference_ticks(seed: int) -> None:
    level = random_level(seed)
    world = TickWorld(level, MARIO_AI_SMALL.tile_px)
    fast, ref = TickSim(world, MARIO_AI_SMALL), ReferenceTickSim(world, MARIO_AI_SMALL)
    rng = random.Random(seed)
    ticks = moved = 0
    for _ in range(30):
        x0 = rng.uniform(0, level.width * 16)
        a, b = TickState(x0, rng.uniform(-40, 120)), TickState(x0, 0.0)
        b.y = a.y
        jump = False
        for _ in range(200):
            move, j = rng.choice((-1, 0, 1, 1)), rng.random() < 0.3
            fast.step(a, move, j, was_jump=jump)
            ref.step(b, move, j, was_jump=jump)
            jump = j
            assert state(a) == state(b)
            ticks += 1
            moved += a.on_ground
    assert ticks == 6000 and moved > 500  # the walks touched ground, not only free fall


@pytest.mark.parametrize("name", ["clean.txt", "detour.txt", "softlock_pit.txt", "too_high.txt"])
def test_the_ground_graph_is_the_reference_graph(name: str) -> None:
    level = load_level(EXAMPLES / name)
    goal = np.zeros((level.height, level.width), dtype=bool)
    goal[:, level.width - 3] = True  # a column goal: the hits are compared too
    graphs = []
    for sim in (TickSim, ReferenceTickSim):
        g = ground_graph(level, MARIO_AI_SMALL, goal)
        g.sim = sim(g.sim.world, MARIO_AI_SMALL)
        for p in g.platforms:
            g.out_edges(p.index)
        graphs.append(g)
    fast, ref = graphs
    assert fast.edges == ref.edges and fast.ticks == ref.ticks
    assert set(fast.hits) == set(ref.hits)
    assert {k: [p.ticks for p in v] for k, v in fast.programs.items()} == {
        k: [p.ticks for p in v] for k, v in ref.programs.items()
    }
    assert sum(len(e) for e in fast.edges.values()) > 0
