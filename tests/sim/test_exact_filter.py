"""``jump-trajectory-exact``: check() and batch() decide alike, the scalar and batch
ground-graph builders give the same edges with the exact chains, the kinematic verdicts of
the README hold at factors 1-3, and the sub-cell cases the paper's lines miss are caught."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest
from helpers import problem_for
from test_kinematics import ROOFED_STEP, pit_level, step_level

from paastar_cli.levels import load_level
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile, resolve_profile
from paastar_cli.search import jumpgraph
from paastar_cli.search.filters import PAPER_CHAINS, ChainSet, Reject, get
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.chains import exact_chain_ids
from paastar_cli.search.filters.jump_trajectory_exact import JumpTrajectoryExact
from paastar_cli.search.problem import Problem
from paastar_cli.search.state import FALLING, GROUNDED, JUMPING, State

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))
EXACT = EXACT_CHAINSET

GAP = """
.....
...G.
##.##
.....
S....
#....
"""
APEX_LEDGE = """
......
.....G
....##
....##
....##
S...##
######
"""


def test_the_exact_chains_replace_the_paper_trajectory_filter():
    ids = exact_chain_ids()
    for mode in (JUMPING, FALLING):
        assert ids[mode] == tuple(
            "jump-trajectory-exact" if i == "jump-trajectory" else i for i in PAPER_CHAINS[mode]
        )
    assert ids[GROUNDED][-1] == "jump-trajectory-exact"
    assert all(f.id != "jump-trajectory" for chain in EXACT.chains for f in chain)


@pytest.mark.parametrize("factor", [1, 2, 3])
@pytest.mark.parametrize(("k", "climbable"), [(1, True), (3, True), (4, False)])
def test_step_height_against_jump_height(k, climbable, factor):
    p = problem_for(step_level(k), factor=factor, chains=EXACT)
    assert p.paastar(p.level.spawn, p.level.goal).found is climbable


@pytest.mark.parametrize(
    ("w", "crossable", "factors"),
    # a 6-cell pit needs 7 cells of travel aligned to whole cells; at factor 2 and 3 the
    # body may overhang the edges by part of a cell, as in paper mode (README)
    [(4, True, (1, 2, 3)), (5, True, (1,)), (6, False, (1,)), (7, False, (1, 2, 3))],
)
def test_pit_width_against_jump_distance(w, crossable, factors):
    for factor in factors:
        p = problem_for(pit_level(w), factor=factor, bottom="pit", chains=EXACT)
        assert p.paastar(p.level.spawn, p.level.goal).found is crossable, factor


@pytest.mark.parametrize(
    ("text", "H", "D", "bottom"), [(GAP, 3.5, 6.5, "pit"), (APEX_LEDGE, 4.0, 6.0, "floor")]
)
def test_sub_cell_cases_the_paper_lines_miss(text, H, D, bottom):
    paper = problem_for(text, H=H, D=D, bottom=bottom)
    exact = problem_for(text, H=H, D=D, bottom=bottom, chains=EXACT)
    lv = paper.level
    assert paper.paastar(lv.spawn, lv.goal).found
    assert not exact.paastar(lv.spawn, lv.goal).found


def test_a_roof_over_the_run_up_still_blocks_the_step():
    p = problem_for(ROOFED_STEP, chains=EXACT)
    assert not p.paastar(p.level.spawn, p.level.goal).found


def _levels():
    for path in EXAMPLES:
        yield path.name, load_level(path), resolve_profile(), (1, 1), "floor", 1
    rng = random.Random(7)
    for seed in range(10):
        H, D = rng.choice([(4.0, 6.0), (3.5, 6.5), (2.0, 6.0), (5.0, 5.0)])
        yield (
            f"gen{seed}",
            generate(rng.randint(12, 22), rng.randint(7, 11), seed),
            PhysicsProfile.from_jump(H, D),
            rng.choice([(1, 1), (1, 2), (2, 1)]),
            rng.choice(["floor", "pit"]),
            rng.choice([1, 1, 2]),
        )


@pytest.mark.parametrize(
    ("name", "level", "phys", "agent", "bottom", "factor"),
    list(_levels()),
    ids=lambda v: v if isinstance(v, str) else "",
)
def test_batch_builder_equals_scalar_builder_with_exact_chains(
    name, level, phys, agent, bottom, factor
):
    def fresh():
        return Problem(
            level, phys, agent=agent, factor=factor, bottom=bottom, chains=EXACT_CHAINSET
        )

    a, b = jumpgraph.build_scalar(fresh()), jumpgraph.build_batch(fresh())
    assert b.builder == "batch"
    assert a.edge_set() == b.edge_set()


@pytest.mark.parametrize("path", EXAMPLES[:3], ids=lambda p: p.name)
def test_check_and_batch_decide_alike(path):
    """For every ground take-off cell and every relative candidate in a window, with a jump
    and a walk-off, the scalar check and the batch check agree cell by cell."""
    problem = Problem(load_level(path), resolve_profile(), chains=EXACT_CHAINSET)
    grid = jumpgraph.BatchGrid(problem)
    f = JumpTrajectoryExact()
    ctx = problem.ctx
    ground = np.flatnonzero(problem.body.ground.ravel())
    padded = grid.to_padded(ground)
    w = ctx.width
    checked = accepted = 0
    for v0y, mode in ((ctx.jump_v0y, JUMPING), (0.0, FALLING)):
        for dx in range(-7, 8):
            for dy in range(-5, 7):
                rel = State(dx, dy, mode, 0, 0, v0y)
                kept = set(
                    f.batch(State(0, 0, GROUNDED, 0, 0, 0.0), rel, grid, padded)[0][1].tolist()
                )
                for flat, pad in zip(ground.tolist(), padded.tolist()):
                    gy, gx = divmod(flat, w)
                    cand = State(gx + dx, gy + dy, mode, gx, gy, v0y)
                    ok = (
                        f.check(State(gx, gy, GROUNDED, gx, gy, 0.0), cand, ctx).__class__
                        is not Reject
                    )
                    assert ok == (pad in kept), (gx, gy, dx, dy, v0y)
                    checked += 1
                    accepted += ok
    assert checked > 1000 and 0 < accepted < checked


def test_registration_lines_work():
    """The exact filter and the chains of exact_chain_ids() build a working chain set by id."""
    exact = JumpTrajectoryExact()
    chains = exact_chain_ids()
    resolved = tuple(
        tuple(exact if i == exact.id else get(i) for i in chains[m])
        for m in (GROUNDED, JUMPING, FALLING)
    )
    cs = ChainSet(chains=resolved, post=(get("transition-to-ground"),))
    p = problem_for(step_level(3), chains=cs)
    assert p.paastar(p.level.spawn, p.level.goal).found


def test_the_registered_exact_chains_are_exact_chain_ids():
    """``--trajectory exact`` must also sweep the move that starts an air time (grounded
    chain): without it a one-move hop onto a ledge under a low ceiling passes, and exact
    mode keeps the paper's 'one-move air time' false positives (69 on the fpfn suite)."""
    from paastar_cli.search.chains import TRAJECTORY_MODES as modes

    want = exact_chain_ids()
    got = {
        m: tuple(f.id for f in chain)
        for m, chain in zip((GROUNDED, JUMPING, FALLING), modes["exact"].chains)
    }
    assert got == {m: tuple(want[m]) for m in (GROUNDED, JUMPING, FALLING)}


LOW_HOP = """
#####
...G.
S.##.
#####
"""


def test_a_one_move_hop_under_a_low_ceiling_is_rejected():
    # (1,2) -> (2,1) is one grounded move: the box fits over the ledge only at the instant
    # its top touches the ceiling, so it cannot get onto it.
    paper = problem_for(LOW_HOP, bottom="pit")
    exact = problem_for(LOW_HOP, bottom="pit", chains=EXACT)
    assert paper.paastar(paper.level.spawn, paper.level.goal).found
    assert not exact.paastar(exact.level.spawn, exact.level.goal).found
