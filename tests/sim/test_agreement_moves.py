"""benchmarks/fpfn.py's ``--moves`` rows in small: on seeded generated levels changed to use
each move of issue 11 (ladders planted on floors, springs, one-way platforms to drop
through, a map that wraps sideways), PAA*'s exact mode reports no ledge pair the strict
ground truth cannot reach, and the sampled true positives fly in the simulator."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import fpfn  # noqa: E402

from paastar_cli.levels.model import Tile  # noqa: E402


@pytest.mark.parametrize("move", sorted(fpfn.MOVES))
def test_exact_mode_has_no_false_positive_with_the_move(move: str) -> None:
    rows, replays = Counter(), Counter()
    for name, spec, prof, agent, bottom in fpfn.suite(6, 1000):
        out = fpfn.run_level((name, spec, prof, agent, bottom, 0.05, 2, fpfn.DEFAULT_DT, 1, "none", move))
        rows.update(out["rows"][("exact", "strict")])
        replays.update(out["replays"])
        if spec[0] == "gen" and move in ("ladders", "springs"):
            kind = Tile.LADDER if move == "ladders" else Tile.SPRING
            assert np.any(fpfn.load(spec, move).tiles == kind), name
    assert rows["fp"] == 0, rows
    assert rows["tp"] > 50
    flown = replays[("exact", "tp", "executed")]
    assert flown >= 8 and replays[("exact", "tp", "failed")] == KNOWN_REPLAY_MISSES.get(move, 0), replays


# Replays of true positives the controller does not fly, pinned so a change either way fails.
# wall-jump: seed 1002, (16,5) -> (10,9): the ground truth reaches the pair too (so the verdict
# is right), but the controller's input schedule hits the wall at 10,10 and lands at 11,11;
# a controller finding, open in issue 11.
KNOWN_REPLAY_MISSES = {"wall-jump": 1}


@pytest.mark.parametrize(
    ("seed", "a", "b"),
    [(1029, (19, 7), (7, 7)), (1019, (3, 3), (8, 7))],
    ids=["turn-back-after-a-bounce", "jump-up-onto-a-spring"],
)
def test_spring_findings_of_the_benchmark(seed: int, a, b) -> None:
    # 1029: walk right onto the spring at the map's right end, bounce, fly left to the ledge.
    # The truth kept the walk's direction through the bounce and called the pair unreachable
    # (25 false positives of fpfn --moves); a bounce is a new air time and picks its side.
    # 1019 (a 2x1 agent): a step up onto the spring's top is a jump, not a walk (the replay
    # walked into the spring).
    import random

    from paastar_cli.physics import PhysicsProfile
    from paastar_cli.search.chains import EXACT
    from paastar_cli.sim.controller import verify_path
    from paastar_cli.sim.groundtruth import GroundTruth
    from paastar_cli.sim.simulator import sim_moves_of

    i = seed - 1000
    H, D = fpfn.PROFILES[i % 5]
    agent, bottom = fpfn.AGENTS[(i // 5) % 4], "pit" if i % 3 == 0 else "floor"
    rng = random.Random(seed)
    level = fpfn.load(("gen", rng.randint(12, 24), rng.randint(8, 12), seed), "springs")
    phys = fpfn.with_mechanic(PhysicsProfile.from_jump(H, D), "default")
    p = fpfn.make_problem(level, phys, agent, 1, bottom, chains=EXACT, top="open", moves=fpfn.moves_of("springs", H)[0])
    r = p.paastar(a, b)
    assert r.found
    assert verify_path(p, r).executed
    gt = GroundTruth(p.grid_level, phys, agent, bottom, moves=sim_moves_of(p))
    k = p.top_rows
    assert gt.reaches((a[0], a[1] + k), (b[0], b[1] + k))


def test_a_one_move_hop_under_a_one_way_top_flies_with_a_lower_jump() -> None:
    # fpfn --moves (drop-through, seed 1025): a hop up and left onto a solid block whose
    # cell above is a one-way tile. A full jump rises through the one-way top and lands on
    # it; the variable jump's lower take-off (which the hop's state does not carry) lands on
    # the block. The replay tries the lower take-off speeds for such hops.
    import random

    from paastar_cli.physics import PhysicsProfile
    from paastar_cli.search.chains import EXACT
    from paastar_cli.sim.verify import verify_route

    seed = 1025
    rng = random.Random(seed)
    level = fpfn.load(("gen", rng.randint(12, 24), rng.randint(8, 12), seed), "drop-through")
    phys = fpfn.with_mechanic(PhysicsProfile.from_jump(4.0, 6.0), "default")
    p = fpfn.make_problem(level, phys, (1, 1), 1, "floor", chains=EXACT, top="open", moves=fpfn.moves_of("drop-through", 4.0)[0])
    r = p.paastar((13, 3), (12, 2))
    assert [(s.x, s.y) for s in r.steps] == [(13, 3), (12, 2)]
    v = verify_route(p, r, margins=False)
    assert v.executed, v.divergence
    assert any(t.jump_speed is not None for t in v.script.ticks)  # the lower jump, in the script
