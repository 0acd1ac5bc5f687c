"""A small version of benchmarks/fpfn.py as a regression test: on seeded generated levels
the exact mode reports no ledge pair the strict ground truth cannot reach, and the paper
mode's known false positives are still there (so the comparison has teeth)."""

from __future__ import annotations

import random

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.filters import PAPER
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.problem import Problem
from paastar_cli.sim.groundtruth import GroundTruth, ledge_cells

PROFILES = [(4.0, 6.0), (3.5, 6.5), (2.0, 6.0), (5.0, 5.0), (4.5, 8.5)]
AGENTS = [(1, 1), (1, 2), (2, 1)]


def pairs(problem):
    rep = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    return {tuple(map(tuple, p)) for p in rep.reachable_pairs}


def test_exact_mode_has_no_false_positive_on_seeded_levels():
    paper_fp = exact_fp = 0
    for i in range(24):
        rng = random.Random(i)
        level = generate(rng.randint(12, 20), rng.randint(8, 11), 5000 + i)
        H, D = PROFILES[i % len(PROFILES)]
        phys, agent, bottom = (
            PhysicsProfile.from_jump(H, D),
            AGENTS[i % 3],
            "pit" if i % 2 else "floor",
        )
        truth = GroundTruth(level, phys, agent=agent, bottom=bottom).reachable_pairs(
            ledge_cells(level, agent, bottom), "strict"
        )
        exact = pairs(Problem(level, phys, agent=agent, bottom=bottom, chains=EXACT_CHAINSET))
        paper = pairs(Problem(level, phys, agent=agent, bottom=bottom, chains=PAPER))
        exact_fp += len(exact - truth)
        paper_fp += len(paper - truth)
    assert exact_fp == 0
    assert paper_fp > 0
