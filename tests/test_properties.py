"""Property tests on random small levels (hypothesis): PAA*'s paths pass indirect validation,
PAA* never finds what geometry forbids and never beats plain A*'s cost, mirror images get the
same verdicts and costs, and plain A*'s neighbours are exactly the universal filters'.

Each property also counts what it saw and asserts a non-trivial rate (paths found, pairs
reachable): a property that holds because every query is unreachable proves nothing. The
examples are derandomized so the rates are the same on every run."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from paastar_cli.levels import Level, to_text
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.filters import ChainSet
from paastar_cli.search.problem import MOVES, Problem, path_cells
from paastar_cli.search.state import FALLING, GROUNDED, JUMPING, State

SETTINGS = settings(
    max_examples=80,
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
PROFILES = st.sampled_from([(3.5, 6.5), (2.5, 4.0), (4.5, 8.0), (1.5, 3.0)])
UNIVERSAL = ChainSet.from_ids(
    {m: ("valid-cell", "blocked-diagonal") for m in (GROUNDED, JUMPING, FALLING)}, post=()
)


@st.composite
def levels(draw, min_w=6, max_w=12, min_h=5, max_h=9, density=0.3):
    """A random level with a solid bottom row; solids elsewhere with probability ~density."""
    w = draw(st.integers(min_w, max_w))
    h = draw(st.integers(min_h, max_h))
    cells = draw(st.lists(st.integers(0, 99), min_size=(h - 1) * w, max_size=(h - 1) * w))
    solid = (np.array(cells).reshape(h - 1, w) < density * 100).astype(np.uint8)
    tiles = np.vstack([solid, np.ones((1, w), dtype=np.uint8)])
    return Level(tiles=tiles)


@st.composite
def cases(draw, agents=((1, 1),), bottoms=("floor", "pit")):
    """(level, agent, bottom, (H, D), start, goal) with start and goal on ground cells."""
    level = draw(levels())
    agent = draw(st.sampled_from(agents))
    bottom = draw(st.sampled_from(bottoms))
    profile = draw(PROFILES)
    problem = Problem(level, PhysicsProfile.from_jump(*profile), agent=agent, bottom=bottom)
    ys, xs = np.nonzero(problem.coarse_body.ground)
    ground = sorted(zip(xs.tolist(), ys.tolist()))
    assume(len(ground) >= 2)
    start = draw(st.sampled_from(ground))
    goal = draw(st.sampled_from([c for c in ground if c != start]))
    return problem, start, goal


def assert_rate(seen: Counter, what: str, of: str, at_least: float) -> None:
    """``seen[what] / seen[of] >= at_least``, with the counts in the message."""
    assert seen[of] > 0 and seen[what] >= at_least * seen[of], (
        f"{what}: {seen[what]} of {seen[of]} {of} (want >= {at_least:.0%}); all counts {dict(seen)}"
    )


def describe(problem: Problem, start, goal) -> str:
    return (
        f"{start} -> {goal}, agent {problem.agent}, bottom {problem.bottom}, "
        f"H {problem.physics.jump_height:.2f} D {problem.physics.jump_distance:.2f}:\n"
        f"{to_text(problem.level)}"
    )


def test_paastar_paths_pass_indirect_validation():
    seen: Counter = Counter()

    @SETTINGS
    @given(cases(agents=((1, 1), (2, 1), (1, 2))))
    def prop(case):
        problem, start, goal = case
        result = problem.paastar(start, goal)
        where = describe(problem, start, goal)
        event(result.status)
        seen["queries"] += 1
        assert result.status in ("found", "unreachable"), where
        if not result.found:
            return
        seen["found"] += 1
        cells = path_cells(result)
        assert problem.validate(cells) == [], where
        assert cells[0] == problem.to_fine(start) and problem.to_coarse(cells[-1]) == goal, where
        # Every step is one of plain A*'s moves, and the cost is their sum.
        total = 0.0
        for a, b in zip(cells, cells[1:]):
            moves = dict(problem.geometric_successors(a))
            assert b in moves, where
            total += moves[b]
        assert total == pytest.approx(result.cost), where
        # The path ends grounded (the goal is a ground cell) and its states replay exactly.
        states, jumps = problem.replay(cells)
        assert jumps == [] and list(states) == list(result.fine_path), where
        assert result.fine_path[-1].mode == GROUNDED, where
        seen["jumping paths"] += any(s.mode == JUMPING for s in result.fine_path)

    prop()
    assert_rate(seen, "found", of="queries", at_least=0.2)
    assert_rate(seen, "jumping paths", of="found", at_least=0.1)


def test_paastar_reachable_implies_plain_astar_reachable_and_costs_more():
    seen: Counter = Counter()

    @SETTINGS
    @given(cases(agents=((1, 1), (2, 2))))
    def prop(case):
        problem, start, goal = case
        paa = problem.paastar(start, goal)
        plain = problem.plain_astar(start, goal)
        where = describe(problem, start, goal)
        seen["queries"] += 1
        assert plain.status in ("found", "unreachable"), where
        if paa.found:
            seen["paa* found"] += 1
            assert plain.found, where
            assert paa.cost >= plain.cost - 1e-9, where
        event(f"paa* {paa.status}, plain {plain.status}")
        if plain.found:
            seen["plain found"] += 1
            # Indirect validation of the geometric path agrees with PAA*: a path PAA* would
            # also take validates clean; when PAA* finds nothing, plain A*'s path has an
            # impossible jump.
            jumps = problem.validate(path_cells(plain))
            if not paa.found:
                seen["only plain found"] += 1
                assert jumps, where
        if not plain.found:
            assert not paa.found, where

    prop()
    assert_rate(seen, "paa* found", of="queries", at_least=0.2)
    # The interesting case (geometry allows, physics forbids) is exercised too. Under the
    # default variable jump and open top PAA* finds more, so this case is rarer than under
    # the paper's fixed impulse: 3 of 63 plain-found queries in a CI=true run (hypothesis'
    # CI profile draws other examples than a local run).
    assert_rate(seen, "only plain found", of="plain found", at_least=0.03)


def mirrored_cell(level: Level, agent, cell):
    # Positions are the body's bottom-left cell: the mirror of a body spanning x .. x+w-1
    # spans W-w-x .. W-1-x.
    return (level.width - agent[0] - cell[0], cell[1])


def test_mirror_image_gets_the_same_verdict_and_cost():
    seen: Counter = Counter()

    @SETTINGS
    @given(cases(agents=((1, 1), (2, 1), (2, 2))))
    def prop(case):
        problem, start, goal = case
        mirror = Problem(
            problem.level.mirrored(), problem.physics, agent=problem.agent, bottom=problem.bottom
        )
        a = problem.paastar(start, goal)
        b = mirror.paastar(
            mirrored_cell(problem.level, problem.agent, start),
            mirrored_cell(problem.level, problem.agent, goal),
        )
        where = describe(problem, start, goal)
        assert a.status == b.status, where
        assert a.cost == pytest.approx(b.cost), where
        pa = problem.plain_astar(start, goal)
        pb = mirror.plain_astar(
            mirrored_cell(problem.level, problem.agent, start),
            mirrored_cell(problem.level, problem.agent, goal),
        )
        assert pa.status == pb.status and pa.cost == pytest.approx(pb.cost), where
        seen["queries"] += 1
        seen["found"] += a.found

    prop()
    assert_rate(seen, "found", of="queries", at_least=0.2)


def test_mirror_symmetry_holds_at_factor_two():
    seen: Counter = Counter()

    @settings(SETTINGS, max_examples=25)
    @given(cases(agents=((1, 1), (2, 1))))
    def prop(case):
        problem, start, goal = case
        kw = {"agent": problem.agent, "factor": 2, "bottom": problem.bottom}
        a = Problem(problem.level, problem.physics, **kw).paastar(start, goal)
        b = Problem(problem.level.mirrored(), problem.physics, **kw).paastar(
            mirrored_cell(problem.level, problem.agent, start),
            mirrored_cell(problem.level, problem.agent, goal),
        )
        where = describe(problem, start, goal)
        assert a.status == b.status and a.cost == pytest.approx(b.cost), where
        seen["queries"] += 1
        seen["found"] += a.found

    prop()
    assert_rate(seen, "found", of="queries", at_least=0.2)


def test_geometric_successors_are_exactly_the_universal_filters():
    seen: Counter = Counter()

    @SETTINGS
    @given(
        levels(density=0.4),
        st.sampled_from([(1, 1), (2, 1), (1, 2), (2, 2)]),
        st.sampled_from(["floor", "pit"]),
    )
    def prop(level, agent, bottom):
        problem = Problem(level, PhysicsProfile.from_jump(3.5, 6.5), agent=agent, bottom=bottom)
        ctx = problem.ctx
        cost_of = {(dx, dy): c for dx, dy, c in MOVES}
        for y in range(ctx.height):
            for x in range(ctx.width):
                if not ctx.is_valid(x, y):
                    continue
                geometric = dict(problem.geometric_successors((x, y)))
                seen["valid cells"] += 1
                seen["with a move"] += bool(geometric)
                for mode in (GROUNDED, JUMPING, FALLING):
                    state = State(x, y, mode, x, y, 0.0 if mode != JUMPING else ctx.jump_v0y)
                    universal = {}
                    for (dx, dy), cost in cost_of.items():
                        cand = State(x + dx, y + dy, mode, x, y, state.v0y)
                        out = UNIVERSAL.step(state, cand, ctx)
                        if isinstance(out, State):
                            universal[(out.x, out.y)] = cost
                    assert universal == geometric, ((x, y), mode, to_text(level))
                # And PAA*'s physics-aware successors are a subset of them, at the same costs.
                state = problem.start_state((x, y))
                for nxt, cost in problem.successors(state):
                    assert geometric.get((nxt.x, nxt.y)) == cost
                    seen["physics-aware moves"] += 1

    prop()
    assert_rate(seen, "with a move", of="valid cells", at_least=0.5)
    assert seen["physics-aware moves"] >= seen["valid cells"], dict(seen)


def test_factor_two_paths_validate_and_never_beat_plain_astar():
    seen: Counter = Counter()

    @settings(SETTINGS, max_examples=25)
    @given(cases(bottoms=("floor",)))
    def prop(case):
        problem, start, goal = case
        fine = Problem(
            problem.level, problem.physics, agent=problem.agent, factor=2, bottom=problem.bottom
        )
        paa = fine.paastar(start, goal)
        where = describe(problem, start, goal)
        assert paa.status in ("found", "unreachable"), where
        seen["queries"] += 1
        if paa.found:
            seen["found"] += 1
            assert fine.validate(path_cells(paa)) == [], where
            plain = fine.plain_astar(start, goal)
            assert plain.found and paa.cost >= plain.cost - 1e-9, where
            assert paa.steps[0].x == start[0] and (paa.steps[-1].x, paa.steps[-1].y) == goal, where

    prop()
    assert_rate(seen, "found", of="queries", at_least=0.2)


def test_costs_are_euclidean_steps():
    assert {(dx, dy): c for dx, dy, c in MOVES} == {
        (dx, dy): math.hypot(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy
    }
