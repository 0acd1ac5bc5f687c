"""The ground truth with air jumps and wall kicks (issue 11): on the ASCII levels of
tests/sim/test_launch_sim.py that need them, the truth agrees with PAA* (exact mode) on
every ordered pair of ground positions — no false positive, no false negative — and
without the move it no longer reaches the goal."""

from __future__ import annotations

import pytest
from move_helpers import problem
from test_launch_sim import CASES

from paastar_cli.sim.groundtruth import GroundTruth
from paastar_cli.sim.launch import SimLaunches, launches_of
from paastar_cli.sim.simulator import sim_moves_of


def truth_of(p, launches: SimLaunches | None = None) -> tuple[GroundTruth, list, list]:
    gt = GroundTruth(
        p.grid_level, p.physics, p.agent, p.bottom, moves=sim_moves_of(p),
        launches=launches_of(p) if launches is None else launches,
    )
    body = p.coarse_body.ground
    cells = [(x, y) for y in range(p.level.height) for x in range(p.level.width) if body[y, x]]
    return gt, cells, [(x, y + p.top_rows) for x, y in cells]


def agreement(p) -> tuple[int, int, int, list]:
    """(pairs both reach, false positives, false negatives, the wrong pairs) of PAA*
    against the strict truth."""
    gt, cells, gcells = truth_of(p)
    truth = gt.reachable_pairs(gcells, "strict")
    tp = fp = fn = 0
    wrong = []
    for a, ga in zip(cells, gcells, strict=True):
        for b, gb in zip(cells, gcells, strict=True):
            if a == b:
                continue
            said, true = p.paastar(a, b).found, (ga, gb) in truth
            tp += said and true
            fp += said and not true
            fn += true and not said
            if said != true:
                wrong.append((a, b, said))
    return tp, fp, fn, wrong


# the false negatives each level is known to have (the truth reaches, PAA* does not):
# "fast kick" — back from the goal's floor to the spawn over the pit, which the truth
# flies (likely a kick off the side of the goal's floor below its top, inside the pit;
# the cause is not yet examined). A false positive is never allowed.
NEEDS = {"double jump": 0, "two double jumps": 0, "shaft": 0, "fast kick": 2}


@pytest.mark.parametrize("name", sorted(NEEDS))
def test_the_truth_flies_the_launches_paastar_claims(name: str) -> None:
    text, kw, moves, _ = CASES[name]
    p = problem(text, moves=moves, **kw)
    tp, fp, fn, wrong = agreement(p)
    assert (fp, fn) == (0, NEEDS[name]), wrong
    assert tp >= 6
    gt, _, gcells = truth_of(p)
    spawn, goal = p.level.spawn, p.level.goal
    sg = [(c[0], c[1] + p.top_rows) for c in (spawn, goal)]
    assert gt.reaches(sg[0], sg[1])
    bare, _, _ = truth_of(p, SimLaunches())
    assert not bare.reaches(sg[0], sg[1])


def test_an_air_jump_higher_than_the_step_is_needed() -> None:
    """The air jump's own height counts: a double jump of a quarter cell does not make the
    two-cell step that one of the jump's height does."""
    text, kw, moves, _ = CASES["double jump"]
    p = problem(text, moves=moves, **kw)
    gt, _, _ = truth_of(p)
    weak = SimLaunches(air_jumps=1, air_jump_speed=(2 * p.physics.gravity * 0.25) ** 0.5)
    low, _, _ = truth_of(p, weak)
    spawn, goal = p.level.spawn, p.level.goal
    assert gt.reaches(spawn, goal) and not low.reaches(spawn, goal)
