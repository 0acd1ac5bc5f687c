"""``paastar bench`` (the paper's Tables 1 and 2, the crossover) and the paper-shaped maps of
``examples/paper/``. No timing assertions: only structure, counts and invariants."""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import problem_for
from PIL import Image

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.bench.harness import (
    PAPER_MAPS,
    Crossover,
    Quartiles,
    bench,
    ledge_pairs,
    ledges,
)
from paastar_cli.bench.render import csv_header
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_OK
from paastar_cli.levels import load_level
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.problem import Problem

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
PAPER = EXAMPLES / "paper"

# Floating platforms, a step, and a pit whose walls (4 rows above the block in it) are too
# high to climb: some A* paths validate, some do not, and some pairs are out of PAA*'s reach.
TINY = """\
..........
......###.
..........
..........
.##.......
.......###
###...####
###...####
###...####
###...####
###.#.####
"""

QUARTILE_KEYS = ("min", "q1", "median", "q3", "max")


def ordered(q: dict) -> bool:
    vals = [q[k] for k in QUARTILE_KEYS]
    return all(a <= b for a, b in itertools.pairwise(vals))


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.txt"
    p.write_text(TINY)
    return p


# Output formats ---------------------------------------------------------------------------


def test_json_has_both_algorithms_with_ordered_quartiles(cli, tiny: Path) -> None:
    r = cli("bench", tiny, "--factor", "1", "--factor", "2", "--format", "json", "--max-pairs", "12")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    assert isinstance(doc, list) and [c["factor"] for c in doc] == [1, 2]
    for conf in doc:
        assert conf["map"] == "tiny" and conf["dimensions"] == f"{10 * conf['factor']}x{11 * conf['factor']}"
        assert conf["pairs"] == 12 < conf["pairs_total"] and conf["sampled"] is True
        assert conf["precompute_ms"] > 0
        astar, paa = conf["astar"], conf["paastar"]
        assert {"found", "validated", "time_s", "memory_mb"} <= set(astar)
        assert {"found", "time_s", "memory_mb"} <= set(paa) and "validated" not in paa
        assert 0 <= astar["validated"] <= astar["found"] <= conf["pairs"]
        assert paa["found"] <= astar["found"]  # a traversable path is a geometric one
        for algo in (astar, paa):
            for metric in ("time_s", "memory_mb"):
                assert set(algo[metric]) == set(QUARTILE_KEYS)
                assert ordered(algo[metric]), algo[metric]
                assert algo[metric]["min"] >= 0
        assert conf["ratios"]["time"] == pytest.approx(paa["time_s"]["median"] / astar["time_s"]["median"])
        assert conf["ratios"]["memory"] == pytest.approx(paa["memory_mb"]["median"] / astar["memory_mb"]["median"])
        assert conf["anomalies"] == []


def test_counts_equal_a_direct_count_through_problem() -> None:
    problem = problem_for(TINY)
    cells = ledges(problem)
    a_found = a_valid = p_found = 0
    for a in cells:
        for b in cells:
            if a == b:
                continue
            plain = problem.plain_astar(a, b)
            a_found += plain.found
            a_valid += plain.found and problem.validate(plain.fine_path) == []
            p_found += problem.paastar(a, b).found
    result = bench(problem, memory=False, with_all_pairs=True)
    assert result.pairs == result.pairs_total == len(cells) * (len(cells) - 1)
    assert (result.astar.found, result.astar.validated, result.paastar.found) == (a_found, a_valid, p_found)
    full = result.all_pairs  # --all-pairs-counts: untimed, PAA* read from the ground graph
    assert full is not None
    assert (full.pairs, full.astar_found, full.astar_validated, full.paastar_found) == (
        result.pairs, a_found, a_valid, p_found)
    # the tiny level is built so that the three counts differ
    assert a_valid < p_found < a_found, (a_valid, p_found, a_found)
    assert result.astar.memory_mb is None and result.paastar.memory_mb is None


def test_csv_has_the_header_and_one_row_per_configuration(cli, tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "bench.csv"
    r = cli("bench", tiny, "--factor", "1", "--factor", "2", "--csv", out, "--format", "json", "--max-pairs", "8")
    assert r.exit_code == EXIT_OK, r.output
    rows = list(csv.reader(io.StringIO(out.read_text())))
    assert rows[0] == csv_header()
    assert len(rows) == 3
    doc = json.loads(r.stdout)
    for row, conf in zip(rows[1:], doc):
        rec = dict(zip(rows[0], row))
        assert rec["factor"] == str(conf["factor"])
        assert int(rec["astar_validated"]) == conf["astar"]["validated"]
        assert int(rec["paastar_found"]) == conf["paastar"]["found"]
        assert float(rec["paastar_time_s_median"]) == pytest.approx(conf["paastar"]["time_s"]["median"])
    # --format csv prints the same table on stdout
    r2 = cli("bench", tiny, "--format", "csv", "--no-memory", "--max-pairs", "4")
    assert r2.exit_code == EXIT_OK, r2.output
    lines = r2.stdout.splitlines()
    assert lines[0].split(",") == csv_header() and len(lines) == 2


def test_plot_writes_a_png(cli, tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "box.png"
    r = cli("bench", tiny, "--plot", out, "--max-pairs", "10")
    assert r.exit_code == EXIT_OK, r.output
    with Image.open(out) as im:
        assert im.format == "PNG"
        w, h = im.size
        colours = {c for _, c in im.convert("RGB").getcolors(maxcolors=1 << 20)}
    assert w > 100 and h > 300
    assert (200, 50, 50) in colours and (30, 150, 60) in colours  # an A* and a PAA* box
    mask = os.umask(0)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask  # a normal file, not mkstemp's 0600


def test_csv_into_a_missing_folder_is_one_error_line(cli, tiny: Path, tmp_path: Path) -> None:
    r = cli("bench", tiny, "--csv", tmp_path / "nowhere" / "b.csv", "--max-pairs", "2", "--no-memory")
    assert r.exit_code == EXIT_ERROR
    assert "does not exist" in r.output and "Traceback" not in r.output


def test_table_output_names_both_tables(cli, tiny: Path) -> None:
    r = cli("bench", tiny, "--max-pairs", "5", "--crossover")
    assert r.exit_code == EXIT_OK, r.output
    for text in ("Table 1", "Table 2", "PAA* / A* at the median", "Crossover", "5 of", "seeded sample"):
        assert text in r.stdout, r.stdout


def test_bad_options_exit_2_with_one_line(cli, tiny: Path) -> None:
    r = cli("bench", tiny, "--format", "xml")
    assert r.exit_code == EXIT_ERROR, r.output
    r = cli("bench", tiny, "--plot", tiny)
    assert r.exit_code == EXIT_ERROR and "refusing to overwrite" in r.output


# Sampling ---------------------------------------------------------------------------------


def test_sampling_is_deterministic_and_reported(cli, tiny: Path) -> None:
    problem = problem_for(TINY)
    all_pairs, total = ledge_pairs(problem)
    a, t1 = ledge_pairs(problem, 7, seed=3)
    b, t2 = ledge_pairs(problem, 7, seed=3)
    c, _ = ledge_pairs(problem, 7, seed=4)
    assert t1 == t2 == total == len(all_pairs) > 7
    assert a == b and len(a) == 7 and set(a) <= set(all_pairs) and a != c
    # the same cells at another factor
    assert ledge_pairs(problem_for(TINY, factor=2), 7, seed=3)[0] == a
    r = cli("bench", tiny, "--max-pairs", "7", "--seed", "3", "--format", "json", "--no-memory")
    conf = json.loads(r.stdout)[0]
    assert (conf["pairs"], conf["pairs_total"], conf["sampled"], conf["seed"]) == (7, total, True, 3)
    assert conf["astar"]["memory_mb"] is None
    assert f"7 of {total} ordered ledge pairs" in r.stderr


# Crossover --------------------------------------------------------------------------------


def test_crossover_agrees_with_paastar_and_reports_n_star(cli, tiny: Path) -> None:
    r = cli("bench", tiny, "--crossover", "--format", "json", "--no-memory", "--build-repeats", "2", "--max-pairs", "20")
    assert r.exit_code == EXIT_OK, r.output
    c = json.loads(r.stdout)[0]["crossover"]
    assert c["agree"] == c["queries"] > 0  # the graph answers every query as PAA* does
    assert len(c["build_runs_s"]) == 2 and c["build_s"] > 0 and c["graph_edges"] > 0
    assert ordered(c["graph_query_s"]) and ordered(c["paastar_query_s"])
    gain = c["paastar_query_s"]["median"] - c["graph_query_s"]["median"]
    if gain > 0:
        assert c["n_star"] == pytest.approx(c["build_s"] / gain)
    else:
        assert c["n_star"] is None


def test_n_star_formula() -> None:
    def q(m: float) -> Quartiles:
        return Quartiles(m, m, m, m, m, 1)

    c = Crossover(2.0, (2.0,), q(0.001), q(0.101), 10, 5, 5, 0.2, 0.001, 11)
    assert c.n_star == pytest.approx(20.0)
    assert c.n_star_mean == pytest.approx(2.0 / 0.199)
    assert Crossover(2.0, (2.0,), q(0.2), q(0.1), 10, 5, 5, 0.1, 0.2, None).n_star is None


def test_quartiles_are_ordered_and_nan_when_empty() -> None:
    q = Quartiles.of([0.5, 3.0, 0.1, 9.0, 2.0, 2.0])
    assert q.min <= q.q1 <= q.median <= q.q3 <= q.max and (q.min, q.max, q.n) == (0.1, 9.0, 6)
    assert all(math.isnan(v) for v in Quartiles.of([]).as_dict().values())


# Configuration and legends ---------------------------------------------------------------


def test_configuration_is_read_and_flags_override_it(cli, tiny: Path) -> None:
    (tiny.parent / "paastar.toml").write_text("[physics]\njump_height = 2.5\njump_distance = 5.0\nfactor = 2\n")
    conf = json.loads(cli("bench", tiny, "--max-pairs", "3", "--no-memory", "--format", "json").stdout)[0]
    assert (conf["physics"]["jump_height"], conf["physics"]["jump_distance"], conf["factor"]) == (
        pytest.approx(2.5), pytest.approx(5.0), 2)
    r = cli("bench", tiny, "--max-pairs", "3", "--no-memory", "--format", "json", "--jump-height", "3", "--factor", "1")
    conf = json.loads(r.stdout)[0]
    assert (conf["physics"]["jump_height"], conf["physics"]["jump_distance"], conf["factor"]) == (
        pytest.approx(3.0), pytest.approx(5.0), 1)
    conf = json.loads(cli("bench", tiny, "--max-pairs", "3", "--no-memory", "--format", "json", "--no-config").stdout)[0]
    assert (conf["physics"]["jump_height"], conf["factor"]) == (pytest.approx(4.0), 1)


def test_builtin_vglc_legend(cli, tmp_path: Path) -> None:
    level = tmp_path / "mario.txt"  # VGLC SMB: 'S' is a brick, not a spawn
    level.write_text("----------\n----SS----\n----------\n--------X-\nXXXX--XXXX\nXXXX--XXXX\n")
    r = cli("bench", level, "--legend", "vglc-smb", "--no-memory", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    conf = json.loads(r.stdout)[0]
    assert conf["ledges"] >= 4 and conf["pairs"] == conf["pairs_total"] > 0
    r = cli("bench", level, "--no-memory")  # the default legend has no 'S' brick: a second spawn
    assert r.exit_code == EXIT_ERROR and "second spawn" in r.output
    cli.expect(EXIT_ERROR, "bench", level, "--legend", "no-such-legend")
# The paper-shaped maps --------------------------------------------------------------------

DIMENSIONS = {
    "smb_1_3_like.txt": (176, 23),
    "lion_king_like.txt": (63, 86),
    "sotn_gallery_like.txt": (96, 41),
    "sotn_stairs_like.txt": (45, 105),
}


def test_make_maps_regenerates_byte_identical_maps(tmp_path: Path) -> None:
    r = subprocess.run(
        [sys.executable, str(PAPER / "make_maps.py"), "--out", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.glob("*.txt")) == sorted(PAPER_MAPS)
    for name in PAPER_MAPS:
        assert (tmp_path / name).read_bytes() == (PAPER / name).read_bytes(), f"{name} differs from make_maps.py's output"


@pytest.mark.parametrize("name", sorted(PAPER_MAPS))
def test_paper_map_dimensions_and_profile(name: str) -> None:
    assert set(DIMENSIONS) == set(PAPER_MAPS)
    level = load_level(PAPER / name)
    assert (level.width, level.height) == DIMENSIONS[name]
    assert level.spawn is not None and level.goal is not None
    H, D = PAPER_MAPS[name]
    assert name.removesuffix(".txt").replace("_", " ") in (PAPER / "README.md").read_text().replace("_", " ")
    assert f"{H:g}" in (PAPER / "README.md").read_text() and f"{D:g}" in (PAPER / "README.md").read_text()


def _check(level, H: float, D: float):
    problem = Problem(level, PhysicsProfile.from_jump(H, D))
    return check_level(problem, level.spawn, level.goal, all_pairs=True, explain=False)


def _reachable_pairs(level, H: float, D: float) -> set:
    return set(_check(level, H, D).reachable_pairs or [])


@pytest.mark.parametrize("name", sorted(PAPER_MAPS))
def test_paper_map_jumps_are_at_the_limit(name: str) -> None:
    """With its profile, some pair is reachable by PAA* while plain A*'s path for it fails
    validation; and a profile 0.6 cells weaker in height, or in distance, loses pairs."""
    level = load_level(PAPER / name)
    H, D = PAPER_MAPS[name]
    problem = Problem(level, PhysicsProfile.from_jump(H, D))
    report = _check(level, H, D)
    reachable = set(report.reachable_pairs or [])
    # Each map can be finished with its profile, and most ledge pairs reach each other.
    assert report.goal_status == "reachable", f"{name}: {report.goal_status}"
    n = len(ledges(problem))
    assert len(reachable) >= 0.8 * n * (n - 1), f"{name}: {len(reachable)} of {n * (n - 1)} ledge pairs"
    # the shortest reachable pairs first: their PAA* searches are the cheapest
    for a, b in sorted(reachable, key=lambda p: abs(p[0][0] - p[1][0]) + abs(p[0][1] - p[1][1])):
        plain = problem.plain_astar(a, b)
        if plain.found and problem.validate(plain.fine_path):
            assert problem.paastar(a, b).found, (a, b)
            break
    else:
        pytest.fail(f"{name}: every reachable pair's plain A* path validates")
    for weaker in ((H - 0.6, D), (H, D - 0.6)):
        lost = reachable - _reachable_pairs(level, *weaker)
        assert lost, f"{name}: the profile {weaker} reaches every pair that {(H, D)} does"


def test_paper_profiles_option_uses_the_table(cli) -> None:
    name = "sotn_stairs_like.txt"
    r = cli("bench", PAPER / name, "--paper-profiles", "--max-pairs", "2", "--no-memory", "--format", "json",
               "--jump-height", "9")
    assert r.exit_code == EXIT_OK, r.output
    conf = json.loads(r.stdout)[0]
    H, D = PAPER_MAPS[name]
    assert conf["physics"]["jump_height"] == pytest.approx(H)
    assert conf["physics"]["jump_distance"] == pytest.approx(D)
    assert (conf["pairs"], conf["sampled"]) == (2, True)


def test_old_import_paths_still_work() -> None:
    # The harness moved out of analysis/ and the rendering out of the command; the old
    # paths re-export the same objects, so scripts written against them keep working.
    from paastar_cli.analysis import bench as old_harness
    from paastar_cli.bench import harness, render
    from paastar_cli.commands import bench as command

    assert old_harness.bench is harness.bench and old_harness.PAPER_MAPS is harness.PAPER_MAPS
    assert command.csv_header is render.csv_header
