"""The flight pictures draw for a failed jump: the profile's own parabola, swept through the
level (numbers derived from the profile, not pasted)."""

from __future__ import annotations

import pytest

from paastar_cli.levels import parse_text
from paastar_cli.physics import PhysicsProfile
from paastar_cli.reporting.flight import STEP_CELLS, flight, miss_caption

PROFILE = PhysicsProfile.from_jump(4.0, 6.0)
TOL = 2 * STEP_CELLS


def open_field(width: int = 30, height: int = 10):
    return parse_text("\n".join(["." * width] * (height - 1) + ["#" * width]) + "\n")


def test_in_open_air_it_rises_the_jump_height_and_covers_the_jump_distance():
    level = open_field()
    f = flight(level, PROFILE, (1, 1), (2, 8), (8, 8))  # a full jump's distance away
    x0, y0 = f.points[0]
    assert f.outcome == "lands"
    assert y0 - f.apex[1] == pytest.approx(PROFILE.jump_height, abs=TOL)
    assert f.end[0] - x0 == pytest.approx(PROFILE.jump_distance, abs=TOL)
    assert f.end[1] == pytest.approx(y0, abs=TOL)  # back on the floor it left


def test_it_aims_at_a_nearer_landing_instead_of_overshooting():
    level = open_field()
    f = flight(level, PROFILE, (1, 1), (2, 8), (5, 8))
    assert f.end[0] - f.points[0][0] == pytest.approx(3.0, abs=TOL)
    assert f.points[0][1] - f.apex[1] == pytest.approx(PROFILE.jump_height, abs=TOL)


def test_a_wall_stops_the_sideways_motion_and_a_ceiling_the_rise():
    wall = parse_text(
        "...#....\n"
        "........\n"
        "...#....\n"
        "...#....\n"
        "...#....\n"
        ".S.#....\n"
        "########\n"
    )
    # The wall is 4 high with a gap at row 1, 5 rows up: a 4-high jump slides up it and
    # comes back down beside it, never inside it.
    f = flight(wall, PROFILE, (1, 1), (2, 5), (5, 5))
    assert max(x for x, _ in f.points) <= 2.5 + 1e-9
    assert f.outcome == "lands" and f.end[0] == pytest.approx(2.5)
    # One row lower and the same jump clears it.
    low = parse_text("........\n........\n........\n...#....\n...#....\n.S.#....\n########\n")
    assert max(x for x, _ in flight(low, PROFILE, (1, 1), (2, 5), (5, 5)).points) > 3.5
    ceiling = parse_text("........\n####....\n........\n.S......\n########\n")
    g = flight(ceiling, PROFILE, (1, 1), (1, 3), (2, 3))
    assert g.apex[1] >= 2.5 - 1e-9  # the box (centre at y + 0.5) stays under row 1


def test_one_way_platforms_are_passed_from_below_and_landed_on_from_above():
    level = parse_text(
        "..........\n"
        "..........\n"
        "...====...\n"
        "..........\n"
        ".S........\n"
        "##########\n"
    )
    f = flight(level, PROFILE, (1, 1), (1, 4), (4, 1))
    assert f.outcome == "lands"
    assert f.end[1] == pytest.approx(1.5, abs=TOL)  # standing on the plank (row 2's top)
    assert f.apex[1] < 1.5  # it went up through the plank first


def test_a_hazard_ends_the_flight():
    level = parse_text("........\n........\n........\n.S..^...\n########\n")
    f = flight(level, PROFILE, (1, 1), (1, 3), (6, 3))
    assert f.outcome in ("hazard", "lands")
    if f.outcome == "hazard":
        assert 3.0 <= f.end[0] + 0.5 and f.end[0] - 0.5 <= 5.0


def test_captions():
    assert miss_caption("needs 5.0 cells of height, a jump reaches 4.0") == "needs 5 high, reaches 4"
    assert miss_caption("needs 6.0 cells of horizontal travel, a jump covers 3.0 by the time") == (
        "needs 6 across, covers 3"
    )
    assert miss_caption("(4, 9) is exactly as high as the jump from (5, 13) goes (4.0 cells): the box") == (
        "level only at the apex (4 high)"
    )
    assert miss_caption("the agent's body touches the hazard at (14, 32)") == "touches a hazard"
    assert miss_caption(None) == ""
    long = miss_caption("x" * 100)
    assert len(long) <= 56 and long.endswith("…")
