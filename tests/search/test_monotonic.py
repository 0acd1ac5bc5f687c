"""Monotonicity under the default profile (issue 10): with a variable jump and an open top,
a stronger jump or a faster run never takes a reachable target away.

"Stronger jump" holds the run speed and gravity: the same character with a higher jump.
(Holding ``jump_distance`` instead makes a higher jump a *slower* character — the run speed
is ``D / air time`` — and a slower character really does reach less off a ledge; that is
physics, not the model, and the README says so.) Raising ``jump_distance`` holds the
jump height, so it raises the run speed alone.
"""

from __future__ import annotations

import random

import numpy as np

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels import Level
from paastar_cli.levels.generate import generate
from paastar_cli.levels.model import Tile
from paastar_cli.physics import DEFAULT_JUMP_HEIGHT_MIN, resolve_profile
from paastar_cli.search.chains import EXACT
from paastar_cli.search.problem import Problem
from paastar_cli.sim.groundtruth import ledge_cells

CASES = 30


def random_level(rng: random.Random, i: int) -> Level:
    """A generated platformer level with a few random solid and hazard cells added."""
    level = generate(rng.randint(12, 18), rng.randint(8, 11), 9100 + i)
    tiles = level.tiles.copy()
    h, w = tiles.shape
    for _ in range(rng.randint(0, 6)):
        tiles[rng.randrange(h - 1), rng.randrange(w)] = Tile.SOLID
    for _ in range(rng.randint(0, 2)):
        y, x = rng.randrange(h - 1), rng.randrange(w)
        if tiles[y, x] == Tile.EMPTY:
            tiles[y, x] = Tile.HAZARD
    return Level(tiles=tiles)


def reachable(level: Level, physics, agent, bottom) -> tuple[set, int]:
    problem = Problem(level, physics, agent=agent, bottom=bottom, chains=EXACT, top="open")
    rep = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    got = {tuple(map(tuple, p)) for p in rep.reachable_pairs}
    return got, len(ledge_cells(level, agent, bottom))


def test_a_higher_jump_never_loses_a_target():
    rng = random.Random(10)
    found = total = 0
    for i in range(CASES):
        level = random_level(rng, i)
        agent = rng.choice([(1, 1), (1, 2), (2, 1)])
        bottom = rng.choice(["floor", "pit"])
        run = rng.uniform(5.0, 9.0)
        h1 = rng.uniform(1.5, 5.0)
        h2 = h1 + rng.choice([0.25, 0.5, 1.0, rng.uniform(0.01, 2.0)])
        low, _ = reachable(level, resolve_profile(jump_height=h1, run_speed=run, jump_height_min=DEFAULT_JUMP_HEIGHT_MIN), agent, bottom)
        high, ledges = reachable(level, resolve_profile(jump_height=h2, run_speed=run, jump_height_min=DEFAULT_JUMP_HEIGHT_MIN), agent, bottom)
        assert low <= high, (i, h1, h2, sorted(low - high)[:4])
        found += len(low)
        total += max(ledges * (ledges - 1), 1)
    assert found / total > 0.15, f"reachable rate {found / total:.2f}: the property has no teeth"
    assert found / total < 0.95


def test_a_longer_jump_never_loses_a_target():
    rng = random.Random(11)
    found = total = 0
    for i in range(CASES):
        level = random_level(rng, i)
        agent = rng.choice([(1, 1), (1, 2), (2, 1)])
        bottom = rng.choice(["floor", "pit"])
        h = rng.uniform(1.5, 5.0)
        d1 = rng.uniform(2.0, 8.0)
        d2 = d1 + rng.uniform(0.01, 3.0)
        near, _ = reachable(level, resolve_profile(jump_height=h, jump_distance=d1, jump_height_min=DEFAULT_JUMP_HEIGHT_MIN), agent, bottom)
        far, ledges = reachable(level, resolve_profile(jump_height=h, jump_distance=d2, jump_height_min=DEFAULT_JUMP_HEIGHT_MIN), agent, bottom)
        assert near <= far, (i, h, d1, d2, sorted(near - far)[:4])
        found += len(near)
        total += max(ledges * (ledges - 1), 1)
    assert found / total > 0.15, f"reachable rate {found / total:.2f}: the property has no teeth"


def test_the_detour_example_is_reachable_at_every_jump_height():
    """issue 10: examples/detour.txt was reachable at 7, unreachable at 7.5 and 8 and
    reachable again at 8.5 (a full jump always rose to its apex and the map's top edge was
    a ceiling). Under the default profile it is reachable at every height from 6.5 up."""
    from pathlib import Path

    from paastar_cli.levels import load_level

    level = load_level(Path(__file__).resolve().parents[2] / "examples" / "detour.txt")
    for h in np.arange(6.5, 10.01, 0.5):
        for top, hmin in (("open", DEFAULT_JUMP_HEIGHT_MIN), ("solid", DEFAULT_JUMP_HEIGHT_MIN), ("open", None)):
            p = Problem(level, resolve_profile(jump_height=float(h), jump_height_min=hmin), chains=EXACT, top=top)
            assert p.paastar(level.spawn, level.goal).found, (h, top, hmin)
    # the paper's fixed impulse under a solid top is the non-monotonic case the issue saw
    fixed = [
        Problem(level, resolve_profile(jump_height=h), chains=EXACT, top="solid").paastar(level.spawn, level.goal).found
        for h in (7.0, 7.5, 8.0, 8.5)
    ]
    assert fixed == [True, False, False, True]
