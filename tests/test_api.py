"""The Python API: the same answers as the CLI (compared with ``--format json``), frozen typed
records, the CLI's domain exceptions, and docs/api.md's examples run for real."""

from __future__ import annotations

import dataclasses
import doctest
import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import paastar_cli
from paastar_cli import Profile, check, level_from_array, level_from_text, load, path
from paastar_cli.cli import app
from paastar_cli.errors import LevelError, PaastarError, UsageError
from paastar_cli.levels import Tile
from paastar_cli.levels.generate import generate
from paastar_cli.levels.text import to_text

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
DOC = ROOT / "docs" / "api.md"
ENV = {"COLUMNS": "200", "NO_COLOR": "1", "TERM": "dumb"}
runner = CliRunner()


def untimed(doc):
    """The JSON without wall-clock figures (``*_ms``), which differ between any two runs."""
    if isinstance(doc, dict):
        return {k: untimed(v) for k, v in doc.items() if not k.endswith("_ms")}
    if isinstance(doc, list):
        return [untimed(v) for v in doc]
    return doc


def cli_json(*args: str) -> dict:
    r = runner.invoke(app, [str(a) for a in args], env=ENV)
    assert r.exit_code in (0, 1), r.output
    return json.loads(r.stdout)


FLAG_CASES = [
    ({}, []),
    ({"bottom": "pit"}, ["--bottom", "pit"]),
    ({"jump_height": 3.0, "jump_distance": 4.5}, ["--jump-height", "3", "--jump-distance", "4.5"]),
    ({"agent": "1x2"}, ["--agent", "1x2"]),
    ({"all_pairs": True}, ["--all-pairs"]),
    ({"trajectory": "paper", "engine": "pairwise"}, ["--trajectory", "paper", "--engine", "pairwise"]),
    ({"fail_on": ("goal", "softlock", "unreachable")}, ["--fail-on", "goal,softlock,unreachable"]),
]


@pytest.mark.parametrize("example", sorted(p.name for p in EXAMPLES.glob("*.txt")))
@pytest.mark.parametrize("settings, flags", FLAG_CASES, ids=[str(f) for _, f in FLAG_CASES])
def test_check_equals_the_cli_json(example: str, settings: dict, flags: list[str]) -> None:
    file = EXAMPLES / example
    level = level_from_text(file.read_text(), source=str(file))
    doc = cli_json("check", file, "--no-config", "--format", "json", *flags)
    assert untimed(check(level, **settings).to_json()) == untimed(doc["files"][0])


def test_check_equals_the_cli_on_editor_files_and_profiles() -> None:
    for name, flags, profile in [
        ("ldtk/world.ldtk#Level_1", [], None),
        ("godot/levels/level.tscn", ["--profile", "smb-small-mario"], "smb-small-mario"),
        ("ogmo/levels/level.json", ["--jump-height", "2"], Profile(jump_height=2)),
    ]:
        target = f"{EXAMPLES / name}"
        doc = cli_json("check", target, "--no-config", "--format", "json", *flags)
        result = check(load(target, no_config=True), profile)
        assert untimed(result.to_json()) == untimed(doc["files"][0]), name


def test_path_equals_the_cli_json(tmp_path: Path) -> None:
    for example, extra, kwargs in [
        ("detour.txt", [], {}),
        ("too_high.txt", [], {}),
        ("detour.txt", ["--jump-height", "2.5", "--verify"], {"jump_height": 2.5, "verify": True}),
    ]:
        file = EXAMPLES / example
        doc = cli_json("path", file, "--no-config", "--format", "json", *extra)
        answer = path(level_from_text(file.read_text(), source=str(file)), **kwargs)
        assert untimed(answer.to_json()) == untimed(doc), example
        assert answer.found == doc["found"] and list(answer.steps) == [(s["x"], s["y"]) for s in doc["path"]]


def test_results_are_frozen_and_typed() -> None:
    result = check(level_from_text((EXAMPLES / "softlock_pit.txt").read_text()))
    assert isinstance(result, paastar_cli.CheckResult)
    assert result.goal_reachable is True and result.goal_status == "reachable"
    assert [f.rule.id for f in result.findings] == ["PAA002"] and result.failing
    assert isinstance(result.findings, tuple) and isinstance(result.platforms, tuple)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.goal_reachable = False  # type: ignore[misc]
    answer = path(level_from_text((EXAMPLES / "too_high.txt").read_text()))
    assert answer.found is False and answer.status == "unreachable" and answer.cost is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        answer.found = True  # type: ignore[misc]
    assert (ROOT / "paastar_cli" / "py.typed").is_file()


def test_level_from_array_is_the_same_level_as_its_text() -> None:
    for seed in range(5):
        generated = generate(30, 10, seed=seed)
        again = level_from_array(generated.tiles.astype(np.int64), generated.spawn, generated.goal)
        text = level_from_text(to_text(generated))
        assert (again.tiles == text.tiles).all() and again.spawn == text.spawn and again.goal == text.goal
        assert untimed({**check(again).to_json(), "path": None}) == untimed({**check(text).to_json(), "path": None})


@pytest.mark.parametrize(
    "tiles, kwargs, message",
    [
        (np.zeros((2, 2, 2), dtype=int), {}, "2-D array, got shape"),
        (np.zeros((2, 2)), {}, "integer tile classes, got dtype float64"),
        (np.zeros((2, 2), dtype=bool), {}, "integer tile classes, got dtype bool"),
        (np.array([[0, 7], [1, 1]]), {}, r"cell \(1, 0\) holds 7, not a tile class"),
        (np.array([[0, 0], [1, 1]]), {"spawn": (0, 1)}, "spawn .* is inside a solid"),
        (np.array([[0, 0], [1, 1]]), {"goal": (5, 0)}, "goal .* is outside"),
    ],
)
def test_level_from_array_refuses_bad_arrays(tiles, kwargs, message: str) -> None:
    with pytest.raises(LevelError, match=message):
        level_from_array(tiles, **kwargs)


def test_bad_settings_are_the_clis_usage_errors() -> None:
    level = level_from_text("S..G\n####")
    for kwargs, message in [
        ({"agent": "0x1"}, "agent"),
        ({"jump_height": 3, "jump_speed": 9}, "jump"),
        ({"bottom": "lava"}, "--bottom must be one of"),
        ({"engine": "warp"}, "engine must be one of"),
        ({"fail_on": "everything"}, "fail_on"),
        ({"colour": "red"}, "unknown setting 'colour'"),
    ]:
        with pytest.raises(UsageError, match=message):
            check(level, **kwargs)
    with pytest.raises(UsageError, match="no spawn"):
        path(level_from_text("...G\n####"))
    with pytest.raises(PaastarError):
        Profile.named("moon-gravity")
    with pytest.raises(LevelError, match="unknown character 'Q'"):
        level_from_text("SQG\n###")


def test_load_reads_the_configuration_like_the_cli(tmp_path: Path) -> None:
    (tmp_path / "paastar.toml").write_text('[legend]\nsolid = ["W"]\n')
    (tmp_path / "l.txt").write_text("S.G\nWWW\n")
    assert load(tmp_path / "l.txt").tiles[1].tolist() == [Tile.SOLID] * 3
    with pytest.raises(LevelError, match="unknown character 'W'"):
        load(tmp_path / "l.txt", no_config=True)


# --- docs/api.md ----------------------------------------------------------------------------


def test_the_docs_doctests(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # the examples are named relative to the checkout, as in the docs
    result = doctest.testfile(str(DOC), module_relative=False, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 5 and result.failed == 0


def test_the_docs_batch_example_runs(capsys) -> None:
    text = DOC.read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.DOTALL)
    batch = next(b for b in blocks if "levels/s" in b)
    assert "N = 1000" in batch
    code = compile(batch.replace("N = 1000", "N = 12"), str(DOC), "exec")
    exec(code, {"__name__": "__docs__"})  # noqa: S102 - running the documented example is the test
    out = capsys.readouterr().out
    m = re.search(r"checked (\d+) levels in [\d.]+ s: ([\d.]+) levels/s; (\d+) playable", out)
    assert m is not None, out
    assert int(m.group(1)) == 12 and float(m.group(2)) > 0 and 0 < int(m.group(3)) <= 12


def test_path_and_check_agree_on_playability() -> None:
    found = 0
    for seed in range(16):
        level = generate(36, 12, seed=seed)
        assert level.spawn is not None and level.goal is not None
        for bottom in ("floor", "pit"):
            answer = path(level, bottom=bottom)
            assert answer.found == check(level, bottom=bottom).goal_reachable, (seed, bottom)
            found += answer.found
    assert 4 <= found <= 28  # a mix of playable and unplayable levels, not one kind
