"""The simulator's physics: a full jump on flat ground rises H and lands D away; ceilings
bonk, walls stop, pits kill, one-way tiles hold from above only, hazards kill; and halving
the step changes no outcome on the shipped examples."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paastar_cli.levels import load_level
from paastar_cli.levels.model import Tile
from paastar_cli.physics import PhysicsProfile, resolve_profile
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.problem import Problem
from paastar_cli.sim.controller import verify_path
from paastar_cli.sim.groundtruth import GroundTruth, ledge_cells
from paastar_cli.sim.simulator import DEFAULT_DT, Simulator
from paastar_cli.sim.world import World

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))


def flat(width=40, height=12):
    tiles = np.zeros((height, width), np.uint8)
    tiles[-1, :] = Tile.SOLID
    return tiles


def full_jump(sim: Simulator, start=(2, 10)):
    s = sim.spawn(start)
    y0, top = s.y, s.y
    events = sim.step(s, 1.0, True)
    while not s.grounded and s.alive:
        events += sim.step(s, 1.0)
        top = min(top, s.y)
    return s, y0 - top, events


@pytest.mark.parametrize(("H", "D"), [(4.0, 6.0), (3.5, 6.5), (2.0, 6.0)])
def test_a_full_jump_rises_H_and_lands_D_away(H, D):
    p = PhysicsProfile.from_jump(H, D)
    sim = Simulator(World(flat()), p)
    s, rise, events = full_jump(sim)
    assert [e.kind for e in events] == ["jump", "land"]
    assert rise == pytest.approx(H, abs=1e-3)  # samples lie on the parabola; the apex within a step
    # The landing step moves x before y, so the travel exceeds D by at most one step of run.
    assert D - 1e-9 <= s.x - 2 <= D + p.run_speed * DEFAULT_DT + 1e-9
    assert s.t == pytest.approx(p.air_time, abs=DEFAULT_DT + 1e-9)
    assert s.y == 11.0 and s.grounded


def test_a_ceiling_bonks_the_jump_and_it_falls_from_there():
    tiles = flat()
    tiles[7, :] = Tile.SOLID  # ceiling: the box (feet at 11, top at 10) can rise 2 cells
    sim = Simulator(World(tiles), PhysicsProfile.from_jump(4.0, 6.0))
    s, rise, events = full_jump(sim)
    kinds = [e.kind for e in events]
    assert kinds == ["jump", "bonk", "land"]
    assert rise == pytest.approx(2.0, abs=1e-9)  # flush under the ceiling
    bonk = events[1]
    assert bonk.cell[1] == 7 and bonk.y == 9.0
    # fall from rest after the bonk: 2 cells take sqrt(4 / g) = 0.283 s after t_bonk
    assert s.t - bonk.t == pytest.approx((4.0 / 50.0) ** 0.5, abs=2 * DEFAULT_DT)


def test_a_wall_stops_the_box_flush():
    tiles = flat()
    tiles[8:11, 6] = Tile.SOLID
    sim = Simulator(World(tiles), resolve_profile())
    s = sim.spawn((2, 10))
    events = []
    for _ in range(200):
        events += sim.step(s, 1.0)
    assert s.x == 5.0 and s.grounded  # the 1-wide box ends flush against column 6
    assert any(e.kind == "wall" and e.cell == (6, 10) for e in events)
    wide = Simulator(World(tiles), resolve_profile(), agent=(2, 1))
    s = wide.spawn((1, 10))
    for _ in range(200):
        wide.step(s, 1.0)
    assert s.x == 4.0


@pytest.mark.parametrize(("bottom", "dies"), [("pit", True), ("floor", False)])
def test_walking_off_into_the_bottom_edge(bottom, dies):
    tiles = np.zeros((6, 12), np.uint8)
    tiles[5, :4] = Tile.SOLID
    sim = Simulator(World(tiles, bottom), resolve_profile())
    s = sim.spawn((1, 4))
    events = []
    for _ in range(400):
        events += sim.step(s, 1.0)
        if not s.alive or (s.grounded and s.x > 5):
            break
    kinds = [e.kind for e in events]
    assert "leave" in kinds
    assert (not s.alive) == dies
    if dies:
        assert kinds[-1] == "pit"
    else:
        assert s.grounded and s.y == 6.0  # stands on the floor edge below the grid


def test_one_way_tiles_hold_from_above_only_and_hazards_kill():
    tiles = flat()
    tiles[8, 0:10] = Tile.ONE_WAY  # 2 cells above the floor: jump through, land on top
    sim = Simulator(World(tiles), resolve_profile())
    s = sim.spawn((2, 10))
    events = sim.step(s, 0.0, True)
    while not s.grounded:
        events += sim.step(s, 0.0)
    assert [e.kind for e in events] == ["jump", "land"] and s.y == 8.0  # on the one-way
    tiles = flat()
    tiles[10, 6] = Tile.HAZARD
    sim = Simulator(World(tiles), resolve_profile())
    s = sim.spawn((2, 10))
    for _ in range(200):
        ev = sim.step(s, 1.0)
        if not s.alive:
            break
    assert not s.alive and ev[-1].kind == "hazard" and ev[-1].cell == (6, 10)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_halving_dt_changes_no_replay_outcome(path):
    level = load_level(path)
    for chains in (None, EXACT_CHAINSET):
        problem = Problem(level, resolve_profile(), **({"chains": chains} if chains else {}))
        result = problem.paastar(level.spawn, level.goal)
        if not result.found:
            continue
        a, b = (
            verify_path(problem, result, DEFAULT_DT),
            verify_path(problem, result, DEFAULT_DT / 2),
        )
        assert a.executed and b.executed
        assert [(j.take_off, j.landing, j.executed) for j in a.jumps] == [
            (j.take_off, j.landing, j.executed) for j in b.jumps
        ]
        assert [j.overhang > 0 for j in a.jumps] == [j.overhang > 0 for j in b.jumps]


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_halving_dt_changes_no_ground_truth_verdict(path):
    level = load_level(path)
    ledges = ledge_cells(level)
    for reading in ("strict", "lenient"):
        a = GroundTruth(level, resolve_profile(), dt=DEFAULT_DT).reachable_pairs(ledges, reading)
        b = GroundTruth(level, resolve_profile(), dt=DEFAULT_DT / 2).reachable_pairs(
            ledges, reading
        )
        assert a == b
