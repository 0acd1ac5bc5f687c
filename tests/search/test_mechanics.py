"""Issue 10's mechanics, each held three ways on seeded generated levels: the fast engine
(the jump graph, batch and scalar builders) gives exactly pairwise PAA*'s answers; the exact
mode claims no ledge pair that the simulator's exhaustive ground truth cannot reach; and
the paths PAA* finds are flown by the frame-stepped replay (``--verify``)."""

from __future__ import annotations

import functools
import math
import random

import pytest
from helpers import level_of

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import EXACT, PAPER
from paastar_cli.search.problem import Problem
from paastar_cli.sim.controller import verify_path
from paastar_cli.sim.groundtruth import GroundTruth, ledge_cells

G = 50.0
LOW = math.sqrt(2 * G * 1.0)  # the take-off speed of a 1-cell hop

MECHANICS = {
    "variable-jump": ({"jump_speed_min": LOW}, "solid"),
    "air-full": ({"air_control": "full"}, "solid"),
    "air-none": ({"air_control": "none"}, "solid"),
    "max-fall-speed": ({"max_fall_speed": 12.0}, "solid"),
    "top-open": ({}, "open"),
    # coyote time (exact mode only: the paper's arcs have none), with and without the others
    "coyote": ({"coyote_time": 0.1}, "solid"),
    "coyote-all": ({"coyote_time": 0.08, "jump_speed_min": LOW, "air_control": "full"}, "open"),
    # run acceleration (exact mode only); the ground truth runs at top speed at once, so for
    # it the truth test is a bound, and the replay (which runs up) is the real check
    "run-acceleration": ({"run_acceleration": 15.0}, "solid"),
    "run-acceleration-none": ({"run_acceleration": 20.0, "air_control": "none", "coyote_time": 0.05}, "solid"),
    "all": ({"jump_speed_min": LOW, "air_control": "full", "max_fall_speed": 14.0}, "open"),
}
PROFILES = [(4.0, 6.0), (3.5, 6.5), (5.0, 5.0)]
AGENTS = [(1, 1), (1, 2), (2, 1)]


def case(i: int, mechanic: str):
    rng = random.Random(i)
    level = generate(rng.randint(12, 17), rng.randint(8, 10), 7000 + i)
    changes, top = MECHANICS[mechanic]
    physics = PhysicsProfile.from_jump(*PROFILES[i % 3]).with_mechanics(**changes)
    return level, physics, AGENTS[i % 3], "pit" if i % 2 else "floor", top


def pairs(problem: Problem) -> set:
    rep = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    return {tuple(map(tuple, p)) for p in rep.reachable_pairs}


@pytest.mark.parametrize("mechanic", sorted(MECHANICS))
@pytest.mark.parametrize("chains", [EXACT, PAPER], ids=["exact", "paper"])
def test_batch_and_scalar_graphs_are_identical(mechanic, chains):
    if mechanic.startswith(("coyote", "run-")) and chains is PAPER:
        pytest.skip("coyote time and run acceleration need --trajectory exact (Problem refuses them in paper mode)")
    for i in range(3):
        level, physics, agent, bottom, top = case(i, mechanic)

        fresh = functools.partial(Problem, level, physics, agent=agent, bottom=bottom, chains=chains, top=top)

        a, b = jumpgraph.build_scalar(fresh()), jumpgraph.build_batch(fresh())
        assert a.edge_set() == b.edge_set(), (mechanic, i)
        assert a.edge_set(), "no edges at all: the comparison has no teeth"


@pytest.mark.parametrize("mechanic", sorted(MECHANICS))
def test_the_fast_engine_answers_as_pairwise_paastar(mechanic):
    checked = reachable = 0
    for i in range(2):
        level, physics, agent, bottom, top = case(i, mechanic)
        problem = Problem(level, physics, agent=agent, bottom=bottom, chains=EXACT, top=top)
        fast = pairs(problem)
        cells = ledge_cells(level, agent, bottom)
        rng = random.Random(i)
        for a in rng.sample(cells, min(5, len(cells))):
            for b in rng.sample(cells, min(5, len(cells))):
                if a == b:
                    continue
                found = problem.paastar(a, b).found
                assert found == ((a, b) in fast), (mechanic, i, a, b)
                checked += 1
                reachable += found
    assert checked >= 20 and reachable >= 3


@pytest.mark.parametrize("mechanic", sorted(MECHANICS))
def test_exact_mode_has_no_false_positive_and_its_paths_fly(mechanic):
    model = truth_n = 0
    flown = 0
    for i in range(8):
        level, physics, agent, bottom, top = case(i, mechanic)
        problem = Problem(level, physics, agent=agent, bottom=bottom, chains=EXACT, top=top)
        k = problem.top_rows
        gl = problem.grid_level
        gt = GroundTruth(gl, physics, agent=agent, bottom=bottom)
        truth = {
            ((a[0], a[1] - k), (b[0], b[1] - k))
            for a, b in gt.reachable_pairs(ledge_cells(gl, agent, bottom), "strict")
        }
        got = pairs(problem)
        assert got <= truth, (mechanic, i, sorted(got - truth)[:5])
        model += len(got)
        truth_n += len(truth)
        if i < 3 and got:
            for a, b in random.Random(i).sample(sorted(got), min(3, len(got))):
                result = problem.paastar(a, b)
                replay = verify_path(problem, result)
                assert replay.executed, (mechanic, i, a, b, replay.to_json())
                flown += 1
    assert model >= 25, "too few reachable pairs for the comparison to have teeth"
    assert flown >= 3
    assert truth_n >= model


HAZARD_CEILING = """
^^^^^^
......
...G..
S..###
######
"""


def test_a_hop_under_a_hazard_ceiling_needs_a_jump_that_stays_under_it():
    """Every full jump rises into the spikes: rising into a hazard is death, not a bonk.
    With a variable jump the 1-cell hop stays under them, and the replay flies it."""
    level = level_of(HAZARD_CEILING)
    fixed = PhysicsProfile.from_jump(4.0, 6.0)
    problem = Problem(level, fixed, chains=EXACT)
    assert problem.paastar(level.spawn, level.goal).status == "unreachable"
    variable = fixed.with_mechanics(jump_speed_min=LOW)
    problem = Problem(level, variable, chains=EXACT)
    result = problem.paastar(level.spawn, level.goal)
    assert result.found
    take_off = next(s for s in result.fine_path if s.v0y < 0)
    assert take_off.v0y > -fixed.jump_speed  # a lower jump than the full one
    assert verify_path(problem, result).executed


TURN_BACK = """
.G........
###.......
..........
..........
..S.......
###.......
"""


def test_full_air_control_turns_back_round_an_overhang():
    """The only take-off is under the overhang: the jump must go out to the right and come
    back left onto it. ``steer`` cannot, ``full`` can, and the replay flies it."""
    level = level_of(TURN_BACK)
    for control, reachable in (("steer", False), ("full", True)):
        physics = PhysicsProfile.from_jump(5.0, 12.0).with_mechanics(air_control=control)
        problem = Problem(level, physics, bottom="pit", chains=EXACT, top="open")
        result = problem.paastar(level.spawn, level.goal)
        assert result.found is reachable, control
        gl = problem.grid_level
        assert GroundTruth(gl, physics, bottom="pit").reaches(gl.spawn, gl.goal) is reachable
        if reachable:
            assert verify_path(problem, result).executed


def test_terminal_velocity_shortens_long_drops_only():
    """A walk-off 8 cells down: without a cap the fall covers v0x * sqrt(2 * 8 / g); with
    ``max_fall_speed`` it takes longer, so it covers more. A 1-cell drop is unchanged."""
    p = PhysicsProfile.from_jump(4.0, 6.0)
    capped = p.with_mechanics(max_fall_speed=10.0)
    assert capped.times_at_drop(0.0, 8.0)[1] > p.times_at_drop(0.0, 8.0)[1]
    t_cap = 10.0 / G  # speed 10 reached after 0.2 s, 1 cell down
    assert capped.times_at_drop(0.0, 0.5)[1] == pytest.approx(p.times_at_drop(0.0, 0.5)[1])
    assert capped.fall_time(0.0, 8.0) == pytest.approx(t_cap + (8.0 - 1.0) / 10.0)


BALLISTIC = """
.....
..G..
..#..
S.^..
#####
"""


def test_ballistic_air_control_cannot_rise_first_and_step_over_later():
    """``none`` keeps the take-off speed. Steering rises straight up beside the spikes and
    then moves over the block; the ballistic model, whose arcs are single lines from an
    aligned take-off at the speeds it tries, finds none that ends aligned on the block. The
    ground truth does find one (a slow take-off from the far end of the platform, held by
    the block's side until it is over the top): ``none`` is conservative, never generous."""
    level = level_of(BALLISTIC)
    for control, model, truth in (("steer", True, True), ("none", False, True)):
        physics = PhysicsProfile.from_jump(3.0, 6.0).with_mechanics(air_control=control)
        problem = Problem(level, physics, chains=EXACT)
        assert problem.paastar(level.spawn, level.goal).found is model, control
        assert GroundTruth(level, physics).reaches(level.spawn, level.goal) is truth
