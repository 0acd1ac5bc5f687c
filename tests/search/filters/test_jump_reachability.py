"""``jump-reachability`` (paper, Section 3, Figure 5b): uniformly accelerated motion on y and
uniform motion on x from the take-off cell. H = 3.5 and D = 6.5 cells unless stated.

With g = 50 cells/s^2: |v0y| = sqrt(2 g H) = 18.708 cells/s, air time 2 |v0y| / g = 0.748 s,
v0x = D / air time = 8.686 cells/s.
"""

from __future__ import annotations

import math

import pytest
from helpers import Reject, candidate, check, ctx_for, falling, jumping

from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.filters.jump_reachability import adjusted_run, reach

# An empty room; the take-off cell T = (1, 8) is on the floor. The filter reads only the
# candidate's offset from its take-off cell and v0y, never the grid.
ROOM = "\n".join(["." * 12] * 9 + ["#" * 12]) + "\n"
T = (1, 8)


def jump_to(dx: int, dy: int, **physics):
    ctx = ctx_for(ROOM, **physics)
    state = jumping(T[0], T[1], origin=T, ctx=ctx)
    cand = candidate(state, T[0] + dx, T[1] + dy)
    return cand, check("jump-reachability", state, cand, ctx)


def fall_to(dx: int, dy: int, **physics):
    ctx = ctx_for(ROOM, **physics)
    state = falling(T[0], T[1], origin=T, v0y=0.0)
    cand = candidate(state, T[0] + dx, T[1] + dy)
    return cand, check("jump-reachability", state, cand, ctx)


@pytest.mark.parametrize("rise", [1, 2, 3])
def test_accepts_heights_up_to_the_jump_height(rise):
    cand, out = jump_to(0, -rise)
    assert out is cand


def test_rejects_unreachable_height_with_the_numbers():
    # Figure 5b: a 4-cell rise with H = 3.5.
    _, out = jump_to(0, -4)
    assert isinstance(out, Reject)
    assert out.message == "needs 4.0 cells of height, a jump reaches 3.5"
    assert out.values["need"] == 4.0
    assert out.values["limit"] == pytest.approx(3.5)


@pytest.mark.parametrize(
    ("H", "rise", "ok"), [(2.0, 2, True), (2.0, 3, False), (4.0, 4, True), (4.0, 5, False)]
)
def test_the_height_limit_follows_H(H, rise, ok):
    _, out = jump_to(1, -rise, H=H)
    assert (not isinstance(out, Reject)) == ok


def test_a_fall_from_a_ledge_cannot_rise():
    _, out = fall_to(1, -1)
    assert isinstance(out, Reject)
    assert out.message == "needs 1.0 cells of height, a fall from a ledge cannot rise"


@pytest.mark.parametrize(("dx", "ok"), [(6, True), (-6, True), (7, False), (-7, False)])
def test_horizontal_reach_at_take_off_height_is_D(dx, ok):
    # A full jump travels D = 6.5 cells: landing 6 columns away is reachable, 7 is not.
    _, out = jump_to(dx, 0)
    assert (not isinstance(out, Reject)) == ok
    if not ok:
        assert out.message == (
            "needs 7.0 cells of horizontal travel, a jump covers 6.5 by the time it is "
            "0.0 cells level with the take-off"
        )


def test_horizontal_reach_above_take_off_uses_the_latest_time():
    # 3 cells up, the descending branch is at t = (18.708 + sqrt(350 - 300)) / 50 = 0.5156 s,
    # when the jump has covered 8.686 * 0.5156 = 4.48 cells: 4 columns away is fine, 5 is not.
    cand, out = jump_to(4, -3)
    assert out is cand
    _, out = jump_to(5, -3)
    assert isinstance(out, Reject)
    assert out.message == (
        "needs 5.0 cells of horizontal travel, a jump covers 4.5 by the time it is "
        "3.0 cells above the take-off"
    )


@pytest.mark.parametrize(
    ("dx", "dy", "ok"), [(5, 4, False), (5, 5, False), (5, 6, True), (4, 4, True), (1, 1, True)]
)
def test_a_walk_off_needs_one_cell_less_of_air_travel(dx, dy, ok):
    # Off a ledge (v0y = 0) the first column is walked: 5 across needs 4 cells of fall travel.
    # 4 down: t = sqrt(8 / 50) = 0.4 s covers 3.47; 5 down: 3.88; 6 down: 0.49 s covers 4.26.
    _, out = fall_to(dx, dy)
    need = dx - 1
    physics = PhysicsProfile.from_jump(3.5, 6.5)  # the module's H and D
    covered = physics.run_speed * math.sqrt(2 * dy / physics.gravity)
    assert ok == (need <= covered)
    assert (not isinstance(out, Reject)) == ok, getattr(out, "message", out)


def test_walk_off_rejection_carries_the_numbers():
    _, out = fall_to(5, 4)
    assert isinstance(out, Reject)
    assert out.message == (
        "needs 4.0 cells of horizontal travel, a fall covers 3.5 by the time it is "
        "4.0 cells below the take-off"
    )


def test_adjusted_run():
    assert [adjusted_run(dx, -1.0) for dx in (-3, 0, 3)] == [3, 0, 3]
    assert [adjusted_run(dx, 0.0) for dx in (-3, -1, 0, 1, 3)] == [2, 0, 0, 0, 2]


def test_numbers_are_in_search_cells_and_render_in_file_cells():
    # At factor 2 a search cell is half a file cell: 8 fine rows are 4 file rows.
    ctx = ctx_for(ROOM, factor=2)
    out = reach(ctx.physics, 0, -8, ctx.jump_v0y)
    assert isinstance(out, Reject)
    assert out.message == "needs 8.0 cells of height, a jump reaches 7.0"
    assert out.render(2) == "needs 4.0 cells of height, a jump reaches 3.5"
    assert reach(ctx.physics, 0, -7, ctx.jump_v0y) is None


def test_the_same_offset_gets_the_same_verdict_wherever_it_is():
    ctx = ctx_for(ROOM)
    verdicts = set()
    for gx in (1, 3):
        state = jumping(gx, 8, origin=(gx, 8), ctx=ctx)
        out = check("jump-reachability", state, candidate(state, gx + 5, 5), ctx)
        verdicts.add(out.message if isinstance(out, Reject) else None)
    assert len(verdicts) == 1
    assert verdicts != {None}


def test_reach_matches_the_kinematics_formula():
    # Exists t > 0 with dy = v0y t + g t^2 / 2 and v0x t >= |dx|, solved here independently
    # (latest root of the quadratic); offsets within 0.05 cells of the boundary are skipped.
    for H, D in ((3.5, 6.5), (2.0, 4.0), (5.0, 9.0)):
        p = PhysicsProfile.from_jump(H, D)
        for v0y in (-p.jump_speed, 0.0):
            for dy in range(-6, 8):
                for dx in range(-10, 11):
                    need = abs(dx) if v0y < 0 else max(abs(dx) - 1, 0)
                    disc = v0y * v0y + 2 * p.gravity * dy
                    if disc < 0:
                        ok, margin = False, 1.0
                    else:
                        t = (-v0y + math.sqrt(disc)) / p.gravity
                        ok, margin = p.run_speed * t >= need, abs(p.run_speed * t - need)
                    if margin < 0.05 or abs(-dy - p.rise_limit(v0y)) < 0.05:
                        continue
                    assert (reach(p, dx, dy, v0y) is None) == ok, (H, D, v0y, dx, dy)
