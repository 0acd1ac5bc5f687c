"""Bounded memory (issue 17): the --max-memory budget, the two-step estimate that refuses a
level before it is allocated, the address-space cap that turns a wrong estimate into a clean
error, and the bounded reach cache of the exact sweep (same answers with a tiny bound)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from paastar_cli import memory
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_OK
from paastar_cli.levels import load_level
from paastar_cli.physics import resolve_profile
from paastar_cli.search.filters import TRAJECTORY_MODES
from paastar_cli.search.filters import jump_trajectory_exact as exact
from paastar_cli.search.problem import Problem

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def one_error_line(r) -> str:
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert "Traceback" not in r.output and len(lines) == 1 and lines[0].startswith("error: "), r.output
    return lines[0]


@pytest.mark.parametrize(("text", "size"), [("2G", 2 * 1024**3), ("1500M", 1500 * 1024**2), ("2GiB", 2 * 1024**3),
                                            ("512mb", 512 * 1024**2), ("1.5G", 1536 * 1024**2)])
def test_sizes(text: str, size: int) -> None:
    assert memory.parse_size(text) == size


@pytest.mark.parametrize("text", ["lots", "", "-1G", "1X", "10", "16M"])
def test_bad_sizes_are_one_error_line(cli, text: str) -> None:
    r = cli.expect(EXIT_ERROR, "check", EXAMPLES / "clean.txt", "--max-memory", text)
    assert "--max-memory must be" in one_error_line(r)


def test_the_default_budget_is_half_the_machine() -> None:
    total = memory.machine_memory()
    assert total is None or memory.default_budget() == int(total * memory.DEFAULT_SHARE)


def test_a_level_over_the_budget_is_refused_with_the_estimate_before_allocation(cli, tmp_path: Path) -> None:
    lvl = tmp_path / "wide.txt"
    lvl.write_text(("." * 256 + "\n") * 79 + "#" * 256 + "\n")
    cells = 256 * 80 * 8 * 8
    r = cli.expect(EXIT_ERROR, "check", lvl, "--factor", "8", "--max-memory", "64M", "--format", "json")
    line = one_error_line(r)
    assert f"{lvl}: 256 x 80 cells at factor 8 needs about {memory.show_size(cells * memory.BYTES_PER_CELL)}" in line, line
    assert "over the --max-memory budget of 64 MiB" in line
    # anywhere on the line, also before the command
    small = tmp_path / "small.txt"
    small.write_text(".S..G\n#####\n")
    cli.expect(EXIT_OK, "--max-memory", "64M", "check", small, "--factor", "8")


def test_the_ground_graph_estimate_refuses_before_the_graph_is_built(cli, monkeypatch) -> None:
    import paastar_cli.search.jumpgraph as jumpgraph

    monkeypatch.setattr(memory, "BYTES_PER_REACH", 10**9)
    monkeypatch.setattr(jumpgraph, "build", lambda *a, **k: pytest.fail("the graph was built"))
    r = cli.expect(EXIT_ERROR, "check", EXAMPLES / "clean.txt", EXAMPLES / "detour.txt", "--max-memory", "1G")
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 2 and all("the ground graph needs about" in line for line in lines), r.output


def test_the_reach_estimate_is_of_the_order_of_the_graph(monkeypatch) -> None:
    problem = Problem(load_level(EXAMPLES / "detour.txt"), resolve_profile(), chains=TRAJECTORY_MODES["exact"])
    t = exact.tables(problem.ctx)
    pairs = 0
    ground = problem.body.ground
    for gy, gx in zip(*ground.nonzero(), strict=True):
        for v0y in (problem.ctx.jump_v0y, 0.0):
            a, n = t._reach(int(gx), int(gy), v0y)
            pairs += len(a) + len(n) + 1
    est = memory.reach_estimate(problem) / memory.BYTES_PER_REACH
    assert 0.5 * pairs <= est <= 3 * pairs, (est, pairs)


def test_running_out_of_memory_anyway_is_that_files_error(cli, monkeypatch) -> None:
    import paastar_cli.pipeline as pipeline

    real = pipeline.check_level

    def hungry(problem, *args, **kwargs):
        if problem.level.source.endswith("detour.txt"):
            raise MemoryError
        return real(problem, *args, **kwargs)

    monkeypatch.setattr(pipeline, "check_level", hungry)
    r = cli.expect(EXIT_ERROR, "check", EXAMPLES / "detour.txt", EXAMPLES / "clean.txt", "--max-memory", "3G")
    line = one_error_line(r)
    assert line.startswith(f"error: {EXAMPLES / 'detour.txt'}: out of memory within the --max-memory budget of 3.0 GiB")


def test_the_address_space_cap_turns_an_allocation_into_memory_error() -> None:
    code = (
        "from paastar_cli.memory import AddressSpaceLimit\n"
        "with AddressSpaceLimit(64 * 1024**2):\n"
        "    try:\n        bytearray(1024**3)\n    except MemoryError:\n        print('refused')\n"
        "x = bytearray(1024**3)\nprint('restored')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.stdout.split() == ["refused", "restored"], r.stderr


@pytest.mark.parametrize("name", ["detour.txt", "softlock_pit.txt", "unreachable_platform.txt"])
def test_a_tiny_reach_cache_gives_the_same_answers(name: str, monkeypatch) -> None:
    from paastar_cli.analysis.levelcheck import check_level

    level = load_level(EXAMPLES / name)

    def run():
        problem = Problem(level, resolve_profile(), chains=TRAJECTORY_MODES["exact"])
        # The scalar chain (one PAA* search per pair) is what reads the reach cache; the
        # graph builder indexes every take-off's sets once, without it.
        report = check_level(problem, level.spawn, level.goal, all_pairs=True, engine="pairwise")
        t = exact.tables(problem.ctx)
        return report, t

    full, _ = run()
    monkeypatch.setattr(exact, "REACH_CACHE_CELLS", 40)
    small, t = run()
    # at most the bound, or the one take-off whose sets alone are larger
    assert (t.cache_cells <= 40 or len(t.cache) == 1) and len(t.cache) >= 1, (t.cache_cells, len(t.cache))
    assert small.goal_status == full.goal_status
    assert sorted(small.reachable_pairs) == sorted(full.reachable_pairs)
    assert sorted((f.rule.id, f.cell) for f in small.findings) == sorted((f.rule.id, f.cell) for f in full.findings)
    assert len(full.reachable_pairs) > 0
