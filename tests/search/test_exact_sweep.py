"""The exact trajectory's sweep for all take-offs at once (filters/exact_sweep.py) finds, for
every take-off and take-off speed, exactly the sets of the scalar sweep it vectorises."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paastar_cli.levels import load_level
from paastar_cli.levels.generate import generate
from paastar_cli.physics import resolve_profile
from paastar_cli.search.filters import TRAJECTORY_MODES, exact_sweep
from paastar_cli.search.filters import jump_trajectory_exact as exact
from paastar_cli.search.filters.exact_sweep import sweep_all
from paastar_cli.search.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(autouse=True, params=[1, exact_sweep.MIN_GROUP], ids=["all-numpy", "default"])
def min_group(request, monkeypatch):
    """Every row swept with numpy (1), and the default split with the scalar sweep."""
    monkeypatch.setattr(exact_sweep, "MIN_GROUP", request.param)
    return request.param


def _both(problem: Problem) -> tuple[int, int]:
    """Compare on every take-off and every v0y the graph builder uses; (landings, air cells)."""
    t = exact.tables(problem.ctx)
    ground = np.flatnonzero(problem.body.ground.ravel())
    gy, gx = np.divmod(ground, t.w)
    speeds = {m[3] for mode in problem.moves for side in mode for m in side if m[3] is not None}
    speeds |= {0.0}
    landings = air = 0
    for v0y in sorted(speeds):
        (c_take, c_dx, c_dy), (r_take, r_dy, r_a, r_b) = sweep_all(t, gx, gy, v0y)
        got_cells: dict[int, set] = {}
        for k, dx, dy in zip(c_take.tolist(), c_dx.tolist(), c_dy.tolist(), strict=True):
            got_cells.setdefault(k, set()).add((dx, dy))
        got_near: dict[int, set] = {}
        for k, dy, a, b in zip(r_take.tolist(), r_dy.tolist(), r_a.tolist(), r_b.tolist(), strict=True):
            got_near.setdefault(k, set()).update((dx, dy) for dx in range(a, b + 1))
        for k, (x, y) in enumerate(zip(gx.tolist(), gy.tolist(), strict=True)):
            cells, near = t._reach(x, y, v0y)
            want_near = {(dx, dy) for dy, a, b in near for dx in range(a, b + 1)}
            assert got_cells.get(k, set()) == cells, (x, y, v0y)
            assert got_near.get(k, set()) == want_near, (x, y, v0y)
            landings += len(cells)
            air += len(want_near)
    return landings, air


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.txt")))
def test_examples(name: str) -> None:
    level = load_level(EXAMPLES / name)
    for factor in (1, 2):
        landings, air = _both(Problem(level, resolve_profile(), factor=factor, chains=TRAJECTORY_MODES["exact"]))
        assert landings > 0 and air > landings


@pytest.mark.parametrize("seed", range(6))
def test_generated_levels_and_other_air_controls(seed: int) -> None:
    level = generate(50, 18, seed=seed)
    air_control = ("steer", "full", "none")[seed % 3]
    physics = resolve_profile(air_control=air_control, max_fall_speed=12.0 if seed == 4 else None)
    landings, _ = _both(Problem(level, physics, factor=1 + seed % 2, chains=TRAJECTORY_MODES["exact"]))
    assert landings > 100


@pytest.mark.parametrize("mechanic", [{"coyote_time": 0.1}, {"run_acceleration": 6.0}])
def test_mechanics_only_the_scalar_sweep_has_go_there(mechanic: dict) -> None:
    """Coyote jumps and run-up caps: the batch sweep hands every take-off to the scalar one."""
    landings, _ = _both(Problem(generate(50, 18, seed=2), resolve_profile(**mechanic), chains=TRAJECTORY_MODES["exact"]))
    assert landings > 100
