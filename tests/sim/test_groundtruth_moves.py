"""The ground truth with the moves of issue 11 (ladders, drop-through, wrap, springs): on the
ASCII levels of tests/sim/test_moves_sim.py it agrees with PAA* (exact mode) on every ordered
pair of ground positions, and without the move it reaches less."""

from __future__ import annotations

import pytest
from move_helpers import CHAINS, problem
from test_moves_sim import CLIMB, DROP, GRAB, OPEN_TOP, SHAFT, SPRING, WRAP, with_springs

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.moves import Moves, make_problem
from paastar_cli.sim.groundtruth import GroundTruth, GTLadder
from paastar_cli.sim.moves import SimMoves
from paastar_cli.sim.simulator import sim_moves_of


def truth_of(p, wrap: str = "none", moves: SimMoves | None = None) -> tuple[GroundTruth, list, list]:
    gt = GroundTruth(p.grid_level, p.physics, p.agent, p.bottom, moves=moves or sim_moves_of(p), wrap=wrap)
    body = p.coarse_body.ground
    cells = [(x, y) for y in range(p.level.height) for x in range(p.level.width) if body[y, x]]
    return gt, cells, [(x, y + p.top_rows) for x, y in cells]


def agreement(p, wrap: str = "none") -> tuple[int, int, int]:
    """(pairs both reach, false positives, false negatives) of PAA* against the strict truth."""
    gt, cells, gcells = truth_of(p, wrap)
    truth = gt.reachable_pairs(gcells, "strict")
    tp = fp = fn = 0
    for a, ga in zip(cells, gcells, strict=True):
        for b, gb in zip(cells, gcells, strict=True):
            if a == b:
                continue
            said, true = p.paastar(a, b).found, (ga, gb) in truth
            tp += said and true
            fp += said and not true
            fn += true and not said
    return tp, fp, fn


@pytest.mark.parametrize(
    ("text", "H", "D"),
    [(CLIMB, 1.5, 3.0), (OPEN_TOP, 2.5, 5.0), (GRAB, 0.5, 1.0), (SHAFT, 1.5, 3.0)],
    ids=["climb", "open-top", "grab", "shaft"],
)
def test_the_truth_climbs_ladders_as_paastar_does(text: str, H: float, D: float) -> None:
    p = problem(text, H=H, D=D)
    tp, fp, fn = agreement(p)
    assert (fp, fn) == (0, 0) and tp > 100
    gt, cells, _ = truth_of(p)
    assert gt.ladders and all(isinstance(gt.node(lad.index), GTLadder) for lad in gt.ladders)


def test_without_the_ladder_the_truth_does_not_reach_the_floor_above() -> None:
    p = problem(CLIMB)
    gt, _, _ = truth_of(p)
    assert gt.reaches(p.level.spawn, (3, 0))
    flat = problem(CLIMB.replace("|", "."))
    gt_flat, _, _ = truth_of(flat)
    assert not gt_flat.reaches(p.level.spawn, (3, 0))


def test_the_truth_drops_through_only_with_drop_through() -> None:
    p = problem(DROP, moves=Moves(drop_through=True))
    assert agreement(p)[1:] == (0, 0)
    on, _, _ = truth_of(p)
    off, _, _ = truth_of(p, moves=SimMoves(drop_through=False))
    assert on.reaches(p.level.spawn, p.level.goal) and not off.reaches(p.level.spawn, p.level.goal)


def test_the_truth_wraps_around() -> None:
    p = problem(WRAP, moves=Moves(wrap="horizontal"))
    tp, fp, fn = agreement(p, "horizontal")
    assert (fp, fn) == (0, 0) and tp > 20
    gt, _, _ = truth_of(p, "horizontal")
    edges, _, _ = truth_of(p, "none")
    assert gt.reaches(p.level.spawn, p.level.goal) and not edges.reaches(p.level.spawn, p.level.goal)


@pytest.mark.parametrize("springs", [[(1, 6)], [(1, 6), (2, 6)], [(2, 6)]], ids=["one", "two", "middle"])
def test_the_truth_bounces_on_springs(springs) -> None:
    level = with_springs(SPRING, springs)
    p = make_problem(level, PhysicsProfile.from_jump(1.5, 3.0), chains=CHAINS["exact"], moves=Moves(spring_height=4.0))
    tp, fp, fn = agreement(p)
    assert (fp, fn) == (0, 0) and tp >= 6
    strong, _, _ = truth_of(p)
    weak, _, _ = truth_of(p, moves=SimMoves(spring_height=2.0))
    assert strong.reaches(level.spawn, level.goal) and not weak.reaches(level.spawn, level.goal)


def test_the_truth_wraps_vertically() -> None:
    from test_moves_sim import VWRAP

    p = problem(VWRAP, moves=Moves(wrap="vertical"))
    tp, fp, fn = agreement(p, "vertical")
    assert (fp, fn) == (0, 0) and tp > 30
    gt, _, _ = truth_of(p, "vertical")
    assert gt.reaches(p.level.spawn, p.level.goal)
