"""The fast engine (ground graph) must give exactly the answers of the simple one (one PAA*
search per question), and the batch graph builder exactly the edges of the scalar one, under
every trajectory mode (``exact``, the default, and ``paper``)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels import load_level
from paastar_cli.levels.generate import generate
from paastar_cli.levels.model import Level
from paastar_cli.physics import resolve_profile
from paastar_cli.search import jumpgraph
from paastar_cli.search.filters import DEFAULT_TRAJECTORY, TRAJECTORY_MODES
from paastar_cli.search.problem import Problem

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))
MODES = sorted(TRAJECTORY_MODES)
every_mode = pytest.mark.parametrize("mode", MODES)


def test_every_mode_is_covered_and_the_default_first_of_all() -> None:
    assert DEFAULT_TRAJECTORY in MODES and set(MODES) == {"paper", "exact"}


def _summary(report):
    return (
        report.goal_status,
        [(ps.platform.y, ps.platform.x0, ps.reachable, ps.softlock) for ps in report.platforms],
        sorted(report.reachable_pairs) if report.reachable_pairs is not None else None,
        sorted((f.rule.id, f.cell) for f in report.findings),
    )


@every_mode
@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
@pytest.mark.parametrize("all_pairs", [False, True])
def test_fast_equals_pairwise_on_examples(path: Path, all_pairs: bool, mode: str) -> None:
    level = load_level(path)
    chains = TRAJECTORY_MODES[mode]
    runs = [
        check_level(
            Problem(level, resolve_profile(), chains=chains), level.spawn, level.goal, all_pairs=all_pairs, engine=e
        )
        for e in ("fast", "pairwise")
    ]
    assert _summary(runs[0]) == _summary(runs[1])


@every_mode
@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
@pytest.mark.parametrize("factor", [1, 2])
def test_batch_builder_equals_scalar_builder(path: Path, factor: int, mode: str) -> None:
    problem = Problem(load_level(path), resolve_profile(), factor=factor, chains=TRAJECTORY_MODES[mode])
    a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
    assert b.builder == "batch"
    assert a.edge_set() == b.edge_set()
    assert len(a.edge_set()) > len(a.nodes)  # a real graph: walking alone gives ~2 edges a node


levels = st.builds(
    generate,
    width=st.integers(12, 28),
    height=st.integers(6, 12),
    seed=st.integers(0, 10_000),
)


@every_mode
def test_fast_equals_pairwise_on_random_levels(mode: str) -> None:
    # Agreement on levels where nothing is reachable would prove nothing: count the reachable
    # ordered ledge pairs over all examples, and the spawn-to-goal checks that ran. Derandomized
    # so the rate asserted below is the same on every run (about half the pairs, 3 or 4 goals).
    seen = {"pairs": 0, "reachable": 0, "spawn_checks": 0, "goals_reached": 0}

    @settings(
        max_examples=25, deadline=None, database=None, derandomize=True,
        suppress_health_check=[HealthCheck.too_slow],
    )
    @given(
        level=levels,
        h=st.sampled_from([2.0, 3.5, 4.0]),
        d=st.sampled_from([3.0, 6.5, 9.0]),
        bottom=st.sampled_from(["floor", "pit"]),
        agent=st.sampled_from([(1, 1), (1, 2), (2, 1)]),
    )
    def agree(level: Level, h, d, bottom, agent) -> None:
        problem = Problem(
            level, resolve_profile(jump_height=h, jump_distance=d), agent=agent, bottom=bottom,
            chains=TRAJECTORY_MODES[mode],
        )

        def fits(cell):
            return cell is not None and bool(problem.coarse_body.valid[cell[1], cell[0]])

        spawn = level.spawn if fits(level.spawn) else None
        fast = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
        pair = check_level(problem, None, None, all_pairs=True, engine="pairwise", explain=False)
        assert sorted(fast.reachable_pairs) == sorted(pair.reachable_pairs)
        n = len(pair.ledges)
        seen["pairs"] += n * (n - 1)
        seen["reachable"] += len(pair.reachable_pairs)
        a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
        assert a.edge_set() == b.edge_set()
        if spawn is not None:
            goal = level.goal if fits(level.goal) else None
            f = check_level(problem, spawn, goal, engine="fast", explain=False)
            p = check_level(problem, spawn, goal, engine="pairwise", explain=False)
            assert _summary(f) == _summary(p)
            seen["spawn_checks"] += 1
            seen["goals_reached"] += p.goal_status == "reachable"

    agree()
    assert seen["reachable"] >= 0.2 * seen["pairs"], seen
    assert seen["spawn_checks"] >= 10 and seen["goals_reached"] >= 1, seen


@every_mode
def test_mid_air_goal_and_spawn_agree(mode: str) -> None:
    text = (
        "..........\n"
        "..........\n"
        "....G.....\n"
        "..........\n"
        "..S.......\n"
        "..........\n"
        "##########\n"
    )
    from paastar_cli.levels import parse_text

    level = parse_text(text)
    for h in (1.0, 4.0):
        problem = Problem(level, resolve_profile(jump_height=h), chains=TRAJECTORY_MODES[mode])
        fast = check_level(problem, level.spawn, level.goal, engine="fast")
        pair = check_level(problem, level.spawn, level.goal, engine="pairwise")
        assert fast.goal_status == pair.goal_status
    # The spawn drops to the floor (row 5), and a 4-cell jump reaches row 2 (rise 3) there.
    problem = Problem(level, resolve_profile(jump_height=4.0), chains=TRAJECTORY_MODES[mode])
    assert check_level(problem, level.spawn, level.goal).goal_status == "reachable"
    problem = Problem(level, resolve_profile(jump_height=1.0), chains=TRAJECTORY_MODES[mode])
    assert check_level(problem, level.spawn, level.goal).goal_status == "unreachable"


@every_mode
def test_mid_air_spawn_with_a_region_goal_agrees(mode: str) -> None:
    from paastar_cli.goals import Site, parse_spec, resolve_goal
    from paastar_cli.levels import parse_text

    # The spawn hangs in the air above a plateau and lands on it; the floor below the
    # plateau's edge can be fallen onto but never left. Without a goal there is nothing to
    # lose (no soft-locks); with the goal "the plateau's row" the floor is a soft-lock.
    text = (
        "..........\n"
        "..S.......\n"
        "..........\n"
        "..........\n"
        "#####.....\n"
        "#####.....\n"
        "#####.....\n"
        "#####.....\n"
        "##########\n"
    )
    level = parse_text(text)
    problem = Problem(level, resolve_profile(jump_height=2.0), chains=TRAJECTORY_MODES[mode])
    fast = check_level(problem, level.spawn, None, engine="fast")
    pair = check_level(problem, level.spawn, None, engine="pairwise")
    assert _summary(fast) == _summary(pair)
    assert [(ps.platform.label, ps.reachable, ps.softlock) for ps in fast.platforms] == [
        ("0..4,3", True, False), ("5..9,7", True, False)
    ]
    row = resolve_goal(parse_spec("row:3", "goal"), Site(level.width, level.height))
    fast = check_level(problem, level.spawn, row, engine="fast")
    pair = check_level(problem, level.spawn, row, engine="pairwise")
    assert _summary(fast) == _summary(pair) and fast.goal_status == "reachable"
    assert [(ps.platform.label, ps.softlock) for ps in fast.platforms] == [("0..4,3", False), ("5..9,7", True)]


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
@pytest.mark.parametrize("factor", [1, 2])
@pytest.mark.parametrize("mechanic", ["coyote_time", "run_acceleration"])
def test_late_jumps_and_run_ups_fast_equals_pairwise_and_batch_equals_scalar(path: Path, factor: int, mechanic: str) -> None:
    """Coyote time adds late jumps off every ledge, run acceleration takes speed from short
    run-ups (exact mode only): the ground graph's two builders and the two engines still
    agree, on every example and at factor 2, and each mechanic really changes the graph."""
    from paastar_cli.search.chains import EXACT

    level = load_level(path)
    physics = resolve_profile(**{mechanic: 0.1 if mechanic == "coyote_time" else 6.0})
    problem = Problem(level, physics, factor=factor, chains=EXACT, top="open")
    a, b = jumpgraph.build_scalar(problem), jumpgraph.build_batch(problem)
    assert a.edge_set() == b.edge_set()
    plain = jumpgraph.build_scalar(Problem(level, resolve_profile(), factor=factor, chains=EXACT, top="open"))
    if mechanic == "coyote_time":
        assert plain.edge_set() < a.edge_set()  # a late jump only adds edges, and here it does
    else:
        assert a.edge_set() < plain.edge_set()  # a short run-up only takes edges away
    runs = [
        check_level(problem, level.spawn, level.goal, all_pairs=True, engine=e) for e in ("fast", "pairwise")
    ]
    assert _summary(runs[0]) == _summary(runs[1])
